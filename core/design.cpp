#include "core/design.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/diophantine.h"
#include "core/errors.h"
#include "core/root_refinement.h"

namespace waterbed {

namespace {

constexpr double kPi = std::numbers::pi;

std::string idx(const std::string& f, std::size_t i) {
    return f + "[" + std::to_string(i) + "]";
}

/// z-roots of a complex-coefficient polynomial in x (ascending).
std::vector<cplx> complexZRoots(std::vector<cplx> c) {
    while (c.size() > 1 && c.back() == 0.0) {
        c.pop_back();
    }
    std::size_t lead = 0;
    while (lead < c.size() && c[lead] == 0.0) {
        ++lead;
    }
    std::vector<cplx> asc;
    for (std::size_t i = c.size(); i-- > lead;) {
        asc.push_back(c[i]);
    }
    return complexPolyRootsX(asc);
}

/// A numerator p = z^-delay (gain + ...).
struct LeadingDelay {
    int delay = 0;
    double gain = 0.0;
};

/// The leading z^-1 factors of p (coefficients up to 1e-15 of the largest count as zero) and the
/// first coefficient after them.
LeadingDelay leadingDelay(const Polynomial& p) {
    double mx = 0;
    for (double v : p.coeffs()) {
        mx = std::max(mx, std::abs(v));
    }
    int s = 0;
    while (s < static_cast<int>(p.size()) &&
           std::abs(p[static_cast<std::size_t>(s)]) <= 1e-15 * mx) {
        ++s;
    }
    return {s, s < static_cast<int>(p.size()) ? p[static_cast<std::size_t>(s)] : 0.0};
}

Polynomial power(const Polynomial& p, int k) {
    Polynomial r{1.0};
    for (int i = 0; i < k; ++i) {
        r = r * p;
    }
    return r;
}

/// 1 - (1 - rho)^m, accurate for small |rho| (binomial series, O eq. 14) and large.
/// @pre 0 <= m <= kMaxDelay
cplx oneMinusPow(cplx rho, int m) {
    if (std::abs(rho) < 0.5) {
        // rho * sum_{i=1}^m C(m,i) (-rho)^(i-1), evaluated by Horner from the top.
        cplx acc = 0.0;
        double binom = 1.0;  // C(m, i) built up
        std::array<double, kMaxDelay + 1> c{};
        for (int i = 1; i <= m; ++i) {
            binom = binom * (m - i + 1) / i;
            c[static_cast<std::size_t>(i)] = binom;
        }
        for (int i = m; i >= 1; --i) {
            acc = acc * (-rho) + c[static_cast<std::size_t>(i)];
        }
        return rho * acc;
    }
    return 1.0 - powi(1.0 - rho, m);
}

Polynomial fixedZeroFactor(const FixedZero& z, double fs) {
    switch (z.kind) {
        case FixedZero::Kind::Dc:
            return Polynomial{1.0, -1.0};
        case FixedZero::Kind::Nyquist:
            return Polynomial{1.0, 1.0};
        case FixedZero::Kind::Real:
            return Polynomial{1.0, -z.value};
        case FixedZero::Kind::Pair:
            return Polynomial{1.0, -2.0 * z.value * std::cos(toRad(z.hz, fs)), z.value * z.value};
    }
    return Polynomial{1.0};
}

/// The x-domain roots of B0 (x = 1/z).
std::vector<cplx> fixedZeroXRoots(const FixedZero& z, double fs) {
    switch (z.kind) {
        case FixedZero::Kind::Dc:
            return {1.0};
        case FixedZero::Kind::Nyquist:
            return {-1.0};
        case FixedZero::Kind::Real:
            return {1.0 / z.value};
        case FixedZero::Kind::Pair: {
            const cplx r = std::polar(z.value, toRad(z.hz, fs));
            return {1.0 / r, 1.0 / std::conj(r)};
        }
    }
    return {};
}

std::vector<cplx> fixedZerosXRoots(const DesignSpec& s) {
    std::vector<cplx> xr;
    for (const auto& z : s.fixedZeros) {
        auto r = fixedZeroXRoots(z, s.fs);
        xr.insert(xr.end(), r.begin(), r.end());
    }
    return xr;
}

/// Band frequencies in the open interval (0, fs/2), pairwise distinct.
void validateBands(const DesignSpec& s) {
    const double nyq = s.fs / 2;
    for (std::size_t i = 0; i < s.bandsHz.size(); ++i) {
        requireRange(idx("design.bands", i), s.bandsHz[i], 0.0, nyq, false, false);
    }
    for (std::size_t i = 0; i < s.bandsHz.size(); ++i) {
        for (std::size_t j = i + 1; j < s.bandsHz.size(); ++j) {
            if (std::abs(s.bandsHz[i] - s.bandsHz[j]) <= 1e-9 * nyq) {
                throw InputError(idx("design.bands", j),
                                 idx("design.bands", j) + " = " + formatExact(s.bandsHz[j]) +
                                     " Hz duplicates " + idx("design.bands", i) +
                                     ": band frequencies must be distinct");
            }
        }
    }
}

/// Fixed zeros (Y eq. 15): in range, of bounded total order, distinct and coprime with A_beta.
void validateFixedZeros(const DesignSpec& s) {
    if (s.fixedZeros.empty()) {
        return;  // nothing to check (and no A_beta to build for it on every design)
    }
    const double nyq = s.fs / 2;
    int nB0 = 0;
    for (std::size_t i = 0; i < s.fixedZeros.size(); ++i) {
        const auto& z = s.fixedZeros[i];
        const std::string f = idx("design.fixedZeros", i);
        if (z.kind == FixedZero::Kind::Real) {
            requireRange(f + ".r", z.value, -1.0, 1.0, true, true);
            if (z.value == 0.0) {
                throw InputError(f + ".r", f + ".r = 0 adds no zero: allowed [-1, 0) or (0, 1]");
            }
        }
        if (z.kind == FixedZero::Kind::Pair) {
            requireRange(f + ".rho", z.value, 0.0, 1.0, false, true);
            requireRange(f + ".hz", z.hz, 0.0, nyq, false, false);
        }
        nB0 += z.kind == FixedZero::Kind::Pair ? 2 : 1;
    }
    if (nB0 > 2 * kMaxBands) {
        throw InputError("design.fixedZeros", "design.fixedZeros: total order " +
                                                  std::to_string(nB0) + " exceeds " +
                                                  std::to_string(2 * kMaxBands));
    }
    // Distinct fixed zeros, none on a band zero of A_beta (coprimeness, Y after eq. 15).
    std::vector<cplx> xr;
    for (const auto& z : s.fixedZeros) {
        auto r = fixedZeroXRoots(z, s.fs);
        xr.insert(xr.end(), r.begin(), r.end());
    }
    for (std::size_t i = 0; i < xr.size(); ++i) {
        for (std::size_t j = i + 1; j < xr.size(); ++j) {
            if (std::abs(xr[i] - xr[j]) <= 1e-9 * std::abs(xr[i])) {
                throw InputError(
                    "design.fixedZeros",
                    "design.fixedZeros contains the same zero twice: fixed zeros must be distinct");
            }
        }
    }
    const FactoredPoly aBeta = FactoredPoly::bandPoly(
        [&] {
            std::vector<double> w;
            for (double f : s.bandsHz) {
                w.push_back(toRad(f, s.fs));
            }
            return w;
        }(),
        s.beta);
    for (std::size_t i = 0; i < xr.size(); ++i) {
        if (std::abs(aBeta.evalX(xr[i])) <= 1e-10) {
            throw InputError("design.fixedZeros",
                             "design.fixedZeros: a fixed zero coincides with a zero of A_beta at a "
                             "band; B0 and A_beta must be coprime (Y sec. 3.2)");
        }
    }
}

// ---- the stages of Q ------------------------------------------------------------------------

/// Relative root accuracy the coefficients must give for their roots to be used as they are
/// (issue 16 asks 1e-10 of q.num; the 10-band design of bench/ gives 5e-12).
constexpr double kCoefficientRootTol = 1e-11;

/// The z-roots of the real polynomial p (leading z^-1 factors removed). Above degree 2 from the
/// coefficients by Aberth's iteration (aberthZRoots, no companion matrix); where the coefficients
/// do not fix the roots to kCoefficientRootTol (clustered roots near the unit circle,
/// docs/numerics.md) the roots are refined on the accurate structural evaluation nOfX, as every
/// root was before issue 16.
std::vector<cplx> polishedZRoots(const Polynomial& p, const std::function<cplx(cplx)>& nOfX,
                                 const std::vector<cplx>& starts = {}) {
    if (Polynomial(p).trim().degree() <= 2) {
        return refineZRoots(p.zRoots(), nOfX);
    }
    const CoefficientRoots r = aberthZRoots(p, starts);
    if (r.conditionError <= kCoefficientRootTol) {
        return r.roots;
    }
    return refineZRoots(std::isfinite(r.conditionError) ? r.roots : p.zRoots(), nOfX);
}

/// One stage of Q: z^-delay * gain * prod(zeros) / A_alpha^p, with every zero factor of degree
/// <= 2 and constant term 1 (exact where it is known: B0's factors).
struct QStage {
    std::vector<Polynomial> zeros;
    double gain = 0.0;  ///< constant term of the numerator after its leading delays
    int delay = 0;      ///< leading z^-1 factors of the numerator
    int p = 1;          ///< power of A_alpha in the denominator
};

/// Starting values for the zeros of B'_Q: on the designs measured for issue 16 they lie between
/// the bands, near the unit circle, so conjugate pairs midway between neighbouring bands at the
/// roots' geometric-mean radius, the rest on the real axis (any start converges; these are
/// faster); Aberth's iteration then needs about
/// a third fewer sweeps than from a circle (7 instead of 10 at 10 bands). Empty when the degree
/// does not leave room for them.
std::vector<cplx> bandStarts(std::vector<double> w, const Polynomial& p) {
    Polynomial t = p;
    t.trim();
    const int d = t.degree();
    if (d < 2 * static_cast<int>(w.size()) - 2 || d < 3 || t[0] == 0.0) {
        return {};
    }
    std::sort(w.begin(), w.end());
    const double radius = std::pow(std::abs(t[static_cast<std::size_t>(d)] / t[0]), 1.0 / d);
    std::vector<cplx> z;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        const double mid = 0.5 * (w[i] + w[i + 1]);
        z.push_back(std::polar(radius, mid));
        z.push_back(std::polar(radius, -mid));
    }
    for (int k = 0; static_cast<int>(z.size()) < d; ++k) {  // distinct real starts
        z.emplace_back((k % 2 == 0 ? 1.0 : -1.0) * radius * (1.0 + 0.01 * k));
    }
    return z;
}

/// Q0 = B0 B'_Q / A_alpha of the direct method (Y eq. 11/15). B0's zeros are exact; B'_Q's start
/// from its companion matrix and are polished on the structural remainder A_alpha - K A_beta,
/// whose other zeros (z = 0 and B0's) are divided out.
QStage directQ0(const BandDiophantine& sol, const FactoredPoly& b0) {
    const Polynomial& bqT = sol.bqScaled();
    const LeadingDelay lead = leadingDelay(bqT);
    QStage q0;
    q0.delay = lead.delay;
    q0.gain = sol.scale() * lead.gain;
    const int sh = sol.equation().m + lead.delay;
    const Polynomial bq = dropLeading(bqT, lead.delay);
    auto bqRoots = polishedZRoots(
        bq, [&](cplx x) { return sol.scaledRemainderX(x) / (powi(x, sh) * b0.evalX(x)); },
        bandStarts(sol.equation().bandsRad, bq));
    q0.zeros = b0.factors;
    for (auto& f : Sos::rootFactors(bqRoots)) {
        q0.zeros.push_back(f);
    }
    return q0;
}

/// Q0 = Q1^m of the multi-Q method, O eq. (13) generalized to beta: z^-1 Q1 = 1 - A_beta/A_alpha,
/// whose numerator (A_alpha - A_beta)/z^-1 = (alpha - beta) D~ / z^-1 (O eq. 13:
/// (alpha^i - 1) a_i) is never formed by a subtraction.
QStage multiQ0(const std::vector<double>& cosW, double alpha, double beta, int m) {
    const double ab = alpha - beta;
    const Polynomial n1 = dropLeading(bandDifference(cosW, alpha, beta), 1);
    const LeadingDelay lead = leadingDelay(n1);
    const int s = lead.delay;
    auto r1 = polishedZRoots(dropLeading(n1, s), [&cosW, alpha, beta, s](cplx x) {
        return bandDifferenceX(cosW, alpha, beta, x) / powi(x, 1 + s);
    });
    QStage q0;
    q0.p = m;
    q0.delay = s * m;
    q0.gain = std::pow(ab * lead.gain, m);
    const auto f1 = Sos::rootFactors(r1);
    for (int i = 0; i < m; ++i) {
        q0.zeros.insert(q0.zeros.end(), f1.begin(), f1.end());
    }
    return q0;
}

/// The cascaded IIR enhancement of Y eq. (17): q times (A_alpha - eta A_1)/A_alpha, with the
/// numerator (1 - eta) A_alpha + eta (alpha - 1) D~(alpha, 1) (no subtraction of A_1 from A_alpha).
Polynomial etaNumerator(const FactoredPoly& aA, const std::vector<double>& cosW, double alpha,
                        double eta) {
    return (1.0 - eta) * aA.expand() + (eta * (alpha - 1.0)) * bandDifference(cosW, alpha, 1.0);
}

void cascadeEta(QStage& q, const FactoredPoly& aA, const std::vector<double>& cosW, double alpha,
                double eta) {
    const Polynomial ne = etaNumerator(aA, cosW, alpha, eta);
    const LeadingDelay lead = leadingDelay(ne);
    const int s = lead.delay;
    auto re = polishedZRoots(dropLeading(ne, s), [&, s](cplx x) {
        return ((1.0 - eta) * aA.evalX(x) +
                eta * (alpha - 1.0) * bandDifferenceX(cosW, alpha, 1.0, x)) /
               powi(x, s);
    });
    for (auto& f : Sos::rootFactors(re)) {
        q.zeros.push_back(f);
    }
    q.gain *= lead.gain;
    q.delay += s;
    q.p += 1;
}

// ---- the zeros of 1 - z^-m Q ----------------------------------------------------------------

/// The zeros of 1 - z^-m Q: those computed here and the factors known exactly (A_beta's).
struct OneMinusZeros {
    std::vector<cplx> computed;
    std::vector<Polynomial> exact;
};

/// Multi-Q without eta: 1 - g (1 - rho)^m = prod_k [1 - c_k (1 - rho)], c_k = g^(1/m)
/// e^{2 pi i k/m}, rho = A_beta/A_alpha. Each factor's numerator (1 - c_k) A_alpha + c_k A_beta
/// has degree 2n and complex coefficients; its roots are refined on
/// A_alpha - c_k (alpha - beta) D~.
OneMinusZeros multiQOneMinusZeros(const DesignSpec& spec, const FactoredPoly& aA,
                                  const FactoredPoly& aB, const std::vector<double>& cosW) {
    const int m = spec.m;
    const Polynomial aAlphaX = aA.expand(), aBetaX = aB.expand();
    OneMinusZeros out;
    for (int kk = 0; kk < m; ++kk) {
        const cplx ck = std::pow(spec.g, 1.0 / m) * std::polar(1.0, 2 * kPi * kk / m);
        if (kk == 0 && spec.g == 1.0) {
            out.exact = aB.factors;
            continue;
        }
        std::vector<cplx> c(std::max(aAlphaX.size(), aBetaX.size()));
        for (std::size_t i = 0; i < c.size(); ++i) {
            c[i] = (1.0 - ck) * aAlphaX[i] + ck * aBetaX[i];
        }
        auto r = complexZRoots(c);
        const double ab = spec.alpha - spec.beta;
        auto fk = [&, ck, ab](cplx x) {
            return aA.evalX(x) - ck * ab * bandDifferenceX(cosW, spec.alpha, spec.beta, x);
        };
        r = refineZRoots(r, fk, false);
        out.computed.insert(out.computed.end(), r.begin(), r.end());
    }
    for (auto& z : out.computed) {
        if (std::abs(z.imag()) <= 1e-13 * std::max(1.0, absFast(z))) {
            z = z.real();
        }
    }
    return out;
}

/// The zeros of 1 - z^-m Q, the roots of N = A_alpha^p (1 - z^-m Q) (p = q.p), polished on the
/// structural evaluation of N.
OneMinusZeros oneMinusZeros(const QDesign& d, int p) {
    const DesignSpec& spec = d.spec();
    const FactoredPoly& aA = d.aAlpha();
    const FactoredPoly& aB = d.aBeta();
    auto nEval = [&d, p](cplx x) { return powi(d.aAlpha().evalX(x), p) * d.oneMinusZmQX(x); };
    if (spec.method == Method::Direct && spec.g == 1.0 && !spec.eta) {
        // 1 - z^-m Q = K A_beta / A_alpha (Y eq. 12): zeros of K and the exact zeros of A_beta.
        return {polishedZRoots(d.k(), nEval), aB.factors};
    }
    std::vector<double> cosW;
    for (double w : d.bandsRad()) {
        cosW.push_back(std::cos(w));
    }
    if (spec.method == Method::MultiQ && !spec.eta) {
        return multiQOneMinusZeros(spec, aA, aB, cosW);
    }
    // General case: expand N = A_alpha^p - g (z^-m B_Q0) (A_alpha - eta A_1)
    // A_alpha^(p-p0-e) for starting values and polish on the structural evaluation.
    const Polynomial aAlphaX = aA.expand(), aBetaX = aB.expand();
    Polynomial t0 =
        spec.method == Method::Direct ? aAlphaX - d.k() * aBetaX : power(aAlphaX - aBetaX, spec.m);
    Polynomial t = spec.g * t0;
    if (spec.eta) {
        t = t * (aAlphaX - *spec.eta * FactoredPoly::bandPoly(d.bandsRad(), 1.0).expand());
    }
    const Polynomial n = power(aAlphaX, p) - t;
    return {refineZRoots(Polynomial(n).trim(1e-15).zRoots(), nEval), {}};
}

/// The expanded numerator of the direct Q from the solve's coefficients: g B0 B'_Q (Y eq. 15,
/// Prop. 5), times the eta numerator (Y eq. 17); the first `delay` coefficients (the leading
/// z^-1 factors of the SOS) exactly zero.
Polynomial directNumerator(const QDesign& d, const Polynomial& bqPrime, int delay) {
    const DesignSpec& spec = d.spec();
    Polynomial num = spec.g * (d.b0().expand() * bqPrime);
    if (spec.eta) {
        std::vector<double> cosW;
        for (double w : d.bandsRad()) {
            cosW.push_back(std::cos(w));
        }
        num = num * etaNumerator(d.aAlpha(), cosW, spec.alpha, *spec.eta);
    }
    for (int i = 0; i < delay && i < static_cast<int>(num.size()); ++i) {
        num.coeffs()[static_cast<std::size_t>(i)] = 0.0;
    }
    return num.trim();
}

/// max |coefficient of the SOS numerator - qNum()| / max |coefficient of qNum()|: how well the
/// zeros found for the sections reproduce the numerator (0 when qNum() is the SOS's own).
double sosNumeratorError(const QDesign& d) {
    const Polynomial diff = d.qSos().numerator() - d.qNum();
    const double mx = d.qNum().maxAbsCoeff();
    return mx > 0 ? diff.maxAbsCoeff() / mx : 0.0;
}

std::vector<std::string> designWarnings(const QDesign& d) {
    std::vector<std::string> w;
    const double sosErr = sosNumeratorError(d);
    if (sosErr > 1e-10) {
        w.push_back("the second-order sections of Q reproduce its numerator B0 B'_Q only to " +
                    formatExact(sosErr) +
                    " relative: the zeros of Q are numerically delicate (many bands, or bands "
                    "close together); q.num is accurate, the SOS rows are not to that digit");
    }
    if (d.diophantineResidual() > 1e-8) {
        w.push_back("Diophantine residual " + formatExact(d.diophantineResidual()) +
                    " is large: the design is numerically delicate (bands very close "
                    "together or alpha very close to 1)");
    }
    int unstable = 0;
    for (const auto& z : d.oneMinusZmQSos().zeros()) {
        unstable += std::norm(z) > (1.0 + 1e-12) * (1.0 + 1e-12);  // |z| > 1 + 1e-12, no hypot
    }
    if (unstable > 0) {
        w.push_back("1 - z^-m Q has " + std::to_string(unstable) +
                    " zero(s) outside the unit circle: the Bode integral is positive "
                    "and the waterbed amplification larger (Y Corollary 4)");
    }
    return w;
}

}  // namespace

