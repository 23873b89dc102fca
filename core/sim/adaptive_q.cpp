#include "core/sim/adaptive_q.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/polynomial.h"
#include "core/sim/indexing.h"

namespace waterbed::sim {

namespace {

using cd = std::complex<double>;

/// Monomial coefficients (ascending in x) of p(x) with z^-n A(z^-1) = p(z + z^-1).
/// With D_k(x) = z^k + z^-k: D_0 = 2, D_1 = x, D_{k+1} = x D_k - D_{k-1};
/// p = c_n + sum_{k=1..n} c_{n-k} D_k.
std::vector<double> chebyshevPoly(const std::vector<double>& theta) {
    const std::size_t n = theta.size();
    const std::vector<double> c = internalModel(theta);
    std::vector<double> p(n + 1, 0.0);
    p[0] = c[n];
    std::vector<double> dPrev(n + 1, 0.0), dCur(n + 1, 0.0), dNext(n + 1, 0.0);
    dPrev[0] = 2.0;  // D_0
    dCur[1] = 1.0;   // D_1
    for (std::size_t k = 1; k <= n; ++k) {
        for (std::size_t j = 0; j <= n; ++j) {
            p[j] += c[n - k] * dCur[j];
        }
        if (k == n) {
            break;
        }
        for (std::size_t j = 0; j <= n; ++j) {
            dNext[j] = (j > 0 ? dCur[j - 1] : 0.0) - dPrev[j];
        }
        std::swap(dPrev, dCur);
        std::swap(dCur, dNext);
    }
    return p;
}

cd evalMonic(const std::vector<double>& p, cd x) {
    cd acc = p.back();
    for (std::size_t i = p.size() - 1; i-- > 0;) {
        acc = acc * x + p[i];
    }
    return acc;
}

/// Durand-Kerner (Weierstrass) iteration from `z`; true on convergence.
bool durandKerner(const std::vector<double>& p, std::vector<cd>& z) {
    const std::size_t n = z.size();
    for (int it = 0; it < 40; ++it) {
        double maxStep = 0.0, scale = 1.0;
        for (std::size_t i = 0; i < n; ++i) {
            cd den = 1.0;
            for (std::size_t j = 0; j < n; ++j) {
                if (j != i) {
                    den *= z[i] - z[j];
                }
            }
            if (den == cd(0.0)) {
                return false;
            }
            const cd step = evalMonic(p, z[i]) / den;
            z[i] -= step;
            maxStep = std::max(maxStep, std::abs(step));
            scale = std::max(scale, std::abs(z[i]));
        }
        if (!std::isfinite(maxStep)) {
            return false;
        }
        if (maxStep <= 1e-15 * scale) {
            return true;
        }
    }
    return false;
}

constexpr int kMaxN = 16;

/// p(x) of chebyshevPoly into p[0..n] without allocation.
void chebyshevPolyInPlace(const double* theta, int n, double* p) {
    double c[2 * kMaxN + 1];
    c[0] = 1.0;
    c[2 * static_cast<std::size_t>(n)] = 1.0;
    for (int i = 1; i <= n; ++i) {
        c[i] = c[2 * n - i] = theta[i - 1];
    }
    // Only the n + 1 entries used are initialized (zeroing the whole arrays with `= {}` took a
    // third of the per-sample admissibility check for n = 3).
    double dPrev[kMaxN + 1], dCur[kMaxN + 1], dNext[kMaxN + 1];
    for (int j = 0; j <= n; ++j) {
        p[j] = 0.0;
        dPrev[j] = 0.0;
        dCur[j] = 0.0;
    }
    p[0] = c[n];
    dPrev[0] = 2.0;
    dCur[1] = 1.0;
    for (int k = 1; k <= n; ++k) {
        for (int j = 0; j <= n; ++j) {
            p[j] += c[n - k] * dCur[j];
        }
        if (k == n) {
            break;
        }
        for (int j = 0; j <= n; ++j) {
            dNext[j] = (j > 0 ? dCur[j - 1] : 0.0) - dPrev[j];
        }
        for (int j = 0; j <= n; ++j) {
            dPrev[j] = dCur[j];
            dCur[j] = dNext[j];
        }
    }
}

/// Real Weierstrass iteration: converges when all roots are real (the admissible case), which is
/// what the per-sample check needs; complex roots make it fail and fall back to Eigen.
bool durandKernerReal(const double* p, int n, double* z) {
    for (int it = 0; it < 60; ++it) {
        double maxStep = 0.0, scale = 1.0;
        for (int i = 0; i < n; ++i) {
            double den = 1.0;
            for (int j = 0; j < n; ++j) {
                if (j != i) {
                    den *= z[i] - z[j];
                }
            }
            if (den == 0.0) {
                return false;
            }
            double v = p[n];
            for (int k = n; k-- > 0;) {
                v = v * z[i] + p[k];
            }
            const double step = v / den;
            z[i] -= step;
            maxStep = std::max(maxStep, std::abs(step));
            scale = std::max(scale, std::abs(z[i]));
        }
        if (!std::isfinite(maxStep)) {
            return false;
        }
        if (maxStep <= 1e-13 * scale) {
            return true;
        }
    }
    return false;
}

/// All n roots of the monic p (p[0..n], ascending) real, simple and in [xLo, xHi], found
/// without iteration to convergence: with t_0 = xHi, t_i the midpoints between consecutive
/// previous roots `warm` (descending) and t_n = xLo, p(t_i) alternating in sign means one root
/// in each bracket (p is monic of degree n, so these are all of them). Each is then polished by
/// safeguarded Newton steps from its previous value. Returns false (roots untouched) when the
/// signs do not alternate: a root left its bracket or the domain, or two became complex; the
/// caller then solves from scratch. Durand-Kerner stalls above its tolerance when roots cluster
/// near x = 2 (tones far below Nyquist: 40/90/150 Hz at 2500 Hz) and fell back to a dense
/// eigen-solver at every sample.
bool bracketedRoots(const double* p, int n, double xLo, double xHi, const cd* warm, double* r) {
    auto eval = [&](double x) {
        double v = p[n];
        for (int k = n; k-- > 0;) {
            v = v * x + p[k];
        }
        return v;
    };
    double t[kMaxN + 1];
    t[0] = xHi;
    t[n] = xLo;
    for (int i = 1; i < n; ++i) {
        t[i] = 0.5 * (warm[i - 1].real() + warm[i].real());
    }
    double f[kMaxN + 1];
    for (int i = 0; i <= n; ++i) {
        if (i > 0 && !(t[i] < t[i - 1])) {
            return false;
        }
        f[i] = eval(t[i]);
        const bool wantPositive = i % 2 == 0;
        if (!(wantPositive ? f[i] > 0.0 : f[i] < 0.0)) {
            return false;
        }
    }
    for (int i = 0; i < n; ++i) {
        double hi = t[i], lo = t[i + 1];
        const bool fHiPositive = i % 2 == 0;  // sign of p at hi; p changes sign once inside
        double x = std::clamp(warm[i].real(), lo, hi);
        double prevStep = std::numeric_limits<double>::infinity();
        // Safeguarded Newton: a step leaving the bracket bisects instead. It stops at
        // convergence, when the bracket has closed, or at the rounding floor of p near
        // clustered roots (a tiny step that no longer halves); never on a large step.
        for (int it = 0; it < 80; ++it) {
            double v = p[n], d = 0.0;
            for (int k = n; k-- > 0;) {
                d = d * x + v;
                v = v * x + p[k];
            }
            if (v == 0.0) {
                break;
            }
            if ((v > 0.0) == fHiPositive) {
                hi = x;
            } else {
                lo = x;
            }
            double xn = d != 0.0 ? x - v / d : 0.5 * (lo + hi);
            if (!(xn > lo && xn < hi)) {
                xn = 0.5 * (lo + hi);
            }
            const double step = std::abs(xn - x);
            x = xn;
            const double tiny = 1e-10 * std::max(1.0, std::abs(x));
            if (step <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x)) ||
                hi - lo <=
                    4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x)) ||
                (step < tiny && step > 0.5 * prevStep)) {
                break;
            }
            prevStep = step;
        }
        r[i] = x;
    }
    return true;
}

}  // namespace

