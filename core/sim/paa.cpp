#include "core/sim/paa.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/design.h"
#include "core/sim/adaptive_q.h"

namespace waterbed::sim {

Paa::Paa(const PaaSettings& settings, double alphaPaa, double fs)
    : m_s(settings), m_n(static_cast<int>(settings.guessHz.size())), m_alpha(alphaPaa) {
    const double fMin = m_s.fMinHz > 0.0 ? m_s.fMinHz : fs * 1e-4;
    const double fMax = m_s.fMaxHz > 0.0 ? m_s.fMaxHz : 0.5 * fs * (1.0 - 1e-3);
    m_wMin = toRad(fMin, fs);
    m_wMax = toRad(fMax, fs);
    m_warmup = 2 * static_cast<std::int64_t>(m_n) +
               static_cast<std::int64_t>(std::ceil(3.0 / (1.0 - m_alpha)));
    m_xLo = 2.0 * std::cos(m_wMax);
    m_xHi = 2.0 * std::cos(m_wMin);
    m_alphaPow.resize(2 * static_cast<std::size_t>(m_n) + 1);
    for (int i = 0; i <= 2 * m_n; ++i) {
        m_alphaPow[static_cast<std::size_t>(i)] = std::pow(m_alpha, i);
    }
    std::vector<double> w;
    for (double hz : m_s.guessHz) {
        w.push_back(toRad(hz, fs));
    }
    std::sort(w.begin(), w.end());
    m_theta = thetaFromFrequencies(w);
    for (double wi : w) {
        m_warm.emplace_back(2.0 * std::cos(wi), 0.0);
    }
    m_thetaGood = m_theta;
    m_thetaC = m_theta;
    m_thetaCheckpoint = m_theta;

    const std::size_t n = static_cast<std::size_t>(m_n);
    m_F.assign(n * n, 0.0);
    m_phi.assign(n, 0.0);
    m_phiEta.assign(n, 0.0);
    m_phiF.assign(n * 2 * n, 0.0);
    m_oe = m_s.algorithm == PaaAlgorithm::OutputError;
    if (m_oe) {
        setOePreconditioner(w);
    } else {
        setPreconditioner(w);
    }
    resetGain(m_oe ? m_s.f0Oe : m_s.f0);
    m_fphi.assign(n, 0.0);
    m_varphi.assign(n, 0.0);
    m_len = 2 * m_n + 1;
    m_wBuf.assign(2 * static_cast<std::size_t>(m_len), 0.0);
    m_eBuf.assign(2 * static_cast<std::size_t>(m_len), 0.0);

    m_rho = 1.0 - 1.0 / static_cast<double>(std::max(1, m_s.normSamples));
    m_lambda = m_s.lambdaStart;
    m_fs = fs;
    m_traceMax = m_s.traceFactor * static_cast<double>(m_n) * m_s.f0;
    m_traceMaxOe = m_s.traceFactor * static_cast<double>(m_n) * m_s.f0Oe;
    // The long-run error level must exist before a change can be detected against it.
    m_holdUntil = m_warmup + 20 * static_cast<std::int64_t>(std::max(1, m_s.switchWindow));
    startShadow();
}

void Paa::startShadow() {
    if (m_s.algorithm == PaaAlgorithm::RlsThenOe) {
        PaaSettings oe = m_s;
        oe.algorithm = PaaAlgorithm::OutputError;
        m_shadow = std::make_unique<Paa>(oe, m_alpha, m_fs);
    }
}

void Paa::adoptShadow() {
    // Everything the output-error PAA runs on; the histories of w and the normalization are the
    // same in both (the same w), the counters stay this PAA's.
    const Paa& s = *m_shadow;
    m_theta = s.m_theta;
    m_thetaGood = s.m_theta;
    m_thetaC = s.m_thetaC;
    m_F = s.m_F;
    m_T = s.m_T;
    m_phiF = s.m_phiF;
    m_eBuf = s.m_eBuf;
    m_warm = s.m_warm;
    m_wDirty = true;
    m_startedFromGuesses = true;
}

void Paa::setPreconditioner(const std::vector<double>& wRad) {
    // R_ij = E[psi_i psi_j] for unit-power sinusoids at wRad (r(tau) = mean_j cos(w_j tau)),
    // psi_i = w(k-i) + w(k-2n+i) (i < n), psi_n = w(k-n); T = V diag(lambda)^-1/2 so that
    // T' R T = I. The PAA then runs on eta with theta = T eta; an RLS is invariant under this
    // change of coordinates except for F(0) = f0 I in eta, i.e. F(0) = f0 R^-1 in theta.
    const int n = m_n;
    auto r = [&](int tau) {
        double acc = 0.0;
        for (double w : wRad) {
            acc += std::cos(w * tau);
        }
        return acc / static_cast<double>(wRad.size());
    };
    auto lags = [&](int i, int* out) {
        out[0] = i;
        if (i < n) {
            out[1] = 2 * n - i;
            return 2;
        }
        return 1;
    };
    Eigen::MatrixXd R(n, n);
    for (int i = 1; i <= n; ++i) {
        for (int j = 1; j <= n; ++j) {
            int li[2], lj[2];
            const int ni = lags(i, li), nj = lags(j, lj);
            double acc = 0.0;
            for (int a = 0; a < ni; ++a) {
                for (int b = 0; b < nj; ++b) {
                    acc += r(li[a] - lj[b]);
                }
            }
            R(i - 1, j - 1) = acc;
        }
    }
    setPreconditionerFrom(R);
}

void Paa::setOePreconditioner(const std::vector<double>& wRad) {
    // Covariance of the output-error gradient phi_f = phi / A_alpha for unit-power sinusoids at
    // wRad: phi_i = (z^-i + z^-(2n-i)) w - (alpha^i z^-i + alpha^(2n-i) z^-(2n-i)) e with
    // e = A / A_alpha w, so phi_f,i = H_i w with the H_i below.
    const int n = m_n;
    const std::vector<double> c = internalModel(m_theta);
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
    std::vector<std::complex<double>> h(static_cast<std::size_t>(n));
    for (double w : wRad) {
        const std::complex<double> x = std::polar(1.0, -w);
        std::complex<double> a = 0.0, aa = 0.0, xp = 1.0;
        for (int j = 0; j <= 2 * n; ++j) {
            a += c[static_cast<std::size_t>(j)] * xp;
            aa += m_alphaPow[static_cast<std::size_t>(j)] * c[static_cast<std::size_t>(j)] * xp;
            xp *= x;
        }
        for (int i = 1; i <= n; ++i) {
            const std::complex<double> xi = std::pow(x, i), xo = std::pow(x, 2 * n - i);
            const double ai = m_alphaPow[static_cast<std::size_t>(i)];
            const double ao = m_alphaPow[static_cast<std::size_t>(2 * n - i)];
            const std::complex<double> d = i < n ? xi + xo : xi;
            const std::complex<double> da = i < n ? ai * xi + ao * xo : ai * xi;
            h[static_cast<std::size_t>(i - 1)] = (d - da * a / aa) / aa;
        }
        for (int i = 0; i < n; ++i) {
            for (int k = 0; k < n; ++k) {
                R(i, k) += std::real(h[static_cast<std::size_t>(i)] *
                                     std::conj(h[static_cast<std::size_t>(k)])) /
                           static_cast<double>(wRad.size());
            }
        }
    }
    setPreconditionerFrom(R);
}

void Paa::setPreconditionerFrom(Eigen::MatrixXd R) {
    const int n = m_n;
    R.diagonal().array() += 1e-12 * R.diagonal().maxCoeff();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R);
    Eigen::MatrixXd T = es.eigenvectors() *
                        es.eigenvalues().cwiseMax(1e-300).cwiseSqrt().cwiseInverse().asDiagonal();
    m_T.assign(rowMajor(n, 0, n), 0.0);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            m_T[rowMajor(i, j, n)] = T(i, j);
        }
    }
}

