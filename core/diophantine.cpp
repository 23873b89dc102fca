#include "core/diophantine.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/errors.h"

namespace waterbed {

namespace {

/// Double-double numbers (hi + lo, |lo| <= ulp(hi)/2; Dekker / Knuth error-free transformations):
/// the structured solve runs in about 32 digits, so the expanded band polynomials (whose
/// coefficients reach 1e13 at 24 bands) cost no digits in K and B'_Q.
struct Dd {
    double hi = 0.0, lo = 0.0;
};

Dd twoSum(double a, double b) {
    const double s = a + b;
    const double bb = s - a;
    return {s, (a - (s - bb)) + (b - bb)};
}

Dd twoProd(double a, double b) {
    const double p = a * b;
    return {p, std::fma(a, b, -p)};
}

Dd operator+(Dd a, Dd b) {
    const Dd s = twoSum(a.hi, b.hi);
    const Dd r = twoSum(s.hi, s.lo + a.lo + b.lo);
    return r;
}

Dd operator-(Dd a) {
    return {-a.hi, -a.lo};
}

Dd operator-(Dd a, Dd b) {
    return a + (-b);
}

Dd operator*(Dd a, Dd b) {
    const Dd p = twoProd(a.hi, b.hi);
    return twoSum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi));
}

using DdPoly = std::vector<Dd>;

DdPoly ddMul(const DdPoly& a, const DdPoly& b) {
    if (a.empty() || b.empty()) {
        return {};
    }
    DdPoly c(a.size() + b.size() - 1);
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j) {
            c[i + j] = c[i + j] + a[i] * b[j];
        }
    }
    return c;
}

DdPoly ddAxpy(Dd s, const DdPoly& a, const DdPoly& b) {  // s a + b
    DdPoly c(std::max(a.size(), b.size()));
    for (std::size_t i = 0; i < c.size(); ++i) {
        c[i] = (i < a.size() ? s * a[i] : Dd{}) + (i < b.size() ? b[i] : Dd{});
    }
    return c;
}

DdPoly toDd(const Polynomial& p) {
    DdPoly r;
    r.reserve(p.size());
    for (double v : p.coeffs()) {
        r.push_back({v, 0.0});
    }
    return r;
}

Polynomial toDouble(const DdPoly& p) {
    std::vector<double> c;
    c.reserve(p.size());
    for (const Dd& v : p) {
        c.push_back(v.hi + v.lo);
    }
    return Polynomial(std::move(c));
}

/// Truncated power series (m terms) of num/den for polynomials with den[0] = 1.
DdPoly seriesDivide(const DdPoly& num, const DdPoly& den, int m) {
    DdPoly c(static_cast<std::size_t>(m));
    for (std::size_t k = 0; k < c.size(); ++k) {
        Dd v = k < num.size() ? num[k] : Dd{};
        for (std::size_t j = 1; j <= k && j < den.size(); ++j) {
            v = v - den[j] * c[k - j];
        }
        c[k] = v;
    }
    return c;
}

/// z^-t K1, K1 of degree xr.size() - 1 interpolating v(x_j) / x_j^t at the points x_j of `xr`
/// (Vandermonde system, full-pivot LU; the imaginary parts vanish for conjugate-closed points).
Polynomial interpolateAtRoots(const std::vector<cplx>& xr, int t,
                              const std::function<cplx(cplx)>& v) {
    const int nb = static_cast<int>(xr.size());
    Eigen::MatrixXcd vm(nb, nb);
    Eigen::VectorXcd rhs(nb);
    for (int j = 0; j < nb; ++j) {
        const cplx x = xr[static_cast<std::size_t>(j)];
        for (int c = 0; c < nb; ++c) {
            vm(j, c) = powi(x, c);
        }
        rhs(j) = v(x) / powi(x, t);
    }
    const Eigen::VectorXcd sol = vm.fullPivLu().solve(rhs);
    std::vector<double> c(static_cast<std::size_t>(t + nb), 0.0);
    for (int i = 0; i < nb; ++i) {
        c[static_cast<std::size_t>(t) + static_cast<std::size_t>(i)] = sol(i).real();
    }
    return Polynomial(c);
}

/// Exact forward deconvolution rest / b0 (b0[0] = 1): the quotient's rest.size() - deg b0
/// coefficients. The remainder is zero by construction of K (B0 divides A_alpha - K A_beta).
DdPoly deconvolve(const DdPoly& rest, const DdPoly& b0) {
    const std::size_t nb0 = b0.size() - 1;
    const std::size_t nq = rest.size() > nb0 ? rest.size() - nb0 : 0;
    DdPoly bq(nq);
    DdPoly work = rest;
    for (std::size_t i = 0; i < nq; ++i) {
        const Dd c = work[i];
        bq[i] = c;
        for (std::size_t j = 1; j <= nb0; ++j) {
            work[i + j] = work[i + j] - c * b0[j];
        }
    }
    return bq;
}