// Runs every sample without allocating: bracketing and Newton steps share the warm-start roots
// and the scratch arrays, which is why this is one function of ~110 lines.
bool checkThetaInPlace(const double* theta, int n, double xLo, double xHi, cd* warm, bool warmValid,
                       double* thetaOut) {
    if (n == 1) {
        // A = 1 + a_1 z^-1 + z^-2: admissible iff x = -a_1 = 2 cos w lies in [xLo, xHi].
        const double x = -theta[0];
        const bool valid = std::isfinite(x) && x >= xLo && x <= xHi;
        const double xc = std::isfinite(x) ? std::clamp(x, xLo, xHi) : 0.5 * (xLo + xHi);
        warm[0] = xc;
        thetaOut[0] = valid ? theta[0] : -xc;
        return valid;
    }
    bool finite = true;
    for (int i = 0; i < n; ++i) {
        finite = finite && std::isfinite(theta[i]);
    }
    if (finite && warmValid && n >= 3) {
        // The per-sample case: the roots moved a little within their brackets.
        double p[kMaxN + 1], xr[kMaxN];
        chebyshevPolyInPlace(theta, n, p);
        if (bracketedRoots(p, n, xLo, xHi, warm, xr)) {
            for (int i = 0; i < n; ++i) {
                warm[i] = xr[i];
            }
            std::copy(theta, theta + n, thetaOut);
            return true;
        }
    }
    cd r[kMaxN];
    bool ok = finite;
    if (ok) {
        double p[kMaxN + 1];
        chebyshevPolyInPlace(theta, n, p);
        if (n == 1) {
            r[0] = -p[0];
        } else if (n == 2) {
            const double disc = p[1] * p[1] - 4.0 * p[0];
            if (disc >= 0.0) {
                const double q = -0.5 * (p[1] + std::copysign(std::sqrt(disc), p[1]));
                r[0] = q;
                r[1] = q == 0.0 ? 0.0 : p[0] / q;
            } else {
                const double sq = std::sqrt(-disc);
                r[0] = cd(-0.5 * p[1], 0.5 * sq);
                r[1] = cd(-0.5 * p[1], -0.5 * sq);
            }
        } else {
            bool done = false;
            if (warmValid) {
                double zr[kMaxN];
                for (int i = 0; i < n; ++i) {
                    zr[i] = warm[i].real();
                    for (int j = 0; j < i; ++j) {
                        if (std::abs(zr[i] - zr[j]) < 1e-9) {
                            zr[i] += 1e-6 * (i + 1);
                        }
                    }
                }
                done = durandKernerReal(p, n, zr);
                for (int i = 0; done && i < n; ++i) {
                    r[i] = zr[i];
                }
            }
            if (!done) {
                std::vector<cd> cc(p, p + n + 1);
                const std::vector<cd> rr = complexPolyRootsX(cc);
                ok = static_cast<int>(rr.size()) == n;
                for (int i = 0; ok && i < n; ++i) {
                    r[i] = rr[static_cast<std::size_t>(i)];
                }
            }
        }
    }
    bool valid = ok;
    double x[kMaxN];
    for (int i = 0; i < n; ++i) {
        const bool fin = ok && std::isfinite(r[i].real()) && std::isfinite(r[i].imag());
        if (!fin) {
            valid = false;
        }
        const double xr = fin ? r[i].real() : 0.5 * (xLo + xHi);
        if (fin && (std::abs(r[i].imag()) > 1e-7 || xr < xLo || xr > xHi)) {
            valid = false;
        }
        x[i] = std::clamp(xr, xLo, xHi);
    }
    std::sort(x, x + n, [](double a, double b) { return a > b; });
    for (int i = 0; i < n; ++i) {
        warm[i] = x[i];
    }
    if (valid) {
        std::copy(theta, theta + n, thetaOut);
    } else {
        // Re-expand prod (1 - 2 cos w_i z^-1 + z^-2) (O eq. 37) from the projected frequencies.
        double c[2 * kMaxN + 1];
        c[0] = 1.0;
        int len = 1;
        for (int i = 0; i < n; ++i) {
            const double a = -x[i];
            for (int j = len + 1; j >= 0; --j) {
                double v = j < len ? c[j] : 0.0;
                if (j >= 1 && j - 1 < len) {
                    v += a * c[j - 1];
                }
                if (j >= 2 && j - 2 < len) {
                    v += c[j - 2];
                }
                c[j] = v;
            }
            len += 2;
        }
        for (int i = 0; i < n; ++i) {
            thetaOut[i] = c[i + 1];
        }
    }
    return valid;
}