void Paa::resetGain(double f) {
    const std::size_t n = static_cast<std::size_t>(m_n);
    std::fill(m_F.begin(), m_F.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        m_F[i * n + i] = f;
    }
}

const std::vector<double>& Paa::frequenciesRad() const {
    if (m_wDirty) {
        m_wCache.resize(m_warm.size());
        for (std::size_t i = 0; i < m_warm.size(); ++i) {
            m_wCache[i] = std::acos(std::clamp(0.5 * m_warm[i].real(), -1.0, 1.0));
        }
        m_wDirty = false;
    }
    return m_wCache;
}

std::vector<double> Paa::gainMatrix() const {
    const std::size_t n = static_cast<std::size_t>(m_n);
    std::vector<double> tf(n * n, 0.0), out(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            for (std::size_t k = 0; k < n; ++k) {
                tf[i * n + j] += m_T[i * n + k] * m_F[k * n + j];
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            for (std::size_t k = 0; k < n; ++k) {
                out[i * n + j] += tf[i * n + k] * m_T[j * n + k];
            }
        }
    }
    return out;
}

double Paa::gainTrace() const {
    double t = 0.0;
    for (int i = 0; i < m_n; ++i) {
        t += m_F[rowMajor(i, i, m_n)];
    }
    return t;
}

