#include "core/factored.h"

#include <array>
#include <cmath>

#include "core/errors.h"

namespace waterbed {

namespace {

/// gain * prod_f f(x), each factor of degree <= 2 by its closed form c0 + x (c1 + c2 x) with real
/// coefficients; `Mul` the complex product.
template <class Mul>
cplx factoredValue(const FactoredPoly& p, cplx x, Mul mul) {
    cplx v = p.gain;
    for (const auto& f : p.factors) {
        const std::vector<double>& c = f.coeffs();
        if (c.size() == 3) {
            const cplx t(c[1] + c[2] * x.real(), c[2] * x.imag());
            v = mul(v, c[0] + mul(x, t));
        } else if (c.size() == 2) {
            v = mul(v, cplx(c[0] + c[1] * x.real(), c[1] * x.imag()));
        } else {
            v = mul(v, f.evalX(x));
        }
    }
    return v;
}

}  // namespace

cplx FactoredPoly::evalX(cplx x) const {
    // Factors of degree <= 2 (nearly all of them) by their closed form with real coefficients:
    // the generic complex Horner loop was a fifth of evaluating the responses on a grid (plant,
    // controller and inverse at every point). The products are the textbook ones; where that
    // gives a NaN (an infinite operand or an overflow, where std::complex's C99 recovery would
    // have answered an infinity) the value is recomputed with std::complex's products, so the
    // result is exactly std::complex's in every case.
    const cplx v = factoredValue(*this, x, mulFast);
    if (!std::isnan(v.real()) && !std::isnan(v.imag())) {
        return v;
    }
    return factoredValue(*this, x, [](cplx a, cplx b) { return a * b; });
}

cplx FactoredPoly::derivX(cplx x) const {
    // Product rule: (prod f_i)' = sum_i f_i' prod_{j != i} f_j, without dividing by f_i.
    cplx value = 1.0, deriv = 0.0;
    for (const auto& f : factors) {
        cplx fv = f.evalX(x);
        cplx fd = 0.0;
        for (std::size_t k = f.size(); k-- > 1;) {
            fd = fd * x + static_cast<double>(k) * f[k];
        }
        deriv = deriv * fv + value * fd;
        value *= fv;
    }
    return gain * deriv;
}

Polynomial FactoredPoly::expand() const {
    Polynomial p{gain};
    for (const auto& f : factors) {
        p = p * f;
    }
    return p.trim();
}

std::vector<cplx> FactoredPoly::zRoots() const {
    std::vector<cplx> r;
    for (const auto& f : factors) {
        auto fr = f.zRoots();
        r.insert(r.end(), fr.begin(), fr.end());
    }
    return r;
}

int FactoredPoly::degree() const {
    int d = 0;
    for (const auto& f : factors) {
        d += std::max(0, f.degree());
    }
    return d;
}

FactoredPoly FactoredPoly::bandPoly(const std::vector<double>& w, double r) {
    std::vector<double> cosW;
    cosW.reserve(w.size());
    for (double wi : w) {
        cosW.push_back(std::cos(wi));
    }
    return bandPolyFromCos(cosW, r);
}

FactoredPoly FactoredPoly::bandPolyFromCos(const std::vector<double>& cosW, double r) {
    FactoredPoly p;
    p.factors.reserve(cosW.size());
    for (double c : cosW) {
        p.factors.push_back(Polynomial{1.0, -2.0 * r * c, r * r});
    }
    return p;
}

FactoredPoly FactoredPoly::fromZRoots(const std::vector<cplx>& roots, double gain) {
    FactoredPoly p;
    p.gain = gain;
    std::vector<bool> used(roots.size(), false);
    std::vector<double> reals;
    for (std::size_t i = 0; i < roots.size(); ++i) {
        if (used[i]) {
            continue;
        }
        used[i] = true;
        const cplx z = roots[i];
        if (z.imag() == 0.0) {
            // A root at z = 0 is the factor 1 in z^-1 (its z^-1 belongs to the relative degree).
            if (z.real() != 0.0) {
                p.factors.push_back(Polynomial{1.0, -z.real()});
            }
            continue;
        }
        for (std::size_t j = i + 1; j < roots.size(); ++j) {
            if (!used[j] &&
                std::abs(roots[j] - std::conj(z)) <= 1e-12 * std::max(1.0, std::abs(z))) {
                used[j] = true;
                break;
            }
        }
        p.factors.push_back(Polynomial{1.0, -2.0 * z.real(), std::norm(z)});
    }
    return p;
}

Polynomial bandDifference(const std::vector<double>& cosW, double r1, double r2) {
    Polynomial sum;
    for (std::size_t i = 0; i < cosW.size(); ++i) {
        Polynomial t{0.0, -2.0 * cosW[i], r1 + r2};
        for (std::size_t j = 0; j < cosW.size(); ++j) {
            if (j == i) {
                continue;
            }
            const double r = j < i ? r1 : r2;
            t = t * Polynomial{1.0, -2.0 * r * cosW[j], r * r};
        }
        sum = sum + t;
    }
    return sum;
}

cplx bandDifferenceX(const std::vector<double>& cosW, double r1, double r2, cplx x) {
    const std::size_t n = cosW.size();
    // The suffix products on the stack for every design the core allows (root refinement calls
    // this thousands of times per design; a heap vector per call cost a tenth of the design time).
    constexpr std::size_t kStack = 32;
    std::array<cplx, kStack + 1> onStack;
    std::vector<cplx> onHeap;
    cplx* suffix = onStack.data();
    if (n > kStack) {
        onHeap.resize(n + 1);
        suffix = onHeap.data();
    }
    suffix[n] = 1.0;
    for (std::size_t j = n; j-- > 0;) {
        suffix[j] = suffix[j + 1] * (1.0 - 2.0 * r2 * cosW[j] * x + r2 * r2 * x * x);
    }
    cplx prefix = 1.0, sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sum += prefix * (-2.0 * cosW[i] * x + (r1 + r2) * x * x) * suffix[i + 1];
        prefix *= 1.0 - 2.0 * r1 * cosW[i] * x + r1 * r1 * x * x;
    }
    return sum;
}