std::vector<double> internalModel(const std::vector<double>& theta) {
    const std::size_t n = theta.size();
    std::vector<double> c(2 * n + 1, 0.0);
    c[0] = 1.0;
    c[2 * static_cast<std::size_t>(n)] = 1.0;
    for (std::size_t i = 1; i <= n; ++i) {
        c[i] = theta[i - 1];
        c[2 * n - i] = theta[i - 1];
    }
    return c;
}

std::vector<double> thetaFromFrequencies(const std::vector<double>& wRad) {
    std::vector<double> c{1.0};
    for (double w : wRad) {
        const double f[3] = {1.0, -2.0 * std::cos(w), 1.0};
        std::vector<double> next(c.size() + 2, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            for (std::size_t j = 0; j < 3; ++j) {
                next[i + j] += c[i] * f[j];
            }
        }
        c = std::move(next);
    }
    return std::vector<double>(c.begin() + 1, c.begin() + 1 + static_cast<long>(wRad.size()));
}

std::vector<cd> chebyshevRoots(const std::vector<double>& theta, const std::vector<cd>& warm) {
    const std::size_t n = theta.size();
    if (n == 0) {
        return {};
    }
    const std::vector<double> p = chebyshevPoly(theta);
    if (n == 1) {
        return {cd(-p[0], 0.0)};
    }
    if (n == 2) {
        // x^2 + p1 x + p0, numerically stable form.
        const double disc = p[1] * p[1] - 4.0 * p[0];
        if (disc >= 0.0) {
            const double q = -0.5 * (p[1] + std::copysign(std::sqrt(disc), p[1]));
            if (q == 0.0) {
                return {cd(0.0), cd(0.0)};
            }
            return {cd(q, 0.0), cd(p[0] / q, 0.0)};
        }
        const double s = std::sqrt(-disc);
        return {cd(-0.5 * p[1], 0.5 * s), cd(-0.5 * p[1], -0.5 * s)};
    }
    std::vector<cd> z;
    if (warm.size() == n) {
        z = warm;
        // Separate coincident starting points; Durand-Kerner divides by their differences.
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < i; ++j) {
                if (std::abs(z[i] - z[j]) < 1e-9) {
                    z[i] += cd(1e-6 * static_cast<double>(i + 1), 0.0);
                }
            }
        }
        if (durandKerner(p, z)) {
            return z;
        }
    }
    std::vector<cd> cc(p.begin(), p.end());
    return complexPolyRootsX(cc);
}

