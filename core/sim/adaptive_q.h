#pragma once
/// @file
/// The Q filter of the adaptive loop, rebuilt from the adaptation parameters theta.
///
/// theta = [a_1 .. a_n] parameterizes the palindromic internal model of O eq. (10)/(37),
/// A(z^-1) = 1 + a_1 z^-1 + ... + a_n z^-n + ... + a_1 z^-(2n-1) + z^-2n. From it the Q of the
/// core's design settings is computed directly on coefficients (cheap enough for every sample):
/// - direct method (O eq. 11, Y eq. 11): K = the first m terms of the power series of
///   A(alpha z^-1)/A(beta z^-1) (the minimum-order solution), B_Q = (A_alpha - K A_beta)/z^-m;
/// - multi-Q (O eq. 13): Q = [(A_alpha - A_beta)/z^-1 / A_alpha]^m;
/// - detuning Q~ = g Q (Y Prop. 5), fixed zeros B0 (Y eq. 15) and the eta cascade (Y eq. 17).
/// Designs with more than kMaxFastFixedZeros fixed zeros go through the core's QDesign from the
/// frequencies read off theta.

#include <complex>
#include <string>
#include <vector>

#include "core/design.h"

namespace waterbed::sim {

/// Coefficients of the palindromic A(z^-1) (length 2n+1) from theta (O eq. 10).
std::vector<double> internalModel(const std::vector<double>& theta);

/// theta from frequencies in rad/sample: expansion of the left side of O eq. (37).
std::vector<double> thetaFromFrequencies(const std::vector<double>& wRad);

/// Roots of the degree-n polynomial p(x) = prod_i (x - 2 cos w_i) equivalent to A(z^-1) under
/// x = z + z^-1 (A = z^-n p(z + z^-1)). A has all its roots on the unit circle exactly when
/// every root of p is real and in [-2, 2]; then w_i = acos(x_i / 2) (the angles of O eq. 37).
/// `warm` (may be empty) holds the previous roots to start the iteration from.
std::vector<std::complex<double>> chebyshevRoots(const std::vector<double>& theta,
                                                 const std::vector<std::complex<double>>& warm);

/// Result of reading frequencies off theta and projecting it onto the admissible set.
struct ThetaCheck {
    bool valid = true;          ///< theta was already admissible (no projection needed)
    std::vector<double> wRad;   ///< ascending frequencies in [wMin, wMax]
    std::vector<double> theta;  ///< admissible theta (== input when valid)
};

/// Admissible: every root of A on the unit circle with angle in [wMin, wMax] (so every Q built
/// from it has its poles at radius alpha < 1). Otherwise the Chebyshev roots are projected
/// (imaginary parts dropped, real parts clamped to [2 cos wMax, 2 cos wMin]) and theta is
/// re-expanded from the projected frequencies.
ThetaCheck checkTheta(const std::vector<double>& theta, double wMin, double wMax,
                      std::vector<std::complex<double>>& warmRoots);

/// Allocation- and trigonometry-free form of checkTheta for the per-sample loop, with the bounds
/// given as xLo = 2 cos(wMax), xHi = 2 cos(wMin). `warm` (n entries) receives the projected
/// Chebyshev roots x_i = 2 cos(w_i) (descending, i.e. ascending frequency); `thetaOut` (n) the
/// admissible theta. n <= 16. Returns whether theta was admissible.
bool checkThetaInPlace(const double* theta, int n, double xLo, double xHi,
                       std::complex<double>* warm, bool warmValid, double* thetaOut);

/// Q as a cascade of identical-denominator stages: Q = prod_s num_s / den (direct: one stage;
/// multi-Q: m stages, g folded into the first).
struct QCoeffs {
    std::vector<std::vector<double>> num;  ///< per stage, ascending in z^-1
    std::vector<double> den;               ///< A(alpha z^-1) (or the general design's den)
    int stages() const { return static_cast<int>(num.size()); }
};

/// Q in modal (parallel) form: each stage num_s / A_alpha of a QCoeffs as
///   FIR_s(z^-1) + sum_i [ c_si / (1 - p_i z^-1) + conj(c_si) / (1 - conj(p_i) z^-1) ],
/// with the poles p_i = alpha e^{j w_i} taken from the identified frequencies (factored, never
/// from the expanded A_alpha). Realized as one complex first-order recursion per pole pair,
/// s_i(k) = p_i s_i(k-1) + v(k), output sum_i 2 Re(c_si s_i(k)) + FIR_s v: when the coefficients
/// change every sample, a change of p_i disturbs the output through 1/(1 - alpha) only, where the
/// direct form of the expanded 2n-th order Q amplifies it by |1/A_alpha| (~1e5 at 18/40/90 Hz,
/// 2500 Hz, alpha 0.98; measured: 44 % instead of 99.8 % reduction with sensor noise).
struct ModalQ {
    std::vector<std::complex<double>> pole;                  ///< p_i, i = 0..n-1
    std::vector<std::vector<std::complex<double>>> residue;  ///< [stage][i]
    std::vector<std::vector<double>> fir;  ///< [stage] polynomial part in z^-1 (may be empty)
    int stages() const { return static_cast<int>(residue.size()); }
};

/// Storage for modalForm() for `q`'s shape and order n.
ModalQ modalShape(const QCoeffs& q, int n);

/// The modal form of `q` (a fast-path Q whose stages share den = A(theta, alpha z^-1)) with the
/// poles alpha e^{j w_i}, w_i = acos(x_i / 2), x_i = 2 cos(w_i) the Chebyshev roots of theta
/// (Paa::chebyshevRoot). Returns false, leaving `out` unusable, when two poles are closer than
/// 1e-9 (the partial fractions do not exist).
bool modalForm(const QCoeffs& q, const double* x, int n, double alpha, ModalQ& out);

/// Designs with at most this many fixed zeros (order of B0) take the structured coefficient
/// path; beyond it the core's QDesign is used (and the simulator rebuilds Q at an interval).
constexpr int kMaxFastFixedZeros = 8;

/// True if QBuilder / computeQ() use the structured coefficient path for this design: every
/// valid design except fixed zeros of total order > kMaxFastFixedZeros.
bool fastPathApplies(const DesignSpec& spec);

/// Rebuilds Q from theta for one design, without allocation once constructed. Everything that
/// does not depend on theta (the roots of B0 and the inverse of their Vandermonde matrix) is
/// computed once, so a design with fixed zeros costs about what one without does:
/// - direct: K = K_s + z^-t K_1 (Y eq. 13-15), K_s the first m terms of A_alpha/A_beta
///   (K_s = k0 for m = 0), t = max(m, 1), and K_1 (degree n_B0 - 1) interpolating
///   (A_alpha/A_beta - K_s)/x^t at the roots x_j of B0, so that B0 divides A_alpha - K A_beta;
///   Q_0 = B0 B'_Q / A_alpha with z^-m B0 B'_Q = A_alpha - K A_beta;
/// - multi-Q: m stages (A_alpha - A_beta)/z^-1 / A_alpha (O eq. 13);
/// - Q = g Q_0 (Y Prop. 5), times (A_alpha - eta A)/A_alpha with eta (Y eq. 17) as one more stage.
class QBuilder {
public:
    /// @pre spec valid (validate()), n >= 1, fastPathApplies(spec).
    QBuilder(const DesignSpec& spec, int n);
    QBuilder() = default;
    /// Storage of the right shape for build().
    QCoeffs shape() const;
    /// Q of an admissible theta into `out` (from shape()). Returns false, leaving `out`
    /// unchanged, if theta gives no Q (a band on a fixed zero: A_beta(x_j) = 0).
    bool build(const double* theta, QCoeffs& out);
    /// Storage for buildModal().
    ModalQ modalShape() const;
    /// Q of an admissible theta in modal form, `x` = its Chebyshev roots 2 cos(w_i). Without
    /// fixed zeros the residues come straight from the factored forms, e.g. for the direct
    /// method c_i = -g p_i^m K(x_p) A_beta(x_p) / [(1 - conj(p_i) x_p) prod_{j != i}
    /// A_alpha,j(x_p)] at x_p = 1/p_i (Q = g z^m (1 - K A_beta / A_alpha), Y eq. 12), with no
    /// expanded B_Q; with fixed zeros through build() and modalForm(). Returns false, leaving
    /// `out` unusable, where build() or modalForm() would.
    bool buildModal(const double* theta, const double* x, ModalQ& out);
    /// The smallest distance between two poles of the last buildModal() (between p_i and p_j,
    /// or p_i and its conjugate), 0 if it failed on coinciding poles. Partial fractions of
    /// poles closer than ~(1 - alpha) cancel each other, and a time-varying modal form is then
    /// no longer accurate (see SimContext).
    double poleSeparation() const { return m_poleSep; }

private:
    DesignSpec m_spec;
    int m_n = 0, m_nb0 = 0, m_t = 1;
    std::vector<std::complex<double>> m_xr;    // roots of B0 in x = z^-1
    std::vector<std::complex<double>> m_vinv;  // inverse Vandermonde [row * nb0 + col]
    std::vector<std::complex<double>> m_xt;    // x_j^t
    std::vector<std::complex<double>> m_rhs;
    std::vector<double> m_aA, m_aB, m_c, m_k, m_r;
    std::vector<double> m_alphaPow, m_betaPow;
    double m_invAlpha = 1.0;
    double m_poleSep = 0.0;                         // alpha^i, beta^i, i = 0 .. max(2n + 1, m)
    QCoeffs m_qTmp;                                 // fixed zeros: B_Q for modalForm()
    std::vector<std::complex<double>> m_den, m_xp;  // per pole: residue denominator, 1 / p_i
};

/// `next` with its numerator and denominator factors re-paired and re-ordered like `previous`
/// (each position takes the unused factor nearest to the one it had, coefficients normalized),
/// the same transfer function (the same factors, permuted). For a cascade whose coefficients are
/// replaced while it runs (the adaptive DOB on the target): a design's pairing of zeros with poles
/// can flip between two nearly equal designs (measured: the 1000 and 1300 Hz pole pairs of a
/// two-band Q at alpha 0.9995 swapped sections at a 0.001 Hz change of the estimates), and a
/// section state kept across such a swap belongs to another filter (a burst to 2.5x the
/// baseline). Sections counts differing: `next` unchanged.
Sos matchSections(const Sos& next, const Sos& previous);

/// Q from an admissible theta with the design settings of `spec` (alpha, beta, m, g, method, k0,
/// eta, fixed zeros; spec.bandsHz is ignored). `wRad` are the frequencies of theta (used only by
/// the general path). @throws InputError if the design is invalid for these frequencies.
QCoeffs computeQ(const std::vector<double>& theta, const std::vector<double>& wRad,
                 const DesignSpec& spec);

}  // namespace waterbed::sim
