// The nominal inverse z^-m Phat^-1 (Y Prop. 3, O Fig. 1) and the baseline PI-lead (core/plant.h).
#include "core/plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/design.h"
#include "core/errors.h"
#include "core/presets.h"
#include "core/project.h"

using namespace waterbed;

namespace {

double relErr(cplx a, cplx b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

void expectField(const std::function<void()>& f, const std::string& field) {
    try {
        f();
        ADD_FAILURE() << "accepted invalid " << field;
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), field) << e.what();
    }
}

/// z^-m Phat^-1 is proper and stable, and (z^-m Phat^-1) Phat = z^-m.
void expectStableExactInverse(const NominalInverse& inv) {
    EXPECT_LT(maxAbs(inv.zmPhatInv.den.zRoots()), 1.0);
    for (double w : {0.05, 0.7, 2.2, 3.1}) {
        const cplx x = std::polar(1.0, -w);
        EXPECT_LT(relErr(inv.zmPhatInv.evalX(x) * inv.phat.evalX(x), std::pow(x, inv.m)), 1e-13)
            << w;
    }
}

}  // namespace

TEST(WaferStage, NominalInverseReproducesYSec41) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    EXPECT_EQ(b.inverse.m, 2);
    // z^-m Phat^-1 = 10^7/3.47655 (z - 1)^2 / (z^2 + 0.8 z) = (1 - 2x + x^2) / (k (1 + 0.8 x)).
    const Polynomial num = b.loop.zmPhatInv.numX(), den = b.loop.zmPhatInv.denX();
    ASSERT_EQ(num.size(), 3u);
    ASSERT_EQ(den.size(), 2u);
    EXPECT_NEAR(num[1] / num[0], -2.0, 1e-15);
    EXPECT_NEAR(num[2] / num[0], 1.0, 1e-15);
    EXPECT_NEAR(den[1] / den[0], 0.8, 1e-15);
    const double k = den[0] / num[0];
    // Gain matched at DC: 3.129e-7 * 2 / 1.8 = 3.476667e-7; the paper prints 3.47655e-7
    // (3.4e-5 relative, within the paper's rounding of the plant gain).
    EXPECT_NEAR(k, 3.129e-7 * 2.0 / 1.8, 1e-22);
    EXPECT_NEAR(k / 3.47655e-7, 1.0, 5e-5);
    ASSERT_FALSE(b.inverse.warnings.empty());
    EXPECT_NE(b.inverse.warnings[0].find("moved to -0.8"), std::string::npos)
        << b.inverse.warnings[0];
}

TEST(NominalInverse, StablePlantZerosAreKept) {
    // P = 0.5 (z - 0.5) / (z^2 (z - 0.9)): relative degree 2, minimum phase.
    const TransferFunction p = TransferFunction::fromZpk({0.5}, {0.0, 0.0, 0.9}, 0.5, "plant");
    const NominalInverse inv = nominalInverse(p, 1000.0, InverseRule{});
    EXPECT_EQ(inv.m, 2);
    EXPECT_TRUE(inv.warnings.empty());
    for (double w : {0.0, 0.3, 2.0}) {
        EXPECT_LT(relErr(inv.phat.evalW(w), p.evalW(w)), 1e-14) << w;  // Phat = P
    }
    expectStableExactInverse(inv);
}

TEST(NominalInverse, MoveAndMirrorRulesMatchTheGainWhereAsked) {
    // Non-minimum phase zero at z = 1.25 and a zero on the unit circle at z = -1.
    const TransferFunction p =
        TransferFunction::fromZpk({1.25, -1.0}, {0.0, 0.3, 0.6, 0.9}, 2.0, "plant");
    const double fs = 1000.0;
    for (const InverseRule::Kind kind : {InverseRule::Kind::Move, InverseRule::Kind::Mirror}) {
        for (double matchHz : {0.0, 120.0}) {
            SCOPED_TRACE(matchHz);
            const NominalInverse inv = nominalInverse(p, fs, InverseRule{kind, 0.7, matchHz});
            EXPECT_EQ(inv.warnings.size(), 2u);
            std::vector<cplx> z = inv.phat.num.zRoots();
            std::sort(z.begin(), z.end(), [](cplx a, cplx b) { return a.real() < b.real(); });
            ASSERT_EQ(z.size(), 2u);
            // On the circle: always moved to rho; outside: to rho or to 1/conj(z).
            EXPECT_NEAR(std::abs(z[0] - (-0.7)), 0.0, 1e-15);
            const double expect = kind == InverseRule::Kind::Move ? 0.7 : 1.0 / 1.25;
            EXPECT_NEAR(std::abs(z[1] - expect), 0.0, 1e-15);
            // Gain re-matched: Phat = P at DC (value and sign), |Phat| = |P| elsewhere.
            const double w0 = toRad(matchHz, fs);
            if (matchHz == 0.0) {
                EXPECT_LT(relErr(inv.phat.evalW(0.0), p.evalW(0.0)), 1e-14);
            } else {
                EXPECT_NEAR(std::abs(inv.phat.evalW(w0)) / std::abs(p.evalW(w0)), 1.0, 1e-14);
            }
            expectStableExactInverse(inv);
        }
    }
}