/// The band polynomials in double-double: A_alpha, A_beta and D~ = (A_alpha - A_beta)/(alpha -
/// beta), by the recursion D_k = f_alpha,k D_(k-1) + d_k A_beta,(k-1) (the telescoped product of
/// bandDifference, O(n^2) instead of O(n^3)), f_r,k = 1 - 2 r c_k z^-1 + r^2 z^-2 and
/// d_k = -2 c_k z^-1 + (alpha + beta) z^-2 with 2 r c_k and r^2 formed exactly.
struct DdBands {
    DdPoly aAlpha{Dd{1.0, 0.0}}, aBeta{Dd{1.0, 0.0}}, dTilde{Dd{}};
};

DdBands ddBands(const std::vector<double>& cosW, double alpha, double beta) {
    DdBands b;
    const std::size_t full = 2 * cosW.size() + 1;
    b.aAlpha.reserve(full);
    b.aBeta.reserve(full);
    b.dTilde.reserve(full);
    const Dd apb = twoSum(alpha, beta);
    const Dd a2 = twoProd(alpha, alpha), b2 = twoProd(beta, beta);
    for (double c : cosW) {
        const Dd ac = twoProd(alpha, c), bc = twoProd(beta, c);
        const Dd fa1{-2.0 * ac.hi, -2.0 * ac.lo}, fb1{-2.0 * bc.hi, -2.0 * bc.lo};
        const Dd d1{-2.0 * c, 0.0};
        // All three polynomials have s coefficients here; each grows by two. In place, from the
        // top coefficient down, so every old coefficient is read before it is overwritten (the
        // three products per band used to allocate, a fifth of a 10-band design). The sums run
        // in the order of the former full products, so every coefficient is the same.
        const std::size_t s = b.aBeta.size();
        for (DdPoly* p : {&b.aAlpha, &b.aBeta, &b.dTilde}) {
            p->resize(s + 2);
        }
        for (std::size_t k = s + 2; k-- > 0;) {
            const bool has1 = k >= 1 && k - 1 < s, has2 = k >= 2;
            // D_k = f_alpha,k D_(k-1) + d_k A_beta,(k-1), with the old A_beta.
            Dd d = b.dTilde[k];
            if (has1) {
                d = d + fa1 * b.dTilde[k - 1];
            }
            if (has2) {
                d = d + a2 * b.dTilde[k - 2];
            }
            Dd dv{};
            if (has1) {
                dv = dv + d1 * b.aBeta[k - 1];
            }
            if (has2) {
                dv = dv + apb * b.aBeta[k - 2];
            }
            b.dTilde[k] = d + dv;
            Dd va = b.aAlpha[k], vb = b.aBeta[k];
            if (has1) {
                va = va + fa1 * b.aAlpha[k - 1];
                vb = vb + fb1 * b.aBeta[k - 1];
            }
            if (has2) {
                va = va + a2 * b.aAlpha[k - 2];
                vb = vb + b2 * b.aBeta[k - 2];
            }
            b.aAlpha[k] = va;
            b.aBeta[k] = vb;
        }
    }
    return b;
}

/// p with its first s coefficients dropped.
DdPoly ddDrop(const DdPoly& p, std::size_t s) {
    return s >= p.size() ? DdPoly{} : DdPoly(p.begin() + static_cast<long>(s), p.end());
}

/// max_i |p_i| of a double-double polynomial, rounded.
double ddMaxAbs(const DdPoly& p) {
    double mx = 0.0;
    for (const Dd& v : p) {
        mx = std::max(mx, std::abs(v.hi + v.lo));
    }
    return mx;
}

/// max |coefficient of K A_beta + z^-m B0 B'_Q - A_alpha| / max |coefficient of A_alpha| for the
/// double coefficients K, B'_Q, in double-double: the true residual of what the design uses.
double ddResidual(const DdBands& b, const Polynomial& k, const Polynomial& b0, int m,
                  const Polynomial& bq) {
    DdPoly lhs = ddMul(toDd(k), b.aBeta);
    const DdPoly t = ddMul(toDd(b0), toDd(bq));
    lhs.resize(std::max({lhs.size(), t.size() + static_cast<std::size_t>(m), b.aAlpha.size()}));
    for (std::size_t i = 0; i < t.size(); ++i) {
        lhs[i + static_cast<std::size_t>(m)] = lhs[i + static_cast<std::size_t>(m)] + t[i];
    }
    for (std::size_t i = 0; i < b.aAlpha.size(); ++i) {
        lhs[i] = lhs[i] - b.aAlpha[i];
    }
    return ddMaxAbs(lhs) / ddMaxAbs(b.aAlpha);
}

}  // namespace