void validate(const DesignSpec& s) {
    requireRange("design.fs", s.fs, 0.0, 1e9, false, true);
    if (s.m < 0 || s.m > kMaxDelay) {
        throw InputError("design.m", "design.m = " + std::to_string(s.m) +
                                         " is out of range: allowed integers 0 to " +
                                         std::to_string(kMaxDelay));
    }
    if (s.bandsHz.empty()) {
        throw InputError("design.bands",
                         "design.bands is empty: give at least one band frequency in (0, fs/2)");
    }
    if (static_cast<int>(s.bandsHz.size()) > kMaxBands) {
        throw InputError("design.bands", "design.bands has " + std::to_string(s.bandsHz.size()) +
                                             " entries: at most " + std::to_string(kMaxBands) +
                                             " bands are allowed");
    }
    validateBands(s);
    requireRange("design.alpha", s.alpha, 0.0, 1.0, false, false);
    requireFinite("design.beta", s.beta);
    if (!(s.beta > s.alpha && s.beta <= 1.0)) {
        throw InputError("design.beta", "design.beta = " + formatExact(s.beta) +
                                            " is out of range: allowed (alpha, 1] = (" +
                                            formatExact(s.alpha) + ", 1]");
    }
    requireRange("design.g", s.g, 0.0, 1.0, false, true);
    requireRange("design.k", s.k0, 0.0, 1.0, false, true);
    if (s.eta) {
        requireRange("design.eta", *s.eta, 0.0, 1.0, false, true);
    }
    if (s.method == Method::MultiQ && s.m < 1) {
        throw InputError(
            "design.method",
            "design.method = multi needs design.m >= 1 (it cascades m sub filters, O eq. 13)");
    }
    if (s.method == Method::MultiQ && !s.fixedZeros.empty()) {
        throw InputError(
            "design.fixedZeros",
            "design.fixedZeros apply to the direct (Diophantine) method only (Y eq. 15)");
    }
    validateFixedZeros(s);
}

