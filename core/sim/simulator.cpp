#include "core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.h"

namespace waterbed::sim {

namespace {

Scenario resolveScenario(const LoopDescription& desc, const Scenario& s) {
    Scenario r = s;
    if (r.paa.guessHz.empty()) {
        r.paa.guessHz = desc.design.bandsHz;
    }
    if (r.paa.guessHz.empty()) {
        throw InputError("simulation.paa.guessHz",
                         "simulation.paa.guessHz: the adaptation needs at least one frequency "
                         "guess (the design has no bands to start from); allowed 1 to " +
                             std::to_string(kMaxPaaOrder) + " frequencies in (0, fs/2)");
    }
    // A band next to a fixed zero on the unit circle (Y eq. 15: B0 and A_beta coprime) makes
    // K, and so Q, huge: a transient estimate at the default fMin (fs 1e-4) next to a DC zero blew
    // the loop up (y-fig2-dc-zero, three tones). By default the admissible range keeps a notch
    // width (1 - alpha) fs / pi of the design away from a DC or Nyquist fixed zero.
    const double margin = (1.0 - desc.design.alpha) * desc.fs / std::acos(-1.0);
    for (const FixedZero& z : desc.design.fixedZeros) {
        const bool dc =
            z.kind == FixedZero::Kind::Dc || (z.kind == FixedZero::Kind::Real && z.value == 1.0);
        const bool nyq = z.kind == FixedZero::Kind::Nyquist ||
                         (z.kind == FixedZero::Kind::Real && z.value == -1.0);
        if (dc && r.paa.fMinHz == 0.0) {
            r.paa.fMinHz = std::max(desc.fs * 1e-4, margin);
        }
        if (nyq && r.paa.fMaxHz == 0.0) {
            r.paa.fMaxHz = std::min(0.5 * desc.fs * (1.0 - 1e-3), 0.5 * desc.fs - margin);
        }
    }
    // A selective inverse inverts the plant only over its fit region: a band estimated outside
    // it (noise alone moves the estimates before any tone is on) puts Q where P Phat^-1 is far
    // from 1, and the DOB loop diverged (active suspension, two tones, lambda 0.99, t = 3.7 s).
    // By default the estimates stay inside the region.
    if (desc.inverseHiHz > desc.inverseLoHz) {
        if (r.paa.fMinHz == 0.0) {
            r.paa.fMinHz = desc.inverseLoHz;
        }
        if (r.paa.fMaxHz == 0.0) {
            r.paa.fMaxHz = desc.inverseHiHz;
        }
    }
    validateScenario(r, desc.fs);
    return r;
}

std::uint64_t streamSeed(std::uint64_t seed, int stream) {
    std::uint64_t st = seed;
    std::uint64_t v = 0;
    for (int i = 0; i <= stream; ++i) {
        v = splitMix64(st);
    }
    return v;
}

std::string fmt(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}

}  // namespace

LoopDescription LoopDescription::fromProject(const Project& p) {
    const BuiltProject b = buildProject(p);
    LoopDescription d;
    d.fs = b.loop.fs;
    d.design = p.design;
    // d_r = z^-m Phat^-1 y - u(k - m) needs the m the inverse was built with: a given or
    // selective inverse holds design.m's delay (issue 15; with the plant's relative degree 1
    // the active-suspension run subtracted u(k - 1) from an inverse delayed by 8 samples).
    d.inverseDelay = b.inverse.delayIncluded ? p.design.m : b.inverse.m;
    d.warnings = b.warnings;
    const std::string plantField = p.truePlant ? "truePlant" : "plant";
    d.plant = LtiCoeffs::fromTransferFunction(b.loop.plant, plantField);
    if (!d.plant.strictlyProper()) {
        throw InputError(plantField, plantField +
                                         ": the simulation needs a strictly proper plant "
                                         "(relative degree >= 1)");
    }
    d.controller = LtiCoeffs::fromTransferFunction(b.loop.controller, "controller");
    {
        // The baseline loop with the true plant must be stable, or no figure means anything.
        const Polynomial bp = b.loop.plant.numX(), ap = b.loop.plant.denX();
        const Polynomial bc = b.loop.controller.numX(), ac = b.loop.controller.denX();
        const double r = maxAbs((ap * ac + bp * bc).zRoots());
        if (!(r < 1.0)) {
            throw InputError(plantField, plantField +
                                             ": the baseline loop P C is unstable with this "
                                             "plant (closed-loop pole radius " +
                                             fmt(r) + "); allowed: a plant that C stabilizes");
        }
    }
    d.inverse = LtiCoeffs::fromTransferFunction(b.loop.zmPhatInv, "inverse");
    d.inverseSos = Sos::fromTransferFunction(b.loop.zmPhatInv);
    if (p.inverse.kind == InverseRule::Kind::Selective) {
        d.inverseLoHz = p.inverse.fitLoHz;
        d.inverseHiHz = p.inverse.fitHiHz;
    }
    // Noise-reduction block P_n / (1 + P_n C) = Bp Ac / (Ap Ac + Bp Bc) on the nominal plant.
    const TransferFunction pn = p.plant.build("plant");
    const Polynomial bp = pn.numX(), ap = pn.denX();
    const Polynomial bc = b.loop.controller.numX(), ac = b.loop.controller.denX();
    d.noiseBlock =
        LtiCoeffs::fromPolynomials((bp * ac).coeffs(), (ap * ac + bp * bc).coeffs(), "plant");
    if (!d.noiseBlock.strictlyProper()) {
        throw InputError("plant",
                         "plant: the simulation needs a strictly proper nominal plant "
                         "(relative degree >= 1)");
    }
    if (d.design.m != d.inverseDelay && !b.inverse.delayIncluded) {
        d.warnings.push_back("design.m = " + std::to_string(d.design.m) +
                             " differs from the plant's relative degree " +
                             std::to_string(d.inverseDelay) +
                             "; Q compensates design.m samples of delay");
    }
    return d;
}

namespace {

/// Q rebuild interval of designs that take the core's general design (kMaxFastFixedZeros).
constexpr int kGeneralPathQInterval = 64;

std::string lengthField(const Scenario& s) {
    return s.samples > 0 ? "simulation.samples" : "simulation.seconds";
}

}  // namespace

// Builds every block of the loop (plant, controller, inverse, Q, PAA, disturbance, metrics,
// trace) once, in dependency order; a straight-line sequence, kept in one place (~130 lines).
SimContext::SimContext(const LoopDescription& desc, const Scenario& scenario, const SimOptions& opt)
    : m_desc(desc),
      m_sc(resolveScenario(desc, scenario)),
      m_opt(opt),
      m_qSpec(desc.design),
      m_dist(m_sc, desc.fs, std::llround(m_sc.prerollSeconds * desc.fs), streamSeed(m_sc.seed, 0),
             streamSeed(m_sc.seed, 1)),
      m_paa(m_sc.paa, m_sc.paa.alpha, desc.fs) {
    const double fs = desc.fs;
    m_total = scenarioSamples(m_sc, fs);
    m_n = static_cast<int>(m_sc.paa.guessHz.size());
    const std::size_t N = static_cast<std::size_t>(m_total);
    const std::size_t n = static_cast<std::size_t>(m_n);
    const std::size_t nt = m_sc.tones.size();

    // Memory: per-sample series are bounded; the metrics and the trace are O(1) / O(points).
    {
        const std::int64_t perSample = m_opt.recordSeries
                                           ? static_cast<std::int64_t>(6 + 2 * n + nt)
                                           : (m_opt.recordOutputs ? 2 : 0);
        const std::int64_t maxSamples = perSample > 0 ? kMaxSeriesBytes / (8 * perSample) : 0;
        if (perSample > 0 && m_total > maxSamples) {
            const std::string f = lengthField(m_sc);
            throw InputError(
                f, f + ": a run of " + std::to_string(m_total) + " samples that keeps " +
                       std::to_string(perSample) + " values per sample would hold " +
                       fmt(8.0 * static_cast<double>(perSample) * static_cast<double>(m_total) /
                           (1 << 30)) +
                       " GiB; allowed at most " + std::to_string(maxSamples) +
                       " samples with the per-sample series kept (the limit is 1 GiB), or any "
                       "length with only the decimated trace or a streaming sink");
        }
    }

    const std::int64_t preroll = static_cast<std::int64_t>(std::llround(m_sc.prerollSeconds * fs));
    m_toneX.assign(nt, 0.0);
    m_toneXHz.assign(nt, -1.0);
    m_matchLo.assign(nt, std::numeric_limits<double>::infinity());
    m_matchHi.assign(nt, -std::numeric_limits<double>::infinity());
    m_plantB = Df2tFilter(desc.plant);
    m_ctrlB = Df2tFilter(desc.controller);
    m_plant = Df2tFilter(desc.plant);
    m_ctrl = Df2tFilter(desc.controller);
    m_inv = Df2tFilter(desc.inverse);
    m_noiseBlock = Df2tFilter(desc.noiseBlock);
    if (m_sc.paa.prefilterLoHz > 0.0) {
        m_prefilter =
            Df2tFilter(LtiCoeffs::bandPass(m_sc.paa.prefilterLoHz, m_sc.paa.prefilterHiHz, fs));
        m_hasPrefilter = true;
    }
    m_uHist.assign(static_cast<std::size_t>(std::max(desc.inverseDelay, 1)), 0.0);

    m_fast = fastPathApplies(m_qSpec);
    m_qInterval = m_sc.paa.qUpdateInterval;
    if (m_fast) {
        m_qBuilder = QBuilder(m_qSpec, m_n);
        m_q = m_qBuilder.shape();
        m_modalBuf[0] = m_qBuilder.modalShape();  // Q = 0 until theta gives a valid Q
        m_modalBuf[1] = m_modalBuf[0];
        const ModalQ& mq = m_modalBuf[0];
        m_ms.assign(mq.residue.size(), std::vector<std::complex<double>>(n, 0.0));
        m_firHist.resize(mq.fir.size());
        for (std::size_t s = 0; s < m_firHist.size(); ++s) {
            m_firHist[s].assign(mq.fir[s].size(), 0.0);
        }
    } else {
        m_qInterval = std::max(m_qInterval, kGeneralPathQInterval);
        m_r.warnings.push_back(
            "Q is rebuilt every " + std::to_string(m_qInterval) +
            " samples: a design with more than " + std::to_string(kMaxFastFixedZeros) +
            " fixed zeros goes through the full design, too slow for every sample");
    }
    rebuildQ();
    m_qx.assign(static_cast<std::size_t>(m_q.stages()), std::vector<double>());
    m_qy.assign(static_cast<std::size_t>(m_q.stages()), std::vector<double>());
    for (std::size_t s = 0; s < m_qx.size(); ++s) {
        m_qx[s].assign(m_q.num[s].size() + 64, 0.0);
        m_qy[s].assign(m_q.den.size() + 64, 0.0);
    }

    if (m_opt.target) {
        if (!desc.inverseSos) {
            throw InputError("implementation",
                             "implementation: the DOB on the target needs the "
                             "inverse's sections (LoopDescription::fromProject)");
        }
        const ImplementationSpec& t = *m_opt.target;
        validate(t);
        if (t.arithmetic == Arithmetic::Fixed && !t.signalFullScale) {
            throw InputError("implementation.signalFullScale",
                             "implementation.signalFullScale: the adaptive DOB in fixed point "
                             "needs a signal full scale; allowed [2^-20, 2^20]");
        }
        // Q = 0 (no sections) during the pre-roll: the inverse and the delay line run as in
        // the double loop (d_hat = 0, so u = u_c); the first Q update loads the designed Q with
        // zero state, as the double loop's Q starts.
        QuantizedFilter zero;
        zero.id = "q";
        zero.gain = 0.0;
        m_target.emplace(std::move(zero), quantizeSos(*desc.inverseSos, t, "nominalInverse"),
                         desc.inverseDelay, t);
        m_targetCounters.signalFraction = m_target->signalFraction();
    }
    for (std::int64_t k = 0; k < preroll; ++k) {
        prerollStep();
    }

    // Windows of the metrics.
    m_settle = std::min<std::int64_t>(m_total, std::llround(m_sc.settleSeconds * fs));
    m_lastStart =
        m_total - std::min<std::int64_t>(
                      m_total, std::max<std::int64_t>(2, std::llround(m_sc.lastSeconds * fs)));
    double fLow = fs;
    for (const Tone& t : m_sc.tones) {
        fLow = std::min(fLow, t.hz);
        for (const FrequencyEvent& e : t.events) {
            fLow = std::min(fLow, e.hz);
        }
    }
    m_blockLen = static_cast<std::int64_t>(
        std::min<double>(static_cast<double>(std::max<std::size_t>(2, N / 10)),
                         std::floor(std::max(0.1 * fs, 2.0 * fs / std::max(fLow, 1e-9)))));
    m_blockLen = std::max<std::int64_t>(m_blockLen, 2);
    m_blockSigma.reserve(static_cast<std::size_t>(m_total / m_blockLen + 1));
    if (m_opt.spectra) {
        const std::size_t win = static_cast<std::size_t>(m_total - m_settle);
        m_welchBefore = StreamingWelch(win, m_opt.spectrumSegment, fs);
        m_welchAfter = StreamingWelch(win, m_opt.spectrumSegment, fs);
    }

    m_r.fs = fs;
    m_r.samples = m_total;
    m_r.order = m_n;
    m_r.tones = static_cast<int>(nt);
    m_r.qUpdateInterval = m_qInterval;
    m_r.warnings.insert(m_r.warnings.begin(), desc.warnings.begin(), desc.warnings.end());
    if (m_opt.recordSeries || m_opt.recordOutputs) {
        m_r.yBaseline.reserve(N);
        m_r.y.reserve(N);
    }
    if (m_opt.recordSeries) {
        m_r.u.reserve(N);
        m_r.d.reserve(N);
        m_r.dHat.reserve(N);
        m_r.w.reserve(N);
        m_r.theta.reserve(N * n);
        m_r.freqHz.reserve(N * n);
        m_r.trueHz.reserve(N * nt);
    }
    m_rowNeeded = m_opt.tracePoints > 0 || m_opt.sink != nullptr;
    if (m_rowNeeded) {
        std::vector<std::string> names = traceChannelNames(m_n, static_cast<int>(nt));
        m_row.assign(names.size(), 0.0);
        if (m_opt.tracePoints > 0) {
            m_decimator = TraceDecimator(m_total, m_opt.tracePoints, fs, names);
        }
        if (m_opt.sink != nullptr) {
            m_opt.sink->begin(names);
        }
    }
}

void SimContext::loadTargetQ() {
    // What firmware with the PAA beside its filters does: Q designed from the estimated
    // frequencies (the core's factored design, so the sections are accurate), quantized for the
    // target, loaded into the running cascade.
    DesignSpec spec = m_qSpec;
    spec.bandsHz.clear();
    for (double w : m_paa.frequenciesRad()) {
        spec.bandsHz.push_back(toHz(w, m_desc.fs));
    }
    try {
        const QDesign d = QDesign::design(spec, DesignParts::Evaluation);
        // Keep each section's poles and zeros where they were, so its state stays its own.
        m_targetQ = m_targetCounters.qLoads > 0 ? matchSections(d.qSos(), m_targetQ) : d.qSos();
        m_target->setQ(quantizeSos(m_targetQ, *m_opt.target, "q"));
        ++m_targetCounters.qLoads;
    } catch (const InputError&) {
        ++m_targetCounters.qLoadFailures;  // e.g. two estimates too close: keep the last Q
    } catch (const NumericError&) {
        ++m_targetCounters.qLoadFailures;
    }
}

void SimContext::rebuildQ() {
    if (m_target) {
        loadTargetQ();
        return;
    }
    const std::vector<double>& th = m_paa.theta();
    if (m_fast) {
        double x[16];
        for (int i = 0; i < m_n; ++i) {
            x[i] = m_paa.chebyshevRoot(i);
        }
        // Modal form while the poles are apart. Its partial fractions of close poles cancel
        // each other, and changing them every sample is then inaccurate: when two estimates
        // crossed during a 40/53 Hz transient the output spiked to 15x the baseline (overall
        // reduction 0.4 % instead of 92 %). While two poles are closer than (1 - alpha) / 4 the
        // last Q is held (transients only: well-posed tones are farther apart); if they stay
        // that close for more than 2 / (1 - alpha) samples (tones that close), Q follows theta
        // in direct form I of its coefficients, which has the same input/output history.
        const bool modal = m_qBuilder.buildModal(th.data(), x, m_modalBuf[1 - m_modalCur]);
        const bool apart = modal && m_qBuilder.poleSeparation() >= 0.25 * (1.0 - m_qSpec.alpha);
        if (modal && (apart || !m_modalValid)) {
            m_modalCur = 1 - m_modalCur;
            m_qDirect = false;
            m_modalValid = true;
            m_closeRun = 0;
        } else if (++m_closeRun > static_cast<std::int64_t>(2.0 / (1.0 - m_qSpec.alpha))) {
            if (m_qBuilder.build(th.data(), m_q)) {
                m_qDirect = true;
                m_directValid = true;
            } else {
                ++m_qFailures;  // a band on a fixed zero: keep the last Q
            }
        }
        return;
    }
    try {
        QCoeffs q = computeQ(th, m_paa.frequenciesRad(), m_qSpec);
        // The general design may change order only if the band count changed, which it cannot.
        if (m_q.num.empty() ||
            (q.num[0].size() == m_q.num[0].size() && q.den.size() == m_q.den.size())) {
            m_q = std::move(q);
        }
    } catch (const InputError&) {
        ++m_qFailures;  // keep the last good Q
    }
}

double SimContext::qStepFast(double v) {
    const bool useModal = !m_qDirect && m_modalValid;
    if (!useModal && !(m_qDirect && m_directValid)) {
        return 0.0;  // no valid Q yet
    }
    const std::size_t n = static_cast<std::size_t>(m_n);
    const std::size_t stages = m_ms.size();
    const ModalQ& q = m_modalBuf[m_modalCur];
    for (std::size_t s = 0; s < stages; ++s) {
        std::complex<double>* st = m_ms[s].data();
        const std::complex<double>* c = q.residue[s].data();
        const std::complex<double>* p = q.pole.data();
        double out = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            // s_i = p_i s_i + v, written out (std::complex's * checks for NaN recovery).
            const double re = p[i].real() * st[i].real() - p[i].imag() * st[i].imag() + v;
            const double im = p[i].real() * st[i].imag() + p[i].imag() * st[i].real();
            st[i] = {re, im};
            out += 2.0 * (c[i].real() * re - c[i].imag() * im);
        }
        std::vector<double>& h = m_firHist[s];
        if (!h.empty()) {
            const std::vector<double>& f = q.fir[s];
            for (std::size_t j = h.size() - 1; j > 0; --j) {
                h[j] = h[j - 1];
            }
            h[0] = v;
            for (std::size_t j = 0; j < h.size(); ++j) {
                out += f[j] * h[j];
            }
        }
        // Direct form I histories of this stage, kept in both modes.
        std::vector<double>& xh = m_qx[s];
        std::vector<double>& yh = m_qy[s];
        const std::vector<double>& b = m_q.num[s];
        const std::size_t nb = b.size(), na = m_q.den.size();
        for (std::size_t i = nb - 1; i > 0; --i) {
            xh[i] = xh[i - 1];
        }
        xh[0] = v;
        if (!useModal) {
            out = 0.0;
            for (std::size_t i = 0; i < nb; ++i) {
                out += b[i] * xh[i];
            }
            for (std::size_t i = 1; i < na; ++i) {
                out -= m_q.den[i] * yh[i - 1];
            }
        }
        for (std::size_t i = na - 1; i > 0; --i) {
            yh[i] = yh[i - 1];
        }
        yh[0] = out;
        v = out;
    }
    return v;
}