TEST(NominalInverse, BadRulesNameTheField) {
    const TransferFunction p = TransferFunction::fromZpk({1.0}, {0.0, 0.5}, 1.0, "plant");
    expectField(
        [&] {
            nominalInverse(p, 1000.0, InverseRule{InverseRule::Kind::Move, 1.0, 0.0});
        },
        "inverse.rho");
    expectField(
        [&] {
            nominalInverse(p, 1000.0, InverseRule{InverseRule::Kind::Move, 0.8, 500.0});
        },
        "inverse.matchHz");
    // Matching at DC where the plant has its zero z = 1: no gain to match.
    expectField(
        [&] {
            nominalInverse(p, 1000.0, InverseRule{InverseRule::Kind::Move, 0.8, 0.0});
        },
        "inverse.matchHz");
    EXPECT_NO_THROW(nominalInverse(p, 1000.0, InverseRule{InverseRule::Kind::Move, 0.8, 50.0}));
}

// Issue 15: a gain match on a plant zero is refused, named, never turned into numbers.
TEST(NominalInverse, MatchOnAPlantZeroIsRefused) {
    // The plant: a double zero at z = 1 (DC gain ~1e-17 after root finding), matched at
    // DC; and a single zero on the circle at 100 Hz matched there.
    const double fs = 2500.0;
    const TransferFunction dz = TransferFunction::fromZpk({1.0, 1.0}, {0.0, 0.5, 0.6}, 1.0, "p");
    expectField([&] { nominalInverse(dz, fs, InverseRule{}); }, "inverse.matchHz");
    const cplx z100 = std::polar(1.0, toRad(100.0, fs));
    const TransferFunction p100 =
        TransferFunction::fromZpk({z100, std::conj(z100)}, {0.0, 0.5, 0.6}, 1.0, "p");
    InverseRule at100;
    at100.matchHz = 100.0;
    expectField([&] { nominalInverse(p100, fs, at100); }, "inverse.matchHz");
    // Elsewhere the same plants are fine, and a zero next to (not on) the match frequency is
    // refused exactly when its relative gain falls below the stated tolerance.
    InverseRule at300;
    at300.matchHz = 300.0;
    EXPECT_NO_THROW(nominalInverse(dz, fs, at300));
    EXPECT_NO_THROW(nominalInverse(p100, fs, at300));
    InverseRule near = at100;
    near.matchHz = 100.01;  // |B| there 3.2e-6 of its peak (3.2e-7 at 100.001 Hz)
    EXPECT_NO_THROW(nominalInverse(p100, fs, near));
    near.minRelativeGain = 1e-4;
    expectField([&] { nominalInverse(p100, fs, near); }, "inverse.matchHz");
    InverseRule bad;
    bad.minRelativeGain = 1.0;
    expectField([&] { nominalInverse(p100, fs, bad); }, "inverse.minRelativeGain");
}

