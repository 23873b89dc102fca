// The adaptive DOB on the target (issue 17, section 3): the adaptive loop with z^-m Phat^-1,
// the delay line and Q in the target arithmetic (SimOptions::target, simulateTargetAdaptive),
// the PAA and the plant in double, against the same realization in double. Runs of 10^5 samples
// and more; the claims hold to the end of the run (the last-window figures).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/presets.h"
#include "core/sim/target_sim.h"
#include "sim_test_util.h"

namespace waterbed::sim {
namespace {

using testing::paperScenario;
using testing::waferStage;

ImplementationSpec arith(const char* a) {
    return parseArith(a, ImplementationSpec{}, "--arith");
}

void print(const char* what, const TargetAdaptiveResult& r) {
    std::printf(
        "%s %s: %lld samples, 3 sigma baseline %.4g modal %.4g sections %.4g target %.4g "
        "(%.3g dB, end %.3g dB), floor RMS %.3g max %.3g, freq err %.4g / %.4g Hz, sat %lld / "
        "%lld, loads %lld (failed %lld), S %d%s\n",
        what, r.label.c_str(), static_cast<long long>(r.samples), r.sigma3Baseline, r.sigma3Modal,
        r.sigma3Double, r.sigma3Target, r.degradationDb, r.degradationLastDb, r.residualRms,
        r.residualMax, r.maxFrequencyErrorDouble, r.maxFrequencyErrorTarget,
        static_cast<long long>(r.wordSaturations), static_cast<long long>(r.accumulatorSaturations),
        static_cast<long long>(r.qLoads), static_cast<long long>(r.qLoadFailures),
        r.signalFractionLength, r.failed ? " FAILED" : "");
}

/// The wafer stage with three tones (O sec. 4), 40 s = 10^5 samples at 2.5 kHz.
Scenario waferThreeTones() {
    Scenario s = paperScenario({60.0, 100.0, 180.0});
    s.seconds = 40.0;
    s.settleSeconds = 5.0;
    s.lastSeconds = 5.0;
    return s;
}

/// The six-band cluster's plant (O Fig. 5, 26.4 kHz) with alpha = 0.9995 and two tones tracked
/// by a second-order adaptation.
LoopDescription cluster() {
    Project p = preset("o-fig5-five-band");
    p.design.alpha = 0.9995;
    p.design.m = 2;
    p.design.bandsHz = {1000.0, 1300.0};
    return LoopDescription::fromProject(p);
}

Scenario clusterTones(double seconds) {
    Scenario s;
    for (double hz : {1000.0, 1300.0}) {
        Tone t;
        t.hz = hz;
        t.amplitude = 1e-4;
        s.tones.push_back(t);
    }
    s.sensorNoiseStd = 1e-7;
    s.seconds = seconds;
    s.settleSeconds = 1.0;
    s.lastSeconds = 0.5;
    s.paa.guessHz = {1020.0, 1280.0};
    s.seed = 3;
    return s;
}

}  // namespace

/// The same realization in double is the reference itself (bit-identical: the residual is 0),
/// and it converges like the simulator's modal Q: Q re-designed from the estimates and loaded
/// into running sections is a faithful adaptive DOB.
TEST(TargetAdaptive, DoubleSectionsAreTheReferenceAndConvergeLikeTheModalLoop) {
    const TargetAdaptiveResult r =
        simulateTargetAdaptive(waferStage(), waferThreeTones(), arith("double"));
    print("wafer", r);
    EXPECT_EQ(r.samples, 100000);
    EXPECT_EQ(r.residualMax, 0.0);
    EXPECT_FALSE(r.failed);
    EXPECT_GT(r.qLoads, 0);
    EXPECT_EQ(r.qLoadFailures, 0);
    // Both realizations cancel the tones (baseline 2e-4) down to the noise, within 1 dB.
    EXPECT_LT(r.sigma3Double, 0.1 * r.sigma3Baseline);
    EXPECT_LT(std::abs(20.0 * std::log10(r.sigma3Double / r.sigma3Modal)), 1.0);
    EXPECT_LT(r.maxFrequencyErrorDouble, 0.1);
}

/// float32 filters: a round-off floor, nothing lost to the end of the run.
TEST(TargetAdaptive, Float32FiltersKeepTheAttenuationToTheEnd) {
    const TargetAdaptiveResult r =
        simulateTargetAdaptive(waferStage(), waferThreeTones(), arith("float32"));
    print("wafer", r);
    EXPECT_FALSE(r.failed);
    EXPECT_FALSE(r.diverged);
    EXPECT_GT(r.residualRms, 0.0);  // single precision did run
    EXPECT_LT(std::abs(r.degradationDb), 1.0);
    EXPECT_LT(std::abs(r.degradationLastDb), 1.0);
    EXPECT_NEAR(r.maxFrequencyErrorTarget, r.maxFrequencyErrorDouble, 0.05);
}

/// The cluster's plant at alpha 0.9995: 32-bit filters are fine, 16-bit filters fail.
TEST(TargetAdaptive, SixteenBitFiltersFailWhereThirtyTwoBitFiltersDoNot) {
    const LoopDescription d = cluster();
    const Scenario s = clusterTones(4.0);
    const TargetAdaptiveResult q31 = simulateTargetAdaptive(d, s, arith("q31"));
    print("cluster", q31);
    const TargetAdaptiveResult q15 = simulateTargetAdaptive(d, s, arith("q15"));
    print("cluster", q15);
    EXPECT_GE(q31.samples, 100000);
    // The sections in double follow the modal loop here too, to the end of the run. Before the
    // sections were matched between loads (matchSections), a flip of the zero-pole pairing made
    // them burst to 5.5e-4, 2.5x the baseline (3 sigma 3.8e-5 against the modal loop's 3.0e-7).
    EXPECT_LT(std::abs(20.0 * std::log10(q31.sigma3Double / q31.sigma3Modal)), 1.0);
    EXPECT_LT(q31.sigma3DoubleLast, 1e-2 * q31.sigma3Baseline);
    EXPECT_FALSE(q31.failed);
    EXPECT_FALSE(q31.saturated);
    EXPECT_TRUE(q15.failed);
}

/// matchSections keeps the transfer function and restores the pairing a design flipped.
TEST(TargetAdaptive, MatchSectionsRestoresThePairingAndKeepsTheFilter) {
    const Biquad zA{1.0, -1.93116, 1.00677, 1.0, 0.0, 0.0}, zB{1.0, -1.12116, 0.0, 1.0, 0.0, 0.0};
    const Biquad p1{1.0, 0.0, 0.0, 1.0, -1.9426513, 0.99900025},
        p2{1.0, 0.0, 0.0, 1.0, -1.9040808, 0.99900025};
    const auto section = [](const Biquad& n, const Biquad& d) {
        return Biquad{n.b0, n.b1, n.b2, d.a0, d.a1, d.a2};
    };
    const Sos previous(0.0017, {section(zA, p1), section(zB, p2)});
    // The next design: the same zeros, the poles moved a little and paired the other way round.
    Biquad p1n = p1, p2n = p2;
    p1n.a1 += 1e-7;
    p2n.a1 -= 1e-7;
    const Sos flipped(0.0017, {section(zB, p1n), section(zA, p2n)});
    const Sos m = matchSections(flipped, previous);
    ASSERT_EQ(m.sections().size(), 2u);
    EXPECT_EQ(m.sections()[0], section(zA, p1n));
    EXPECT_EQ(m.sections()[1], section(zB, p2n));
    for (double w : {0.01, 0.2380, 0.3094, 1.0, 3.0}) {
        const cplx a = flipped.evalW(w), b = m.evalW(w);
        EXPECT_LE(std::abs(a - b), 1e-13 * std::abs(a)) << w;
    }
    // A different section count: returned unchanged.
    const Sos one(2.0, {section(zA, p1)});
    EXPECT_EQ(matchSections(one, previous).sections()[0], section(zA, p1));
}

}  // namespace waterbed::sim
