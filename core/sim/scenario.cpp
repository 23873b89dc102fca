#include "core/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"

namespace waterbed::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;

void requirePositiveInt(const std::string& field, std::int64_t v, std::int64_t lo,
                        std::int64_t hi) {
    if (v < lo || v > hi) {
        throw InputError(field, field + " = " + std::to_string(v) + " is out of range: allowed [" +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
}
std::string shortNumber(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    return os.str();
}
}  // namespace

LtiCoeffs primaryPathFilter(const Scenario& s, double fs) {
    const std::string f = "simulation.primaryPath";
    if (!s.primaryPath) {
        throw InputError(f, f + ": required with simulation.injection = primary (a transfer "
                                "function, any form: {\"form\": \"zinv\", \"num\": [...], "
                                "\"den\": [...]})");
    }
    const TransferFunction tf = s.primaryPath->build(f, fs);
    const Polynomial den = tf.denX();
    if (den.coeffs().empty() || den.coeffs()[0] == 0.0) {
        throw InputError(f, f + ": not proper (the denominator has no constant term in z^-1: "
                                "the output would depend on future inputs); allowed: a proper, "
                                "causal transfer function");
    }
    const double r = den.degree() > 0 ? maxAbs(den.zRoots()) : 0.0;
    if (!(r < 1.0)) {
        throw InputError(f, f + ": unstable (pole radius " + shortNumber(r) +
                                "); allowed: poles inside the unit circle");
    }
    return LtiCoeffs::fromTransferFunction(tf, f);
}

std::int64_t scenarioSamples(const Scenario& s, double fs) {
    if (s.samples > 0) {
        return s.samples;
    }
    return static_cast<std::int64_t>(std::llround(s.seconds * fs));
}

void validateScenario(const Scenario& s, double fs) {
    const std::string p = "simulation.";
    const double nyq = 0.5 * fs;
    if (s.samples > 0) {
        requirePositiveInt(p + "samples", s.samples, 16, kMaxSamples);
    } else {
        requireRange(p + "seconds", s.seconds, 16.0 / fs, static_cast<double>(kMaxSamples) / fs,
                     true, true);
    }
    const std::int64_t samples = scenarioSamples(s, fs);
    const double len = static_cast<double>(samples) / fs;
    requireRange(p + "settleSeconds", s.settleSeconds, 0.0, len, true, false);
    requireRange(p + "lastSeconds", s.lastSeconds, 0.0, 1e12, false, true);
    requireRange(p + "sensorNoiseStd", s.sensorNoiseStd, 0.0, kMaxSignalLevel, true, true);
    requireRange(p + "inputNoiseStd", s.inputNoiseStd, 0.0, kMaxSignalLevel, true, true);
    // The pre-roll is work the run does: it has its own limit (issue 11 item 5: 0.5 s at
    // fs = 1e9 was 5e8 uncounted steps for a 1e4-sample run).
    requireRange(p + "prerollSeconds", s.prerollSeconds, 0.0, 100.0, true, true);
    const double prerollSamples = std::round(s.prerollSeconds * fs);
    if (prerollSamples > static_cast<double>(kMaxPrerollSamples)) {
        throw InputError(p + "prerollSeconds",
                         p + "prerollSeconds = " + formatExact(s.prerollSeconds) + " is " +
                             shortNumber(prerollSamples) + " samples at fs = " + formatExact(fs) +
                             ", above the limit of " + std::to_string(kMaxPrerollSamples) +
                             " pre-roll samples: allowed [0, " +
                             shortNumber(static_cast<double>(kMaxPrerollSamples) / fs) + "]");
    }
    if (s.tones.size() > 64) {
        throw InputError(p + "tones", p + "tones has " + std::to_string(s.tones.size()) +
                                          " entries: allowed at most 64");
    }
    for (std::size_t i = 0; i < s.tones.size(); ++i) {
        const Tone& t = s.tones[i];
        const std::string f = p + "tones[" + std::to_string(i) + "].";
        requireRange(f + "hz", t.hz, 0.0, nyq, false, false);
        requireRange(f + "amplitude", t.amplitude, 0.0, kMaxSignalLevel, true, true);
        requireRange(f + "phaseRad", t.phaseRad, -1e6, 1e6, true, true);
        requireRange(f + "onSeconds", t.onSeconds, 0.0, 1e12, true, true);
        requireFinite(f + "offSeconds", t.offSeconds);
        if (t.offSeconds >= 0.0 && t.offSeconds <= t.onSeconds) {
            throw InputError(f + "offSeconds", f + "offSeconds = " + formatExact(t.offSeconds) +
                                                   " must be negative (never off) or greater "
                                                   "than onSeconds = " +
                                                   formatExact(t.onSeconds));
        }
        double lastEnd = 0.0;
        for (std::size_t j = 0; j < t.events.size(); ++j) {
            const FrequencyEvent& e = t.events[j];
            const std::string g = f + "events[" + std::to_string(j) + "].";
            requireRange(g + "atSeconds", e.atSeconds, lastEnd, 1e12, true, true);
            requireRange(g + "durationSeconds", e.durationSeconds, 0.0, 1e12, true, true);
            requireRange(g + "hz", e.hz, 0.0, nyq, false, false);
            lastEnd = e.atSeconds + e.durationSeconds;
        }
    }
    if (s.primaryPath || s.injection == Injection::Primary) {
        primaryPathFilter(s, fs);
    }
    const PaaSettings& a = s.paa;
    const std::string q = p + "paa.";
    if (a.guessHz.size() > static_cast<std::size_t>(kMaxPaaOrder)) {
        throw InputError(q + "guessHz", q + "guessHz has " + std::to_string(a.guessHz.size()) +
                                            " entries: allowed 1 to " +
                                            std::to_string(kMaxPaaOrder));
    }
    for (std::size_t i = 0; i < a.guessHz.size(); ++i) {
        requireRange(q + "guessHz[" + std::to_string(i) + "]", a.guessHz[i], 0.0, nyq, false,
                     false);
    }
    requireRange(q + "alpha", a.alpha, 0.0, 1.0, false, false);
    requireRange(q + "lambda", a.lambda, 0.5, 1.0, false, true);
    requireRange(q + "lambdaStart", a.lambdaStart, 0.5, 1.0, false, true);
    requireRange(q + "lambdaRate", a.lambdaRate, 0.0, 1.0, true, true);
    requireRange(q + "f0", a.f0, 0.0, 1e12, false, true);
    requireRange(q + "f0Oe", a.f0Oe, 0.0, 1e12, false, true);
    requireRange(q + "traceFactor", a.traceFactor, 1e-6, 1e6, true, true);
    requirePositiveInt(q + "normSamples", a.normSamples, 1, 1'000'000);
    requirePositiveInt(q + "switchWindow", a.switchWindow, 1, 1'000'000);
    requireRange(q + "switchTolerance", a.switchTolerance, 0.0, 1.0, true, false);
    requireRange(q + "switchThetaTolerance", a.switchThetaTolerance, 0.0, 1.0, true, true);
    requirePositiveInt(q + "minRlsSamples", a.minRlsSamples, 1, 1'000'000'000);
    requirePositiveInt(q + "qUpdateInterval", a.qUpdateInterval, 1, 1'000'000);
    if (a.resetRatio != 0.0) {
        requireRange(q + "resetRatio", a.resetRatio, 1.0, 1e12, false, true);
    }
    requireRange(q + "resetFloor", a.resetFloor, 0.0, 1e12, true, true);
    if (a.fMinHz != 0.0) {
        requireRange(q + "fMinHz", a.fMinHz, 0.0, nyq, false, false);
    }
    if (a.fMaxHz != 0.0) {
        requireRange(q + "fMaxHz", a.fMaxHz, a.fMinHz > 0.0 ? a.fMinHz : 0.0, nyq, false, false);
    }
    const bool pre = a.prefilterLoHz != 0.0 || a.prefilterHiHz != 0.0;
    if (pre) {
        requireRange(q + "prefilterLoHz", a.prefilterLoHz, 0.0, nyq, false, false);
        requireRange(q + "prefilterHiHz", a.prefilterHiHz, a.prefilterLoHz, nyq, false, false);
    }
}

ToneGenerator::ToneGenerator(const Tone& t, double fs, std::int64_t prerollSamples)
    : m_t(t), m_fs(fs), m_phase(t.phaseRad), m_f(frequencyAt(0.0)), m_k(-prerollSamples) {
    // The phase is given at t = 0: start the pre-roll that much earlier.
    m_phase -= kTwoPi * m_f * static_cast<double>(prerollSamples) / fs;
    m_phase -= kTwoPi * std::floor(m_phase / kTwoPi + 0.5);
}

double ToneGenerator::frequencyAt(double t) const {
    double f = m_t.hz;
    for (const FrequencyEvent& e : m_t.events) {
        if (t < e.atSeconds) {
            break;
        }
        if (e.durationSeconds > 0.0 && t < e.atSeconds + e.durationSeconds) {
            return f + (e.hz - f) * (t - e.atSeconds) / e.durationSeconds;
        }
        f = e.hz;
    }
    return f;
}

bool ToneGenerator::active() const {
    const double t = static_cast<double>(m_k) / m_fs;
    return (m_t.onSeconds <= 0.0 || t >= m_t.onSeconds) &&
           (m_t.offSeconds < 0.0 || t < m_t.offSeconds);
}

double ToneGenerator::next(bool* wasActive) {
    const bool on = active();
    if (wasActive != nullptr) {
        *wasActive = on;
    }
    const double v = on ? m_t.amplitude * std::sin(m_phase) : 0.0;
    // Phase-continuous: integrate the instantaneous frequency, keep the phase in [-pi, pi).
    m_phase += kTwoPi * m_f / m_fs;
    if (m_phase >= 0.5 * kTwoPi) {
        m_phase -= kTwoPi * std::floor(m_phase / kTwoPi + 0.5);
    }
    ++m_k;
    m_f = m_t.events.empty() ? m_t.hz : frequencyAt(std::max(0.0, static_cast<double>(m_k) / m_fs));
    return v;
}

DisturbanceSource::DisturbanceSource(const Scenario& s, double fs, std::int64_t prerollSamples,
                                     std::uint64_t sensorSeed, std::uint64_t inputSeed)
    : m_injection(s.injection),
      m_sensorStd(s.sensorNoiseStd),
      m_inputStd(s.inputNoiseStd),
      m_toneHz(s.tones.size(), 0.0),
      m_toneActive(s.tones.size(), 0),
      m_sensor(sensorSeed),
      m_input(inputSeed) {
    for (const Tone& t : s.tones) {
        m_tones.emplace_back(t, fs, prerollSamples);
    }
    if (s.injection == Injection::Primary) {
        m_primary = Df2tFilter(primaryPathFilter(s, fs));
    }
}

DisturbanceSource::Sample DisturbanceSource::next() {
    double dist = 0.0;
    for (std::size_t i = 0; i < m_tones.size(); ++i) {
        ToneGenerator& g = m_tones[i];
        m_toneHz[i] = g.frequencyHz();
        bool on = false;
        dist += g.next(&on);
        m_toneActive[i] = on ? 1 : 0;
    }
    const double noise = m_sensorStd > 0.0 ? m_sensorStd * m_sensor.normal() : 0.0;
    const double inNoise = m_inputStd > 0.0 ? m_inputStd * m_input.normal() : 0.0;
    switch (m_injection) {
        case Injection::Input:
            return {dist + inNoise, 0.0, noise};
        case Injection::Output:
            return {inNoise, dist, noise};
        case Injection::Primary:
            return {inNoise, m_primary.step(dist), noise};
    }
    return {inNoise, dist, noise};
}

}  // namespace waterbed::sim
