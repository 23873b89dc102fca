// Q designs against the papers' closed forms and numbers, and numeric properties.
#include "core/design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/errors.h"
#include "core/waterbed_metrics.h"

using namespace waterbed;

namespace {

DesignSpec single(double fs, double hz, int m, double alpha, Method method = Method::Direct) {
    DesignSpec s;
    s.fs = fs;
    s.bandsHz = {hz};
    s.m = m;
    s.alpha = alpha;
    s.method = method;
    return s;
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double relDiff(double a, double b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

}  // namespace

// O eq. (12) = Y eq. (14): m = 2, beta = 1, n = 1.
TEST(DirectDesign, MatchesClosedFormOfOEq12AndYEq14) {
    for (double alpha : {0.9882, 0.9, 0.5}) {
        for (double hz : {900.0, 100.0, 5000.0}) {
            const auto dut = QDesign::design(single(26400.0, hz, 2, alpha));
            const double a = -2.0 * std::cos(2.0 * std::numbers::pi * hz / 26400.0);
            // Y eq. (14): Q = (alpha - 1) ((alpha + 1 - a^2) - a z^-1) / A_alpha, K = 1 + (alpha -
            // 1) a z^-1.
            const double b0 = (alpha - 1.0) * (alpha + 1.0 - a * a);
            const double b1 = -(alpha - 1.0) * a;
            ASSERT_EQ(dut.bqPrime().size(), 2u);
            EXPECT_LE(relDiff(dut.bqPrime()[0], b0), 1e-15) << alpha << " " << hz;
            EXPECT_LE(relDiff(dut.bqPrime()[1], b1), 1e-15) << alpha << " " << hz;
            // O eq. (12) written the other way round.
            EXPECT_LE(relDiff(dut.bqPrime()[0], alpha * alpha - 1.0 - a * a * (alpha - 1.0)),
                      1e-14);
            ASSERT_EQ(dut.k().size(), 2u);
            EXPECT_EQ(dut.k()[0], 1.0);
            EXPECT_LE(relDiff(dut.k()[1], (alpha - 1.0) * a), 1e-15);
            // The SOS realization carries the same numerator and A_alpha as denominator.
            const Polynomial num = dut.qNum(), den = dut.qDen();
            EXPECT_LE(relDiff(num[0], b0), 1e-15);
            EXPECT_LE(relDiff(num[1], b1), 1e-14);
            EXPECT_LE(relDiff(den[1], a * alpha), 1e-15);
            EXPECT_LE(relDiff(den[2], alpha * alpha), 1e-15);
        }
    }
}

// O eq. (7): m = 1, the K = 1 case; the multi-Q method with m = 1 reduces to it (O footnote §).
TEST(DirectDesign, MEqualsOneMatchesOEq7AndMultiQ) {
    const double alpha = 0.998, w = 2 * std::numbers::pi * 800 / 26400.0;
    for (Method method : {Method::Direct, Method::MultiQ}) {
        const auto dut = QDesign::design(single(26400.0, 800.0, 1, alpha, method));
        const Polynomial num = dut.qNum();
        EXPECT_LE(relDiff(num[0], -2 * (alpha - 1) * std::cos(w)), 1e-13);
        EXPECT_LE(relDiff(num[1], alpha * alpha - 1), 1e-13);
    }
    EXPECT_EQ(QDesign::design(single(26400.0, 800.0, 1, alpha)).k(), Polynomial{1.0});
}

TEST(DirectDesign, MZeroUsesConstantK) {  // Y eq. (11), Remark 2
    DesignSpec s = single(1000.0, 50.0, 0, 0.9);
    s.k0 = 0.7;
    const auto dut = QDesign::design(s);
    EXPECT_EQ(dut.k(), Polynomial{0.7});
    // 1 - Q = k A_beta / A_alpha: at z = infinity, 1 - Q = k, so ln|sigma + 1| = ln(1/k).
    EXPECT_NEAR(dut.oneMinusZmQAtInfinity().real(), 0.7, 1e-15);
    const WaterbedMetrics mt = designMetrics(dut);
    EXPECT_NEAR(mt.bodeTheory, std::numbers::pi * std::log(0.7), 1e-12);
    EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-9);
    EXPECT_LT(mt.bodeNumeric, 0.0);  // Remark 2: the waterbed is overcome for m = 0
}

TEST(DirectDesign, NotchIsExactAndQEqualsPhaseAdvanceWhenBetaIsOne) {
    DesignSpec s = single(26400.0, 900.0, 2, 0.99);
    s.bandsHz = {300.0, 900.0, 1700.0, 4000.0};
    for (int m : {1, 2, 5, 20}) {
        s.m = m;
        for (Method method : {Method::Direct, Method::MultiQ}) {
            s.method = method;
            const auto dut = QDesign::design(s);
            for (double w : dut.bandsRad()) {
                // Exact up to rounding of the A_beta factor, scaled by |K| (large for m = 20).
                EXPECT_LT(std::abs(dut.oneMinusZmQ(w)), 1e-10) << m;
                // Y after eq. (11): Q(e^{jw_i}) = e^{j m w_i}, also from the SOS realization.
                // The SOS realization loses accuracy with m: K has degree m - 1 and the zeros of
                // B'_Q are polished on A_alpha - K A_beta, whose terms grow with m.
                EXPECT_LT(std::abs(dut.q(w) - std::polar(1.0, m * w)), m <= 5 ? 1e-9 : 1e-6) << m;
            }
        }
    }
}

TEST(DirectDesign, FixedZeroAtDcGivesZeroDcGain) {  // Y sec. 3.2
    DesignSpec s = single(26400.0, 3000.0, 2, 0.97);
    s.fixedZeros = {{FixedZero::Kind::Dc, 0, 0}, {FixedZero::Kind::Nyquist, 0, 0}};
    const auto dut = QDesign::design(s);
    EXPECT_LT(std::abs(dut.q(0.0)), 1e-13);
    EXPECT_LT(std::abs(dut.q(std::numbers::pi)), 1e-13);
    EXPECT_LT(std::abs(dut.oneMinusZmQ(dut.bandsRad()[0])), 1e-12);
}

TEST(DirectDesign, CascadedIirKeepsNotchAndShrinksQOutsideBand) {  // Y eq. (17)
    DesignSpec s = single(2500.0, 100.0, 2, 0.93);
    const auto proto = QDesign::design(s);
    s.eta = 0.9;
    const auto dut = QDesign::design(s);
    EXPECT_LT(std::abs(dut.oneMinusZmQ(dut.bandsRad()[0])), 1e-12);
    const double w700 = toRad(700.0, 2500.0);
    EXPECT_LT(std::abs(dut.q(w700)), std::abs(proto.q(w700)));
    // The SOS realization equals Q0 (1 - eta A_1/A_alpha).
    for (double hz : {5.0, 90.0, 150.0, 700.0}) {
        const double w = toRad(hz, 2500.0);
        const cplx x = std::polar(1.0, -w);
        const cplx b = 1.0 - 0.9 * FactoredPoly::bandPoly(proto.bandsRad(), 1.0).evalX(x) /
                                 proto.aAlpha().evalX(x);
        EXPECT_LT(std::abs(dut.q(w) - proto.q(w) * b), 1e-12 * std::abs(proto.q(w) * b) + 1e-15);
    }
}

TEST(DirectDesign, DetuningFollowsYProposition5) {
    DesignSpec s = single(26400.0, 900.0, 2, 0.95);
    s.bandsHz = {900.0, 1400.0};
    const auto q = QDesign::design(s);
    const double peakQ = designMetrics(q).peakAmplification.value;
    ASSERT_GT(peakQ, 1.0);  // Corollary 4
    for (double g : {0.2, 0.5, 0.8}) {
        s.g = g;
        const auto dut = QDesign::design(s);
        for (double w : dut.bandsRad()) {
            EXPECT_NEAR(std::abs(dut.oneMinusZmQ(w)), 1 - g, 1e-12);
        }
        const double peak = designMetrics(dut).peakAmplification.value;
        // Prop. 5 (with its typo fixed: the bound uses the undetuned Q on the right):
        // ||1 - z^-m gQ|| <= 1 + g (||1 - z^-m Q|| - 1) < ||1 - z^-m Q||.
        EXPECT_LE(peak, 1 + g * (peakQ - 1) + 1e-12);
        EXPECT_LT(peak, peakQ);
        const WaterbedMetrics mt = designMetrics(dut);
        EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-8);
    }
}