ThetaCheck checkTheta(const std::vector<double>& theta, double wMin, double wMax,
                      std::vector<cd>& warmRoots) {
    const int n = static_cast<int>(theta.size());
    const bool warmValid = static_cast<int>(warmRoots.size()) == n;
    warmRoots.resize(theta.size());
    ThetaCheck out;
    out.wRad.resize(theta.size());
    out.theta.resize(theta.size());
    out.valid = checkThetaInPlace(theta.data(), n, 2.0 * std::cos(wMax), 2.0 * std::cos(wMin),
                                  warmRoots.data(), warmValid, out.theta.data());
    for (int i = 0; i < n; ++i) {
        out.wRad[static_cast<std::size_t>(i)] =
            std::acos(std::clamp(0.5 * warmRoots[static_cast<std::size_t>(i)].real(), -1.0, 1.0));
    }
    return out;
}

namespace {

int fixedZeroOrder(const DesignSpec& spec) {
    int nb0 = 0;
    for (const FixedZero& z : spec.fixedZeros) {
        nb0 += z.kind == FixedZero::Kind::Pair ? 2 : 1;
    }
    return nb0;
}

/// Roots of the fixed-zero factors of B0 in x = z^-1 (as the core's design takes them).
std::vector<cd> fixedZeroRootsX(const DesignSpec& spec) {
    std::vector<cd> xr;
    for (const FixedZero& z : spec.fixedZeros) {
        switch (z.kind) {
            case FixedZero::Kind::Dc:
                xr.emplace_back(1.0);
                break;
            case FixedZero::Kind::Nyquist:
                xr.emplace_back(-1.0);
                break;
            case FixedZero::Kind::Real:
                xr.emplace_back(1.0 / z.value);
                break;
            case FixedZero::Kind::Pair: {
                const cd r = std::polar(z.value, toRad(z.hz, spec.fs));
                xr.push_back(1.0 / r);
                xr.push_back(1.0 / std::conj(r));
                break;
            }
        }
    }
    return xr;
}

cd evalX(const double* p, int len, cd x) {
    cd acc = 0.0;
    for (int i = len; i-- > 0;) {
        acc = acc * x + p[i];
    }
    return acc;
}

}  // namespace

bool fastPathApplies(const DesignSpec& spec) {
    return fixedZeroOrder(spec) <= kMaxFastFixedZeros;
}

QBuilder::QBuilder(const DesignSpec& spec, int n)
    : m_spec(spec), m_n(n), m_nb0(fixedZeroOrder(spec)), m_t(std::max(spec.m, 1)) {
    m_xr = fixedZeroRootsX(spec);
    const int nb = m_nb0;
    if (nb > 0) {
        Eigen::MatrixXcd v(nb, nb);
        for (int j = 0; j < nb; ++j) {
            cd p = 1.0;
            for (int c = 0; c < nb; ++c) {
                v(j, c) = p;
                p *= m_xr[static_cast<std::size_t>(j)];
            }
        }
        const Eigen::MatrixXcd vi = v.fullPivLu().inverse();
        m_vinv.resize(rowMajor(nb, 0, nb));
        for (int r = 0; r < nb; ++r) {
            for (int c = 0; c < nb; ++c) {
                m_vinv[rowMajor(r, c, nb)] = vi(r, c);
            }
        }
        m_xt.resize(static_cast<std::size_t>(nb));
        for (int j = 0; j < nb; ++j) {
            m_xt[static_cast<std::size_t>(j)] = std::pow(m_xr[static_cast<std::size_t>(j)], m_t);
        }
        m_rhs.resize(static_cast<std::size_t>(nb));
    }
    const int len = 2 * n + 1;
    for (int i = 0; i <= std::max(len, spec.m); ++i) {
        m_alphaPow.push_back(std::pow(spec.alpha, i));
        m_betaPow.push_back(std::pow(spec.beta, i));
    }
    m_invAlpha = 1.0 / spec.alpha;
    m_xp.resize(static_cast<std::size_t>(n));
    m_den.resize(static_cast<std::size_t>(n));
    m_aA.resize(static_cast<std::size_t>(len));
    m_aB.resize(static_cast<std::size_t>(len));
    m_c.resize(static_cast<std::size_t>(len));
    m_k.resize(static_cast<std::size_t>(m_t) + static_cast<std::size_t>(nb) + 1);
    m_r.resize(static_cast<std::size_t>(len) + static_cast<std::size_t>(m_t) +
               static_cast<std::size_t>(nb));
}

