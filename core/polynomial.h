#pragma once
/// @file
/// Polynomials in the delay operator x = z^-1.
///
/// Coefficient convention, used everywhere in Waterbed: ascending powers of z^-1,
/// `p[0] + p[1] z^-1 + p[2] z^-2 + ...`.

#include <cmath>
#include <complex>
#include <vector>

namespace waterbed {

using cplx = std::complex<double>;

/// a / b without the overflow/NaN bookkeeping of the C99 complex division (__divdc3), which
/// dominates frequency-response loops; the operands here are finite and far from overflow.
inline cplx divFast(cplx a, cplx b) {
    const double d = b.real() * b.real() + b.imag() * b.imag();
    return {(a.real() * b.real() + a.imag() * b.imag()) / d,
            (a.imag() * b.real() - a.real() * b.imag()) / d};
}

/// |v| as sqrt(norm v) where norm v is a normal double, std::abs (hypot, which scales against
/// overflow and underflow) elsewhere: in the tuner's peak and band searches hypot was an eighth
/// of the time. Within the normal range the two differ by at most an ulp or two.
inline double absFast(cplx v) {
    const double n = v.real() * v.real() + v.imag() * v.imag();
    return n > 1e-300 && n < 1e300 ? std::sqrt(n) : std::abs(v);
}

/// A real polynomial in z^-1 with ascending coefficients.
class Polynomial {
public:
    Polynomial() = default;
    Polynomial(std::initializer_list<double> c) : m_c(c) {}
    explicit Polynomial(std::vector<double> c) : m_c(std::move(c)) {}

    /// The polynomial z^-k.
    static Polynomial delay(int k);

    const std::vector<double>& coeffs() const { return m_c; }
    std::vector<double>& coeffs() { return m_c; }
    std::size_t size() const { return m_c.size(); }
    bool empty() const { return m_c.empty(); }
    double operator[](std::size_t i) const { return i < m_c.size() ? m_c[i] : 0.0; }
    /// Degree in z^-1 after trailing zeros; -1 for the zero polynomial.
    int degree() const;

    /// Value at x = z^-1 (Horner). Fine for low orders; use factored forms near the unit circle.
    cplx evalX(cplx x) const;
    /// Value at z = e^{jw}, i.e. x = e^{-jw}.
    cplx evalW(double w) const { return evalX(std::polar(1.0, -w)); }

    /// max_i |p_i| (0 for the empty polynomial).
    double maxAbsCoeff() const;

    /// Drops trailing coefficients whose magnitude is <= tol * max|coefficient|.
    Polynomial& trim(double tol = 0.0);

    /// Roots in the z-plane of p(z^-1) = 0, i.e. the zeros of z^d p(z^-1).
    /// Leading zero coefficients (factors z^-1) contribute no finite root and are skipped.
    std::vector<cplx> zRoots() const;

    friend Polynomial operator*(const Polynomial& a, const Polynomial& b);
    friend Polynomial operator+(const Polynomial& a, const Polynomial& b);
    friend Polynomial operator-(const Polynomial& a, const Polynomial& b);
    friend Polynomial operator*(double s, const Polynomial& a);
    friend bool operator==(const Polynomial& a, const Polynomial& b) = default;

private:
    std::vector<double> m_c;
};

/// p divided by z^-s: the first s coefficients are dropped (the caller knows they vanish); all of
/// them if p has fewer.
Polynomial dropLeading(const Polynomial& p, int s);

/// v^k by repeated multiplication, k >= 0 (std::pow on complex goes through exp and log).
cplx powi(cplx v, int k);

/// Real polynomial with the given z-plane roots (complex roots must come in conjugate pairs),
/// scaled so that its constant coefficient is `gain`: gain * prod(1 - r_i z^-1).
Polynomial polyFromZRoots(const std::vector<cplx>& roots, double gain = 1.0);

/// Roots of the polynomial with complex coefficients c[0] + c[1] x + ... in the variable x.
/// Companion-matrix eigenvalues (Eigen). Trailing zeros must be removed by the caller.
std::vector<cplx> complexPolyRootsX(const std::vector<cplx>& c);

/// max_i |r_i|, 0 for an empty set.
double maxAbs(const std::vector<cplx>& r);

}  // namespace waterbed
