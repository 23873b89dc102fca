#include "core/sim/target_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/sim/rng.h"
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

/// The scenario's disturbance and noise, sample by sample (from t = 0, no preroll).
class Excitation {
public:
    Excitation(const LoopDescription& d, const Scenario& s)
        : m_s(s), m_sensor(s.seed * 2 + 1), m_input(s.seed * 2 + 2) {
        for (const Tone& t : s.tones) {
            m_tones.emplace_back(t, d.fs, 0);
        }
        if (s.injection == Injection::Primary) {
            m_primary = Df2tFilter(primaryPathFilter(s, d.fs));
        }
    }
    struct Sample {
        double dIn, dOut, noise;
    };
    Sample next() {
        double dist = 0.0;
        for (ToneGenerator& g : m_tones) {
            dist += g.next();
        }
        const double noise =
            m_s.sensorNoiseStd > 0.0 ? m_s.sensorNoiseStd * m_sensor.normal() : 0.0;
        const double inNoise = m_s.inputNoiseStd > 0.0 ? m_s.inputNoiseStd * m_input.normal() : 0.0;
        switch (m_s.injection) {
            case Injection::Input:
                return {dist + inNoise, 0.0, noise};
            case Injection::Output:
                return {inNoise, dist, noise};
            case Injection::Primary:
                return {inNoise, m_primary.step(dist), noise};
        }
        return {inNoise, dist, noise};
    }

private:
    const Scenario& m_s;
    std::vector<ToneGenerator> m_tones;
    NormalRng m_sensor, m_input;
    Df2tFilter m_primary;
};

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
        Excitation ex(desc, scenario);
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
    Excitation ex(desc, scenario);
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

}  // namespace waterbed::sim