void Paa::gainUpdate(const double* phiTheta, double err, double sign) {
    const int n = m_n;
    // Regressor in eta coordinates: phi_eta = T' phi.
    for (int j = 0; j < n; ++j) {
        double acc = 0.0;
        for (int i = 0; i < n; ++i) {
            acc += m_T[rowMajor(i, j, n)] * phiTheta[i];
        }
        m_phiEta[static_cast<std::size_t>(j)] = acc;
    }
    const double* phi = m_phiEta.data();
    double d = 0.0;
    for (int i = 0; i < n; ++i) {
        double acc = 0.0;
        for (int j = 0; j < n; ++j) {
            acc += m_F[rowMajor(i, j, n)] * phi[j];
        }
        m_fphi[static_cast<std::size_t>(i)] = acc;
        d += phi[i] * acc;
    }
    // O eq. (22)/(35): theta += F phi err / (1 + phi' F phi), with theta = T eta.
    const double g = sign * err / (1.0 + d);
    for (int i = 0; i < n; ++i) {
        double acc = 0.0;
        for (int j = 0; j < n; ++j) {
            acc += m_T[rowMajor(i, j, n)] * m_fphi[static_cast<std::size_t>(j)];
        }
        m_theta[static_cast<std::size_t>(i)] += g * acc;
    }
    // O eq. (24)/(36), written so that F stays exactly symmetric: the upper triangle is
    // updated and mirrored. The textbook elementwise form is not symmetric in floating point
    // ((c f_i) f_j != (c f_j) f_i in the last bit), and since the subtracted term is symmetric,
    // the antisymmetric part of F is divided by lambda at every step: with lambda = 0.999 it
    // grows as e^(0.001 k) from 1e-16 and wrecks the gain after ~37k samples (issue 14).
    const double il = 1.0 / m_lambda;
    const double c = 1.0 / (m_lambda + d);
    double trace = 0.0;
    for (int i = 0; i < n; ++i) {
        const double ci = c * m_fphi[static_cast<std::size_t>(i)];
        for (int j = i; j < n; ++j) {
            double& f = m_F[rowMajor(i, j, n)];
            f = il * (f - ci * m_fphi[static_cast<std::size_t>(j)]);
            m_F[rowMajor(j, i, n)] = f;
        }
        trace += m_F[rowMajor(i, i, n)];
    }
    // The bound is the trace of the running algorithm's own F(0): with n > tones one direction
    // of theta has no excitation but the sensor noise, F grows in it as lambda^-k, and a bound
    // at the RLS gain (f0 = 100, 1000 times the output-error F(0) of 0.1 per direction: the
    // bound was max(f0, f0Oe)) let the noise drive the unused estimate across the whole range
    // (wafer stage, 18 / 40 / 90 Hz + a 1000 Hz guess, noise 1e-7: trace 0.4 -> 62 in 8000
    // samples, the fourth estimate at the upper bound, thousands of projections, the DOB
    // switched off; issue 14).
    const double traceMax = m_oe ? m_traceMaxOe : m_traceMax;
    if (trace > traceMax) {
        const double s = traceMax / trace;
        for (double& f : m_F) {
            f *= s;
        }
    }
}

