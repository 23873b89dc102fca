#include "core/waterbed_metrics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/decibel.h"
#include "core/quadrature.h"

namespace waterbed {

namespace {

constexpr double kPi = std::numbers::pi;
/// Log-spaced points of the peak search (plus 51 around every band, bandRefinedGrid): 2000 put
/// neighbours 0.6 % apart, and the golden-section refinement between them finds the maximum;
/// 4000 doubled the cost of designMetrics for the same peaks (issue 16).
constexpr int kPeakGridPoints = 2000;

/// sin and cos of w_i / 2 for every band: ln|A_1| below without a libm call per band.
struct HalfAngles {
    std::vector<double> s, c;
};

HalfAngles halfAngles(const std::vector<double>& bandsRad) {
    HalfAngles h;
    for (double w : bandsRad) {
        h.s.push_back(std::sin(0.5 * w));
        h.c.push_back(std::cos(0.5 * w));
    }
    return h;
}

/// ln|A_1(e^{jw})| = sum_i ln|2 (cos w - cos w_i)| = sum_i ln|4 sin((w - w_i)/2) sin((w + w_i)/2)|:
/// the log singularities of ln|1 - z^-m Q| at the bands when beta = 1 and g = 1 (A_1 = A_beta is
/// then a factor of 1 - z^-m Q in every method: Y eq. 12, O eq. 14, Y eq. 17). The sines come
/// from angle addition on sin/cos(w/2) and sin/cos(w_i/2), so cos w - cos w_i never cancels to 0
/// near Nyquist (a band at fs/2 - 1e-7 Hz); a factor that is exactly 0 (w on a band) counts as
/// 1e-300, as ln|1 - z^-m Q| does.
double lnA1(const HalfAngles& h, double w) {
    const double sw = std::sin(0.5 * w), cw = std::cos(0.5 * w);
    double p = 1.0, sum = 0.0;
    for (std::size_t i = 0; i < h.s.size(); ++i) {
        const double s1 = sw * h.c[i] - cw * h.s[i];  // sin((w - w_i)/2)
        const double s2 = sw * h.c[i] + cw * h.s[i];  // sin((w + w_i)/2)
        p *= std::max(std::abs(4.0 * s1 * s2), 1e-300);
        if (p < 1e-200 || p > 1e200) {  // keep the product in range
            sum += std::log(p);
            p = 1.0;
        }
    }
    return sum + std::log(p);
}

/// ln|1 - z^-m Q| - ln|A_1| of the direct design with beta = 1, g = 1 and no eta:
/// ln|K(e^{-jw})| - ln|A_alpha(e^{jw})| (Y eq. 12: 1 - z^-m Q = K A_1 / A_alpha), each band factor
/// of A_alpha as |1 - alpha e^{jt}|^2 = (1 - alpha)^2 + 4 alpha sin^2(t/2) at t = w -+ w_i. Real
/// arithmetic on the same half-angle sines as lnA1, a fifth of the cost of oneMinusZmQ.
double lnRestDirect(const QDesign& q, const HalfAngles& h, double w) {
    const double sw = std::sin(0.5 * w), cw = std::cos(0.5 * w);
    const double a = q.spec().alpha, oa2 = (1.0 - a) * (1.0 - a);
    double p = 1.0, sum = 0.0;
    for (std::size_t i = 0; i < h.s.size(); ++i) {
        const double s1 = sw * h.c[i] - cw * h.s[i];
        const double s2 = sw * h.c[i] + cw * h.s[i];
        p *= (oa2 + 4.0 * a * s1 * s1) * (oa2 + 4.0 * a * s2 * s2);
        if (p < 1e-200 || p > 1e200) {
            sum += std::log(p);
            p = 1.0;
        }
    }
    const double k = std::abs(q.k().evalX(cplx(cw * cw - sw * sw, -2.0 * sw * cw)));
    return (k > 0 ? std::log(k) : std::log(1e-300)) - 0.5 * (sum + std::log(p));
}

/// Numeric side of Y Corollary 4: integral_0^pi ln|1 - e^{-jmw} Q| dw, with break points at the
/// (log-singular) bands. With beta = 1 and g = 1 the singular part ln|A_1| is subtracted: its
/// integral over [0, pi] is exactly 0 (Jensen's formula for 1 - 2 cos(w_i) x + x^2, whose zeros
/// lie on the unit circle; the integrand is even in w), and the rest is smooth, so the adaptive
/// quadrature needs a few hundred nodes per band instead of bisecting 45 times towards every
/// band (issue 16: that was most of designMetrics' time).
double bodeIntegralNumeric(const QDesign& q) {
    std::vector<double> brk{0.0};
    for (double w : q.bandsRad()) {
        brk.push_back(w);
    }
    brk.push_back(kPi);
    std::sort(brk.begin(), brk.end());
    const bool singular = q.spec().beta == 1.0 && q.spec().g == 1.0;
    const HalfAngles half = halfAngles(q.bandsRad());
    const bool direct = singular && q.spec().method == Method::Direct && !q.spec().eta;
    auto lnOm = [&q, &half, singular, direct](double w) {
        if (direct) {
            return lnRestDirect(q, half, w);
        }
        const double v = q.oneMinusZmQAbs(w);
        const double l = v > 0 ? std::log(v) : std::log(1e-300);
        return singular ? l - lnA1(half, w) : l;
    };
    double total = 0;
    for (std::size_t i = 0; i + 1 < brk.size(); ++i) {
        if (brk[i + 1] - brk[i] <= 0) {
            continue;
        }
        total += integrateAdaptive(lnOm, brk[i], brk[i + 1], 1e-12, 4000);
    }
    return total;
}

/// The zero of f between a and b (f(a) = fa and f(b) = fb of opposite signs) by the Illinois
/// variant of regula falsi: superlinear, about 8 evaluations to full precision where the
/// bisection it replaces took 50 per stop-band edge (issue 16). Falls back to the midpoint when
/// the secant leaves the bracket; returns the end with the smaller |f| once the bracket is a few
/// ulps wide.
double crossing(const std::function<double(double)>& f, double a, double fa, double b, double fb) {
    int side = 0;
    for (int i = 0; i < 100 && fa != 0.0 && fb != 0.0; ++i) {
        double c = (a * fb - b * fa) / (fb - fa);
        if (!(c > std::min(a, b) && c < std::max(a, b))) {
            c = 0.5 * (a + b);
        }
        if (c == a || c == b || std::abs(b - a) <= 4e-16 * std::abs(c)) {
            break;
        }
        const double fc = f(c);
        if ((fc < 0) == (fa < 0)) {
            a = c;
            fa = fc;
            fb *= side == -1 ? 0.5 : 1.0;
            side = -1;
        } else {
            b = c;
            fb = fc;
            fa *= side == 1 ? 0.5 : 1.0;
            side = 1;
        }
    }
    return std::abs(fa) <= std::abs(fb) ? a : b;
}

/// -3 dB stop bands: contiguous regions of the grid below 1/sqrt(2), edges by bisection.
/// `mag` holds |1 - z^-m Q| on `grid` (evaluated once for the peak and the stop bands).
std::vector<StopBand> stopBands(const QDesign& q, const std::vector<double>& grid,
                                const std::vector<double>& mag) {
    const double fs = q.spec().fs;
    auto omMag = [&q](double w) { return q.oneMinusZmQAbs(w); };
    const double thr = std::sqrt(0.5);
    auto edge = [&](std::size_t i) {  // mag[i - 1] and mag[i] on opposite sides of thr
        return crossing([&](double w) { return omMag(w) - thr; }, grid[i - 1], mag[i - 1] - thr,
                        grid[i], mag[i] - thr);
    };
    std::vector<StopBand> out;
    bool in = false;
    double lo = 0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const bool below = mag[i] < thr;
        if (below && !in) {
            lo = i == 0 ? grid[0] : edge(i);
            in = true;
        } else if (!below && in) {
            out.push_back({toHz(lo, fs), toHz(edge(i), fs)});
            in = false;
        }
    }
    if (in) {
        out.push_back({toHz(lo, fs), toHz(kPi, fs)});
    }
    return out;
}

/// Y Corollary 6 (eq. 16): an unstable zero z_u of Q bounds ||1 - z^-m Q|| from below by
/// prod_i |z_u conj(gamma_i) - 1| / |z_u - gamma_i| over the unstable zeros gamma_i of
/// 1 - z^-m Q. Sets hasUnstableQZero and corollary6Bound (1 when Q has no unstable zero).
void corollary6(const QDesign& q, WaterbedMetrics& mt) {
    for (const cplx& zu : q.qSos().zeros()) {
        if (std::abs(zu) <= 1.0 + 1e-12) {
            continue;
        }
        mt.hasUnstableQZero = true;
        double b = 1;
        for (const cplx& p : mt.unstableZerosOneMinus) {
            b *= std::abs(zu * std::conj(p) - 1.0) / std::abs(zu - p);
        }
        mt.corollary6Bound = std::max(mt.corollary6Bound, b);
    }
}

/// peakOnGrid(grid, f, fs) for values mag[i] = f(grid[i]) already computed: the best grid point
/// (the first largest finite value) with its two neighbours is the grid peakOnGrid refines on.
Peak peakOfValues(const std::vector<double>& grid, const std::vector<double>& mag,
                  const std::function<double(double)>& f, double fs) {
    std::size_t best = 0;
    double bv = -1;
    for (std::size_t i = 0; i < mag.size(); ++i) {
        if (std::isfinite(mag[i]) && mag[i] > bv) {
            bv = mag[i];
            best = i;
        }
    }
    const std::size_t lo = best == 0 ? 0 : best - 1, hi = std::min(best + 1, grid.size() - 1);
    return peakOnGrid(std::vector<double>(grid.begin() + static_cast<long>(lo),
                                          grid.begin() + static_cast<long>(hi) + 1),
                      f, fs);
}

}  // namespace