namespace {

void requireFiniteAll(const std::vector<double>& v, const std::string& field) {
    for (std::size_t i = 0; i < v.size(); ++i) {
        requireFinite(field + "[" + std::to_string(i) + "]", v[i]);
    }
}

}  // namespace

TransferFunction TransferFunction::fromX(const std::vector<double>& num,
                                         const std::vector<double>& den, const std::string& field,
                                         bool allowZero) {
    requireFiniteAll(num, field + ".num");
    requireFiniteAll(den, field + ".den");
    Polynomial n(num), d(den);
    n.trim();
    d.trim();
    if (d.degree() < 0) {
        throw InputError(field + ".den",
                         field + ".den is zero: a transfer function needs a nonzero denominator");
    }
    if (n.degree() < 0 && !allowZero) {
        throw InputError(field + ".num",
                         field + ".num is zero: the transfer function would be identically zero");
    }
    if (n.degree() < 0) {
        n = Polynomial{0.0};
    }
    if (d[0] == 0.0) {
        throw InputError(
            field + ".den",
            field +
                ".den[0] (the z^0 coefficient) must be nonzero: the system would not be causal");
    }
    // Normalize so that den[0] = 1.
    const double s = 1.0 / d[0];
    TransferFunction tf;
    tf.num.gain = s;
    tf.num.factors.push_back(n);
    tf.den.factors.push_back(s * d);
    return tf;
}

