#pragma once
/// @file
/// Polynomials in the delay operator x = z^-1.
///
/// Coefficient convention, used everywhere in Waterbed: ascending powers of z^-1,
/// `p[0] + p[1] z^-1 + p[2] z^-2 + ...`.

#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace waterbed {

using cplx = std::complex<double>;

/// a / b without the overflow/NaN bookkeeping of the C99 complex division (__divdc3), which
/// dominates frequency-response loops; the operands here are finite and far from overflow.
inline cplx divFast(cplx a, cplx b) {
    // One division and two products (within 1.5 ulps of the two quotients): divisions are the
    // slowest instruction of the response loops.
    const double inv = 1.0 / (b.real() * b.real() + b.imag() * b.imag());
    return {(a.real() * b.real() + a.imag() * b.imag()) * inv,
            (a.imag() * b.real() - a.real() * b.imag()) * inv};
}

/// a * b as the textbook product, without the C99 recovery of infinities that std::complex runs
/// when the result is NaN + jNaN: for operands known to be finite, where the caller checks the
/// result's range anyway (a product of overflowing factors comes out inf or NaN here, never a
/// wrong finite value).
inline cplx mulFast(cplx a, cplx b) {
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

/// |v| as sqrt(norm v) where norm v is a normal double, std::abs (hypot, which scales against
/// overflow and underflow) elsewhere: in the tuner's peak and band searches hypot was an eighth
/// of the time. Within the normal range the two differ by at most an ulp or two.
inline double absFast(cplx v) {
    const double n = v.real() * v.real() + v.imag() * v.imag();
    return n > 1e-300 && n < 1e300 ? std::sqrt(n) : std::abs(v);
}

/// arg v, as std::arg, to within 1e-15 absolute (an ulp or two of pi; tests/core/polynomial_test
/// measures it against the long-double atan2) and with atan's relative accuracy within atan(1/32)
/// of the positive real axis, at a fraction of glibc's atan2 (its rounding-mode save and restore
/// and correctly-rounded fallback were a fifth of evaluating the responses on a grid).
///
/// t = min(|re|, |im|) / max(|re|, |im|) in [0, 1] is split at the nearest c = k / 16:
/// atan t = atan c + atan u with u = (t - c) / (1 + t c), |u| <= 1/32, and atan u from its
/// series to u^11 (truncation below u^13 / 13 < 3e-21). Octant and quadrant by reflection.
/// Zero, non-finite and operands beyond 1e+-30 (outside single precision's range) go to std::arg.
inline double argFast(cplx v) {
    // atan(k / 16), k = 0..16, the nearest doubles (tests/core/polynomial_test.cpp checks them
    // against the long-double atan).
    static constexpr double kAtan16[17] = {
        0.0,
        0.06241880999595735,
        0.12435499454676144,
        0.18534794999569476,
        0.24497866312686414,
        0.30288486837497142,
        0.35877067027057225,
        0.41241044159738732,
        0.46364760900080609,
        0.51238946031073773,
        0.55859931534356244,
        0.60228734613496415,
        0.64350110879328437,
        0.68231655487474807,
        0.71882999962162453,
        0.75315128096219441,
        0.78539816339744828,
    };
    constexpr double kPi = std::numbers::pi, kHalfPi = std::numbers::pi / 2;
    const double ax = std::abs(v.real()), ay = std::abs(v.imag());
    const bool steep = ay > ax;
    const double hi = steep ? ay : ax, lo = steep ? ax : ay;
    if (!(hi > 1e-30 && hi < 1e30)) {  // also NaN and infinity; keeps lo and hi floats below
        return std::arg(v);
    }
    // k = round(16 t), as (floor(32 t) + 1) / 2; it needs t only to well within 1/32, so a
    // single-precision quotient (faster than a double one) does, leaving |u| <= 1/32 + 1e-7.
    const int k =
        (static_cast<int>(32.0f * (static_cast<float>(lo) / static_cast<float>(hi))) + 1) >> 1;
    const double c = k * 0.0625;
    const double u = (lo - c * hi) / (hi + c * lo);
    const double u2 = u * u;
    const double atanU =
        u +
        u * u2 * (-1.0 / 3 + u2 * (1.0 / 5 + u2 * (-1.0 / 7 + u2 * (1.0 / 9 + u2 * (-1.0 / 11)))));
    double r = kAtan16[k] + atanU;
    if (steep) {
        r = kHalfPi - r;
    }
    if (v.real() < 0.0) {
        r = kPi - r;
    }
    return std::copysign(r, v.imag());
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
    /// zRoots() of a polynomial of degree <= 2 without allocating (the sections of a design are
    /// paired and checked by their roots, two per factor): the same values, `n` of them.
    /// @pre size() <= 3
    struct SmallRoots {
        std::array<cplx, 2> z{};
        std::size_t n = 0;
        const cplx* begin() const { return z.data(); }
        const cplx* end() const { return z.data() + n; }
        bool empty() const { return n == 0; }
    };
    SmallRoots smallZRoots() const;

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

/// v^k by binary powering, k >= 0 (std::pow on complex goes through exp and log).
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