QCoeffs QBuilder::shape() const {
    const int len = 2 * m_n + 1;
    QCoeffs q;
    q.den.assign(static_cast<std::size_t>(len), 0.0);
    if (m_spec.method == Method::MultiQ) {
        q.num.assign(static_cast<std::size_t>(m_spec.m),
                     std::vector<double>(static_cast<std::size_t>(len - 1), 0.0));
    } else {
        // B_Q = (A_alpha - K A_beta) / z^-m has degree 2n + n_B0 - 1 (m >= 1), 2n + n_B0 (m = 0).
        const int nq = m_spec.m == 0 ? len + m_nb0 : len - 1 + m_nb0;
        q.num.assign(1, std::vector<double>(static_cast<std::size_t>(nq), 0.0));
    }
    if (m_spec.eta) {
        q.num.emplace_back(static_cast<std::size_t>(len), 0.0);
    }
    return q;
}

// Per-sample rebuild of Q from theta on preallocated buffers (direct, multi-Q and eta stages in
// one pass); about 90 lines because the stages share the power tables and the roots.
bool QBuilder::build(const double* theta, QCoeffs& out) {
    const int n = m_n, len = 2 * n + 1, m = m_spec.m, nb = m_nb0;
    double* aA = m_aA.data();
    double* aB = m_aB.data();
    double* c = m_c.data();
    double pa = 1.0, pb = 1.0;
    for (int i = 0; i < len; ++i) {
        c[i] = (i == 0 || i == len - 1) ? 1.0 : theta[i <= n ? i - 1 : len - 2 - i];
        aA[i] = pa * c[i];
        aB[i] = pb * c[i];
        pa *= m_spec.alpha;
        pb *= m_spec.beta;
    }
    const std::size_t etaStage = out.num.size() - (m_spec.eta ? 1 : 0);
    if (m_spec.method == Method::MultiQ) {
        // O eq. (13): each stage (A_alpha - A_beta)/z^-1 over A_alpha; g on the first stage.
        for (int s = 0; s < m; ++s) {
            std::vector<double>& num = out.num[static_cast<std::size_t>(s)];
            const double gain = s == 0 ? m_spec.g : 1.0;
            for (int j = 0; j < len - 1; ++j) {
                num[static_cast<std::size_t>(j)] = gain * (aA[j + 1] - aB[j + 1]);
            }
        }
    } else {
        // K: its series part K_s, then K_1 at z^-t from the interpolation conditions at B0's
        // roots (the same K as the core's design, Y eq. 13-15).
        double* k = m_k.data();
        const int kl = (m == 0 ? 1 : m) + (nb > 0 ? m_t - (m == 0 ? 1 : m) + nb : 0);
        std::fill(m_k.begin(), m_k.end(), 0.0);
        if (m == 0) {
            k[0] = m_spec.k0;
        } else {
            for (int j = 0; j < m; ++j) {
                double acc = j < len ? aA[j] : 0.0;
                for (int i = 1; i <= j && i < len; ++i) {
                    acc -= aB[i] * k[j - i];
                }
                k[j] = acc;
            }
        }
        if (nb > 0) {
            const int ks = m == 0 ? 1 : m;
            for (int j = 0; j < nb; ++j) {
                const cd x = m_xr[static_cast<std::size_t>(j)];
                const cd b = evalX(aB, len, x);
                const cd a = evalX(aA, len, x);
                if (!(std::abs(b) > 1e-12 * std::abs(a)) || !std::isfinite(std::abs(b))) {
                    return false;  // a band on a fixed zero: B0 and A_beta not coprime
                }
                m_rhs[static_cast<std::size_t>(j)] =
                    (a / b - evalX(k, ks, x)) / m_xt[static_cast<std::size_t>(j)];
            }
            for (int r = 0; r < nb; ++r) {
                cd acc = 0.0;
                for (int j = 0; j < nb; ++j) {
                    acc += m_vinv[rowMajor(r, j, nb)] * m_rhs[static_cast<std::size_t>(j)];
                }
                k[m_t + r] += acc.real();
            }
        }
        // R = A_alpha - K A_beta; its first m coefficients vanish, B_Q = R / z^-m.
        const int rl = len + kl - 1;
        double* r = m_r.data();
        for (int j = 0; j < rl; ++j) {
            double acc = j < len ? aA[j] : 0.0;
            for (int i = std::max(0, j - (len - 1)); i <= std::min(j, kl - 1); ++i) {
                acc -= k[i] * aB[j - i];
            }
            r[j] = acc;
        }
        std::vector<double>& num = out.num[0];
        for (std::size_t j = 0; j < num.size(); ++j) {
            const int src = static_cast<int>(j) + m;
            num[j] = src < rl ? m_spec.g * r[src] : 0.0;
        }
    }
    if (m_spec.eta) {
        // Y eq. (17): (A_alpha - eta A) / A_alpha.
        std::vector<double>& num = out.num[etaStage];
        for (int j = 0; j < len; ++j) {
            num[static_cast<std::size_t>(j)] = aA[j] - *m_spec.eta * c[j];
        }
    }
    std::copy(aA, aA + len, out.den.begin());
    for (double v : out.num[0]) {
        if (!std::isfinite(v)) {
            return false;
        }
    }
    return true;
}