TransferFunction TransferFunction::fromZ(const std::vector<double>& num,
                                         const std::vector<double>& den, const std::string& field,
                                         bool allowZero) {
    requireFiniteAll(num, field + ".num");
    requireFiniteAll(den, field + ".den");
    // Strip leading zeros of the descending forms.
    auto strip = [](std::vector<double> v) {
        std::size_t i = 0;
        while (i < v.size() && v[i] == 0.0) {
            ++i;
        }
        return std::vector<double>(v.begin() + static_cast<long>(i), v.end());
    };
    std::vector<double> n = strip(num), d = strip(den);
    if (d.empty()) {
        throw InputError(field + ".den",
                         field + ".den is zero: a transfer function needs a nonzero denominator");
    }
    if (n.empty() && !allowZero) {
        throw InputError(field + ".num",
                         field + ".num is zero: the transfer function would be identically zero");
    }
    if (n.empty()) {
        return fromX({0.0}, d, field, true);
    }
    if (n.size() > d.size()) {
        throw InputError(field + ".num",
                         field + " is improper (numerator degree " + std::to_string(n.size() - 1) +
                             " > denominator degree " + std::to_string(d.size() - 1) +
                             "): it would not be causal");
    }
    // b(z)/a(z) with deg a = na, deg b = nb: = z^-(na-nb) * (b0 + b1 z^-1 ...)/(a0 + a1 z^-1 ...).
    std::vector<double> nx(d.size() - n.size(), 0.0);
    nx.insert(nx.end(), n.begin(), n.end());
    return fromX(nx, d, field, allowZero);
}

TransferFunction TransferFunction::fromZpk(const std::vector<cplx>& zeros,
                                           const std::vector<cplx>& poles, double k,
                                           const std::string& field) {
    requireFinite(field + ".k", k);
    if (k == 0.0) {
        throw InputError(field + ".k", field + ".k must be nonzero");
    }
    for (std::size_t i = 0; i < zeros.size(); ++i) {
        requireFinite(field + ".zeros[" + std::to_string(i) + "]", zeros[i].real());
        requireFinite(field + ".zeros[" + std::to_string(i) + "]", zeros[i].imag());
    }
    for (std::size_t i = 0; i < poles.size(); ++i) {
        requireFinite(field + ".poles[" + std::to_string(i) + "]", poles[i].real());
        requireFinite(field + ".poles[" + std::to_string(i) + "]", poles[i].imag());
    }
    if (zeros.size() > poles.size()) {
        throw InputError(field + ".zeros",
                         field + " has more zeros than poles: it would not be causal");
    }
    auto conjClosed = [&](const std::vector<cplx>& r, const char* what) {
        for (const auto& z : r) {
            if (z.imag() == 0.0) {
                continue;
            }
            bool found = false;
            for (const auto& w : r) {
                found = found || std::abs(w - std::conj(z)) <= 1e-12 * std::max(1.0, std::abs(z));
            }
            if (!found) {
                throw InputError(
                    field + "." + what,
                    field + "." + what + ": complex roots must come in conjugate pairs");
            }
        }
    };
    conjClosed(zeros, "zeros");
    conjClosed(poles, "poles");
    // k prod(z - z_i)/prod(z - p_j) = k z^-(np - nz) prod(1 - z_i x)/prod(1 - p_j x).
    // Poles at z = 0 become trivial factors; zeros at z = 0 add z factors (handled by the delay).
    TransferFunction tf;
    tf.num = FactoredPoly::fromZRoots(zeros, k);
    tf.den = FactoredPoly::fromZRoots(poles, 1.0);
    const std::size_t delay = poles.size() - zeros.size();
    if (delay > 0) {
        tf.num.factors.insert(tf.num.factors.begin(), Polynomial::delay(static_cast<int>(delay)));
    }
    return tf;
}

int TransferFunction::relativeDegree() const {
    auto leadingZeros = [](const FactoredPoly& p) {
        const Polynomial e = p.expand();
        int i = 0;
        while (i < static_cast<int>(e.size()) && e[static_cast<std::size_t>(i)] == 0.0) {
            ++i;
        }
        return i;
    };
    return leadingZeros(num) - leadingZeros(den);
}

}  // namespace waterbed
