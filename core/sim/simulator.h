#pragma once
/// @file
/// Time-domain simulation of the adaptive narrow-band DOB loop (O Fig. 1 and Fig. 7).
///
/// Drake-style split: LoopDescription (immutable, built once from a project) and Scenario
/// (immutable) describe a run; SimContext holds every number that changes while it runs. A run
/// is a pure function of (description, scenario): the same seed gives bit-identical results, and
/// any number of contexts can run on one description in parallel (see batch.h).
///
/// Per sample k (r = 0):
///   y(k)    = P[u + d](k) + n(k)                        (measured position error)
///   d_r(k)  = z^-m Phat^-1 y(k) - u(k - m)              (raw estimate, O Fig. 1)
///   w(k)    = y(k) + [P_n / (1 + P_n C)] d_hat(k)       (noise-reduction block, O sec. 3)
///   theta   = PAA(w)                                    (O eq. 16-36), projected
///   Q       = Q(theta)                                  (every qUpdateInterval samples)
///   d_hat(k)= Q d_r(k),  u(k) = -C y(k) - d_hat(k)
/// Since y = P/(1+PC) (d - d_hat) + n/(1+PC), w = P/(1+PC) d + n/(1+PC) = y_o exactly when the
/// plant is nominal: the adaptation sees the baseline output whatever Q does, so it is decoupled
/// from the cancellation. The baseline (no DOB) runs on the same d and n realization.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/design.h"
#include "core/project.h"
#include "core/quantize.h"
#include "core/sim/adaptive_q.h"
#include "core/sim/lti_filter.h"
#include "core/sim/metrics.h"
#include "core/sim/paa.h"
#include "core/sim/rng.h"
#include "core/sim/running_metrics.h"
#include "core/sim/scenario.h"
#include "core/sim/trace.h"
#include "core/target_dob.h"

namespace waterbed::sim {

/// The loop blocks of a project as filters; immutable.
struct LoopDescription {
    double fs = 2500.0;
    int inverseDelay = 0;  ///< m of z^-m Phat^-1 (relative degree of the nominal plant)
    DesignSpec design;     ///< Q settings (alpha, beta, m, g, method, ...); bands = default guesses
    LtiCoeffs plant;       ///< true plant P
    LtiCoeffs controller;  ///< baseline C
    LtiCoeffs inverse;     ///< z^-m Phat^-1
    /// z^-m Phat^-1 as second-order sections (the core's factored form), for the DOB on the
    /// target (SimOptions::target); set by fromProject.
    std::optional<Sos> inverseSos;
    LtiCoeffs noiseBlock;  ///< P_n / (1 + P_n C), nominal
    /// Where z^-m Phat^-1 is meant to invert the plant: a selective inverse's fit region, else
    /// [0, 0] (everywhere). The PAA's default admissible range (resolveScenario).
    double inverseLoHz = 0.0, inverseHiHz = 0.0;
    std::vector<std::string> warnings;

    /// Builds the blocks through the core (buildProject). @throws InputError.
    static LoopDescription fromProject(const Project& p);
};

/// What a run keeps besides its metrics (which are always computed, in O(1) memory).
struct SimOptions {
    /// Every channel of every sample (u, d, d_hat, w, theta, frequencies, y, y_baseline).
    bool recordSeries = true;
    /// y and y_baseline of every sample, also without recordSeries.
    bool recordOutputs = true;
    /// A min/max trace of at most this many points per channel (0 = none), see trace.h: a
    /// bounded-memory view of a run of any length.
    std::size_t tracePoints = 0;
    /// Receives every sample as it is computed (not owned; may be null), see trace.h.
    TraceSink* sink = nullptr;
    bool spectra = true;  ///< Welch spectra of y before / after (streaming)
    std::size_t spectrumSegment = 1024;
    /// The DOB's filters as they run on a target (issue 17, section 3): z^-m Phat^-1, the delay
    /// line and Q in this arithmetic (core/target_dob.h, TargetDob, the exported C step), Q
    /// re-designed by the core from the PAA's frequencies at every Q update (QDesign, factored)
    /// and re-quantized (quantizeSos), the section states kept. The PAA, the noise-reduction
    /// block, the plant and the controller stay in double. Arithmetic::Double runs the same
    /// second-order-section realization in double: the reference the target's round-off is
    /// measured against (target_sim.h). Needs LoopDescription::inverseSos. Fixed point needs
    /// ImplementationSpec::signalFullScale.
    std::optional<ImplementationSpec> target;
};

/// Bytes of per-sample series a run may keep (recordSeries / recordOutputs); a longer run is an
/// InputError naming the length, not an allocation failure.
constexpr std::int64_t kMaxSeriesBytes = std::int64_t{1} << 30;

struct SimResult {
    double fs = 0.0;
    std::int64_t samples = 0;
    int order = 0;  ///< adaptation order n
    int tones = 0;

