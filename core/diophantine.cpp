#include "core/diophantine.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/errors.h"

namespace waterbed {

namespace {

/// Truncated power series (m terms) of num/den for polynomials with den[0] = 1.
std::vector<double> seriesDivide(const Polynomial& num, const Polynomial& den, int m) {
    std::vector<double> c(static_cast<std::size_t>(m), 0.0);
    for (int k = 0; k < m; ++k) {
        double v = num[static_cast<std::size_t>(k)];
        for (int j = 1; j <= k; ++j) {
            v -= den[static_cast<std::size_t>(j)] * c[static_cast<std::size_t>(k - j)];
        }
        c[static_cast<std::size_t>(k)] = v / den[0];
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
Polynomial deconvolve(const Polynomial& rest, const Polynomial& b0) {
    const int nb0 = b0.degree();
    const int nq = static_cast<int>(rest.size()) - nb0;
    std::vector<double> bq(static_cast<std::size_t>(std::max(nq, 0)), 0.0);
    std::vector<double> work = rest.coeffs();
    for (int i = 0; i < nq; ++i) {
        const double c = work[static_cast<std::size_t>(i)];
        bq[static_cast<std::size_t>(i)] = c;
        for (int j = 0; j <= nb0; ++j) {
            work[static_cast<std::size_t>(i) + static_cast<std::size_t>(j)] -=
                c * b0[static_cast<std::size_t>(j)];
        }
    }
    return Polynomial(bq);
}

}  // namespace

BandDiophantine BandDiophantine::solve(BandEquation eq) {
    BandDiophantine s;
    s.m_eq = std::move(eq);
    const BandEquation& e = s.m_eq;
    const int m = e.m;
    for (double w : e.bandsRad) {
        s.m_cosW.push_back(std::cos(w));
    }
    s.m_aAlpha = FactoredPoly::bandPoly(e.bandsRad, e.alpha);
    s.m_aBeta = FactoredPoly::bandPoly(e.bandsRad, e.beta);
    const FactoredPoly& aA = s.m_aAlpha;
    const FactoredPoly& aB = s.m_aBeta;
    const Polynomial aAlphaX = aA.expand();
    const Polynomial aBetaX = aB.expand();
    const double ab = e.alpha - e.beta;
    const Polynomial dT = bandDifference(s.m_cosW, e.alpha, e.beta);
    const std::vector<cplx>& xr = e.b0XRoots;
    const int t = std::max(m, 1);
    Polynomial rest;  // (A_alpha - K A_beta) / z^-m, up to the factor scale
    if (m == 0) {
        Polynomial k{e.k0};
        if (!xr.empty()) {
            k = k +
                interpolateAtRoots(xr, t, [&](cplx x) { return aA.evalX(x) / aB.evalX(x) - e.k0; });
        }
        s.m_k = k;
        rest = (1.0 - e.k0) * aAlphaX + (e.k0 * ab) * dT - (k - Polynomial{e.k0}) * aBetaX;
        s.m_scale = 1.0;
    } else {
        Polynomial kT(seriesDivide(dT, aBetaX, m));
        if (!xr.empty()) {
            kT = kT + interpolateAtRoots(xr, t, [&](cplx x) {
                     return bandDifferenceX(s.m_cosW, e.alpha, e.beta, x) / aB.evalX(x) -
                            kT.evalX(x);
                 });
        }
        s.m_k = Polynomial{1.0} + ab * kT;
        s.m_kTilde = kT;
        rest = dropLeading(dT - kT * aBetaX, m);
        s.m_scale = ab;
    }
    // B'_Q = rest / B0 (forward deconvolution; B0[0] = 1 and B0's zeros lie in the closed disk).
    const Polynomial b0 = e.b0.expand();
    s.m_bqScaled = deconvolve(rest, b0).trim(1e-15);
    s.m_bqPrime = s.m_scale * s.m_bqScaled;
    const Polynomial lhs = s.m_k * aBetaX + Polynomial::delay(m) * b0 * s.m_bqPrime - aAlphaX;
    s.m_residual = lhs.maxAbsCoeff() / aAlphaX.maxAbsCoeff();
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
