#pragma once
/// @file
/// The polynomial Diophantine equation of the Q design,
///
///     K(z^-1) A_beta(z^-1) + z^-m B0(z^-1) B'_Q(z^-1) = A_alpha(z^-1)
///
/// (Y eq. 11 and 15; O eq. 11 is the case beta = 1, B0 = 1), with the band polynomials
/// A_r = prod_i (1 - 2 r cos(w_i) z^-1 + r^2 z^-2). Two solvers: BandDiophantine, the structured
/// one the design uses (docs/numerics.md), and solveDiophantineSylvester, the general dense one
/// kept as its test oracle.

#include <vector>

#include "core/factored.h"
#include "core/polynomial.h"

namespace waterbed {

/// The data of the band Diophantine equation.
struct BandEquation {
    std::vector<double> bandsRad;  ///< w_i, distinct, in (0, pi)
    double alpha = 0.99;           ///< radius of A_alpha, (0, 1)
    double beta = 1.0;             ///< radius of A_beta, (alpha, 1]
    int m = 2;                     ///< delay of the estimate, >= 0
    double k0 = 1.0;               ///< the constant K of m = 0 (Y eq. 11, Remark 2), (0, 1]
    /// B0: exact factors with constant term 1 and zeros in the closed unit disk; no factors
    /// means B0 = 1.
    FactoredPoly b0;
    /// The roots of B0 in x = z^-1: distinct, and none a root of A_beta (coprimeness, Y sec. 3.2).
    std::vector<cplx> b0XRoots;
};

/// Minimum-order solution of the band Diophantine equation (Y eq. 13, and after Corollary 6 with
/// fixed zeros), computed without a Sylvester matrix:
///
/// 1. Modulo z^-m the equation reads K A_beta = A_alpha, so for m >= 1 the first m coefficients of
///    K are the power series of A_alpha/A_beta. With A_alpha - A_beta = (alpha - beta) D~
///    (bandDifference), K = 1 + (alpha - beta) K~ with K~ the series of D~/A_beta: the small
///    factor alpha - beta never comes out of a subtraction, so O eq. (12) and Y eq. (14) are exact
///    to the last digit. For m = 0, K = k0 (Y eq. 11).
/// 2. With fixed zeros, K gains z^-t K1 (t = max(m, 1)), K1 of degree n_B0 - 1 interpolating
///    (A_alpha/A_beta - K)/x^t at the roots of B0, so that B0 divides A_alpha - K A_beta.
/// 3. B'_Q = (A_alpha - K A_beta)/(z^-m B0), by exact forward deconvolution of the remainder
///    (alpha - beta)(D~ - K~ A_beta) (m >= 1) or (1 - k0) A_alpha + k0 (alpha - beta) D~ - K1
///    A_beta (m = 0).
///
/// deg K = m + n_B0 - 1 (or n_B0 - 1 for m = 0), deg B'_Q = 2n - 1.
///
/// Steps 1 and 3 run in double-double arithmetic (about 32 digits) on A_alpha, A_beta and D~
/// built factor by factor (DdBands): the expanded A_beta of 24 bands has coefficients up to 1e13,
/// and the series and the remainder cancel that much, so in double K lost up to 6 digits at
/// m = 20 (issue 16). The results are rounded to double once.
class BandDiophantine {
public:
    /// @pre `eq` as documented in BandEquation (validate(const DesignSpec&) checks it for a
    /// design). Does not throw.
    static BandDiophantine solve(BandEquation eq);

    const BandEquation& equation() const { return m_eq; }
    /// K(z^-1).
    const Polynomial& k() const { return m_k; }
    /// B'_Q(z^-1) = scale() * bqScaled() (each rounded once from the double-double solution).
    const Polynomial& bqPrime() const { return m_bqPrime; }
    /// B'_Q / scale(), trailing coefficients below 1e-15 relative trimmed. Its roots are computed
    /// from this form (the exact scale stays out of the root finding).
    const Polynomial& bqScaled() const { return m_bqScaled; }
    /// alpha - beta for m >= 1, 1 for m = 0.
    double scale() const { return m_scale; }
    /// max |coefficient of K A_beta + z^-m B0 B'_Q - A_alpha| / max |coefficient of A_alpha| for
    /// the double coefficients of K and B'_Q, evaluated in double-double arithmetic (the true
    /// residual of what the design uses, not the rounding of its evaluation).
    double residual() const { return m_residual; }
    /// (A_alpha - K A_beta)(x) / scale() = x^m B0(x) bqScaled(x) at x = z^-1, evaluated from the
    /// band factors (and D~ from its factors), never from the expanded remainder: accurate
    /// where the expanded form cancels, so the zeros of B'_Q can be polished on it.
    cplx scaledRemainderX(cplx x) const;

private:
    BandEquation m_eq;
    std::vector<double> m_cosW;
    FactoredPoly m_aAlpha, m_aBeta;
    Polynomial m_k, m_kTilde, m_bqPrime, m_bqScaled;
    double m_scale = 1.0;
    double m_residual = 0.0;
};

/// Solution of the general equation K A + z^-m B Y = C by the dense solver.
struct DiophantineSolution {
    Polynomial k;     ///< degree m + deg(B) - 1 (minimum order, Y eq. 13 and after Corollary 6)
    Polynomial y;     ///< degree deg(C) - m - deg(B) (= 2n - 1 when deg C = deg A = 2n)
    double residual;  ///< max|K A + z^-m B Y - C| / max|C|
};

/// Minimum-order solution from the Sylvester matrix (Eigen, full-pivot LU) on expanded
/// coefficients. General and simple: the independent oracle for BandDiophantine in the tests,
/// accurate for low orders only (the Sylvester matrix of clustered roots is ill-conditioned).
/// @pre a[0] != 0, b[0] != 0, deg C <= deg A + m + deg B - 1, A and z^-m B coprime.
/// @throws InputError if the system is singular (A and z^-m B share a root).
DiophantineSolution solveDiophantineSylvester(const Polynomial& a, const Polynomial& b, int m,
                                              const Polynomial& c);

}  // namespace waterbed
