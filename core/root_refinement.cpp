#include "core/root_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace waterbed {

std::vector<cplx> refineZRoots(std::vector<cplx> z, const std::function<cplx(cplx)>& nOfX,
                               bool realPoly) {
    const std::size_t d = z.size();
    if (d == 0) {
        return z;
    }
    auto g = [&](cplx zz) {
        cplx p = 1.0;
        for (std::size_t i = 0; i < d; ++i) {
            p *= zz;
        }
        return p * nOfX(1.0 / zz);
    };
    // Unusable starts are replaced by distinct points: two equal starts would stall Aberth's
    // correction (1 / (z_k - z_j) is infinite) and leave both where they are.
    for (std::size_t k = 0; k < d; ++k) {
        cplx& zz = z[k];
        if (!std::isfinite(zz.real()) || !std::isfinite(zz.imag()) || std::abs(zz) < 1e-12) {
            zz = std::polar(1e-3, 0.5 + static_cast<double>(k));
        }
    }
    std::vector<bool> done(d, false);
    for (int it = 0; it < 200; ++it) {
        bool all = true;
        for (std::size_t k = 0; k < d; ++k) {
            if (done[k]) {
                continue;
            }
            const cplx gz = g(z[k]);
            if (gz == 0.0) {
                done[k] = true;
                continue;
            }
            const double h = 1e-7 * std::max(std::abs(z[k]), 1e-3);
            const cplx dg = (g(z[k] + h) - g(z[k] - h)) / (2.0 * h);
            const cplx ratio = gz / dg;
            cplx sum = 0.0;
            for (std::size_t j = 0; j < d; ++j) {
                if (j != k) {
                    sum += 1.0 / (z[k] - z[j]);
                }
            }
            cplx step = ratio / (1.0 - ratio * sum);
            if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) {
                step = ratio;
            }
            if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) {
                done[k] = true;
                continue;
            }
            z[k] -= step;
            if (std::abs(step) <= 1e-15 * std::abs(z[k])) {
                done[k] = true;
            }
            all = all && done[k];
        }
        if (all) {
            break;
        }
    }
    if (realPoly) {
        // Exact conjugate symmetry: snap near-real roots to the axis.
        for (auto& zz : z) {
            if (std::abs(zz.imag()) <= 1e-13 * std::max(1.0, std::abs(zz))) {
                zz = zz.real();
            }
        }
    }
    return z;
}

namespace {

/// g(z) / g'(z) of g(z) = sum_j a_j z^(d-j) (a = p's coefficients, a_0 = p_0 leads), and the
/// relative rounding bound of g(z): Horner in z for |z| <= 1, in x = 1/z otherwise
/// (g = z^d P(x), g' = z^(d-1) (d P(x) - x P'(x))).
struct NewtonStep {
    cplx ratio;
    double noise;  ///< eps * sum_j |a_j| |z|^(d-j) / |g(z)|
};

NewtonStep newtonStep(const std::vector<double>& a, cplx z) {
    const std::size_t d = a.size() - 1;
    constexpr double eps = std::numeric_limits<double>::epsilon();
    // |.| as sqrt(norm): std::abs on complex calls hypot, a fifth of the design time.
    if (std::norm(z) <= 1.0) {
        cplx b = a[0], db = 0.0;
        double s = std::abs(a[0]);
        const double az = std::sqrt(std::norm(z));
        for (std::size_t j = 1; j <= d; ++j) {
            db = db * z + b;
            b = b * z + a[j];
            s = s * az + std::abs(a[j]);
        }
        return {divFast(b, db), eps * s / std::sqrt(std::norm(b))};
    }
    const cplx x = std::conj(z) / std::norm(z);
    const double ax = std::sqrt(std::norm(x));
    cplx pv = a[d], dp = 0.0;
    double s = std::abs(a[d]);
    for (std::size_t j = d; j-- > 0;) {
        dp = dp * x + pv;
        pv = pv * x + a[j];
        s = s * ax + std::abs(a[j]);
    }
    const cplx den = static_cast<double>(d) * pv - x * dp;
    return {divFast(z * pv, den), eps * s / std::sqrt(std::norm(pv))};
}

}  // namespace

CoefficientRoots aberthZRoots(const Polynomial& pIn, const std::vector<cplx>& starts) {
    Polynomial p = pIn;
    p.trim();
    const std::vector<double>& a = p.coeffs();
    const std::size_t d = a.size() - 1;
    CoefficientRoots out;
    const double radius = std::pow(std::abs(a[d] / a[0]), 1.0 / static_cast<double>(d));
    std::vector<cplx>& z = out.roots;
    if (starts.size() == d) {
        z = starts;
    } else {
        for (std::size_t k = 0; k < d; ++k) {
            z.push_back(std::polar(radius, (2.0 * std::numbers::pi * static_cast<double>(k) + 0.4) /
                                               static_cast<double>(d)));
        }
    }
    std::vector<bool> done(d, false);
    std::vector<double> cond(d, 0.0);
    bool all = false;
    int it = 0;
    for (; it < 100 && !all; ++it) {
        all = true;
        for (std::size_t k = 0; k < d; ++k) {
            if (done[k]) {
                continue;
            }
            const NewtonStep n = newtonStep(a, z[k]);
            // sum_j 1 / (z_k - z_j) as conj times one reciprocal of the norm: the library's
            // complex division (with its overflow checks) was most of the time, and two real
            // divisions per pair still a third of it.
            double sr = 0.0, si = 0.0;
            for (std::size_t j = 0; j < d; ++j) {
                if (j != k) {
                    const double dr = z[k].real() - z[j].real(), di = z[k].imag() - z[j].imag();
                    const double inv = 1.0 / (dr * dr + di * di);
                    sr += dr * inv;
                    si -= di * inv;
                }
            }
            const cplx sum(sr, si);
            const cplx step = divFast(n.ratio, 1.0 - n.ratio * sum);
            z[k] -= step;
            // Converged: the step is at the rounding level, or |g| is below its rounding bound.
            done[k] = std::norm(step) <= 1.6e-31 * std::norm(z[k]) || n.noise >= 1.0;
            // Relative root error ~ (rounding of g) / (|z| |g'|) = noise |g / (z g')|, from this
            // last evaluation: the step after it is at the rounding level, so evaluating again at
            // the final root (a further sweep's worth of Horner) changes nothing that matters.
            cond[k] = absFast(n.ratio) / absFast(z[k]) * n.noise;
            all = all && done[k];
        }
    }
    out.iterations = it;
    out.conditionError = 0.0;
    for (std::size_t k = 0; k < d; ++k) {
        if (!done[k] || !std::isfinite(z[k].real()) || !std::isfinite(z[k].imag())) {
            out.conditionError = std::numeric_limits<double>::infinity();
            continue;
        }
        out.conditionError = std::max(out.conditionError, cond[k]);
        if (std::abs(z[k].imag()) <= 1e-13 * absFast(z[k])) {
            z[k] = z[k].real();
        }
    }
    return out;
}

}  // namespace waterbed