void SimContext::resetQState() {
    for (auto& v : m_qx) {
        std::fill(v.begin(), v.end(), 0.0);
    }
    for (auto& v : m_qy) {
        std::fill(v.begin(), v.end(), 0.0);
    }
    for (auto& v : m_ms) {
        std::fill(v.begin(), v.end(), 0.0);
    }
    for (auto& v : m_firHist) {
        std::fill(v.begin(), v.end(), 0.0);
    }
}

double SimContext::qStep(double x) {
    if (m_fast) {
        return qStepFast(x);
    }
    if (m_q.num.empty()) {
        return 0.0;  // no valid Q yet
    }
    // Direct form I per stage: output depends only on actual past inputs/outputs, which is the
    // right realization when the coefficients change every sample.
    double v = x;
    const std::size_t na = m_q.den.size();
    for (std::size_t s = 0; s < m_qx.size(); ++s) {
        std::vector<double>& xh = m_qx[s];
        std::vector<double>& yh = m_qy[s];
        const std::vector<double>& b = m_q.num[s];
        const std::size_t nb = b.size();
        for (std::size_t i = nb - 1; i > 0; --i) {
            xh[i] = xh[i - 1];
        }
        xh[0] = v;
        double acc = 0.0;
        for (std::size_t i = 0; i < nb; ++i) {
            acc += b[i] * xh[i];
        }
        for (std::size_t i = 1; i < na; ++i) {
            acc -= m_q.den[i] * yh[i - 1];
        }
        for (std::size_t i = na - 1; i > 0; --i) {
            yh[i] = yh[i - 1];
        }
        yh[0] = acc;
        v = acc;
    }
    return v;
}