// O sec. 2.3: 900 Hz at 26.4 kHz, m = 2.
TEST(PaperCaseStudy, OSec23StopBandAndMultiQPeak) {
    const auto direct = QDesign::design(single(26400.0, 900.0, 2, 0.9882));
    const WaterbedMetrics md = designMetrics(direct);
    ASSERT_EQ(md.stopbands.size(), 1u);
    const double width = md.stopbands[0].hiHz - md.stopbands[0].loHz;
    // "a stop-band width that is about 100 Hz": the -3 dB width of |1 - z^-m Q| is 93.4 Hz; the
    // prototype notch A/A_alpha alone is 2 (1 - alpha) rad = 99.2 Hz wide.
    EXPECT_NEAR(width, 100.0, 10.0);
    EXPECT_NEAR(alphaToWidthHz(0.9882, 900.0, 26400.0), 99.2, 2.0);
    EXPECT_NEAR(md.bodeNumeric, 0.0, 1e-9);  // no unstable zeros, m > 0

    const auto multi = QDesign::design(single(26400.0, 900.0, 2, 0.9765, Method::MultiQ));
    const WaterbedMetrics mm = designMetrics(multi);
    // "about 1.185 (1.5 dB) maximum" near 800 and 1000 Hz.
    EXPECT_NEAR(mm.peakAmplification.value, 1.185, 0.02);
    EXPECT_NEAR(std::abs(mm.peakAmplification.hz - 900.0), 100.0, 60.0);
    ASSERT_EQ(mm.stopbands.size(), 1u);
}