ModalQ QBuilder::modalShape() const {
    return sim::modalShape(shape(), m_n);
}

namespace {
// Complex products written out: std::complex's operator* checks for NaN/inf recovery (C99
// Annex G) on every call, which made the per-sample Q rebuild ~3x slower; the values here are
// finite (checked at the end).
inline cd cmul(cd a, cd b) {
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
inline cd cinv(cd a) {
    const double r = 1.0 / (a.real() * a.real() + a.imag() * a.imag());
    return {a.real() * r, -a.imag() * r};
}
/// 1 - r x_j x + r^2 x^2 at complex x (a factor of A(theta, r z^-1)).
inline cd quad(double xj, double r, cd x) {
    const cd t = {x.real() * (r * r) - r * xj, x.imag() * (r * r)};
    const cd v = cmul(x, t);
    return {1.0 + v.real(), v.imag()};
}
}  // namespace

// The modal form of the same Q (poles, residues and FIR parts of each stage): longer than ~80
// lines for the same reason as build(): one allocation-free pass over shared per-sample tables.
bool QBuilder::buildModal(const double* theta, const double* x, ModalQ& out) {
    const int n = m_n;
    if (m_nb0 > 0) {
        if (m_qTmp.num.empty()) {
            m_qTmp = shape();
        }
        m_poleSep = 0.0;
        if (!build(theta, m_qTmp) || !modalForm(m_qTmp, x, n, m_spec.alpha, out)) {
            return false;
        }
        double sep2 = std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i) {
            sep2 = std::min(sep2, 4.0 * out.pole[static_cast<std::size_t>(i)].imag() *
                                      out.pole[static_cast<std::size_t>(i)].imag());
            for (int j = 0; j < i; ++j) {
                sep2 = std::min(sep2, std::norm(out.pole[static_cast<std::size_t>(i)] -
                                                out.pole[static_cast<std::size_t>(j)]));
            }
        }
        m_poleSep = std::sqrt(sep2);
        return true;
    }
    const double alpha = m_spec.alpha, beta = m_spec.beta, g = m_spec.g;
    const int m = m_spec.m;
    cd* pole = out.pole.data();
    cd* xps = m_xp.data();
    cd* den = m_den.data();
    m_poleSep = 0.0;
    double sep2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
        const double c = std::clamp(0.5 * x[i], -1.0, 1.0);
        const double si = std::sqrt(std::max(0.0, 1.0 - c * c));
        if (alpha * si < 1e-9) {
            return false;  // w = 0 or pi: a real double pole
        }
        pole[i] = {alpha * c, alpha * si};
        sep2 = std::min(sep2, 4.0 * alpha * alpha * si * si);
        for (int j = 0; j < i; ++j) {
            const double d2 = std::norm(pole[i] - pole[j]);
            if (d2 < 1e-18) {
                return false;  // coinciding estimates: no partial fractions
            }
            sep2 = std::min(sep2, d2);
        }
        // x_p = 1/p_i = e^{-jw} / alpha; 1 - conj(p_i) x_p = 1 - e^{-2jw}.
        xps[i] = {c * m_invAlpha, -si * m_invAlpha};
        den[i] = {1.0 - (c * c - si * si), 2.0 * c * si};
    }
    // Per pole, 1 / [(1 - conj(p_i) x_p) prod_{j != i} A_alpha,j(x_p)].
    for (int i = 0; i < n; ++i) {
        cd d = den[i];
        for (int j = 0; j < n; ++j) {
            if (j != i) {
                d = cmul(d, quad(x[j], alpha, xps[i]));
            }
        }
        den[i] = cinv(d);
    }
    auto aBetaAt = [&](cd xp) {
        cd v = quad(x[0], beta, xp);
        for (int j = 1; j < n; ++j) {
            v = cmul(v, quad(x[j], beta, xp));
        }
        return v;
    };
    std::size_t stage = 0;
    if (m_spec.method == Method::MultiQ) {
        // O eq. (13): each stage x^-1 (1 - A_beta / A_alpha); g on the first.
        for (int i = 0; i < n; ++i) {
            const cd c = -cmul(cmul(pole[i], aBetaAt(xps[i])), den[i]);
            for (int s = 0; s < m; ++s) {
                out.residue[static_cast<std::size_t>(s)][static_cast<std::size_t>(i)] =
                    s == 0 ? g * c : c;
            }
        }
        stage = static_cast<std::size_t>(m);
    } else {
        // Y eq. (12): Q = g x^-m (1 - K A_beta / A_alpha). K: the first m terms of
        // A_alpha / A_beta (m >= 1; the series of expanded coefficients, m terms only), or k0.
        double k[kMaxDelay + 1] = {};
        if (m == 0) {
            k[0] = m_spec.k0;
        } else {
            const int len = 2 * n + 1;
            auto coef = [&](int i) {
                return i >= len
                           ? 0.0
                           : (i == 0 || i == len - 1 ? 1.0 : theta[i <= n ? i - 1 : len - 2 - i]);
            };
            const double* ap = m_alphaPow.data();
            const double* bp = m_betaPow.data();
            for (int j = 0; j < m; ++j) {
                double acc = ap[j] * coef(j);
                for (int i = 1; i <= j; ++i) {
                    acc -= bp[i] * coef(i) * k[j - i];
                }
                k[j] = acc;
            }
        }
        const int km = m == 0 ? 1 : m;
        for (int i = 0; i < n; ++i) {
            const cd xp = xps[i];
            cd kv = k[km - 1];
            for (int j = km - 1; j-- > 0;) {
                kv = cmul(kv, xp) + k[j];
            }
            cd pm = 1.0;
            for (int j = 0; j < m; ++j) {
                pm = cmul(pm, pole[i]);
            }
            out.residue[0][static_cast<std::size_t>(i)] =
                -g * cmul(cmul(pm, kv), cmul(aBetaAt(xp), den[i]));
        }
        if (m == 0) {
            // The constant part of g (A_alpha - k0 A_beta) / A_alpha: leading coefficients.
            out.fir[0][0] = g * (1.0 - m_spec.k0 * m_betaPow[2 * static_cast<std::size_t>(n)] /
                                           m_alphaPow[2 * static_cast<std::size_t>(n)]);
        }
        stage = 1;
    }
    if (m_spec.eta) {
        // Y eq. (17): 1 - eta A / A_alpha, constant part 1 - eta alpha^-2n.
        const double eta = *m_spec.eta;
        for (int i = 0; i < n; ++i) {
            cd a = quad(x[0], 1.0, xps[i]);
            for (int j = 1; j < n; ++j) {
                a = cmul(a, quad(x[j], 1.0, xps[i]));
            }
            out.residue[stage][static_cast<std::size_t>(i)] = -eta * cmul(a, den[i]);
        }
        out.fir[stage][0] = 1.0 - eta / m_alphaPow[2 * static_cast<std::size_t>(n)];
    }
    for (const auto& st : out.residue) {
        for (const cd& c : st) {
            if (!std::isfinite(c.real()) || !std::isfinite(c.imag())) {
                return false;
            }
        }
    }
    m_poleSep = std::sqrt(sep2);
    return true;
}