QDesign QDesign::design(const DesignSpec& spec, DesignParts parts) {
    validate(spec);
    QDesign d;
    d.m_spec = spec;
    const std::size_t bands = spec.bandsHz.size();
    for (auto* v : {&d.m_w, &d.m_sinHalf, &d.m_cosHalf, &d.m_cosW}) {
        v->reserve(bands);
    }
    for (double f : spec.bandsHz) {
        d.m_w.push_back(toRad(f, spec.fs));
    }
    for (double w : d.m_w) {
        d.m_sinHalf.push_back(std::sin(0.5 * w));
        d.m_cosHalf.push_back(std::cos(0.5 * w));
        d.m_cosW.push_back(std::cos(w));
    }
    d.m_aAlpha = FactoredPoly::bandPolyFromCos(d.m_cosW, spec.alpha);
    d.m_aBeta = FactoredPoly::bandPolyFromCos(d.m_cosW, spec.beta);
    for (const auto& z : spec.fixedZeros) {
        d.m_b0.factors.push_back(fixedZeroFactor(z, spec.fs));
    }

    QStage q;  // Q0, then g Q0 (A_alpha - eta A_1)/A_alpha (Y Prop. 5 and eq. 17)
    if (spec.method == Method::Direct) {
        const BandDiophantine sol = BandDiophantine::solve(
            {d.m_w, spec.alpha, spec.beta, spec.m, spec.k0, d.m_b0, fixedZerosXRoots(spec)});
        d.m_k = sol.k();
        d.m_bqPrime = sol.bqPrime();
        d.m_residual = sol.residual();
        q = directQ0(sol, d.m_b0);
    } else {
        q = multiQ0(d.m_cosW, spec.alpha, spec.beta, spec.m);
        d.m_residual = 0.0;
    }
    q.gain = spec.g * q.gain;
    if (spec.eta) {
        cascadeEta(q, d.m_aAlpha, d.m_cosW, spec.alpha, *spec.eta);
    }

    std::vector<Polynomial> qPoles;
    for (int i = 0; i < q.p; ++i) {
        qPoles.insert(qPoles.end(), d.m_aAlpha.factors.begin(), d.m_aAlpha.factors.end());
    }
    // The factor lists move into the pairing where they are not needed afterwards: a copy of a
    // list is an allocation per factor (some 30 of a 10-band design's allocations). qPoles is
    // paired again for 1 - z^-m Q below.
    d.m_qSos = Sos::fromFactors(std::move(q.zeros), qPoles, q.gain);
    d.m_qPolePower = q.p;
    for (int i = 0; i < q.delay; ++i) {
        d.m_qSos.sections().push_back(Biquad{0.0, 1.0, 0.0, 1.0, 0.0, 0.0});
    }
    if (spec.method == Method::Direct) {
        d.m_qNum = directNumerator(d, d.m_bqPrime, q.delay);
    }
    if (parts == DesignParts::All) {
        const OneMinusZeros om = oneMinusZeros(d, q.p);
        auto omFactors = Sos::rootFactors(om.computed);
        omFactors.insert(omFactors.end(), om.exact.begin(), om.exact.end());
        d.m_omSos =
            Sos::fromFactors(std::move(omFactors), std::move(qPoles), d.oneMinusZmQX(0.0).real());
    }
    d.m_warnings = designWarnings(d);
    return d;
}