void SimContext::prerollStep() {
    // Baseline operation before the DOB is switched on: both loops are the baseline loop.
    const auto [dIn, dOut, noise] = m_dist.next();
    for (int loop = 0; loop < 2; ++loop) {
        Df2tFilter& plant = loop == 0 ? m_plantB : m_plant;
        Df2tFilter& ctrl = loop == 0 ? m_ctrlB : m_ctrl;
        const double y = plant.peek() + dOut + noise;
        const double u = ctrl.step(-y);
        plant.step(u + dIn);
        if (loop == 1) {
            m_inv.step(y);
            if (m_target) {
                m_target->step(y, u);  // Q = 0: the inverse and the delay line only
            }
            if (m_hasPrefilter) {
                m_prefilter.step(y + m_noiseBlock.peek());
            }
            m_noiseBlock.step(0.0);
            const std::size_t m = static_cast<std::size_t>(m_desc.inverseDelay);
            if (m > 0) {
                for (std::size_t i = m - 1; i > 0; --i) {
                    m_uHist[i] = m_uHist[i - 1];
                }
                m_uHist[0] = u;
            }
        }
    }
}

void SimContext::flushFrequencyError(std::size_t i) {
    if (m_matchLo[i] <= m_matchHi[i]) {
        // acos is monotone: the largest |w_est - w_true| over the stretch is at an extreme.
        const double wt = toRad(m_toneXHz[i], m_desc.fs);
        const double a = std::acos(std::clamp(0.5 * m_matchLo[i], -1.0, 1.0));
        const double b = std::acos(std::clamp(0.5 * m_matchHi[i], -1.0, 1.0));
        m_maxFreqErr =
            std::max(m_maxFreqErr, toHz(std::max(std::abs(a - wt), std::abs(b - wt)), m_desc.fs));
    }
    m_matchLo[i] = std::numeric_limits<double>::infinity();
    m_matchHi[i] = -std::numeric_limits<double>::infinity();
}

