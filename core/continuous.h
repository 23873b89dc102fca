#pragma once
/// @file
/// Continuous-time transfer functions G(s) and their discrete equivalents at a sample rate fs:
/// the zero-order hold (exact), Tustin (optionally prewarped) and matched pole-zero mapping.
///
/// Numerics (docs/project-format.md, "Continuous-time models"):
/// - Everything is computed in normalized time s' = s T (T = 1/fs). Coefficients of a mechanical
///   model in rad/s span 10^20 and more (1/(m s^2) with resonances at kHz); in s' every root
///   below Nyquist has |s'| <= pi and the coefficients are O(1).
/// - Polynomials given by coefficients are factored once (roots of the scaled polynomial, from a
///   balanced companion matrix); everything after that works on the factors.
/// - ZOH: the factors are realized as a cascade of first- and second-order sections (a block
///   triangular state-space model), balanced by a diagonal similarity (powers of 2, Parlett and
///   Reinsch), and exp([A B; 0 0]) is taken by Eigen's scaling-and-squaring Pade (Higham 2005).
///   The discrete poles are exp(p_i T), computed from the continuous poles directly (the
///   eigenvalues of a repeated pole's Jordan block would be accurate to sqrt(eps) only); the
///   numerator is the convolution of the discrete denominator with the Markov parameters
///   D, C Bd, C Ad Bd, ..., which is G_d(z) = C (zI - Ad)^-1 Bd + D times det(zI - Ad) without
///   ever forming the characteristic polynomial of A - B C (scipy's ss2tf does).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/factored.h"

namespace waterbed {

/// A continuous-time transfer function k prod(s - z_i) / prod(s - p_i), s in rad/s. Complex
/// roots come in conjugate pairs; proper: zeros.size() <= poles.size().
struct SZpk {
    std::vector<cplx> zeros, poles;
    double k = 1.0;
};

enum class DiscretizeMethod {
    Zoh,      ///< exact zero-order-hold equivalent (scipy cont2discrete 'zoh', MATLAB c2d 'zoh')
    Tustin,   ///< bilinear s = c (z - 1)/(z + 1), c = 2 fs or prewarped
    Matched,  ///< z = exp(s T) for poles and finite zeros; zeros at infinity to z = -1 but one
};

/// How form "s" is turned into a discrete transfer function at the project's fs.
struct Discretization {
    DiscretizeMethod method = DiscretizeMethod::Zoh;
    /// Tustin only: the frequency (Hz, (0, fs/2)) at which the map is exact,
    /// c = w0 / tan(w0 T / 2); absent: c = 2 fs.
    std::optional<double> prewarpHz;
    friend bool operator==(const Discretization&, const Discretization&) = default;
};

/// The continuous transfer function num(s)/den(s), coefficients in descending powers of s
/// (`[b0, b1, ...]` is b0 s^n + b1 s^(n-1) + ...), factored. Leading zero coefficients are
/// dropped; trailing zero coefficients are exact roots at s = 0. The roots are found from the
/// polynomials scaled to s' = s/fs (balanced companion matrix).
/// @throws InputError naming `field` ("plant.num", "plant.den"): non-finite or empty
/// coefficients, a zero denominator, an improper G (deg num > deg den), a zero numerator unless
/// `allowZero` (then the result has k = 0 and no roots).
SZpk sZpkFromCoefficients(const std::vector<double>& num, const std::vector<double>& den, double fs,
                          const std::string& field, bool allowZero = false);

/// Checks a zeros/poles/k model: finite values, conjugate pairs, proper, k != 0 (k = 0 only with
/// `allowZero`). @throws InputError naming `field` ("plant.zeros[1]", "plant.k", ...)
void validateSZpk(const SZpk& g, const std::string& field, bool allowZero = false);

/// A discretized transfer function and what the user should know about it (a root above fs/2
/// is aliased by every method).
struct Discretized {
    TransferFunction tf;
    std::vector<std::string> warnings;
};

/// The discrete equivalent of `g` at `fs` (factored, ascending in z^-1 as everywhere).
/// ZOH: relative degree 1 for a strictly proper g (0 if proper). Tustin: relative degree 0,
/// the zeros at infinity go to z = -1. Matched: poles and finite zeros map by z = exp(s T); of
/// the zeros at infinity one stays at infinity (one sample of delay, relative degree 1) and the
/// others go to z = -1; the gain is matched at s = 0 (after the roots at the origin, which map
/// to z = 1, are taken out: G ~ K0 s^q and G_d ~ K0 ((z - 1)/T)^q).
/// A zero k gives the zero transfer function.
/// @pre validateSZpk(g) passed, fs > 0 and finite.
/// @throws InputError naming `field`: `prewarpHz` outside (0, fs/2) or given for a method other
/// than Tustin ("field.discretize.prewarpHz"), a root that Tustin maps to infinity (s = c), a
/// nonzero root that matched maps onto z = 1 (|Im s T| a multiple of 2 pi).
Discretized discretize(const SZpk& g, double fs, const Discretization& d, const std::string& field);

/// The value of g at s (for tests and display).
cplx evalS(const SZpk& g, cplx s);

namespace detail {

/// A state-space model x' = A x + B u, y = C x + D u (single input, single output).
struct StateSpace {
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    Eigen::RowVectorXd c;
    double d = 0.0;
};

/// The realization the ZOH exponentiates: g in normalized time (s' = s T), factored into first-
/// and second-order sections (controllable canonical form each, the gain spread evenly over
/// them), connected in series, then balanced. Exposed for the conditioning tests.
/// @pre validateSZpk(g) passed, g.k != 0.
StateSpace zohRealization(const SZpk& g, double fs);

/// Diagonal similarity scaling by powers of 2 (the scaling step of LAPACK's dgebal, Parlett and
/// Reinsch) of [A B; C 0], the last row and column fixed: A <- S^-1 A S, B <- S^-1 B, C <- C S,
/// until every state's row and column norms are within a factor 2 of each other. Returns S.
Eigen::VectorXd balance(StateSpace& ss);

}  // namespace detail

}  // namespace waterbed