BandDiophantine BandDiophantine::solve(BandEquation eq) {
    BandDiophantine s;
    s.m_eq = std::move(eq);
    const BandEquation& e = s.m_eq;
    const int m = e.m;
    s.m_cosW.reserve(e.bandsRad.size());
    for (double w : e.bandsRad) {
        s.m_cosW.push_back(std::cos(w));
    }
    s.m_aAlpha = FactoredPoly::bandPolyFromCos(s.m_cosW, e.alpha);
    s.m_aBeta = FactoredPoly::bandPolyFromCos(s.m_cosW, e.beta);
    const FactoredPoly& aA = s.m_aAlpha;
    const FactoredPoly& aB = s.m_aBeta;
    const DdBands bands = ddBands(s.m_cosW, e.alpha, e.beta);
    const Dd ab = twoSum(e.alpha, -e.beta);
    const std::vector<cplx>& xr = e.b0XRoots;
    const int t = std::max(m, 1);
    DdPoly rest;  // (A_alpha - K A_beta) / z^-m, up to the factor scale
    if (m == 0) {
        Polynomial k1;
        if (!xr.empty()) {
            k1 =
                interpolateAtRoots(xr, t, [&](cplx x) { return aA.evalX(x) / aB.evalX(x) - e.k0; });
        }
        s.m_k = Polynomial{e.k0} + k1;
        const DdPoly k1b = ddMul(toDd(k1), bands.aBeta);
        rest = ddAxpy(twoSum(1.0, -e.k0), bands.aAlpha,
                      ddAxpy(Dd{e.k0, 0.0} * ab, bands.dTilde, ddAxpy(Dd{-1.0, 0.0}, k1b, {})));
        s.m_scale = 1.0;
    } else {
        DdPoly kT = seriesDivide(bands.dTilde, bands.aBeta, m);
        if (!xr.empty()) {
            const Polynomial kT0 = toDouble(kT);
            const Polynomial k1 = interpolateAtRoots(xr, t, [&](cplx x) {
                return bandDifferenceX(s.m_cosW, e.alpha, e.beta, x) / aB.evalX(x) - kT0.evalX(x);
            });
            kT = ddAxpy(Dd{1.0, 0.0}, toDd(k1), kT);
        }
        const DdPoly kA = ddAxpy(ab, kT, {Dd{1.0, 0.0}});
        s.m_k = toDouble(kA);
        s.m_kTilde = toDouble(kT);
        rest = ddDrop(ddAxpy(Dd{-1.0, 0.0}, ddMul(kT, bands.aBeta), bands.dTilde),
                      static_cast<std::size_t>(m));
        s.m_scale = ab.hi + ab.lo;
    }
    // B'_Q = rest / B0 (forward deconvolution; B0[0] = 1 and B0's zeros lie in the closed disk).
    const Polynomial b0 = e.b0.expand();
    const DdPoly bqT = deconvolve(rest, toDd(b0));
    s.m_bqScaled = toDouble(bqT).trim(1e-15);
    DdPoly bq = m == 0 ? bqT : ddAxpy(ab, bqT, {});
    bq.resize(s.m_bqScaled.size());
    s.m_bqPrime = toDouble(bq);
    s.m_residual = ddResidual(bands, s.m_k, b0, m, s.m_bqPrime);
    return s;
}

cplx BandDiophantine::scaledRemainderX(cplx x) const {
    if (m_eq.m == 0) {
        return m_aAlpha.evalX(x) - m_k.evalX(x) * m_aBeta.evalX(x);
    }
    return bandDifferenceX(m_cosW, m_eq.alpha, m_eq.beta, x) - m_kTilde.evalX(x) * m_aBeta.evalX(x);
}

DiophantineSolution solveDiophantineSylvester(const Polynomial& aIn, const Polynomial& bIn, int m,
                                              const Polynomial& cIn) {
    Polynomial a = aIn, b = bIn, c = cIn;
    a.trim();
    b.trim();
    c.trim();
    const int na = a.degree();
    const int dm = m + b.degree();  // degree of z^-m B
    const int nk = dm;              // K has dm coefficients (degree dm - 1)
    const int ny = na;              // Y has na coefficients (degree na - 1)
    const int neq = na + dm;        // coefficients z^0 .. z^-(na+dm-1)
    if (na < 0 || b.degree() < 0) {
        throw InputError("diophantine", "Diophantine equation: A and B must be nonzero");
    }
    if (c.degree() >= neq) {
        throw InputError("diophantine",
                         "Diophantine equation: deg C exceeds deg A + m + deg B - 1");
    }
    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(neq, nk + ny);
    for (int j = 0; j < nk; ++j) {
        for (int i = 0; i <= na; ++i) {
            s(i + j, j) = a[static_cast<std::size_t>(i)];
        }
    }
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i <= b.degree(); ++i) {
            s(m + i + j, nk + j) = b[static_cast<std::size_t>(i)];
        }
    }
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(neq);
    for (int i = 0; i <= c.degree(); ++i) {
        rhs(i) = c[static_cast<std::size_t>(i)];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(s);
    if (!lu.isInvertible()) {
        throw InputError("diophantine",
                         "Diophantine equation is singular: A and z^-m B share a root");
    }
    const Eigen::VectorXd sol = lu.solve(rhs);
    DiophantineSolution out;
    out.k = Polynomial(std::vector<double>(sol.data(), sol.data() + nk));
    out.y = Polynomial(std::vector<double>(sol.data() + nk, sol.data() + nk + ny));
    const Polynomial lhs = out.k * a + Polynomial::delay(m) * b * out.y - c;
    const double mc = c.maxAbsCoeff();
    out.residual = mc > 0 ? lhs.maxAbsCoeff() / mc : lhs.maxAbsCoeff();
    return out;
}

}  // namespace waterbed