template <class BandProduct>
cplx QDesign::evalOneMinus(const BandProduct& bandProduct, cplx x, cplx* aAlpha) const {
    const int m = m_spec.m;
    // A_beta / A_alpha as the ratio of the two products (one division instead of one per band;
    // every band factor is at most 4 in modulus and at least (1 - r)^2, so neither product leaves
    // the double range for 24 bands).
    const cplx pb = bandProduct(m_spec.beta);
    const cplx pa = bandProduct(m_spec.alpha);
    if (aAlpha) {
        *aAlpha = pa;
    }
    const cplx rho = divFast(pb, pa);
    // Y eq. (12): 1 - z^-m Q0 = K A_beta / A_alpha; O eq. (14) for multi-Q.
    const cplx u0 = m_spec.method == Method::Direct ? m_k.evalX(x) * rho : oneMinusPow(rho, m);
    const double g = m_spec.g;
    if (!m_spec.eta) {
        return (1.0 - g) + g * u0;
    }
    // 1 - g (1 - u0)(1 - eta rho1) = (1 - g) + g [u0 + eta rho1 - u0 eta rho1], rho1 = A_1/A_alpha.
    const cplx e = *m_spec.eta * divFast(bandProduct(1.0), pa);
    return (1.0 - g) + g * (u0 + e - u0 * e);
}

