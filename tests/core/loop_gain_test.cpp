// The loop as an engineer reads it (core/loop_gain.h): crossovers and margins against a loop with
// closed-form margins, the wafer stage's two gain margins, the open baseline, the DOB loop's
// identity with S of Y eq. (9) (issue 13, section 2).
#include "core/loop_gain.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/loop_analysis.h"
#include "core/presets.h"
#include "core/project.h"
#include "core/responses.h"

using namespace waterbed;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> logGrid(double fs, int n) {
    std::vector<double> w;
    const double lo = 2 * kPi * 1e-4, hi = kPi;
    for (int i = 0; i < n; ++i) {
        w.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
    }
    (void)fs;
    return w;
}

}  // namespace

TEST(Crossovers, DiscreteIntegratorHasClosedFormMargins) {
    // L = K z^-1 / (1 - z^-1) = K / (e^{jw} - 1): |L| = K / (2 sin(w/2)), arg L = -pi/2 - w/2.
    // Gain crossover at w_c = 2 asin(K/2), phase margin 90 - w_c/2 (deg); phase crossover at
    // w = pi with L = -K/2: gain margin 20 log10(2/K).
    const double fs = 1000, K = 0.3;
    auto L = [K](double w) { return K / (std::polar(1.0, w) - 1.0); };
    LoopMargins m;
    findCrossovers(L, logGrid(fs, 500), fs, false, m);
    ASSERT_EQ(m.gainCrossovers.size(), 1u);
    const double wc = 2 * std::asin(K / 2);
    EXPECT_NEAR(m.gainCrossovers[0].hz, wc * fs / (2 * kPi), 1e-9);
    EXPECT_NEAR(m.gainCrossovers[0].phaseMarginDeg, 90.0 - wc / 2 * 180 / kPi, 1e-9);
    ASSERT_TRUE(m.phaseMargin);
    ASSERT_TRUE(m.upperGainMargin);
    EXPECT_NEAR(m.upperGainMargin->gainMarginDb, 20 * std::log10(2 / K), 1e-12);
    EXPECT_NEAR(m.upperGainMargin->hz, fs / 2, 1e-9);
    EXPECT_FALSE(m.lowerGainMargin);
    EXPECT_TRUE(m.noCrossoverReason.empty());
}

TEST(Crossovers, OpenLoopSaysNoCrossover) {
    LoopMargins m;
    findCrossovers([](double) { return cplx(0); }, logGrid(1000, 50), 1000, true, m);
    EXPECT_FALSE(m.phaseMargin);
    EXPECT_FALSE(m.upperGainMargin);
    EXPECT_NE(m.noCrossoverReason.find("no crossover"), std::string::npos);
    // |L| < 1 everywhere: no gain crossover either, with its own reason.
    findCrossovers([](double w) { return 0.1 / (std::polar(1.0, w) + 2.0); }, logGrid(1000, 50),
                   1000, false, m);
    EXPECT_FALSE(m.phaseMargin);
    EXPECT_EQ(m.noCrossoverReason, "no crossover: |L| < 1 at every frequency");
}

