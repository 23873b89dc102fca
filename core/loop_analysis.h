#pragma once
/// @file
/// Stability and margins of the closed loop with the DOB: the characteristic polynomial of
/// Y eq. (6), the baseline gain and phase margins, the robust-stability margin (Y sec. 3) and the
/// peak sensitivities.

#include "core/frequency_grid.h"
#include "core/loop_gain.h"
#include "core/loop_model.h"

namespace waterbed {

struct LoopAnalysis {
    bool stable = false;
    double maxPoleRadius = 0;  ///< of the characteristic polynomial Y eq. (6)
    /// The baseline loop P C and the loop with the DOB, P C~ (Y eq. 5): crossovers, upper and
    /// lower gain margins, phase margins, modulus margin (core/loop_gain.h). withDob.stable and
    /// withDob.maxPoleRadius are `stable` and `maxPoleRadius` above.
    LoopMargins baseline, withDob;
    /// Baseline P C, as before LoopMargins (kept for existing readers; prefer `baseline`):
    /// smallest gain increase (dB) that reaches -1 at a phase crossover with |P C| < 1. No such
    /// crossover: gainMarginInfinite is set and gainMarginDb is 0. No gain crossover at all:
    /// phaseMarginDeg and crossoverHz are 0 (baseline.phaseMargin is nullopt).
    double gainMarginDb = 0;
    bool gainMarginInfinite = false;
    double phaseMarginDeg = 0;
    double crossoverHz = 0;
    Peak robustMargin;     ///< max_w |Q (P Phat^-1 - 1)| / |1 + P C|; < 1 is robustly stable
    Peak peakSensitivity;  ///< max |S|
    Peak peakBaselineSensitivity;  ///< max |S_o|
};
LoopAnalysis analyzeLoop(const LoopModel& loop);

/// The characteristic polynomial of Y eq. (6), as a polynomial in z^-1 (its z-roots are the
/// closed-loop poles).
Polynomial characteristicPolynomial(const LoopModel& loop);

}  // namespace waterbed