void Paa::watchForChange(double e2) {
    // Covariance resetting on a detected change (issue 14). With lambda(k) -> lambda the gain
    // settles at ~(1 - lambda) R^-1, which tracks slow drifts but takes thousands of samples for
    // a jump (O Fig. 11 converges within 200 from F(0)). When the a-priori adaptation error
    // (normalized: w has unit RMS) jumps, averaged over switchWindow samples, to resetRatio times
    // its long-run level (20 switchWindows) and above resetFloor, F goes back to F(0) (at the
    // current estimate's preconditioner) and lambda(k) restarts from lambdaStart.
    const double win = static_cast<double>(std::max(1, m_s.switchWindow));
    const double rs = 1.0 - 1.0 / win, rl = 1.0 - 1.0 / (20.0 * win);
    m_eShort = rs * m_eShort + (1.0 - rs) * e2;
    m_eLong = rl * m_eLong + (1.0 - rl) * e2;
    if (m_s.resetRatio <= 0.0 || m_k < m_holdUntil) {
        return;
    }
    // The condition must hold for half a window: the gain is reset once the error is large,
    // not at its first rise (measured: 2 tones, 40/53 -> 48/60 Hz, 310 instead of 724 samples
    // to re-converge, no projections).
    const bool high = m_eShort > m_s.resetRatio * m_eLong && m_eShort > m_s.resetFloor;
    m_highCount = high ? m_highCount + 1 : 0;
    if (m_highCount >= std::max(1, m_s.switchWindow / 2)) {
        m_highCount = 0;
        ++m_gainResets;
        m_lambda = m_s.lambdaStart;
        if (m_oe) {
            setOePreconditioner(frequenciesRad());
            resetGain(m_s.f0Oe);
        } else {
            setPreconditioner(frequenciesRad());
            resetGain(m_s.f0);
        }
        m_holdUntil = m_k + static_cast<std::int64_t>(20.0 * win);
    }
}

void Paa::recover() {
    ++m_divergences;
    m_theta = m_thetaGood;
    resetGain(m_oe && m_s.algorithm == PaaAlgorithm::OutputError ? m_s.f0Oe : m_s.f0);
    std::fill(m_eBuf.begin(), m_eBuf.end(), 0.0);
    m_powE = m_powE0 = 0.0;
    std::fill(m_phiF.begin(), m_phiF.end(), 0.0);
    m_ms = 0.0;
    m_msWeight = 0.0;
    std::fill(m_wBuf.begin(), m_wBuf.end(), 0.0);
    if (m_s.algorithm == PaaAlgorithm::RlsThenOe) {
        m_oe = false;
        m_peCheckpoint = -1.0;
        m_pe = 0.0;
        startShadow();
        m_shadow->m_pos = m_pos;  // in step with this PAA's histories
        m_shadow->m_k = m_k;
    }
}

void Paa::project() {
    m_thetaProj.resize(m_theta.size());
    const bool valid = checkThetaInPlace(m_theta.data(), m_n, m_xLo, m_xHi, m_warm.data(), true,
                                         m_thetaProj.data());
    m_wDirty = true;
    if (!valid) {
        ++m_projections;
        std::copy(m_thetaProj.begin(), m_thetaProj.end(), m_theta.begin());
    }
    std::copy(m_theta.begin(), m_theta.end(), m_thetaGood.begin());
}