void SimContext::trackFrequencyError() {
    const std::vector<double>& toneHz = m_dist.toneHz();
    const std::vector<char>& toneActive = m_dist.toneActive();
    const std::size_t nt = toneHz.size();
    std::size_t active = 0;
    for (std::size_t i = 0; i < nt; ++i) {
        if (!toneActive[i]) {
            flushFrequencyError(i);
            continue;
        }
        ++active;
        if (toneHz[i] != m_toneXHz[i]) {
            flushFrequencyError(i);
            m_toneXHz[i] = toneHz[i];
            m_toneX[i] = 2.0 * std::cos(toRad(toneHz[i], m_desc.fs));
        }
    }
    if (active == 0) {
        return;
    }
    auto note = [this](std::size_t i, double x) {
        m_matchLo[i] = std::min(m_matchLo[i], x);
        m_matchHi[i] = std::max(m_matchHi[i], x);
    };
    if (static_cast<std::size_t>(m_n) >= active) {
        for (std::size_t i = 0; i < nt; ++i) {
            if (!toneActive[i]) {
                continue;
            }
            double best = m_paa.chebyshevRoot(0);
            for (int j = 1; j < m_n; ++j) {
                const double x = m_paa.chebyshevRoot(j);
                if (std::abs(x - m_toneX[i]) < std::abs(best - m_toneX[i])) {
                    best = x;
                }
            }
            note(i, best);
        }
    } else {
        for (int j = 0; j < m_n; ++j) {
            const double x = m_paa.chebyshevRoot(j);
            std::size_t best = nt;
            for (std::size_t i = 0; i < nt; ++i) {
                if (toneActive[i] &&
                    (best == nt || std::abs(x - m_toneX[i]) < std::abs(x - m_toneX[best]))) {
                    best = i;
                }
            }
            note(best, x);
        }
    }
}

