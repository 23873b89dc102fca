#pragma once
/// @file
/// Parameter adaptation of the adaptive narrow-band DOB (O sec. 3).
///
/// The adaptation signal w(k) (the noise-reduction block's output, ~ the baseline output y_o)
/// is normalized by a running RMS so that the same gains work whatever the position units;
/// every update is followed by a projection that keeps every identified frequency inside
/// [fMin, fMax] and hence every Q built from theta stable.

#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/sim/indexing.h"

namespace waterbed::sim {

enum class PaaAlgorithm {
    Rls,          ///< RLS on the equation error, O eq. (16)-(24)
    OutputError,  ///< output-error (parallel) PAA with a fixed compensator, O eq. (25)-(36)
    RlsThenOe,    ///< RLS, then an automatic switch to output-error once RLS has converged
};

/// How the output-error PAA forms its adaptation error / regressor.
enum class OeVariant {
    /// O eq. (29)-(36) as printed: adaptation error filtered by the fixed compensator
    /// C(z^-1) = A(theta_c, alpha z^-1), regressor phi.
    FixedCompensator,
    /// Recursive prediction error (Gauss-Newton) on the same output error e of O eq. (25): the
    /// regressor phi filtered by 1 / A(theta, alpha z^-1) is the exact gradient of e (the
    /// compensator moved from the error to the regressor, so no SPR condition on C / A_alpha).
    /// Far better conditioned when the tones are far below Nyquist (see docs/simulation.md).
    FilteredRegressor,
};

struct PaaSettings {
    PaaAlgorithm algorithm = PaaAlgorithm::OutputError;
    OeVariant oeVariant = OeVariant::FilteredRegressor;
    /// Initial frequency guesses in Hz; their number is the model order n (O eq. 37 expanded).
    std::vector<double> guessHz;
    /// alpha of A(theta, alpha z^-1) in O eq. (25)-(36). A wider notch than Q's (0.9 is ~80 Hz
    /// wide at 2500 Hz) gives the adaptation a capture range of tens of percent; the estimate is
    /// unbiased whatever alpha is, and Q keeps the design's alpha.
    double alpha = 0.9;
    /// Forgetting factor lambda(k) -> lambda; variable forgetting
    /// lambda(k) = r lambda(k-1) + (1 - r) lambda, lambda(0) = lambdaStart.
    double lambda = 0.999;
    double lambdaStart = 0.99;
    double lambdaRate = 0.99;
    /// Initial adaptation gain F(0) = f0 R^-1 in normalized units (w / RMS(w)), where R is the
    /// regressor covariance for sinusoids at the current frequency estimate (so the gain is
    /// comparable in every direction of theta; at 2500 Hz and 40 Hz the raw covariance has a
    /// condition number of ~1e5 for n = 2).
    double f0 = 100.0;
    /// Gain F(0) = f0Oe I of the output-error PAA (at the start, or when RLS hands over to it).
    double f0Oe = 0.1;
    /// The trace of F is kept <= traceFactor * n * f0 (RLS) or traceFactor * n * f0Oe (output
    /// error): no gain wind-up with lambda < 1 in a direction without excitation (the
    /// excitation vanishes, or n > tones).
    double traceFactor = 1.0;
    /// Time constant (samples) of the running RMS that normalizes w.
    int normSamples = 250;
    /// RLS -> OE switch: the RLS a-priori error power (EMA over switchWindow samples) has
    /// decreased by less than switchTolerance over the last switchWindow samples, and theta moved
    /// by less than switchThetaTolerance (relative), and at least minRlsSamples have passed.
    int switchWindow = 200;
    double switchTolerance = 0.1;
    double switchThetaTolerance = 2e-3;
    int minRlsSamples = 400;
    /// Covariance resetting on a detected change (a frequency jump): F back to F(0) and
    /// lambda(k) restarted when the a-priori adaptation error power over switchWindow samples
    /// exceeds resetRatio times its level over 20 switchWindows and resetFloor (w normalized to
    /// unit RMS). resetRatio = 0 turns it off.
    double resetRatio = 8.0;
    double resetFloor = 1e-6;
    /// Admissible frequency range in Hz for the projection; 0 = defaults fs*1e-4 and
    /// fs/2 * (1 - 1e-3).
    double fMinHz = 0.0;
    double fMaxHz = 0.0;
    /// Q is rebuilt from theta every qUpdateInterval samples.
    int qUpdateInterval = 1;
    /// Optional band-pass prefilter in the noise-reduction block (O sec. 3 remark); 0 = off.
    double prefilterLoHz = 0.0;
    double prefilterHiHz = 0.0;
    friend bool operator==(const PaaSettings&, const PaaSettings&) = default;
};

/// Running state of one adaptation (the description is PaaSettings + alpha + fs).
class Paa {
public:
    /// @pre settings validated (see validateScenario), alphaPaa in (0, 1), fs > 0.
    Paa(const PaaSettings& settings, double alphaPaa, double fs);

