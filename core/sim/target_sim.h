#pragma once
/// @file
/// The whole loop on the target (issue 17, section 3): the fixed (non-adaptive) DOB of O Fig. 1
/// with its filters in the target arithmetic (core/target_dob.h), the plant and the baseline
/// controller in double, against the same loop with the DOB in double, on the scenario's
/// disturbance (tones, injection, noise, seed; from t = 0, no preroll). Then a zero-input tail.
///
/// Detectors (docs/simulation.md, "Target arithmetic"):
/// - round-off floor: RMS and max of y_target - y_double over the steady window
///   [settleSeconds, end);
/// - diverged: y not finite, or |y_target| > 1e3 max |y_baseline| (the simulator's rule);
/// - saturated: any store into a word (or accumulator addition) saturated during the run;
/// - degraded: 3 sigma of y_target in the steady window exceeds the double loop's by more than
///   implementation.marginDb;
/// - limit cycle: after the run, disturbance and noise off for a tail of
///   max(1 s, 20 / (1 - alpha)) samples: the double loop decays, the target's d_hat in the last
///   half of the tail is nonzero (a dead band or a periodic oscillation sustained by rounding).
/// failed = diverged || degraded || limit cycle larger than `limitCycleBound` (the RMS the
/// round-off floor already has; a cycle below it does not change the residual).

#include <cstdint>
#include <string>

#include "core/quantize.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace waterbed::sim {

struct TargetSimResult {
    std::string label;  ///< arithmeticLabel
    std::int64_t samples = 0, tailSamples = 0;
    int signalFractionLength = 0;  ///< fixed point: S
    double signalFullScale = 1.0;  ///< fixed point: the one used (set, or measured)
    double sigma3Baseline = 0.0;   ///< steady window, no DOB
    double sigma3Double = 0.0;     ///< steady window, DOB in double (same quantized-free filters)
    double sigma3Target = 0.0;     ///< steady window, DOB in the target arithmetic
    double residualRms = 0.0;      ///< RMS of y_target - y_double, steady window
    double residualMax = 0.0;      ///< max |y_target - y_double|, steady window
    double degradationDb = 0.0;    ///< 20 log10(sigma3Target / sigma3Double)
    std::int64_t wordSaturations = 0, accumulatorSaturations = 0;
    double tailPeakDouble = 0.0;  ///< max |d_hat| of the double DOB, last half of the tail
    double tailPeakTarget = 0.0;  ///< the same on the target
    bool diverged = false, saturated = false, degraded = false, limitCycle = false;
    bool failed = false;
    std::vector<std::string> warnings;
};

/// `q` and `inverse` are the accurate (double) realisations (Sos of the design's Q and of
/// z^-m Phat^-1); both loops quantize them, the reference with `double`. @throws InputError
TargetSimResult simulateTargetDob(const LoopDescription& desc, const Sos& q, const Sos& inverse,
                                  const Scenario& scenario, const ImplementationSpec& spec);

/// The adaptive DOB on the target (issue 17, section 3): the adaptive loop (SimContext) with
/// SimOptions::target = `spec`, against the same loop with the same realization in double
/// (second-order sections, Q re-designed from the PAA's frequencies and loaded at every Q
/// update), sample by sample on the same disturbance and noise.
/// - round-off floor: RMS and max of y_target - y_double over [settleSeconds, end);
/// - degraded: the target's 3 sigma exceeds the double realization's by more than
///   implementation.marginDb in the steady window or in the last `lastSeconds` of the run (so a
///   loop that bursts late is caught);
/// - diverged: the target loop blew up (the simulator switched its DOB off) or its PAA had to be
///   reset, where the double realization's did not;
/// - saturated: as for the fixed DOB.
/// Fixed point without a full scale takes it from the double realization's largest signal (a
/// warning says so). There is no zero-input tail: the limit-cycle check is the fixed DOB's
/// (simulateTargetDob). @throws InputError.
struct TargetAdaptiveResult {
    std::string label;
    std::int64_t samples = 0;
    int signalFractionLength = 0;
    double signalFullScale = 1.0;
    double sigma3Baseline = 0.0;    ///< steady window, no DOB
    double sigma3Modal = 0.0;       ///< steady window, the simulator's own double loop (modal Q)
    double sigma3Double = 0.0;      ///< steady window, the sections in double
    double sigma3Target = 0.0;      ///< steady window, the target
    double sigma3DoubleLast = 0.0;  ///< the last lastSeconds, sections in double
    double sigma3TargetLast = 0.0;  ///< ... and on the target
    double residualRms = 0.0, residualMax = 0.0;  ///< y_target - y_double, steady window
    double degradationDb = 0.0;                   ///< steady window
    double degradationLastDb = 0.0;               ///< last window
    double maxFrequencyErrorDouble = 0.0, maxFrequencyErrorTarget = 0.0;  ///< Hz, after settle
    std::vector<double> finalEstimatedHz;                                 ///< the target's
    std::int64_t wordSaturations = 0, accumulatorSaturations = 0;
    std::int64_t qLoads = 0, qLoadFailures = 0;
    bool diverged = false, saturated = false, degraded = false, failed = false;
    std::vector<std::string> warnings;
};

/// `modal` is the simulator's own double run of the same scenario (for sigma3Modal; may be
/// null, then it is run here).
TargetAdaptiveResult simulateTargetAdaptive(const LoopDescription& desc, const Scenario& scenario,
                                            const ImplementationSpec& spec,
                                            const SimResult* modal = nullptr);

}  // namespace waterbed::sim