ModalQ modalShape(const QCoeffs& q, int n) {
    ModalQ m;
    m.pole.assign(static_cast<std::size_t>(n), 0.0);
    m.residue.assign(q.num.size(), std::vector<cd>(static_cast<std::size_t>(n), 0.0));
    m.fir.resize(q.num.size());
    for (std::size_t s = 0; s < q.num.size(); ++s) {
        const std::size_t len = q.num[s].size();
        const std::size_t n2 = 2 * static_cast<std::size_t>(n);
        m.fir[s].assign(len > n2 ? len - n2 : 0, 0.0);
    }
    return m;
}

bool modalForm(const QCoeffs& q, const double* x, int n, double alpha, ModalQ& out) {
    for (int i = 0; i < n; ++i) {
        const double c = std::clamp(0.5 * x[i], -1.0, 1.0);
        out.pole[static_cast<std::size_t>(i)] =
            alpha * cd(c, std::sqrt(std::max(0.0, 1.0 - c * c)));
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < i; ++j) {
            if (std::norm(out.pole[static_cast<std::size_t>(i)] -
                          out.pole[static_cast<std::size_t>(j)]) < 1e-18) {
                return false;
            }
        }
        if (std::abs(out.pole[static_cast<std::size_t>(i)].imag()) < 1e-9) {
            return false;  // a real double pole (w = 0 or pi): not a pair of first-order terms
        }
    }
    const int la = 2 * n + 1;
    for (std::size_t s = 0; s < q.num.size(); ++s) {
        const std::vector<double>& num = q.num[s];
        const int ln = static_cast<int>(num.size());
        // c_i = num(x_p) / [(1 - conj(p_i) x_p) prod_{j != i} (1 - p_j x_p)(1 - conj(p_j) x_p)],
        // x_p = 1 / p_i: the residue of num / A_alpha at the pole (the FIR part vanishes there).
        for (int i = 0; i < n; ++i) {
            const cd pi = out.pole[static_cast<std::size_t>(i)];
            const cd xp = std::conj(pi) / std::norm(pi);
            cd v = 0.0;
            for (int k = ln; k-- > 0;) {
                v = v * xp + num[static_cast<std::size_t>(k)];
            }
            cd d = 1.0 - std::conj(pi) * xp;
            for (int j = 0; j < n; ++j) {
                if (j != i) {
                    const cd pj = out.pole[static_cast<std::size_t>(j)];
                    d *= (1.0 - pj * xp) * (1.0 - std::conj(pj) * xp);
                }
            }
            out.residue[s][static_cast<std::size_t>(i)] = v * std::conj(d) / std::norm(d);
        }
        // FIR part: the quotient of num by A_alpha (den), long division from the top.
        std::vector<double>& fir = out.fir[s];
        if (!fir.empty()) {
            const double top = q.den[static_cast<std::size_t>(la - 1)];
            double rem[2 * 16 + 1 + 2 * kMaxFastFixedZeros + 2];
            for (int k = 0; k < ln; ++k) {
                rem[k] = num[static_cast<std::size_t>(k)];
            }
            for (int d = ln - 1; d >= la - 1; --d) {
                const double qv = rem[d] / top;
                fir[static_cast<std::size_t>(d - (la - 1))] = qv;
                for (int j = 0; j < la; ++j) {
                    rem[d - (la - 1) + j] -= qv * q.den[static_cast<std::size_t>(j)];
                }
            }
        }
        for (const cd& c : out.residue[s]) {
            if (!std::isfinite(c.real()) || !std::isfinite(c.imag())) {
                return false;
            }
        }
    }
    return true;
}

