#include "core/sim/target_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/sim/running_metrics.h"
#include "core/target_dob.h"

namespace waterbed::sim {

namespace {

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

/// One loop: plant and controller in double, the DOB `dob` (any arithmetic).
struct LoopRun {
    Df2tFilter plant, ctrl;
    TargetDob dob;
    LoopRun(const LoopDescription& d, TargetDob t)
        : plant(d.plant), ctrl(d.controller), dob(std::move(t)) {}
    /// y of this sample for the disturbance at the plant input / output and the sensor noise.
    double step(double dIn, double dOut, double noise, bool dobOn) {
        const double y = plant.peek() + dOut + noise;
        const double uc = ctrl.step(-y);
        const double u = dobOn ? dob.step(y, uc) : uc;
        plant.step(u + dIn);
        return y;
    }
};

/// The scenario's disturbance and noise from t = 0 (no preroll), with this file's own noise
/// streams of the seed.
DisturbanceSource excitation(const LoopDescription& d, const Scenario& s) {
    return DisturbanceSource(s, d.fs, 0, s.seed * 2 + 1, s.seed * 2 + 2);
}

}  // namespace

TargetSimResult simulateTargetDob(const LoopDescription& desc, const Sos& q, const Sos& inverse,
                                  const Scenario& scenario, const ImplementationSpec& spec) {
    validateScenario(scenario, desc.fs);
    validate(spec);
    ImplementationSpec ref = spec;
    ref.arithmetic = Arithmetic::Double;
    const int m = desc.inverseDelay;
    const auto make = [&](const ImplementationSpec& s) {
        return TargetDob(quantizeSos(q, s, "q"), quantizeSos(inverse, s, "nominalInverse"), m, s);
    };
    TargetSimResult r;
    r.label = arithmeticLabel(spec);
    r.samples = scenarioSamples(scenario, desc.fs);
    const std::int64_t settle = std::min<std::int64_t>(
        r.samples - 1, static_cast<std::int64_t>(std::llround(scenario.settleSeconds * desc.fs)));
    ImplementationSpec target = spec;
    if (spec.arithmetic == Arithmetic::Fixed && !spec.signalFullScale) {
        // Automatic full scale: the largest signal of the double loop (y, u_c, u, d_hat and
        // every section's input, output and state), one bit of margin.
        DisturbanceSource ex = excitation(desc, scenario);
        Df2tFilter plant(desc.plant), ctrl(desc.controller);
        FixedDob dob(quantizeSos(q, ref, "q"), quantizeSos(inverse, ref, "nominalInverse"), m,
                     spec.structure);
        double peak = 0.0;
        for (std::int64_t k = 0; k < r.samples; ++k) {
            const auto [dIn, dOut, noise] = ex.next();
            const double y = plant.peek() + dOut + noise;
            const double uc = ctrl.step(-y);
            const double u = dob.step(y, uc);
            plant.step(u + dIn);
            peak = std::max({peak, std::abs(y), std::abs(uc), std::abs(u), std::abs(dob.dHat())});
        }
        for (double p : dob.peaks()) {
            peak = std::max(peak, p);
        }
        target.signalFullScale = fullScaleFor(peak);
        r.warnings.push_back("target " + r.label + ": implementation.signalFullScale not set, " +
                             fmt(*target.signalFullScale) +
                             " from the double loop's largest signal " + fmt(peak));
    }
    r.signalFullScale = target.signalFullScale.value_or(1.0);
    LoopRun base(desc, make(ref)), dbl(desc, make(ref)), tgt(desc, make(target));
    r.signalFractionLength = tgt.dob.signalFraction();
    DisturbanceSource ex = excitation(desc, scenario);
    RunningMoments mb, md, mt, me;
    double yBaseMax = 0.0;
    for (std::int64_t k = 0; k < r.samples; ++k) {
        const auto [dIn, dOut, noise] = ex.next();
        const double yb = base.step(dIn, dOut, noise, false);
        const double yd = dbl.step(dIn, dOut, noise, true);
        const double yt = r.diverged ? 0.0 : tgt.step(dIn, dOut, noise, true);
        yBaseMax = std::max(yBaseMax, std::abs(yb));
        if (!r.diverged && (!std::isfinite(yt) || std::abs(yt) > 1e3 * yBaseMax)) {
            r.diverged = true;
        }
        if (k >= settle) {
            mb.add(yb);
            md.add(yd);
            if (!r.diverged) {
                mt.add(yt);
                me.add(yt - yd);
                r.residualMax = std::max(r.residualMax, std::abs(yt - yd));
            }
        }
    }
    r.sigma3Baseline = mb.threeSigma();
    r.sigma3Double = md.threeSigma();
    r.sigma3Target = r.diverged ? std::numeric_limits<double>::infinity() : mt.threeSigma();
    r.residualRms = me.count() > 0 ? std::sqrt(me.energy() / static_cast<double>(me.count())) : 0.0;
    // Zero-input tail: no disturbance, no noise.
    r.tailSamples = std::max<std::int64_t>(
        std::llround(desc.fs), std::llround(20.0 / std::max(1.0 - desc.design.alpha, 1e-6)));
    for (std::int64_t k = 0; k < r.tailSamples && !r.diverged; ++k) {
        dbl.step(0.0, 0.0, 0.0, true);
        tgt.step(0.0, 0.0, 0.0, true);
        if (2 * k >= r.tailSamples) {
            r.tailPeakDouble = std::max(r.tailPeakDouble, std::abs(dbl.dob.dHat()));
            r.tailPeakTarget = std::max(r.tailPeakTarget, std::abs(tgt.dob.dHat()));
        }
    }
    r.wordSaturations = tgt.dob.wordSaturations();
    r.accumulatorSaturations = tgt.dob.accumulatorSaturations();
    r.saturated = r.wordSaturations + r.accumulatorSaturations > 0;
    r.degradationDb = r.diverged ? std::numeric_limits<double>::infinity()
                                 : toDb(r.sigma3Target / std::max(r.sigma3Double, 1e-300));
    r.degraded = r.degradationDb > spec.marginDb;
    r.limitCycle =
        !r.diverged && r.tailPeakTarget > 0.0 && r.tailPeakTarget > 1e3 * r.tailPeakDouble;
    const bool bigCycle = r.limitCycle && r.tailPeakTarget > std::max(r.residualRms, 1e-300);
    r.failed = r.diverged || r.degraded || bigCycle;
    if (r.diverged) {
        r.warnings.push_back("target " + r.label + ": the loop with the DOB diverged");
    }
    if (r.degraded) {
        r.warnings.push_back("target " + r.label + ": steady-state 3 sigma " + fmt(r.sigma3Target) +
                             " against " + fmt(r.sigma3Double) + " in double (" +
                             fmt(r.degradationDb) + " dB, more than " + fmt(spec.marginDb) +
                             " dB)");
    }
    if (r.saturated) {
        r.warnings.push_back("target " + r.label + ": " + std::to_string(r.wordSaturations) +
                             " word and " + std::to_string(r.accumulatorSaturations) +
                             " accumulator saturations");
    }
    if (bigCycle) {
        r.warnings.push_back("target " + r.label + ": limit cycle, |d_hat| up to " +
                             fmt(r.tailPeakTarget) + " with zero input");
    }
    return r;
}

namespace {

/// Keeps the measured y of the last sample of a run (channel 1 of the trace, trace.h).
class LastY : public TraceSink {
public:
    void begin(const std::vector<std::string>& /*names*/) override {}
    void sample(double /*t*/, const double* values) override { y = values[1]; }
    double y = 0.0;
};

}  // namespace

TargetAdaptiveResult simulateTargetAdaptive(const LoopDescription& desc, const Scenario& scenario,
                                            const ImplementationSpec& spec,
                                            const SimResult* modal) {
    validate(spec);
    TargetAdaptiveResult r;
    r.label = arithmeticLabel(spec);
    SimOptions opt;
    opt.recordSeries = false;
    opt.recordOutputs = false;
    opt.spectra = false;
    ImplementationSpec ref = spec;
    ref.arithmetic = Arithmetic::Double;
    ref.signalFullScale.reset();
    ImplementationSpec target = spec;
    LastY yDouble, yTarget;
    SimOptions refOpt = opt;
    refOpt.target = ref;
    refOpt.sink = &yDouble;
    if (spec.arithmetic == Arithmetic::Fixed && !spec.signalFullScale) {
        // Automatic full scale: the double realization's largest signal, one bit of margin.
        const SimResult dry = simulate(desc, scenario, refOpt);
        const double peak = dry.target ? dry.target->peak : 0.0;
        target.signalFullScale = fullScaleFor(peak);
        r.warnings.push_back(
            "adaptive target " + r.label + ": implementation.signalFullScale not set, " +
            fmt(*target.signalFullScale) + " from the double loop's largest signal " + fmt(peak));
    }
    r.signalFullScale = target.signalFullScale.value_or(1.0);
    SimOptions tgtOpt = opt;
    tgtOpt.target = target;
    tgtOpt.sink = &yTarget;
    SimContext dbl(desc, scenario, refOpt), tgt(desc, scenario, tgtOpt);
    const std::int64_t n = dbl.total();
    const std::int64_t settle = std::min<std::int64_t>(
        n, static_cast<std::int64_t>(std::llround(scenario.settleSeconds * desc.fs)));
    RunningMoments me;
    for (std::int64_t k = 0; k < n; ++k) {
        dbl.advance(1);
        tgt.advance(1);
        if (k >= settle) {
            const double e = yTarget.y - yDouble.y;
            me.add(e);
            r.residualMax = std::max(r.residualMax, std::abs(e));
        }
    }
    const SimResult rd = dbl.finish(), rt = tgt.finish();
    std::optional<SimResult> ownModal;
    if (modal == nullptr) {
        ownModal = simulate(desc, scenario, opt);
        modal = &*ownModal;
    }
    r.samples = rt.samples;
    r.signalFractionLength = rt.target ? rt.target->signalFraction : 0;
    r.sigma3Baseline = rt.sigma3BeforeSteady;
    r.sigma3Modal = modal->sigma3AfterSteady;
    r.sigma3Double = rd.sigma3AfterSteady;
    r.sigma3Target = rt.sigma3AfterSteady;
    r.sigma3DoubleLast = rd.sigma3AfterLast;
    r.sigma3TargetLast = rt.sigma3AfterLast;
    r.residualRms = me.count() > 0 ? std::sqrt(me.energy() / static_cast<double>(me.count())) : 0.0;
    r.degradationDb = toDb(r.sigma3Target / std::max(r.sigma3Double, 1e-300));
    r.degradationLastDb = toDb(r.sigma3TargetLast / std::max(r.sigma3DoubleLast, 1e-300));
    r.maxFrequencyErrorDouble = rd.maxFrequencyErrorAfterSettle;
    r.maxFrequencyErrorTarget = rt.maxFrequencyErrorAfterSettle;
    r.finalEstimatedHz = rt.finalEstimatedHz;
    if (rt.target) {
        r.wordSaturations = rt.target->wordSaturations;
        r.accumulatorSaturations = rt.target->accumulatorSaturations;
        r.qLoads = rt.target->qLoads;
        r.qLoadFailures = rt.target->qLoadFailures;
    }
    r.saturated = r.wordSaturations + r.accumulatorSaturations > 0;
    r.diverged = (rt.loopDiverged && !rd.loopDiverged) || rt.paaDivergences > rd.paaDivergences;
    r.degraded =
        r.diverged || r.degradationDb > spec.marginDb || r.degradationLastDb > spec.marginDb;
    r.failed = r.diverged || r.degraded;
    if (rd.loopDiverged) {
        r.warnings.push_back("adaptive target " + r.label +
                             ": the loop in double with these sections diverged too");
    }
    if (r.diverged) {
        r.warnings.push_back("adaptive target " + r.label + ": the loop with the DOB diverged");
    }
    if (r.degraded && !r.diverged) {
        r.warnings.push_back(
            "adaptive target " + r.label + ": 3 sigma " + fmt(r.sigma3Target) + " (last " +
            fmt(r.sigma3TargetLast) + ") against " + fmt(r.sigma3Double) + " (last " +
            fmt(r.sigma3DoubleLast) + ") in double (" + fmt(r.degradationDb) + " / " +
            fmt(r.degradationLastDb) + " dB, more than " + fmt(spec.marginDb) + " dB)");
    }
    if (r.saturated) {
        r.warnings.push_back("adaptive target " + r.label + ": " +
                             std::to_string(r.wordSaturations) + " word and " +
                             std::to_string(r.accumulatorSaturations) + " accumulator saturations");
    }
    if (r.qLoadFailures > 0) {
        r.warnings.push_back("adaptive target " + r.label + ": " + std::to_string(r.qLoadFailures) +
                             " Q updates gave no design (the last Q was kept)");
    }
    return r;
}

}  // namespace waterbed::sim