    /// One sample of the adaptation signal; updates theta (projected, always admissible).
    void update(double w);

    const std::vector<double>& theta() const { return m_theta; }
    /// Identified frequencies (rad/sample, ascending): angles of the roots of O eq. (37).
    const std::vector<double>& frequenciesRad() const;
    int order() const { return m_n; }
    bool usingOutputError() const { return m_oe; }
    /// Sample index at which RLS handed over to output-error, -1 if not (yet).
    std::int64_t switchSample() const { return m_switchSample; }
    /// RLS -> OE: at the hand-over, the output-error PAA that ran from the initial guesses
    /// alongside RLS went on, because its output error (O eq. 25) was smaller than the one at the
    /// RLS estimate (see update()).
    bool oeStartedFromGuesses() const { return m_startedFromGuesses; }
    int projections() const { return m_projections; }
    int divergences() const { return m_divergences; }
    /// Covariance resets on a detected change (PaaSettings::resetRatio).
    int gainResets() const { return m_gainResets; }
    double lambdaNow() const { return m_lambda; }
    /// Adaptation gain F (n x n, row-major) in theta coordinates, T F_eta T' (diagnostics: it
    /// must stay symmetric positive definite and bounded).
    std::vector<double> gainMatrix() const;
    /// trace(F) in the preconditioned coordinates the PAA runs on (where it is bounded).
    double gainTrace() const;
    /// x_i = 2 cos(w_i) of the current estimate (descending x = ascending frequency).
    double chebyshevRoot(int i) const { return m_warm[static_cast<std::size_t>(i)].real(); }

private:
    void gainUpdate(const double* phi, double err, double sign);
    void setPreconditioner(const std::vector<double>& wRad);
    void setOePreconditioner(const std::vector<double>& wRad);
    void setPreconditionerFrom(Eigen::MatrixXd R);
    void resetGain(double f);
    void project();
    void recover();
    void adoptShadow();
    void watchForChange(double e2);
    void startShadow();
    double hist(int lag) const {
        return m_wBuf[static_cast<std::size_t>(m_pos) + static_cast<std::size_t>(lag)];
    }
    double ehist(int lag) const {
        return m_eBuf[static_cast<std::size_t>(m_pos) + static_cast<std::size_t>(lag)];
    }

    PaaSettings m_s;
    int m_n;
    double m_alpha;
    double m_fs = 1.0;
    double m_wMin, m_wMax;
    std::vector<double> m_alphaPow;  // alpha^i, i = 0..2n
    std::vector<double> m_theta, m_thetaGood, m_thetaC, m_thetaCheckpoint;
    std::vector<double> m_F, m_phi, m_fphi, m_varphi;
    std::vector<double> m_phiF;         // filtered regressor histories [i * 2n + lag-1]
    std::vector<double> m_T, m_phiEta;  // theta = T eta; the PAA runs on eta (see Paa())
    std::vector<std::complex<double>> m_warm;
    std::vector<double> m_thetaProj;
    mutable std::vector<double> m_wCache;  // frequencies of m_warm, computed on demand
    mutable bool m_wDirty = true;
    double m_xLo, m_xHi;
    std::int64_t m_warmup = 0;  // samples before the output-error PAA may adapt
    // Histories of raw w and of the output-error signal e (O eq. 26), newest at m_pos + 0,
    // lag i at m_pos + i; stored twice so a window never wraps.
    std::vector<double> m_wBuf, m_eBuf;
    // RLS -> OE: powers (EMA over switchWindow) of the output error at the RLS estimate and of
    // the shadow output-error PAA's.
    std::unique_ptr<Paa> m_shadow;  // RLS -> OE: the output-error PAA from the guesses
    double m_powE = 0.0, m_powE0 = 0.0;
    bool m_startedFromGuesses = false;
    int m_pos = 0, m_len = 0;
    std::int64_t m_k = 0;
    double m_ms = 0.0, m_msWeight = 0.0, m_rho;
    double m_lambda;
    double m_traceMax = 0.0, m_traceMaxOe = 0.0;  // trace bounds of RLS / output error
    bool m_oe = false;
    std::int64_t m_switchSample = -1;
    double m_pe = 0.0, m_peCheckpoint = -1.0;
    int m_projections = 0, m_divergences = 0, m_gainResets = 0;
    double m_eShort = 0.0, m_eLong = 0.0;  // adaptation error power, short / long EMA
    std::int64_t m_holdUntil = 0;
    int m_highCount = 0;
};

}  // namespace waterbed::sim