QCoeffs computeQ(const std::vector<double>& theta, const std::vector<double>& wRad,
                 const DesignSpec& spec) {
    const int n = static_cast<int>(theta.size());
    QCoeffs q;
    if (fastPathApplies(spec)) {
        QBuilder b(spec, n);
        q = b.shape();
        if (!b.build(theta.data(), q)) {
            throw InputError("design.fixedZeros",
                             "design.fixedZeros: a frequency of theta lies on a fixed zero (B0 and "
                             "A_beta must be coprime, Y sec. 3.2)");
        }
        return q;
    }
    DesignSpec s = spec;
    s.bandsHz.clear();
    std::vector<double> w = wRad;
    std::sort(w.begin(), w.end());
    // The core refuses coincident bands; keep projected duplicates a hair apart.
    const double gap = 1e-7 * std::acos(-1.0);
    for (std::size_t i = 1; i < w.size(); ++i) {
        w[i] = std::max(w[i], w[i - 1] + gap);
    }
    for (double wi : w) {
        s.bandsHz.push_back(toHz(wi, s.fs));
    }
    const QDesign d = QDesign::design(s);
    std::vector<double> num = d.qNum().coeffs();
    std::vector<double> den = d.qDen().coeffs();
    const double a0 = den.empty() ? 1.0 : den[0];
    for (double& v : num) {
        v /= a0;
    }
    for (double& v : den) {
        v /= a0;
    }
    q.num.push_back(std::move(num));
    q.den = std::move(den);
    return q;
}

Sos matchSections(const Sos& next, const Sos& previous) {
    const std::vector<Biquad>& nx = next.sections();
    const std::vector<Biquad>& pv = previous.sections();
    const std::size_t n = nx.size();
    if (n != pv.size() || n < 2) {
        return next;
    }
    using Triple = std::array<double, 3>;
    const auto num = [](const Biquad& b) {
        const double s = std::max({std::abs(b.b0), std::abs(b.b1), std::abs(b.b2)});
        const double k = s > 0.0 ? 1.0 / s : 1.0;
        return Triple{b.b0 * k, b.b1 * k, b.b2 * k};
    };
    const auto den = [](const Biquad& b) { return Triple{1.0, b.a1 / b.a0, b.a2 / b.a0}; };
    const auto dist = [](const Triple& a, const Triple& b) {
        return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
    };
    // Greedy nearest assignment per position, numerators and denominators separately.
    const auto assign = [&](auto key) {
        std::vector<std::size_t> pick(n);
        std::vector<char> used(n, 0);
        for (std::size_t j = 0; j < n; ++j) {
            const Triple want = key(pv[j]);
            std::size_t best = n;
            for (std::size_t i = 0; i < n; ++i) {
                if (!used[i] && (best == n || dist(key(nx[i]), want) < dist(key(nx[best]), want))) {
                    best = i;
                }
            }
            used[best] = 1;
            pick[j] = best;
        }
        return pick;
    };
    const std::vector<std::size_t> pn = assign(num), pd = assign(den);
    std::vector<Biquad> out(n);
    for (std::size_t j = 0; j < n; ++j) {
        const Biquad& bn = nx[pn[j]];
        const Biquad& bd = nx[pd[j]];
        out[j] = Biquad{bn.b0, bn.b1, bn.b2, bd.a0, bd.a1, bd.a2};
    }
    return Sos(next.gain(), std::move(out));
}

}  // namespace waterbed::sim