void SimContext::stepOnce() {
    const auto [dIn, dOut, noise] = m_dist.next();

    // Baseline loop.
    const double yb = m_plantB.peek() + dOut + noise;
    const double ub = m_ctrlB.step(-yb);
    m_plantB.step(ub + dIn);

    // DOB loop.
    const double y = m_plant.peek() + dOut + noise;
    const std::size_t m = static_cast<std::size_t>(m_desc.inverseDelay);
    const double uDelayed = m == 0 ? 0.0 : m_uHist[m - 1];
    const double invY = m_inv.step(y);
    double w = y + m_noiseBlock.peek();
    if (m_hasPrefilter) {
        w = m_prefilter.step(w);
    }
    if (m_k == m_settle) {
        m_projectionsAtSettle = m_paa.projections();
    }
    m_paa.update(w);
    if (--m_qCountdown <= 0) {
        rebuildQ();
        m_qCountdown = m_qInterval;
    }
    const double uc = m_ctrl.step(-y);
    double dHat = 0.0;
    double u = uc;
    if (m_dobOn && m_target) {
        // The DOB's filters on the target: u as the target computes it (its own delay line).
        u = m_target->step(y, uc);
        dHat = m_target->dHat();
        m_targetCounters.peak = std::max(
            {m_targetCounters.peak, std::abs(y), std::abs(uc), std::abs(u), std::abs(dHat)});
    } else if (m_dobOn) {
        // m = 0: d_r = Phat^-1 y - u(k) needs u(k), which needs d_hat(k): an algebraic loop.
        // It is solved with the controller part of u and the previous d_hat.
        const double dr = m == 0 ? invY - (uc - m_dHatPrev) : invY - uDelayed;
        dHat = qStep(dr);
        u = uc - dHat;
    }
    m_plant.step(u + dIn);
    m_noiseBlock.step(dHat);
    m_dHatPrev = dHat;
    if (m > 0) {
        for (std::size_t i = m - 1; i > 0; --i) {
            m_uHist[i] = m_uHist[i - 1];
        }
        m_uHist[0] = u;
    }

    m_yBaseMax = std::max(m_yBaseMax, std::abs(yb));
    const double limit = 1e3 * m_yBaseMax;
    if (m_dobOn &&
        (!std::isfinite(y) || !std::isfinite(u) || (limit > 0.0 && std::abs(y) > limit))) {
        // The loop with the DOB is unstable (e.g. plant mismatch): switch the DOB off, which
        // leaves the stable baseline loop, and report it.
        m_dobOn = false;
        m_loopDivergedAt = m_k;
        resetQState();
        m_noiseBlock.reset();
        if (!std::isfinite(y) || !std::isfinite(u)) {
            m_plant.reset();
            m_ctrl.reset();
            m_inv.reset();
        }
    }
    if (m_k >= m_settle) {
        trackFrequencyError();
    }
    record(yb, std::isfinite(y) ? y : 0.0, std::isfinite(u) ? u : 0.0, dIn + dOut,
           std::isfinite(dHat) ? dHat : 0.0, std::isfinite(w) ? w : 0.0);
    ++m_k;
}

