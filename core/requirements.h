#pragma once
/// @file
/// Design requirements (issue 16): what a user demands of a design, and the evaluator that says
/// for a design and its loop whether each one is met and by how many dB.
///
/// Per band: |1 - z^-m Q| (or |S| with the DOB) at most -A dB over a width W centred on a
/// frequency. Global: peak |1 - z^-m Q| at most X dB (optionally over [loHz, hiHz]), peak |S| at
/// most Y dB, robust-stability margin at least r, closed loop stable. Margins are in dB,
/// positive when met (docs/equations.md, "Requirements").

#include <optional>
#include <string>
#include <vector>

#include "core/frequency_grid.h"
#include "core/loop_model.h"

namespace waterbed {

/// The response a band requirement is put on.
enum class RequirementResponse {
    OneMinusZmQ,  ///< |1 - z^-m Q|
    S,            ///< |S| with the DOB, Y eq. (9)
};

/// At least `attenuationDb` of attenuation over [hz - widthHz/2, hz + widthHz/2].
struct BandRequirement {
    double hz = 0;
    double attenuationDb = 0;  ///< A > 0: the response stays at or below -A dB
    double widthHz = 0;        ///< W > 0
    RequirementResponse response = RequirementResponse::OneMinusZmQ;
    friend bool operator==(const BandRequirement&, const BandRequirement&) = default;
};

struct Requirements {
    std::vector<BandRequirement> bands;
    std::optional<double> maxAmplificationDb;  ///< peak |1 - z^-m Q| <= X dB
    /// The range of the amplification cap (Hz); absent: [0, fs/2].
    std::optional<double> amplificationLoHz, amplificationHiHz;
    std::optional<double> maxSensitivityDb;  ///< peak |S| <= Y dB
    /// Robust-stability margin r in [0, 1): max |Q (P Phat^-1 - 1)| / |1 + P C| <= 1 - r, i.e.
    /// |Q| stays at or below (1 - r) times the bound of the Robust stability plot.
    std::optional<double> minRobustMargin;
    bool closedLoopStable = false;
    bool empty() const {
        return bands.empty() && !maxAmplificationDb && !maxSensitivityDb && !minRobustMargin &&
               !closedLoopStable;
    }
    /// Whether any requirement needs the plant and controller (S, robust margin, stability).
    bool needsLoop() const;
    friend bool operator==(const Requirements&, const Requirements&) = default;
};

inline constexpr int kMaxBandRequirements = 64;
/// Largest attenuation a requirement may ask for (dB); the responses are clamped at -400 dB.
inline constexpr double kMaxRequirementDb = 200.0;

/// Checks every field against the sample rate. @throws InputError naming the field
/// ("requirements.bands[0].widthHz", "requirements.maxAmplificationDb", ...) and the range.
void validateRequirements(const Requirements& r, double fs);

/// One requirement's verdict.
struct RequirementResult {
    std::string name;     ///< "bands[0]", "maxAmplification", "maxSensitivity", "minRobustMargin",
                          ///< "closedLoopStable" (the project file's key)
    double value = 0;     ///< measured: worst dB in the band / peak dB / margin r / max pole radius
    double limit = 0;     ///< the demanded value in the same unit
    double atHz = 0;      ///< where the worst value is (0 for stability)
    double marginDb = 0;  ///< > = 0: met. Stability: -20 log10(max pole radius)
    bool met = false;
};

struct RequirementsReport {
    std::vector<RequirementResult> results;
    bool allMet = true;
    double worstMarginDb = 0;  ///< min of the margins (0 when there are no requirements)
};

/// Evaluates `r` on `loop` (its Q, plant, controller and nominal inverse).
RequirementsReport evaluateRequirements(const LoopModel& loop, const Requirements& r);

/// Peak of |1 - z^-m Q| over [loHz, hiHz] (all of [0, fs/2] by default), found on the band-refined
/// grid and refined by golden-section search: the tuner's objective.
Peak peakOneMinusZmQ(const QDesign& q, double loHz = 0, double hiHz = -1);

}  // namespace waterbed
