#pragma once
/// @file
/// The loop as a control engineer reads it: the open-loop gain of the baseline loop, L_o = P C,
/// and of the loop with the DOB in place, L = P C~ with the equivalent feedback controller of
/// Y eq. (5), C~ = (C + z^-m Phat^-1 Q) / (1 - z^-m Q); its gain and phase crossovers, the upper
/// and lower gain margins of a conditionally stable loop, the phase margin at every crossover and
/// the modulus margin 1 / max |S|; and the loop-gain / Nyquist curves the window plots.
///
/// 1 / (1 + P C~) is S of Y eq. (9), so the closed loop of L is the one whose characteristic
/// polynomial is Y eq. (6) (core/loop_analysis.h), and its modulus margin is 1 / peak |S|.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/frequency_grid.h"
#include "core/loop_model.h"

namespace waterbed {

/// L_o(e^{jw}) = P C (w in rad/sample).
cplx baselineLoopGain(const LoopModel& loop, double w);
/// L(e^{jw}) = P C~ = P (C + Q z^-m Phat^-1) / (1 - z^-m Q), Y eq. (5). Infinite at the band
/// frequencies of a design with beta = 1 (C~ has its poles there: the internal model).
cplx dobLoopGain(const LoopModel& loop, double w);

/// A gain crossover |L| = 1 and the phase margin there: 180 deg + arg L, wrapped to
/// (-180, 180] (negative: the phase lags more than 180 deg).
struct GainCrossover {
    double hz = 0;
    double phaseMarginDeg = 0;
};

/// A phase crossover, L real and negative: the gain change that moves L onto -1 there,
/// -20 log10 |L| dB (> 0: an increase, < 0: a decrease).
struct PhaseCrossover {
    double hz = 0;
    double gainMarginDb = 0;
};

/// Margins of one loop. They are meaningful only when `stable` is set; the core computes them
/// anyway (the window may draw the crossovers of an unstable loop), but the CLI prints none.
struct LoopMargins {
    bool stable = false;       ///< every pole of 1 / (1 + L) strictly inside the unit circle
    double maxPoleRadius = 0;  ///< of the closed loop's characteristic polynomial
    std::vector<GainCrossover> gainCrossovers;    ///< every |L| = 1, ascending frequency
    std::vector<PhaseCrossover> phaseCrossovers;  ///< every L < 0 real, ascending frequency
    /// The smallest gain increase that makes the loop marginally stable (a phase crossover with
    /// |L| < 1). nullopt: none exists, the upper gain margin is infinite.
    std::optional<PhaseCrossover> upperGainMargin;
    /// The smallest gain decrease that does (a phase crossover with |L| > 1: a conditionally
    /// stable loop; gainMarginDb < 0). nullopt: none, the lower gain margin is infinite.
    std::optional<PhaseCrossover> lowerGainMargin;
    /// The crossover whose phase margin is smallest in magnitude (closest to -1); nullopt: no
    /// gain crossover, see noCrossoverReason.
    std::optional<GainCrossover> phaseMargin;
    /// Why there is no gain crossover ("" if there is one): the loop gain is zero (C = 0), or
    /// |L| stays below (above) 1 at every frequency.
    std::string noCrossoverReason;
    Peak peakSensitivity;      ///< max |1 / (1 + L)| and where
    double modulusMargin = 0;  ///< 1 / peakSensitivity.value = min |1 + L|
};

/// Crossovers and margins of `loopGain` (w in rad/sample -> L) on the grid `w` (sorted, in
/// (0, pi]): a sign change of ln|L| between neighbouring points is a gain crossover, a sign
/// change of Im L with Re L < 0 on both sides of the refined point (a pole of L on the unit
/// circle flips the sign of Re L as well, and is skipped) a phase crossover; each is refined by
/// bisection to machine precision. w = 0 and w = pi, where L is real, are checked on their own.
/// Fills gainCrossovers, phaseCrossovers, upperGainMargin, lowerGainMargin, phaseMargin and
/// noCrossoverReason; the rest of `out` is the caller's (characteristic polynomial, |S| peak).
/// `zeroLoop`: L is identically zero (the open baseline, C = 0).
void findCrossovers(const std::function<cplx(double)>& loopGain, const std::vector<double>& w,
                    double fs, bool zeroLoop, LoopMargins& out);

/// The crossovers of both loops on the analysis grid, and the stability of the baseline loop
/// (roots of A_P A_C + B_P B_C). The caller (analyzeLoop) adds the stability of the DOB loop
/// (Y eq. 6) and both sensitivity peaks.
void loopMargins(const LoopModel& loop, const std::vector<double>& grid, LoopMargins& baseline,
                 LoopMargins& withDob);

/// The closed-loop characteristic polynomial of the baseline loop, A_P A_C + B_P B_C (z^-1).
Polynomial baselineCharacteristicPolynomial(const LoopModel& loop);

/// True if the controller is identically zero (the baseline loop is open).
bool isZeroController(const LoopModel& loop);

/// Loop-gain curves for a Bode plot and a Nyquist plot of both loops.
struct LoopGainCurves {
    std::vector<double> hz;
    /// L values. Non-finite values (a pole of L on the unit circle, hit exactly) are replaced by
    /// a point of magnitude kLoopGainClamp in the direction of the neighbouring value, so nothing
    /// non-finite reaches a plot.
    std::vector<cplx> baseline, withDob;
    std::vector<double> baselineDb, baselineDeg;  ///< |P C| (dB, clamped), unwrapped phase
    std::vector<double> withDobDb, withDobDeg;    ///< |P C~| (dB, clamped), unwrapped phase
};
/// Magnitude that stands for an infinite loop gain in LoopGainCurves (1e20 = 400 dB, kDbCeil).
constexpr double kLoopGainClamp = 1e20;

/// The curves on `hz` (Hz, in (0, fs/2]). Costs about what computeResponses costs per point;
/// `out` keeps its storage between calls (the window calls it per edit).
void computeLoopGain(const LoopModel& loop, const std::vector<double>& hz, LoopGainCurves& out);
LoopGainCurves computeLoopGain(const LoopModel& loop, const std::vector<double>& hz);

}  // namespace waterbed