void SimContext::record(double yb, double y, double u, double d, double dHat, double w) {
    m_baseAll.add(yb);
    m_dobAll.add(y);
    if (m_k >= m_settle) {
        m_baseSteady.add(yb);
        m_dobSteady.add(y);
        if (m_opt.spectra) {
            m_welchBefore.add(yb);
            m_welchAfter.add(y);
        }
    }
    if (m_k >= m_lastStart) {
        m_baseLast.add(yb);
        m_dobLast.add(y);
    }
    m_block.add(y);
    if (m_block.count() == m_blockLen) {
        m_blockSigma.push_back(m_block.threeSigma());
        m_block.reset();
    }
    const double fs = m_desc.fs;
    if (m_opt.recordSeries || m_opt.recordOutputs) {
        m_r.yBaseline.push_back(yb);
        m_r.y.push_back(y);
    }
    if (m_opt.recordSeries) {
        m_r.u.push_back(u);
        m_r.d.push_back(d);  // the whole disturbance, wherever it enters
        m_r.dHat.push_back(dHat);
        m_r.w.push_back(w);
        for (double t : m_paa.theta()) {
            m_r.theta.push_back(t);
        }
        for (double wr : m_paa.frequenciesRad()) {
            m_r.freqHz.push_back(toHz(wr, fs));
        }
        for (double hz : m_dist.toneHz()) {
            m_r.trueHz.push_back(hz);
        }
    }
    if (m_rowNeeded) {
        double* r = m_row.data();
        r[0] = yb;
        r[1] = y;
        r[2] = u;
        r[3] = d;
        r[4] = dHat;
        r[5] = w;
        std::size_t c = 6;
        for (double t : m_paa.theta()) {
            r[c++] = t;
        }
        for (double wr : m_paa.frequenciesRad()) {
            r[c++] = toHz(wr, fs);
        }
        for (double hz : m_dist.toneHz()) {
            r[c++] = hz;
        }
        if (m_opt.tracePoints > 0) {
            m_decimator.add(m_k, r);
        }
        if (m_opt.sink != nullptr) {
            m_opt.sink->sample(static_cast<double>(m_k) / fs, r);
        }
    }
}