// Selective inversion (issue 15): an FIR-representable inverse is recovered exactly, the fit is
// the weighted least-squares optimum (normal equations), and the reported error is the fit's.
TEST(SelectiveInverse, RecoversAnFirInverseAndReportsItsError) {
    const double fs = 800.0;
    // P = z^-1 (1 - 0.3 z^-1) / (1 - 0.5 z^-1 + 0.2 z^-2): z^-1 P^-1 = (1 - 0.5 z^-1 +
    // 0.2 z^-2) / (1 - 0.3 z^-1) is IIR; with the FIR plant P = z^-1 / (1 - 0.5 z^-1 + 0.2
    // z^-2), z^-1 P^-1 = 1 - 0.5 z^-1 + 0.2 z^-2 exactly.
    const TransferFunction fir = TransferFunction::fromX({0.0, 1.0}, {1.0, -0.5, 0.2}, "p");
    InverseRule r;
    r.kind = InverseRule::Kind::Selective;
    r.fitLoHz = 45.0;
    r.fitHiHz = 100.0;
    r.taps = 3;
    r.ridge = 0.0;
    r.outsideWeight = 0.0;  // else |F P| outside the region is pulled towards 0 as well
    const NominalInverse inv = selectiveInverse(fir, fs, 1, r);
    const std::vector<double> want = {1.0, -0.5, 0.2};
    const Polynomial got = inv.zmPhatInv.numX();
    for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_NEAR(got[i], want[i], 1e-10) << i;
    }
    EXPECT_LT(inv.fitErrorMax, 1e-9);
    EXPECT_TRUE(inv.delayIncluded);

    // An IIR inverse: the error is no longer zero, and the reported max / rms are those of
    // |z^m P F - 1| over the region (checked on a finer grid: the max is within 1 %).
    const TransferFunction iir = TransferFunction::fromX({0.0, 1.0, -0.3}, {1.0, -0.5, 0.2}, "p");
    r.taps = 4;
    r.ridge = 1e-8;
    r.outsideWeight = 1e-3;
    const NominalInverse approx = selectiveInverse(iir, fs, 1, r);
    double maxE = 0.0;
    for (int k = 0; k <= 2000; ++k) {
        const double w = toRad(45.0 + 55.0 * k / 2000.0, fs);
        maxE = std::max(
            maxE, std::abs(approx.zmPhatInv.evalW(w) * iir.evalW(w) * std::polar(1.0, w) - 1.0));
    }
    EXPECT_GT(approx.fitErrorMax, 0.0);
    EXPECT_NEAR(approx.fitErrorMax, maxE, 0.01 * maxE);
    EXPECT_LE(approx.fitErrorRms, approx.fitErrorMax);
    // More taps never fit worse (the 4-tap solution is one of the 8-tap candidates).
    r.taps = 8;
    EXPECT_LE(selectiveInverse(iir, fs, 1, r).fitErrorRms, approx.fitErrorRms * (1 + 1e-9));

    InverseRule empty = r;
    empty.fitHiHz = 45.0;
    expectField([&] { selectiveInverse(iir, fs, 1, empty); }, "inverse.fitHiHz");
}

TEST(GivenInverse, UsedAsGivenWhenProperAndStable) {
    const TransferFunction p = TransferFunction::fromX({0.0, 1.0}, {1.0, -0.5}, "p");
    const TransferFunction g = TransferFunction::fromX({1.0, -0.5}, {1.0, -0.1}, "g");
    const NominalInverse inv = givenInverse(p, g, 1);
    EXPECT_LT(relErr(inv.zmPhatInv.evalW(0.3), g.evalW(0.3)), 1e-15);
    EXPECT_TRUE(inv.delayIncluded);
    // A pole on the circle (the benchmark's published H-infinity inverse inverts the plant's
    // double DC zero with a double pole at |z| = 1.00000002) or outside it is refused.
    const TransferFunction integ = TransferFunction::fromX({1.0}, {1.0, -1.0}, "g");
    expectField([&] { givenInverse(p, integ, 1); }, "inverse.given");
    const TransferFunction outside = TransferFunction::fromX({1.0}, {1.0, -1.5}, "g");
    expectField([&] { givenInverse(p, outside, 1); }, "inverse.given");
}

TEST(PiLead, CrossesOverAtItsFrequencyWithTheLeadCentredThere) {
    const TransferFunction p = preset("wafer-stage").plant.build("plant");
    const double fs = 2500.0, fc = 40.0, ratio = 12.0, fi = 4.0;
    const Zpk c = designPiLead(p, fs, fc, ratio, fi);
    const double ts = 1.0 / fs, wc = 2.0 * std::numbers::pi * fc;
    ASSERT_EQ(c.zeros.size(), 2u);
    ASSERT_EQ(c.poles.size(), 2u);
    // Matched pole-zero mapping z = e^{s Ts} of the continuous lead and integrator.
    EXPECT_NEAR(c.zeros[0].real(), std::exp(-wc / std::sqrt(ratio) * ts), 1e-15);
    EXPECT_NEAR(c.zeros[1].real(), std::exp(-2.0 * std::numbers::pi * fi * ts), 1e-15);
    EXPECT_NEAR(c.poles[0].real(), std::exp(-wc * std::sqrt(ratio) * ts), 1e-15);
    EXPECT_EQ(c.poles[1], cplx(1.0));
    const TransferFunction ct = TransferFunction::fromZpk(c.zeros, c.poles, c.k, "controller");
    EXPECT_NEAR(std::abs(p.evalW(toRad(fc, fs)) * ct.evalW(toRad(fc, fs))), 1.0, 1e-13);
    EXPECT_NEAR(c.k, 47953.1, 0.05);  // docs/presets.md
}
