#pragma once
// The long-run matrix of issue 14: every preset plant, 1, 2 and 3 tones, no noise and the
// papers' SNR, each PAA, held for many samples. Shared by the 2e5-sample suite (sim_tests) and
// the 1e6-sample one (sim_long_tests, label "long").

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "core/presets.h"
#include "core/sim/batch.h"

namespace waterbed::sim::testing {

struct LongRunCase {
    std::string preset;
    std::vector<double> hz;
    double noise;
    PaaAlgorithm algorithm;
    double extraGuessHz = 0.0;  ///< > 0: one more initial guess where there is no tone (n > tones)
};

inline const char* algorithmName(PaaAlgorithm a) {
    switch (a) {
        case PaaAlgorithm::Rls:
            return "rls";
        case PaaAlgorithm::OutputError:
            return "oe";
        case PaaAlgorithm::RlsThenOe:
            return "rls-oe";
    }
    return "?";
}

inline std::string label(const LongRunCase& c) {
    std::string s = c.preset + " " + algorithmName(c.algorithm) + " noise " +
                    (c.noise > 0.0 ? "1e-7" : "0") + " tones";
    for (double f : c.hz) {
        s += " " + std::to_string(static_cast<int>(f));
    }
    if (c.extraGuessHz > 0.0) {
        s += " + guess " + std::to_string(static_cast<int>(c.extraGuessHz));
    }
    return s;
}

inline const std::vector<std::string>& longRunPresets() {
    static const std::vector<std::string> p = {
        "wafer-stage",        "o-sec2.3-direct", "o-sec2.3-multi",
        "o-fig5-five-band",   "y-fig2-dc-zero",  "y-fig3-zero-modulation",
        "y-sec4.1-prototype", "y-sec4.1-eta",    "y-sec4.1-fixed-zeros"};
    return p;
}

inline const LoopDescription& presetLoop(const std::string& name) {
    static std::map<std::string, LoopDescription> cache;
    static std::mutex mutex;
    const std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(name);
    if (it == cache.end()) {
        it = cache.emplace(name, LoopDescription::fromProject(preset(name))).first;
    }
    return it->second;
}

/// Tones per sample rate: the papers' wafer-stage frequencies (O Tables I, II: 18-90 Hz at
/// 2500 Hz), and at 26.4 kHz (O sec. 2.3, Fig. 5) the 1.2 + 4 kHz pair.
inline std::vector<std::vector<double>> toneSets(double fs) {
    if (fs < 3000.0) {
        return {{40.0}, {40.0, 53.0}, {18.0, 40.0, 90.0}};
    }
    return {{900.0}, {1200.0, 4000.0}, {600.0, 900.0, 2400.0}};
}

inline std::vector<LongRunCase> longRunMatrix(const std::string& presetName) {
    std::vector<LongRunCase> m;
    for (const std::vector<double>& hz : toneSets(presetLoop(presetName).fs)) {
        for (double noise : {0.0, 1e-7}) {
            for (PaaAlgorithm a :
                 {PaaAlgorithm::Rls, PaaAlgorithm::OutputError, PaaAlgorithm::RlsThenOe}) {
                m.push_back({presetName, hz, noise, a});
            }
        }
    }
    return m;
}

/// n = tones + 1 (issue 14's last case): the three tones of toneSets and one more initial guess
/// where there is no tone (200 Hz at 2500 Hz, the measured failure: the output-error transient
/// reached the lower end of the range and the loop detector switched the DOB off; 5 kHz at
/// 26.4 kHz), at the papers' SNR, for the output-error PAAs (RLS is biased there anyway).
inline std::vector<LongRunCase> extraGuessMatrix(const std::string& presetName) {
    const double fs = presetLoop(presetName).fs;
    const std::vector<double> hz = toneSets(fs).back();
    const double extra = fs < 3000.0 ? 200.0 : 5000.0;
    std::vector<LongRunCase> m;
    for (PaaAlgorithm a : {PaaAlgorithm::OutputError, PaaAlgorithm::RlsThenOe}) {
        m.push_back({presetName, hz, 1e-7, a, extra});
    }
    return m;
}

/// Baseline 3 sigma 2e-4 and sensor noise 1e-7 (the papers' SNR, O sec. 4), guesses 10 % above
/// the tones, steady state from a quarter of the run, "last" figures over its last second.
inline Scenario longRunScenario(const LongRunCase& c, std::int64_t samples) {
    const LoopDescription& d = presetLoop(c.preset);
    Scenario s;
    for (std::size_t i = 0; i < c.hz.size(); ++i) {
        Tone t;
        t.hz = c.hz[i];
        t.amplitude = 1.0;
        t.phaseRad = 0.3 + 1.1 * static_cast<double>(i);
        s.tones.push_back(t);
        s.paa.guessHz.push_back(1.1 * c.hz[i]);
    }
    if (c.extraGuessHz > 0.0) {
        s.paa.guessHz.push_back(c.extraGuessHz);
    }
    scaleTonesToBaseline3Sigma(d, s.tones, 2e-4);
    s.sensorNoiseStd = c.noise;
    s.samples = samples;
    s.settleSeconds = 0.25 * static_cast<double>(samples) / d.fs;
    s.lastSeconds = 1.0;
    s.paa.algorithm = c.algorithm;
    s.seed = 11;
    return s;
}

inline SimOptions leanOptions() {
    SimOptions o;
    o.recordSeries = false;
    o.recordOutputs = false;
    o.spectra = false;
    return o;
}

/// Issue 14 section 1: no divergence (a run that needs the detector fails), no projection and
/// no covariance reset after convergence, the steady reduction held to the last second, and for
/// the output-error PAAs the estimate exact and the reduction at the design's level (1 - (1 - g)
/// at the notch: g = 0.8 in the Y Fig. 2/3 presets). RLS is biased at the papers' SNR (O sec. 3:
/// "accurate parameter convergence only when w(k) has a high signal-to-noise ratio"), so for it
/// only stability and the holding of its own reduction are required there.
inline void checkLongRun(const LongRunCase& c, const SimResult& r) {
    const std::string l = label(c);
    EXPECT_FALSE(r.diverged) << l;
    EXPECT_EQ(r.paaDivergences, 0) << l;
    EXPECT_FALSE(r.loopDiverged) << l;
    EXPECT_EQ(r.projectionsAfterSettle, 0) << l;
    EXPECT_EQ(r.gainResets, 0) << l;
    EXPECT_GE(r.reductionLast, r.reductionSteady - 2e-3) << l;
    EXPECT_GT(r.reductionLast, 0.0) << l;
    const double g = presetLoop(c.preset).design.g;
    const double fMax = *std::max_element(c.hz.begin(), c.hz.end());
    const bool exact = c.algorithm != PaaAlgorithm::Rls || c.noise == 0.0;
    if (exact) {
        EXPECT_GE(r.reductionLast, 0.99 * g) << l;
        EXPECT_LE(r.maxFrequencyErrorAfterSettle, 1e-3 * fMax) << l;
    }
    std::printf(
        "%-52s steady %.5f last %.5f  max |f err| %.2e Hz  projections %d (%d after settle)\n",
        l.c_str(), r.reductionSteady, r.reductionLast, r.maxFrequencyErrorAfterSettle,
        r.projections, r.projectionsAfterSettle);
}

inline void runCases(const std::vector<LongRunCase>& cases, std::int64_t samples) {
    const std::string presetName = cases.front().preset;
    std::vector<Scenario> scenarios;
    for (const LongRunCase& c : cases) {
        scenarios.push_back(longRunScenario(c, samples));
    }
    const std::vector<SimResult> results =
        runBatch(presetLoop(presetName), scenarios, leanOptions());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        checkLongRun(cases[i], results[i]);
    }
}

inline void runLongRunMatrix(const std::string& presetName, std::int64_t samples) {
    runCases(longRunMatrix(presetName), samples);
}

}  // namespace waterbed::sim::testing