void SimContext::advance(std::int64_t count) {
    const std::int64_t end = std::min(m_total, m_k + std::max<std::int64_t>(count, 0));
    while (m_k < end) {
        stepOnce();
    }
}

SimResult SimContext::finish() {
    advance(m_total - m_k);
    SimResult& r = m_r;
    const double fs = m_desc.fs;
    const std::int64_t N = m_total;
    r.sigma3Before = m_baseAll.threeSigma();
    r.sigma3BeforeSteady = m_baseSteady.threeSigma();
    r.sigma3AfterOverall = m_dobAll.threeSigma();
    r.sigma3AfterSteady = m_dobSteady.threeSigma();
    r.reductionOverall = r.sigma3Before > 0 ? 1.0 - r.sigma3AfterOverall / r.sigma3Before : 0.0;
    r.reductionSteady =
        r.sigma3BeforeSteady > 0 ? 1.0 - r.sigma3AfterSteady / r.sigma3BeforeSteady : 0.0;
    r.lastSeconds = static_cast<double>(N - m_lastStart) / fs;
    r.sigma3BeforeLast = m_baseLast.threeSigma();
    r.sigma3AfterLast = m_dobLast.threeSigma();
    r.reductionLast = r.sigma3BeforeLast > 0 ? 1.0 - r.sigma3AfterLast / r.sigma3BeforeLast : 0.0;
    r.globalAttenuationDb =
        m_baseSteady.count() > 0
            ? attenuationDbFromEnergies(m_baseSteady.energy(), m_dobSteady.energy())
            : 0.0;
    if (!std::isfinite(r.sigma3Before) || !std::isfinite(r.sigma3AfterOverall) ||
        !std::isfinite(r.globalAttenuationDb)) {
        const std::string f = m_sc.tones.empty() ? "simulation.sensorNoiseStd" : "simulation.tones";
        throw InputError(f, f + ": the disturbance and noise are too large for this loop: its "
                                "output overflows double precision (3 sigma not finite); allowed: "
                                "amplitudes and noise for which the loop output stays below about "
                                "1e150");
    }

    if (m_target) {
        SimResult::TargetCounters t = m_targetCounters;
        t.wordSaturations = m_target->wordSaturations();
        t.accumulatorSaturations = m_target->accumulatorSaturations();
        if (m_target->spec().arithmetic == Arithmetic::Double) {
            for (double p : m_target->doublePeaks()) {
                t.peak = std::max(t.peak, p);
            }
        }
        r.target = t;
    }

    const double thr = std::max(2.0 * r.sigma3AfterSteady, 0.05 * r.sigma3Before);
    std::int64_t tr = 0;
    for (std::size_t b = 0; b < m_blockSigma.size(); ++b) {
        if (m_blockSigma[b] > thr) {
            tr = static_cast<std::int64_t>(b + 1) * m_blockLen;
        }
    }
    r.transientSeconds = static_cast<double>(tr) / fs;
    if (r.sigma3Before > 0 && tr + m_blockLen > N) {
        r.warnings.push_back("the error did not settle: its 3 sigma over the last " +
                             fmt(static_cast<double>(m_blockLen) / fs) +
                             " s is above max(2 x steady-state 3 sigma, 5 % of the baseline)");
    }

    const std::vector<ToneGenerator>& tones = m_dist.tones();
    for (std::size_t i = 0; i < tones.size(); ++i) {
        if (tones[i].active()) {
            r.finalTrueHz.push_back(tones[i].frequencyHz());
        }
        flushFrequencyError(i);
    }
    r.maxFrequencyErrorAfterSettle = m_maxFreqErr;
    std::sort(r.finalTrueHz.begin(), r.finalTrueHz.end());
    for (double w : m_paa.frequenciesRad()) {
        r.finalEstimatedHz.push_back(toHz(w, fs));
    }
    r.switchSample = m_paa.switchSample();
    r.projections = m_paa.projections();
    r.projectionsAfterSettle = m_settle < N ? r.projections - m_projectionsAtSettle : 0;
    r.paaDivergences = m_paa.divergences();
    r.gainResets = m_paa.gainResets();
    r.loopDiverged = m_loopDivergedAt >= 0;
    r.diverged = r.loopDiverged || r.paaDivergences > 0;
    if (r.projections > 0) {
        r.warnings.push_back(
            "the frequency estimate left the admissible range or the unit circle " +
            std::to_string(r.projections) + " times and was projected back");
    }
    if (r.paaDivergences > 0) {
        r.warnings.push_back("the adaptation diverged " + std::to_string(r.paaDivergences) +
                             " times and was reset to its last admissible estimate");
    }
    if (r.loopDiverged) {
        r.warnings.push_back("the closed loop with the DOB diverged at t = " +
                             fmt(static_cast<double>(m_loopDivergedAt) / fs) +
                             " s; the DOB was switched off for the rest of the run");
    }
    if (m_sc.paa.algorithm == PaaAlgorithm::RlsThenOe && r.switchSample < 0) {
        r.warnings.push_back(
            "RLS did not converge well enough to hand over to the output-error PAA");
    }
    if (m_qFailures > 0) {
        r.warnings.push_back("the Q design failed " + std::to_string(m_qFailures) +
                             " times for the estimated frequencies; the last good Q was kept");
    }
    if (m_opt.spectra) {
        r.spectrumBefore = m_welchBefore.result();
        r.spectrumAfter = m_welchAfter.result();
    }
    if (m_opt.tracePoints > 0) {
        r.trace = m_decimator.take();
    }
    if (m_opt.sink != nullptr) {
        m_opt.sink->end();
    }
    return std::move(m_r);
}