    std::vector<double> yBaseline, y;   ///< position error without / with the DOB (recordOutputs)
    std::vector<double> u, d, dHat, w;  ///< recorded if SimOptions::recordSeries
    std::vector<double> theta, freqHz;  ///< [k * order + i]
    std::vector<double> trueHz;         ///< [k * tones + i]
    DecimatedTrace trace;               ///< SimOptions::tracePoints > 0

    std::vector<double> finalTrueHz;       ///< frequencies of the tones active at the end
    std::vector<double> finalEstimatedHz;  ///< ascending

    double sigma3Before = 0, sigma3BeforeSteady = 0;  ///< baseline, overall / after settle
    double sigma3AfterOverall = 0, sigma3AfterSteady = 0;
    double reductionOverall = 0, reductionSteady = 0;  ///< 1 - after / before (O Tables I, II)
    /// The last `lastSeconds` of the run (Scenario::lastSeconds, shortened to the run): baseline
    /// and DOB 3 sigma, and the reduction there. A reduction that holds to the end of the run
    /// has reductionLast ~ reductionSteady.
    double lastSeconds = 0;
    double sigma3BeforeLast = 0, sigma3AfterLast = 0, reductionLast = 0;
    double globalAttenuationDb = 0;  ///< steady window, see metrics.h
    double transientSeconds = 0;
    /// max over the samples from settleSeconds on of the distance (Hz) between each active
    /// tone and the nearest estimated frequency (n >= active tones), or between each estimate
    /// and the nearest active tone (n < active tones); 0 if no tone is active there.
    double maxFrequencyErrorAfterSettle = 0;
    std::int64_t switchSample = -1;  ///< RLS -> OE hand-over, -1 if none
    int projections = 0;             ///< theta projections onto the admissible set
    int projectionsAfterSettle = 0;  ///< ... of them at samples >= settleSeconds
    int paaDivergences = 0;          ///< PAA resets after a non-finite estimate
    int gainResets = 0;              ///< covariance resets on a detected change (PaaSettings)
    bool loopDiverged = false;       ///< closed loop with DOB blew up; DOB switched off
    bool diverged = false;           ///< paaDivergences > 0 || loopDiverged
    int qUpdateInterval = 1;         ///< the interval Q was rebuilt at (see PaaSettings)
    Spectrum spectrumBefore, spectrumAfter;  ///< steady-state window
    /// With SimOptions::target: what the target DOB counted.
    struct TargetCounters {
        int signalFraction = 0;  ///< fixed point: S of every signal
        std::int64_t wordSaturations = 0, accumulatorSaturations = 0;
        /// Largest |y|, |u_c|, |u|, |d_hat| and (double arithmetic) section input, output or
        /// state seen: what a fixed-point full scale must hold.
        double peak = 0.0;
        std::int64_t qLoads = 0;         ///< re-quantized Q loaded into the target
        std::int64_t qLoadFailures = 0;  ///< frequencies that gave no design (last Q kept)
    };
    std::optional<TargetCounters> target;
    std::vector<std::string> warnings;
};

/// The running state of one simulation.
class SimContext {
public:
    /// @throws InputError for an invalid scenario (validateScenario) or order 0.
    SimContext(const LoopDescription& desc, const Scenario& scenario, const SimOptions& opt = {});

    /// Runs up to `count` more samples (stops at the scenario's end).
    void advance(std::int64_t count);
    std::int64_t sample() const { return m_k; }
    std::int64_t total() const { return m_total; }
    /// Computes the metrics (runs the remaining samples first) and hands over the result.
    SimResult finish();

private:
    void stepOnce();
    void prerollStep();
    void rebuildQ();
    void loadTargetQ();
    double qStep(double x);
    double qStepFast(double x);
    void resetQState();
    void record(double yb, double y, double u, double d, double dHat, double w);
    void trackFrequencyError();
    void flushFrequencyError(std::size_t tone);

