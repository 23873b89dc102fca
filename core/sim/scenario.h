#pragma once
/// @file
/// A simulation scenario: disturbance, noise, length, seed and adaptation settings.
/// Immutable input of simulate(); the same scenario always gives the same result.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/project.h"
#include "core/sim/lti_filter.h"
#include "core/sim/paa.h"
#include "core/sim/rng.h"

namespace waterbed::sim {

/// A change of a tone's frequency: a step at `atSeconds`, or (durationSeconds > 0) a linear
/// chirp from the frequency at `atSeconds` to `hz` at atSeconds + durationSeconds.
struct FrequencyEvent {
    double atSeconds = 0.0;
    double durationSeconds = 0.0;
    double hz = 0.0;
    friend bool operator==(const FrequencyEvent&, const FrequencyEvent&) = default;
};

/// One sinusoidal disturbance component C sin(phi(t)), phi' = 2 pi f(t) (O eq. 8).
struct Tone {
    double hz = 0.0;
    double amplitude = 0.0;  ///< in plant-input units (or output units, see Injection)
    double phaseRad = 0.0;
    double onSeconds =
        0.0;  ///< present from onSeconds (0: already present during the pre-roll) ...
    double offSeconds = -1.0;            ///< ... until offSeconds (< 0: never off)
    std::vector<FrequencyEvent> events;  ///< sorted by time, chirps may not overlap
    friend bool operator==(const Tone&, const Tone&) = default;
};

enum class Injection {
    Input,   ///< d enters at the plant input (O Fig. 1)
    Output,  ///< d is added to the plant output (equivalent input disturbance, O sec. 2.1 remark)
    /// d passes through the primary path (Scenario::primaryPath) and is added to the plant
    /// output: the residual of the active-suspension benchmark (issue 15), y = G u + P_p d.
    Primary,
};

struct Scenario {
    std::vector<Tone> tones;
    Injection injection = Injection::Input;
    /// The primary path P_p of Injection::Primary (any project TF form, at the project's fs):
    /// stable and proper, degree at most kMaxTfDegree. Kept (and validated) with any injection.
    std::optional<TfSpec> primaryPath;
    double sensorNoiseStd = 0.0;  ///< white noise at the measured output (m)
    double inputNoiseStd = 0.0;   ///< white broadband noise added to the plant input
    double seconds = 10.0;        ///< length, used when samples == 0
    std::int64_t samples = 0;     ///< length in samples (takes precedence when > 0)
    double settleSeconds = 2.0;   ///< start of the steady-state window
    /// Length of the window at the end of the run the "last" figures are measured over
    /// (SimResult::reductionLast): a reduction that holds to the end shows there. Shortened to
    /// the run's length.
    double lastSeconds = 1.0;
    /// The loop runs this long without the DOB before t = 0, when the DOB and the adaptation are
    /// switched on (as in the paper's experiments: "before and after turning on"), so the run
    /// starts from the baseline's steady state rather than from rest. Not recorded.
    double prerollSeconds = 0.5;
    std::uint64_t seed = 1;
    PaaSettings paa;  ///< guessHz empty: the project's design bands
    friend bool operator==(const Scenario&, const Scenario&) = default;
};

/// The primary path as a filter (ascending z^-1): s.primaryPath built at fs and checked.
/// @throws InputError naming "simulation.primaryPath" (missing with injection = primary, not
/// proper, or unstable: a pole radius >= 1).
LtiCoeffs primaryPathFilter(const Scenario& s, double fs);

/// Sample count of the scenario at rate fs.
std::int64_t scenarioSamples(const Scenario& s, double fs);

/// Validates every field against the sample rate; @throws InputError naming the field
/// ("simulation.tones[0].hz", "simulation.paa.lambda", ...) and the allowed range.
void validateScenario(const Scenario& s, double fs);

constexpr int kMaxPaaOrder = 12;
/// Samples a run may have; the pre-roll before it at most kMaxPrerollSamples more.
constexpr std::int64_t kMaxSamples = 100'000'000;
constexpr std::int64_t kMaxPrerollSamples = 1'000'000;
/// Largest tone amplitude and noise standard deviation: squares and sums of 1e8 samples of
/// signals this large (times any sane loop gain) stay finite in double precision.
constexpr double kMaxSignalLevel = 1e100;

/// Generates the disturbance sample by sample (phase-continuous through steps and chirps).
class ToneGenerator {
public:
    /// Starts `prerollSamples` before t = 0.
    ToneGenerator(const Tone& t, double fs, std::int64_t prerollSamples = 0);
    /// Value at the current sample, then advances to the next. `wasActive` (may be null)
    /// receives active() of the current sample.
    double next(bool* wasActive = nullptr);
    /// Frequency (Hz) at the current sample (before next()).
    double frequencyHz() const { return m_f; }
    bool active() const;

private:
    double frequencyAt(double t) const;
    Tone m_t;
    double m_fs;
    double m_phase;
    double m_f;
    std::int64_t m_k;
};

/// The scenario's disturbance and noise, sample by sample, as every loop of a run sees them: the
/// tones (from `prerollSamples` before t = 0), the sensor and input noise (NormalRng streams of
/// the given seeds) and the injection point (Injection::Primary through the primary path).
class DisturbanceSource {
public:
    /// @pre s validated (validateScenario). @throws InputError for a bad primary path.
    DisturbanceSource(const Scenario& s, double fs, std::int64_t prerollSamples,
                      std::uint64_t sensorSeed, std::uint64_t inputSeed);
    struct Sample {
        double dIn;    ///< at the plant input
        double dOut;   ///< at the plant output
        double noise;  ///< sensor noise
    };
    /// This sample's values; advances. toneHz() / toneActive() then hold this sample's.
    Sample next();
    const std::vector<ToneGenerator>& tones() const { return m_tones; }
    const std::vector<double>& toneHz() const { return m_toneHz; }
    const std::vector<char>& toneActive() const { return m_toneActive; }

private:
    Injection m_injection;
    double m_sensorStd, m_inputStd;
    std::vector<ToneGenerator> m_tones;
    std::vector<double> m_toneHz;
    std::vector<char> m_toneActive;
    NormalRng m_sensor, m_input;
    Df2tFilter m_primary;
};

}  // namespace waterbed::sim