cplx QDesign::oneMinusZmQX(cplx x) const {
    return evalOneMinus(
        [this, x](double r) {
            cplx p = 1.0;
            for (const double c : m_cosW) {
                p *= 1.0 - 2.0 * r * c * x + r * r * x * x;
            }
            return p;
        },
        x);
}

void QDesign::unitCircleAngles(double w, UnitCircleAngles& a) const {
    // Per band, the two angles t1 = w_i - w and t2 = -(w_i + w) enter only through the product
    // sin(t1/2) sin(t2/2). Away from the notch (|t1| > kDirectSin) and from Nyquist the sines come
    // from angle-addition formulas on precomputed sin/cos(w_i/2) (no cancellation there, and no
    // libm calls); close to the notch sin is called directly, so the relative accuracy at the notch
    // is kept. The addition formulas carry an absolute error of ~eps in sin(t/2), i.e. a relative
    // error of ~eps / |sin(t/2)| in a factor with r = 1; 0.01 rad bounds it by 5e-14.
    constexpr double kDirectSin = 0.01;
    const double sw = std::sin(0.5 * w), cw = std::cos(0.5 * w);
    // x = e^{-jw} from the half angle: cos w = 1 - 2 sin^2(w/2), sin w = 2 sin(w/2) cos(w/2).
    a.x = cplx(1.0 - 2.0 * sw * sw, -2.0 * sw * cw);
    for (std::size_t i = 0; i < m_w.size(); ++i) {
        const double si = m_sinHalf[i], ci = m_cosHalf[i];
        const double t1 = m_w[i] - w;
        const double sh1 = std::abs(t1) < kDirectSin ? std::sin(0.5 * t1) : si * cw - ci * sw;
        const double sh2 = m_w[i] + w > 2.0 * std::numbers::pi - kDirectSin
                               ? std::sin(-0.5 * (m_w[i] + w))
                               : -(si * cw + ci * sw);
        a.sinProduct[i] = sh1 * sh2;
    }
}