TEST(Waterbed, RandomDesignsSatisfyTheProperties) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 60; ++trial) {
        DesignSpec s;
        s.fs = 10000.0;
        s.m = static_cast<int>(u(rng) * 6);
        s.method = (s.m > 0 && u(rng) < 0.3) ? Method::MultiQ : Method::Direct;
        const int n = 1 + static_cast<int>(u(rng) * 6);
        for (int i = 0; i < n; ++i) {
            s.bandsHz.push_back(50.0 + u(rng) * 4800.0);
        }
        s.alpha = 0.9 + 0.099 * u(rng);
        if (u(rng) < 0.3) {
            s.g = 0.3 + 0.7 * u(rng);
        }
        if (u(rng) < 0.3) {
            s.eta = 0.2 + 0.8 * u(rng);
        }
        if (s.method == Method::Direct && u(rng) < 0.3) {
            s.fixedZeros = {{FixedZero::Kind::Real, -0.5, 0}};
        }
        const auto dut = QDesign::design(s);
        SCOPED_TRACE(trial);
        EXPECT_LT(dut.diophantineResidual(), 1e-12);
        const WaterbedMetrics mt = designMetrics(dut);
        EXPECT_TRUE(mt.qStable);
        if (s.g == 1.0) {
            for (double w : dut.bandsRad()) {
                EXPECT_LT(std::abs(dut.oneMinusZmQ(w)), 1e-11);
            }
        }
        EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-7 * std::max(1.0, std::abs(mt.bodeTheory)));
        // SOS realization of 1 - z^-m Q agrees with the structural evaluation.
        for (double w : {0.01, 0.5, 2.0}) {
            const cplx a = dut.oneMinusZmQSos().evalW(w), b = dut.oneMinusZmQ(w);
            EXPECT_LT(std::abs(a - b), 1e-8 * std::abs(b) + 1e-12);
        }
    }
}

TEST(AlphaWidth, ConversionsAreInverseAndNearTanFormula) {
    for (double alpha : {0.9882, 0.99, 0.9995, 0.9}) {
        const double w = alphaToWidthHz(alpha, 900.0, 26400.0);
        EXPECT_NEAR(widthHzToAlpha(w, 900.0, 26400.0), alpha, 1e-12);
        // The first-order width 2 (1 - alpha) rad, and the tan formula, are close for narrow
        // notches.
        if (alpha >= 0.98) {
            EXPECT_NEAR(widthHzToAlphaTan(w, 26400.0), alpha, 0.05 * (1 - alpha));
        }
    }
}