namespace {

/// |tone -> baseline output| at w for an injection: P/(1+PC), 1/(1+PC) or P_p/(1+PC).
double baselineGain(const LoopDescription& desc, Injection injection, const LtiCoeffs* primary,
                    double w) {
    const std::complex<double> p = desc.plant.response(w), c = desc.controller.response(w);
    const std::complex<double> s = 1.0 / (1.0 + p * c);
    switch (injection) {
        case Injection::Input:
            return std::abs(p * s);
        case Injection::Output:
            return std::abs(s);
        case Injection::Primary:
            return primary != nullptr ? std::abs(primary->response(w) * s) : 0.0;
    }
    return 0.0;
}

void scaleTones(const LoopDescription& desc, std::vector<Tone>& tones, double sigma3,
                Injection injection, const LtiCoeffs* primary) {
    requireRange("simulation.baseline3Sigma", sigma3, 0.0, kMaxSignalLevel, false, true);
    // rms = sqrt(sum_i (C_i |G_i|)^2 / 2), scaled by the largest term so that it cannot overflow.
    std::vector<double> g;
    double gMax = 0.0;
    for (const Tone& t : tones) {
        const double w = toRad(t.hz, desc.fs);
        g.push_back(baselineGain(desc, injection, primary, w) * t.amplitude);
        gMax = std::max(gMax, g.back());
    }
    double ms = 0.0;
    for (double gi : g) {
        ms += gMax > 0.0 ? 0.5 * (gi / gMax) * (gi / gMax) : 0.0;
    }
    if (!(gMax > 0.0) || !std::isfinite(gMax) || !(ms > 0.0)) {
        throw InputError("simulation.tones",
                         "simulation.tones: scaling to a baseline 3 sigma needs at least one tone "
                         "with a nonzero, finite amplitude and a nonzero loop response");
    }
    const double k = sigma3 / (3.0 * gMax * std::sqrt(ms));
    for (Tone& t : tones) {
        t.amplitude *= k;
        if (!(t.amplitude <= kMaxSignalLevel)) {
            throw InputError("simulation.baseline3Sigma",
                             "simulation.baseline3Sigma = " + formatExact(sigma3) +
                                 " needs a tone amplitude of " + formatExact(t.amplitude) +
                                 " for this loop: allowed amplitudes up to " +
                                 formatExact(kMaxSignalLevel) + ", so a smaller baseline 3 sigma");
        }
    }
}

}  // namespace

void scaleTonesToBaseline3Sigma(const LoopDescription& desc, std::vector<Tone>& tones,
                                double sigma3) {
    scaleTones(desc, tones, sigma3, Injection::Input, nullptr);
}

void scaleTonesToBaseline3Sigma(const LoopDescription& desc, Scenario& s, double sigma3) {
    if (s.injection == Injection::Primary) {
        const LtiCoeffs primary = primaryPathFilter(s, desc.fs);
        scaleTones(desc, s.tones, sigma3, s.injection, &primary);
    } else {
        scaleTones(desc, s.tones, sigma3, s.injection, nullptr);
    }
}

SimResult simulate(const LoopDescription& desc, const Scenario& scenario, const SimOptions& opt) {
    SimContext c(desc, scenario, opt);
    return c.finish();
}

}  // namespace waterbed::sim