cplx QDesign::shiftedBandProduct(double r, const UnitCircleAngles& a) const {
    // e^{jw} (1 - 2 r cos w_i e^{-jw} + r^2 e^{-2jw}) = (1 + r^2) cos w - 2 r cos w_i
    // + j (1 - r^2) sin w, and (1 + r^2) cos w - 2 r cos w_i = (1 - r)^2 cos w
    // + 2 r (cos w - cos w_i) with cos w - cos w_i = -2 sin((w_i - w)/2) sin(-(w_i + w)/2):
    // docs/numerics.md. The imaginary part is the same for every band, and zero at r = 1.
    const double cosW = a.x.real(), sinW = -a.x.imag();
    const double c = (1.0 - r) * (1.0 - r) * cosW, fourR = 4.0 * r;
    const double d = (1.0 - r) * (1.0 + r) * sinW;  // 1 - r^2 without cancellation near r = 1
    // Two running products (even and odd bands), multiplied at the end: the loop is a chain of
    // dependent products, and two chains run in parallel (responsesOnly/10 396-400 us against
    // 400-404 us with one).
    const std::size_t n = m_w.size();
    if (d == 0.0) {
        double p0 = 1.0, p1 = 1.0;
        std::size_t i = 0;
        for (; i + 1 < n; i += 2) {
            p0 *= c - fourR * a.sinProduct[i];
            p1 *= c - fourR * a.sinProduct[i + 1];
        }
        if (i < n) {
            p0 *= c - fourR * a.sinProduct[i];
        }
        return p0 * p1;
    }
    // The products stay finite (every factor lies between (1 - r)^2 and 4 in modulus), so the
    // textbook complex product is exactly std::complex's, without its NaN recovery branch.
    cplx p0 = 1.0, p1 = 1.0;
    std::size_t i = 0;
    for (; i + 1 < n; i += 2) {
        p0 = mulFast(p0, cplx(c - fourR * a.sinProduct[i], d));
        p1 = mulFast(p1, cplx(c - fourR * a.sinProduct[i + 1], d));
    }
    if (i < n) {
        p0 = mulFast(p0, cplx(c - fourR * a.sinProduct[i], d));
    }
    return mulFast(p0, p1);
}