    const LoopDescription& m_desc;
    Scenario m_sc;
    SimOptions m_opt;
    DesignSpec m_qSpec;
    std::int64_t m_total = 0, m_k = 0;
    std::int64_t m_settle = 0, m_lastStart = 0;
    int m_n = 0;
    int m_qInterval = 1;
    bool m_fast = true;
    QBuilder m_qBuilder;

    DisturbanceSource m_dist;  // tones, noise, injection (P_p shared by both loops: same d)

    Df2tFilter m_plantB, m_ctrlB;                     // baseline loop
    Df2tFilter m_plant, m_ctrl, m_inv, m_noiseBlock;  // DOB loop
    Df2tFilter m_prefilter;
    bool m_hasPrefilter = false;
    std::vector<double> m_uHist;  // u(k-1) .. u(k-m)
    Paa m_paa;
    std::optional<TargetDob> m_target;  // SimOptions::target
    Sos m_targetQ;                      // the last Q loaded into it (before quantization)
    SimResult::TargetCounters m_targetCounters;

    // Q filter. Structured path: modal form (adaptive_q.h), one complex state per pole pair and
    // stage plus the FIR part's input history. General path: direct form I stages sharing the
    // denominator.
    QCoeffs m_q;
    ModalQ m_modalBuf[2];  // the current Q and the one being built
    int m_modalCur = 0;
    bool m_modalValid = false, m_directValid = false, m_qDirect = false;
    std::vector<std::vector<std::complex<double>>> m_ms;  // [stage][i]
    std::vector<std::vector<double>> m_firHist;           // [stage], v(k) .. v(k - len + 1)
    std::int64_t m_closeRun = 0;  // consecutive rebuilds with two poles too close for modal
    std::vector<std::vector<double>> m_qx, m_qy;  // per stage input / output histories
    double m_dHatPrev = 0.0;
    bool m_dobOn = true;
    double m_yBaseMax = 0.0;
    std::int64_t m_loopDivergedAt = -1;
    int m_qFailures = 0;
    int m_qCountdown = 0;

    // Metrics, streaming.
    RunningMoments m_baseAll, m_baseSteady, m_baseLast, m_dobAll, m_dobSteady, m_dobLast;
    RunningMoments m_block;
    std::int64_t m_blockLen = 2;
    std::vector<double> m_blockSigma;  // 3 sigma of y per transient block
    StreamingWelch m_welchBefore, m_welchAfter;
    int m_projectionsAtSettle = 0;
    // Frequency error after settle: per tone, the extremes of x = 2 cos(w) of the estimates
    // matched to it since its frequency last changed (acos is monotone, so the largest error
    // over that stretch is at one of them).
    std::vector<double> m_toneX, m_toneXHz, m_matchLo, m_matchHi;
    double m_maxFreqErr = 0.0;

    // Series and traces.
    bool m_rowNeeded = false;
    std::vector<double> m_row;
    TraceDecimator m_decimator;

    SimResult m_r;
};

/// Scales every tone amplitude by one factor so that the noise-free steady-state baseline output
/// has 3 sigma = `sigma3` (from |P/(1+PC)| of the true plant at each tone's initial frequency;
/// 3 sigma = 3 sqrt(sum_i (C_i |G_i|)^2 / 2)). @throws InputError if the tones give no output.
void scaleTonesToBaseline3Sigma(const LoopDescription& desc, std::vector<Tone>& tones,
                                double sigma3);

/// The same for the scenario's injection: the tone-to-baseline gain is P/(1+PC) (input),
/// 1/(1+PC) (output) or P_p/(1+PC) (primary, s.primaryPath). @throws InputError.
void scaleTonesToBaseline3Sigma(const LoopDescription& desc, Scenario& s, double sigma3);

/// One complete run. @throws InputError.
SimResult simulate(const LoopDescription& desc, const Scenario& scenario,
                   const SimOptions& opt = {});

}  // namespace waterbed::sim