WaterbedMetrics designMetrics(const QDesign& q) {
    WaterbedMetrics mt;
    const double fs = q.spec().fs;
    // DC belongs to the search: for low bands |1 - z^-m Q| often peaks exactly there.
    auto grid = bandRefinedGrid(q.bandsRad(), q.spec().alpha, 1e-5, kPeakGridPoints, true);
    grid.insert(grid.begin(), 0.0);
    auto omMag = [&q](double w) { return q.oneMinusZmQAbs(w); };
    std::vector<double> mag(grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
        mag[i] = omMag(grid[i]);
    }
    mt.peakAmplification = peakOfValues(grid, mag, omMag, fs);

    // Bode integral, Y Corollary 4.
    mt.bodeNumeric = bodeIntegralNumeric(q);
    double sumLn = 0;
    for (const cplx& z : q.oneMinusZmQZeros()) {
        if (std::abs(z) > 1.0 + 1e-12) {
            mt.unstableZerosOneMinus.push_back(z);
            sumLn += std::log(std::abs(z));
        }
    }
    // sigma + 1 = 1 / (1 - z^-m Q)|_{z = inf}.
    mt.bodeTheory = kPi * (sumLn + std::log(std::abs(q.oneMinusZmQAtInfinity())));

    for (double w : q.bandsRad()) {
        mt.bandAttenuationDb.push_back(toDb(omMag(w)));
    }
    mt.stopbands = stopBands(q, grid, mag);
    mt.qMaxPoleRadius = maxAbs(q.qSos().poles());
    mt.qStable = mt.qMaxPoleRadius < 1.0;
    corollary6(q, mt);
    return mt;
}

}  // namespace waterbed