cplx QDesign::oneMinusZmQ(double w) const {
    UnitCircleAngles a;
    unitCircleAngles(w, a);
    return oneMinusZmQ(a);
}

cplx QDesign::oneMinusZmQ(const UnitCircleAngles& a) const {
    return evalOneMinus([this, &a](double r) { return shiftedBandProduct(r, a); }, a.x);
}

void QDesign::qAndOneMinusZmQ(const UnitCircleAngles& a, cplx& q, cplx& om) const {
    cplx pa;
    om = evalOneMinus([this, &a](double r) { return shiftedBandProduct(r, a); }, a.x, &pa);
    // Where |Q| is not small against |1 - z^-m Q|, Q = (1 - (1 - z^-m Q)) z^m, |z^m| = 1, from
    // the structural value at the cost of one subtraction: its absolute error, a few eps times
    // max(1, |1 - z^-m Q|), is at most ~1e-13 relative to Q when |Q| >= 0.01 max(1, |om|) (4e-14 to
    // 8e-14 against the oracle: Precision.QAndOneMinusTogetherMatchTheOracleAtTenBands). Below
    // that the subtraction would cancel, and Q comes from its numerator sections over A_alpha^p.
    constexpr double kDirectNorm = 1e-4;  // (0.01)^2, on squared magnitudes
    const cplx zmq = 1.0 - om;
    if (std::norm(zmq) >= kDirectNorm * std::max(1.0, std::norm(om))) {
        q = mulFast(zmq, std::conj(powi(a.x, m_spec.m)));
        return;
    }
    // x^2 once: each numerator b0 + b1 x + b2 x^2 then costs four real products. The product is
    // range-checked below (a NaN or infinity there takes the section-by-section path).
    const double xr = a.x.real(), xi = a.x.imag();
    const double x2r = xr * xr - xi * xi, x2i = 2.0 * xr * xi;
    // Two running products (even and odd sections), as in shiftedBandProduct.
    const std::vector<Biquad>& sections = m_qSos.sections();
    auto numerator = [xr, xi, x2r, x2i](const Biquad& s) {
        return cplx(s.b0 + s.b1 * xr + s.b2 * x2r, s.b1 * xi + s.b2 * x2i);
    };
    cplx num0 = m_qSos.gain(), num1 = 1.0;
    std::size_t k = 0;
    for (; k + 1 < sections.size(); k += 2) {
        num0 = mulFast(num0, numerator(sections[k]));
        num1 = mulFast(num1, numerator(sections[k + 1]));
    }
    if (k < sections.size()) {
        num0 = mulFast(num0, numerator(sections[k]));
    }
    const cplx num = mulFast(num0, num1);
    // A_alpha = x^n pa (n bands; shiftedBandProduct), Q's denominator A_alpha^p.
    const cplx aAlpha = powi(a.x, static_cast<int>(m_w.size())) * pa;
    const cplx den = m_qPolePower == 1 ? aAlpha : powi(aAlpha, m_qPolePower);
    const double nn = std::norm(num), nd = std::norm(den);
    if (nd > 1e-280 && nd < 1e280 && (nn == 0.0 || (nn > 1e-280 && nn < 1e280))) {
        q = divFast(num, den);
    } else {
        q = m_qSos.evalX(a.x);  // section by section where a product leaves the safe range
    }
}