TEST(Validation, EveryFieldIsCheckedWithItsName) {
    auto expectField = [](DesignSpec s, const std::string& field) {
        try {
            validate(s);
            ADD_FAILURE() << "accepted invalid " << field;
        } catch (const InputError& e) {
            EXPECT_EQ(e.field().substr(0, field.size()), field) << e.what();
        }
    };
    const DesignSpec ok = single(2500.0, 100.0, 2, 0.99);
    EXPECT_NO_THROW(validate(ok));
    DesignSpec s = ok;
    for (double a : {0.0, 1.0, -0.1, 1.2, kNan, kInf}) {
        s = ok;
        s.alpha = a;
        expectField(s, "design.alpha");
    }
    s = ok;
    s.beta = 0.98;
    expectField(s, "design.beta");
    s.beta = 1.01;
    expectField(s, "design.beta");
    for (double b : {0.0, -5.0, 1250.0, 3000.0, kNan}) {
        s = ok;
        s.bandsHz = {b};
        expectField(s, "design.bands[0]");
    }
    s = ok;
    s.bandsHz = {100.0, 100.0};
    expectField(s, "design.bands[1]");
    s = ok;
    s.bandsHz.assign(25, 0);
    for (int i = 0; i < 25; ++i) {
        s.bandsHz[static_cast<std::size_t>(i)] = 10.0 + 40.0 * i;
    }
    expectField(s, "design.bands");
    for (int m : {-1, 21}) {
        s = ok;
        s.m = m;
        expectField(s, "design.m");
    }
    for (double g : {0.0, 1.5, kNan}) {
        s = ok;
        s.g = g;
        expectField(s, "design.g");
    }
    for (double e : {0.0, 1.5, kInf}) {
        s = ok;
        s.eta = e;
        expectField(s, "design.eta");
    }
    s = ok;
    s.fixedZeros = {{FixedZero::Kind::Pair, 1.0, 100.0}};
    expectField(s, "design.fixedZeros");
}

// The tuner's designs (DesignParts::Evaluation) skip only the zeros of 1 - z^-m Q: Q's sections
// and the structural 1 - z^-m Q are bit for bit those of the full design, and |1 - z^-m Q| of
// oneMinusZmQAbs is std::abs(oneMinusZmQ) to rounding, in every family (issue 16 speed).
TEST(DesignParts, EvaluationDesignsAgreeWithFullOnes) {
    DesignSpec base;
    base.fs = 2500.0;
    base.m = 2;
    base.bandsHz = {20.0, 115.0, 210.0, 305.0, 1249.0};
    base.alpha = 0.995;
    std::vector<DesignSpec> specs(5, base);
    specs[1].beta = 0.999;
    specs[2].g = 0.8;
    specs[3].eta = 0.6;
    specs[4].method = Method::MultiQ;
    for (const DesignSpec& s : specs) {
        const QDesign full = QDesign::design(s);
        const QDesign light = QDesign::design(s, DesignParts::Evaluation);
        EXPECT_FALSE(full.oneMinusZmQSos().sections().empty());
        EXPECT_TRUE(light.oneMinusZmQSos().sections().empty());
        EXPECT_TRUE(light.oneMinusZmQZeros().empty());
        ASSERT_EQ(full.qSos().sections().size(), light.qSos().sections().size());
        EXPECT_EQ(full.qSos().sections(), light.qSos().sections());
        for (int k = 0; k <= 2000; ++k) {
            // Log grid plus every band frequency itself (the notch, where beta = 1 gives 0).
            const double w = k < 2000 ? 1e-4 * std::pow(std::numbers::pi / 1e-4, k / 1999.0)
                                      : toRad(s.bandsHz[1], s.fs);
            const cplx a = full.oneMinusZmQ(w), b = light.oneMinusZmQ(w);
            EXPECT_EQ(a, b) << w;
            EXPECT_NEAR(light.oneMinusZmQAbs(w), std::abs(a), 4e-15 * std::abs(a) + 1e-300) << w;
        }
    }
}
