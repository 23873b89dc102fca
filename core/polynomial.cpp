#include "core/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace waterbed {

Polynomial Polynomial::delay(int k) {
    std::vector<double> c(static_cast<std::size_t>(k) + 1, 0.0);
    c.back() = 1.0;
    return Polynomial(std::move(c));
}

int Polynomial::degree() const {
    for (int i = static_cast<int>(m_c.size()) - 1; i >= 0; --i) {
        if (m_c[static_cast<std::size_t>(i)] != 0.0) {
            return i;
        }
    }
    return -1;
}

cplx Polynomial::evalX(cplx x) const {
    if (m_c.empty()) {
        return 0.0;
    }
    // Horner from the leading coefficient (the first step 0 * x + c_n was a complex product).
    auto it = m_c.rbegin();
    cplx acc = *it;
    for (++it; it != m_c.rend(); ++it) {
        acc = acc * x + *it;
    }
    return acc;
}

double Polynomial::maxAbsCoeff() const {
    double mx = 0.0;
    for (double v : m_c) {
        mx = std::max(mx, std::abs(v));
    }
    return mx;
}

Polynomial& Polynomial::trim(double tol) {
    const double mx = maxAbsCoeff();
    while (!m_c.empty() && std::abs(m_c.back()) <= tol * mx) {
        m_c.pop_back();
    }
    return *this;
}

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
    if (a.empty() || b.empty()) {
        return {};
    }
    std::vector<double> c(a.size() + b.size() - 1, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j) {
            c[i + j] += a.m_c[i] * b.m_c[j];
        }
    }
    return Polynomial(std::move(c));
}

Polynomial operator+(const Polynomial& a, const Polynomial& b) {
    std::vector<double> c(std::max(a.size(), b.size()), 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
        c[i] = a[i] + b[i];
    }
    return Polynomial(std::move(c));
}

Polynomial operator-(const Polynomial& a, const Polynomial& b) {
    return a + (-1.0) * b;
}

Polynomial operator*(double s, const Polynomial& a) {
    std::vector<double> c = a.m_c;
    for (double& v : c) {
        v *= s;
    }
    return Polynomial(std::move(c));
}

std::vector<cplx> complexPolyRootsX(const std::vector<cplx>& c) {
    // Roots in x of c0 + c1 x + ... + cn x^n via the companion matrix of the monic polynomial.
    const int n = static_cast<int>(c.size()) - 1;
    if (n < 1) {
        return {};
    }
    if (n == 1) {
        return {-c[0] / c[1]};
    }
    Eigen::MatrixXcd comp = Eigen::MatrixXcd::Zero(n, n);
    for (int i = 1; i < n; ++i) {
        comp(i, i - 1) = 1.0;
    }
    for (int i = 0; i < n; ++i) {
        comp(i, n - 1) = -c[static_cast<std::size_t>(i)] / c.back();
    }
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(comp, false);
    std::vector<cplx> r(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        r[static_cast<std::size_t>(i)] = es.eigenvalues()[i];
    }
    return r;
}

namespace {

/// The z-roots of a + b z^-1 + c z^-2 (a, c != 0), i.e. of a z^2 + b z + c, in closed form:
/// exact conjugates for real coefficients.
std::array<cplx, 2> quadraticZRoots(double a, double b, double c) {
    const double disc = b * b - 4 * a * c;
    if (disc < 0) {
        const cplx r(-b / (2 * a), std::sqrt(-disc) / (2 * std::abs(a)));
        return {r, std::conj(r)};
    }
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) {
        return {0.0, 0.0};
    }
    return {q / a, c / q};
}

}  // namespace

Polynomial::SmallRoots Polynomial::smallZRoots() const {
    SmallRoots r;
    if (m_c.size() == 3 && m_c[0] != 0.0 && m_c[2] != 0.0) {
        r.z = quadraticZRoots(m_c[0], m_c[1], m_c[2]);
        r.n = 2;
        return r;
    }
    const std::vector<cplx> v = zRoots();
    if (v.size() > r.z.size()) {
        throw std::invalid_argument("Polynomial::smallZRoots: degree above 2");
    }
    for (const cplx& z : v) {
        r.z[r.n++] = z;
    }
    return r;
}

std::vector<cplx> Polynomial::zRoots() const {
    // p(z^-1) = sum p_k z^-k = z^-d sum p_k z^(d-k): the z-roots are the roots of the polynomial
    // whose descending coefficients are p_0..p_d, i.e. ascending coefficients p_d..p_0 in z.
    if (m_c.size() == 3 && m_c[0] != 0.0 && m_c[2] != 0.0) {
        // The second-order factors of every design, without the copies below (a design asks
        // for the roots of each of its sections' factors).
        const std::array<cplx, 2> q = quadraticZRoots(m_c[0], m_c[1], m_c[2]);
        return {q[0], q[1]};
    }
    Polynomial p = *this;
    p.trim();
    std::size_t lead = 0;
    while (lead < p.size() && p.coeffs()[lead] == 0.0) {
        ++lead;
    }
    std::vector<cplx> asc;
    for (std::size_t i = p.size(); i-- > lead;) {
        asc.push_back(p.coeffs()[i]);
    }
    if (asc.size() < 2) {
        return {};
    }
    if (asc.size() == 3) {
        const std::array<cplx, 2> q = quadraticZRoots(asc[2].real(), asc[1].real(), asc[0].real());
        return {q[0], q[1]};
    }
    auto r = complexPolyRootsX(asc);
    // Clean up conjugate symmetry: snap nearly-real roots of a real polynomial to the axis.
    for (auto& z : r) {
        if (std::abs(z.imag()) <= 1e-14 * std::max(1.0, std::abs(z))) {
            z = z.real();
        }
    }
    return r;
}

Polynomial dropLeading(const Polynomial& p, int s) {
    std::vector<double> c(p.coeffs().begin() + std::min<long>(s, static_cast<long>(p.size())),
                          p.coeffs().end());
    return Polynomial(std::move(c));
}

cplx powi(cplx v, int k) {
    // Binary powering: ceil(log2 k) squarings and at most as many products, each a rounding of
    // ~eps relative, the same error order (k eps) as k successive products.
    cplx r = 1.0;
    for (; k > 0; k >>= 1) {
        if (k & 1) {
            r *= v;
        }
        if (k > 1) {
            v *= v;
        }
    }
    return r;
}

Polynomial polyFromZRoots(const std::vector<cplx>& roots, double gain) {
    std::vector<cplx> c{1.0};
    for (const cplx& r : roots) {
        std::vector<cplx> n(c.size() + 1, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            n[i] += c[i];
            n[i + 1] -= r * c[i];
        }
        c = std::move(n);
    }
    std::vector<double> out(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        out[i] = gain * c[i].real();
    }
    return Polynomial(std::move(out));
}

double maxAbs(const std::vector<cplx>& r) {
    double m = 0.0;
    for (const auto& z : r) {
        m = std::max(m, std::abs(z));
    }
    return m;
}

}  // namespace waterbed