double QDesign::oneMinusZmQAbs(double w) const {
    if (m_spec.method != Method::Direct || m_spec.g != 1.0 || m_spec.eta) {
        return absFast(oneMinusZmQ(w));
    }
    // Y eq. (12): |1 - z^-m Q| = |K| |A_beta| / |A_alpha|, each band factor of A_r on the unit
    // circle as |1 - r e^{jt}|^2 = (1 - r)^2 + 4 r sin^2(t/2) at t = w_i - w and -(w_i + w):
    // real arithmetic on the half-angle sines (as unitCircleAngles: angle addition, sin called
    // directly within 0.01 rad of a notch or of 2 pi, so no cancellation at the notch), one square
    // root at the end. Only sin(t/2) is needed here, not sin t.
    constexpr double kDirectSin = 0.01;
    const double sw = std::sin(0.5 * w), cw = std::cos(0.5 * w);
    const double al = m_spec.alpha, be = m_spec.beta;
    const double oa2 = (1.0 - al) * (1.0 - al), ob2 = (1.0 - be) * (1.0 - be);
    const double a4 = 4.0 * al, b4 = 4.0 * be;
    double ratio = 1.0;
    for (std::size_t i = 0; i < m_w.size(); ++i) {
        const double si = m_sinHalf[i], ci = m_cosHalf[i];
        const double t1 = m_w[i] - w;
        const double sh1 = std::abs(t1) < kDirectSin ? std::sin(0.5 * t1) : si * cw - ci * sw;
        const double sh2 = m_w[i] + w > 2.0 * std::numbers::pi - kDirectSin
                               ? std::sin(-0.5 * (m_w[i] + w))
                               : -(si * cw + ci * sw);
        const double h1 = sh1 * sh1, h2 = sh2 * sh2;
        ratio *= ((ob2 + b4 * h1) * (ob2 + b4 * h2)) / ((oa2 + a4 * h1) * (oa2 + a4 * h2));
    }
    const cplx x(1.0 - 2.0 * sw * sw, -2.0 * sw * cw);
    return std::sqrt(std::norm(m_k.evalX(x)) * ratio);
}

// ---- notch width <-> alpha ------------------------------------------------------------------

namespace {

double notchMag(double w, double w0, double alpha) {
    const cplx x = std::polar(1.0, -w);
    const cplx a = 1.0 - 2.0 * std::cos(w0) * x + x * x;
    const cplx aa = 1.0 - 2.0 * alpha * std::cos(w0) * x + alpha * alpha * x * x;
    return std::abs(a / aa);
}

/// Bisection for |N(w)| = 1/sqrt(2) between the notch (where |N| = 0) and `far`.
double halfPowerEdge(double w0, double far, double alpha) {
    const double target = std::sqrt(0.5);
    if (notchMag(far, w0, alpha) < target) {
        return far;
    }
    double lo = w0, hi = far;
    for (int i = 0; i < 200 && hi != lo; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) {
            break;
        }
        (notchMag(mid, w0, alpha) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

double alphaToWidthHz(double alpha, double centerHz, double fs) {
    requireRange("design.alpha", alpha, 0.0, 1.0, false, false);
    requireRange("design.bands[0]", centerHz, 0.0, fs / 2, false, false);
    const double w0 = toRad(centerHz, fs);
    return toHz(halfPowerEdge(w0, kPi, alpha) - halfPowerEdge(w0, 0.0, alpha), fs);
}

double widthHzToAlphaTan(double widthHz, double fs) {
    const double t = std::tan(kPi * widthHz / fs);
    return std::sqrt((1.0 - t) / (1.0 + t));
}

double widthHzToAlpha(double widthHz, double centerHz, double fs) {
    requireRange("design.width", widthHz, 0.0, fs / 2, false, false);
    requireRange("design.bands[0]", centerHz, 0.0, fs / 2, false, false);
    // Width decreases monotonically as alpha -> 1; bisection on alpha, bracketed on (0, 1).
    double lo = 1e-9, hi = 1.0 - 1e-15;
    const double wMax = alphaToWidthHz(lo, centerHz, fs);
    if (widthHz >= wMax) {
        throw InputError("design.width", "design.width = " + formatExact(widthHz) +
                                             " Hz is out of range: at " + formatExact(centerHz) +
                                             " Hz the notch can be at most " + formatExact(wMax) +
                                             " Hz wide");
    }
    const double wMin = alphaToWidthHz(hi, centerHz, fs);
    if (widthHz <= wMin) {
        throw InputError("design.width", "design.width = " + formatExact(widthHz) +
                                             " Hz is out of range: must exceed " +
                                             formatExact(wMin) + " Hz");
    }
    // Start from the tan formula to narrow the bracket.
    const double guess = widthHzToAlphaTan(widthHz, fs);
    if (std::isfinite(guess) && guess > lo && guess < hi) {
        (alphaToWidthHz(guess, centerHz, fs) > widthHz ? lo : hi) = guess;
    }
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) {
            break;
        }
        (alphaToWidthHz(mid, centerHz, fs) > widthHz ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace waterbed