TEST(WaferStage, BothGainMarginsOfTheConditionallyStableBaseline) {  // issue 13, section 2
    const BuiltProject b = buildProject(preset("wafer-stage"));
    const LoopAnalysis a = analyzeLoop(b.loop);
    ASSERT_TRUE(a.baseline.lowerGainMargin);
    // The issue quotes -20.9 dB at 7.5 Hz for the lower margin.
    EXPECT_NEAR(a.baseline.lowerGainMargin->gainMarginDb, -20.9, 0.05);
    EXPECT_NEAR(a.baseline.lowerGainMargin->hz, 7.5, 0.05);
    ASSERT_TRUE(a.baseline.upperGainMargin);
    EXPECT_GT(a.baseline.upperGainMargin->gainMarginDb, 0);
    ASSERT_TRUE(a.baseline.phaseMargin);
    EXPECT_NEAR(a.baseline.phaseMargin->hz, 40.0, 0.5);
    EXPECT_EQ(a.phaseMarginDeg, a.baseline.phaseMargin->phaseMarginDeg);
    EXPECT_TRUE(a.baseline.stable);
    // Every reported crossover is one: |L| = 1 resp. L real negative with -20 log10|L| the margin.
    for (const LoopMargins* m : {&a.baseline, &a.withDob}) {
        const bool dob = m == &a.withDob;
        auto L = [&](double hz) {
            const double w = 2 * kPi * hz / b.loop.fs;
            return dob ? dobLoopGain(b.loop, w) : baselineLoopGain(b.loop, w);
        };
        EXPECT_FALSE(m->gainCrossovers.empty());
        for (const GainCrossover& g : m->gainCrossovers) {
            EXPECT_NEAR(std::abs(L(g.hz)), 1.0, 1e-9) << g.hz;
            EXPECT_NEAR(g.phaseMarginDeg,
                        std::remainder(std::arg(L(g.hz)) * 180 / kPi + 180.0, 360.0), 1e-6);
        }
        for (const PhaseCrossover& p : m->phaseCrossovers) {
            const cplx l = L(p.hz);
            EXPECT_LT(l.real(), 0.0) << p.hz;
            EXPECT_LT(std::abs(l.imag()), 1e-8 * std::abs(l)) << p.hz;
            EXPECT_NEAR(p.gainMarginDb, -20 * std::log10(std::abs(l)), 1e-6) << p.hz;
        }
    }
}

TEST(WaferStage, DobLoopGainClosesToTheSensitivityOfYEq9) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    const std::vector<double> hz{1.0, 20.0, 40.0, 99.0, 101.0, 300.0, 1200.0};
    const Responses r = computeResponses(b.loop, hz);
    for (std::size_t i = 0; i < hz.size(); ++i) {
        const cplx l = dobLoopGain(b.loop, 2 * kPi * hz[i] / b.loop.fs);
        EXPECT_NEAR(-20 * std::log10(std::abs(1.0 + l)), r.sDb[i], 1e-9) << hz[i];
    }
    const LoopAnalysis a = analyzeLoop(b.loop);
    EXPECT_NEAR(a.withDob.modulusMargin, 1.0 / a.peakSensitivity.value, 1e-15);
    // The modulus margin is min |1 + L|: no point of a dense grid is closer to -1.
    double minDist = 1e9;
    for (double f = 0.5; f < 1250; f += 0.25) {
        minDist = std::min(minDist, std::abs(1.0 + dobLoopGain(b.loop, 2 * kPi * f / 2500)));
    }
    EXPECT_LE(a.withDob.modulusMargin, minDist * (1 + 1e-9));
    EXPECT_GT(a.withDob.modulusMargin, 0.98 * minDist);
}

TEST(DelayOnly, OpenBaselineHasNoCrossoverButTheDobLoopIsAnalysed) {
    const BuiltProject b = buildProject(preset("o-sec2.3-direct"));
    const LoopAnalysis a = analyzeLoop(b.loop);
    EXPECT_FALSE(a.baseline.phaseMargin);
    EXPECT_NE(a.baseline.noCrossoverReason.find("C = 0"), std::string::npos);
    EXPECT_TRUE(a.withDob.stable);
}

TEST(LoopGainCurves, FiniteEverywhereIncludingTheInternalModelPole) {
    Project p = preset("wafer-stage");
    p.design.beta = 1.0;
    const BuiltProject b = buildProject(p);
    const LoopGainCurves c = computeLoopGain(b.loop, {10.0, 100.0, 200.0});
    for (std::size_t i = 0; i < c.hz.size(); ++i) {
        EXPECT_TRUE(std::isfinite(c.withDobDb[i]) && std::isfinite(c.withDobDeg[i]));
        EXPECT_TRUE(std::isfinite(c.withDob[i].real()) && std::isfinite(c.withDob[i].imag()));
    }
}