// One sample of the PAA, in the order of O eq. (19)-(36): RLS or output-error step, the
// a-posteriori error, the hand-over, projection. Longer than ~80 lines on purpose: it is the
// per-sample hot path over preallocated state, and the steps share the history position and the
// regressors; split, each piece would take half a dozen of them as arguments.
void Paa::update(double w) {
    if (m_shadow) {
        m_shadow->update(w);  // sample by sample in step with this PAA (same history position)
    }
    if (!std::isfinite(w)) {
        recover();
        return;
    }
    ++m_k;
    const int n = m_n, n2 = 2 * m_n;
    m_pos = (m_pos - 1 + m_len) % m_len;
    m_wBuf[static_cast<std::size_t>(m_pos)] =
        m_wBuf[static_cast<std::size_t>(m_pos) + static_cast<std::size_t>(m_len)] = w;
    m_eBuf[static_cast<std::size_t>(m_pos)] =
        m_eBuf[static_cast<std::size_t>(m_pos) + static_cast<std::size_t>(m_len)] = 0.0;
    m_ms = m_rho * m_ms + (1.0 - m_rho) * w * w;
    m_msWeight = m_rho * m_msWeight + (1.0 - m_rho);
    // The output error e = A / A_alpha w (O eq. 26) and the filtered regressors run from the
    // first sample, from rest: the histories before it are zero, which is consistent with w = 0
    // before the PAA starts. Starting them at k = 2n + 1 on a full w history (as before) gave
    // them an inconsistent initial state, which 1 / A(theta, alpha z^-1) amplifies: its 2n
    // poles at radius alpha, clustered near z = 1, have an impulse-response envelope of
    // C(k + 2n - 1, 2n - 1) alpha^k (1.6e6 at k = 62 for n = 4, alpha = 0.9). Sensor noise of
    // 1e-7 passed through A (gain up to 2^2n at high frequencies) then made e 500 times w
    // (-4e-2 for w ~ 8e-5) at the end of the warm-up, and the first updates threw 19.8 / 44 /
    // 99 / 200 Hz to 45 / 45 / 130 / 186 Hz in one step (issue 14, n > tones).
    const bool early = m_k <= n2;  // the RLS regressor needs w(k - 2n)
    // The output-error filter A/A_alpha starts from rest; adapting on its start-up transient
    // (the tones switched on at k = 1; time constant 1/(1 - alpha)) throws theta far off. Let
    // it settle first.
    const bool warm = m_k > m_warmup;
    const double ms = m_ms / m_msWeight;
    if (!(ms > 0.0)) {
        return;  // no excitation yet: nothing to learn (e = 0 is consistent with w = 0)
    }
    const double inv = 1.0 / std::sqrt(ms);
    if (!early) {
        m_lambda = m_s.lambdaRate * m_lambda + (1.0 - m_s.lambdaRate) * m_s.lambda;
    }
    const double* ap = m_alphaPow.data();

    if (!m_oe && !early) {
        // RLS, O eq. (19)-(24) with v = 0 in the regressor.
        for (int i = 1; i < n; ++i) {
            m_phi[static_cast<std::size_t>(i - 1)] = (hist(i) + hist(n2 - i)) * inv;
        }
        m_phi[static_cast<std::size_t>(n - 1)] = hist(n) * inv;
        double pred = 0.0;
        for (int i = 0; i < n; ++i) {
            pred += m_phi[static_cast<std::size_t>(i)] * m_theta[static_cast<std::size_t>(i)];
        }
        const double eo = -pred - (hist(0) + hist(n2)) * inv;  // O eq. (23)
        gainUpdate(m_phi.data(), eo, 1.0);
        const double r = 1.0 - 1.0 / static_cast<double>(std::max(1, m_s.switchWindow));
        m_pe = r * m_pe + (1.0 - r) * eo * eo;
        watchForChange(eo * eo);
    } else if (m_oe) {
        // Output-error PAA with fixed compensator, O eq. (27)-(36).
        for (int i = 1; i < n; ++i) {
            m_phi[static_cast<std::size_t>(i - 1)] =
                (hist(i) + hist(n2 - i) - ap[i] * ehist(i) - ap[n2 - i] * ehist(n2 - i)) * inv;
            m_varphi[static_cast<std::size_t>(i - 1)] =
                (ap[i] * ehist(i) + ap[n2 - i] * ehist(n2 - i)) * inv;
        }
        m_phi[static_cast<std::size_t>(n - 1)] = (hist(n) - ap[n] * ehist(n)) * inv;
        m_varphi[static_cast<std::size_t>(n - 1)] = ap[n] * ehist(n) * inv;
        double eo = (hist(0) + hist(n2) - ap[n2] * ehist(n2)) * inv;  // O eq. (29)
        double comp = ap[n2] * ehist(n2) * inv;                       // O eq. (30), (34)
        for (int i = 0; i < n; ++i) {
            eo += m_phi[static_cast<std::size_t>(i)] * m_theta[static_cast<std::size_t>(i)];
            comp += m_varphi[static_cast<std::size_t>(i)] * m_thetaC[static_cast<std::size_t>(i)];
        }
        if (m_s.oeVariant == OeVariant::FixedCompensator) {
            if (warm) {
                gainUpdate(m_phi.data(), eo + comp, -1.0);  // O eq. (35)
                watchForChange((eo + comp) * (eo + comp));
            }
        } else {
            // de/dtheta_i = phi_i / A(theta, alpha z^-1): filter each regressor component.
            const std::size_t L = static_cast<std::size_t>(n2);
            for (int i = 0; i < n; ++i) {
                double* h = &m_phiF[static_cast<std::size_t>(i) * L];
                double f = m_phi[static_cast<std::size_t>(i)];
                for (int j = 1; j <= n2; ++j) {
                    const int c = j <= n ? j : n2 - j;
                    const double aj =
                        ap[j] * (c == 0 ? 1.0 : m_theta[static_cast<std::size_t>(c - 1)]);
                    f -= aj * h[j - 1];
                }
                for (std::size_t j = L - 1; j > 0; --j) {
                    h[j] = h[j - 1];
                }
                h[0] = f;
                m_varphi[static_cast<std::size_t>(i)] = f;
            }
            if (warm) {
                gainUpdate(m_varphi.data(), eo, -1.0);
                watchForChange(eo * eo);
            }
        }
    }

    bool finite = true;
    for (double t : m_theta) {
        finite = finite && std::isfinite(t);
    }
    for (double f : m_F) {
        finite = finite && std::isfinite(f);
    }
    if (!finite) {
        recover();
        project();
        return;
    }
    project();

    // A-posteriori output error e(k), O eq. (26): kept running in the RLS phase as well so the
    // output-error PAA starts from a settled filter state.
    double e = hist(0) + hist(n2) - ap[n2] * ehist(n2);
    for (int i = 1; i < n; ++i) {
        e += m_theta[static_cast<std::size_t>(i - 1)] *
             (hist(i) + hist(n2 - i) - ap[i] * ehist(i) - ap[n2 - i] * ehist(n2 - i));
    }
    e += m_theta[static_cast<std::size_t>(n - 1)] * (hist(n) - ap[n] * ehist(n));
    if (!std::isfinite(e)) {
        recover();
        return;
    }
    m_eBuf[static_cast<std::size_t>(m_pos)] =
        m_eBuf[static_cast<std::size_t>(m_pos) + static_cast<std::size_t>(m_len)] = e;
    const bool rlsPhase = m_s.algorithm == PaaAlgorithm::RlsThenOe && !m_oe;
    if (rlsPhase) {
        // The output-error PAA from the initial guesses runs alongside the RLS phase; at the
        // hand-over the one whose output error (O eq. 25) is the smaller goes on.
        const double e0 = m_shadow->m_eBuf[static_cast<std::size_t>(m_shadow->m_pos)];
        const double r = 1.0 - 1.0 / static_cast<double>(std::max(1, m_s.switchWindow));
        m_powE = r * m_powE + (1.0 - r) * e * e;
        m_powE0 = r * m_powE0 + (1.0 - r) * e0 * e0;
    }

    if (rlsPhase && m_k >= m_s.minRlsSamples &&
        (m_k - m_s.minRlsSamples) % std::max(1, m_s.switchWindow) == 0) {
        double dTheta = 0.0, normTheta = 0.0;
        for (int i = 0; i < n; ++i) {
            const double t = m_theta[static_cast<std::size_t>(i)];
            dTheta = std::max(dTheta, std::abs(t - m_thetaCheckpoint[static_cast<std::size_t>(i)]));
            normTheta = std::max(normTheta, std::abs(t));
        }
        const bool peSettled =
            m_peCheckpoint >= 0.0 && m_pe > (1.0 - m_s.switchTolerance) * m_peCheckpoint;
        const bool thetaSettled = dTheta <= m_s.switchThetaTolerance * std::max(1.0, normTheta);
        if (peSettled && thetaSettled) {
            // Hand over: the compensator C(z^-1) of O eq. (30) from the converged RLS estimate,
            // unless the output-error PAA that ran from the initial guesses explains w better (a
            // smaller output error, O eq. 25): at low SNR the equation-error RLS settles on a
            // biased estimate (44 / 579 Hz for 40 / 53 Hz at the paper's noise; 750 / 2395 /
            // 9895 Hz for 600 / 900 / 2400 Hz at 26.4 kHz), from which the output-error PAA
            // travels far through the projection or stops in a local optimum (O sec. 3).
            m_oe = true;
            m_switchSample = m_k - 1;
            if (m_powE0 < m_powE) {
                adoptShadow();
            } else {
                m_thetaC = m_theta;
                setOePreconditioner(frequenciesRad());
                resetGain(m_s.f0Oe);
            }
            m_shadow.reset();
        }
        m_peCheckpoint = m_pe;
        m_thetaCheckpoint = m_theta;
    }
}

}  // namespace waterbed::sim
