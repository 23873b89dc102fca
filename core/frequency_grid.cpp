#include "core/frequency_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

namespace waterbed {

namespace {

constexpr double kPi = std::numbers::pi;

/// Golden-section refinement of a maximum of f bracketed by [a, b].
std::pair<double, double> refineMax(const std::function<double(double)>& f, double a, double b) {
    const double gr = (std::sqrt(5.0) - 1) / 2;
    double c = b - gr * (b - a), d = a + gr * (b - a);
    double fc = f(c), fd = f(d);
    for (int i = 0; i < 80 && b - a > 1e-14 * std::max(1.0, b); ++i) {
        if (fc > fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            fd = f(d);
        }
    }
    const double x = 0.5 * (a + b);
    return {x, f(x)};
}

}  // namespace

std::vector<double> frequencyGrid(const LoopModel& loop, const GridOptions& opt) {
    const double fLow = opt.fLowHz > 0 ? opt.fLowHz : loop.fs * 1e-4;
    auto w = bandRefinedGrid(loop.q.bandsRad(), loop.q.spec().alpha, toRad(fLow, loop.fs),
                             std::max(opt.points, 2), opt.refineBands);
    for (double& v : w) {
        v = toHz(v, loop.fs);
    }
    return w;
}

std::vector<double> bandRefinedGrid(const std::vector<double>& bandsRad, double alpha, double wLow,
                                    int points, bool refine) {
    std::vector<double> w;
    w.reserve(static_cast<std::size_t>(points) + bandsRad.size() * 60);
    const double l0 = std::log(wLow), l1 = std::log(kPi);
    for (int i = 0; i < points; ++i) {
        w.push_back(std::exp(l0 + (l1 - l0) * i / (points - 1)));
    }
    w.back() = kPi;
    if (refine) {
        // The log-spaced part is ascending; the band points are sorted on their own and merged
        // in (a sort of the whole grid was a third of building it).
        const double h = std::max(1.0 - alpha, 1e-12);
        std::array<double, 25> offsets;
        for (std::size_t i = 0; i < offsets.size(); ++i) {  // h 10^(k/4), k = -16..8
            offsets[i] = h * std::pow(10.0, (static_cast<int>(i) - 16) / 4.0);
        }
        const auto logSpaced = static_cast<std::ptrdiff_t>(w.size());
        for (double wi : bandsRad) {
            w.push_back(wi);
            for (double off : offsets) {
                w.push_back(wi - off);
                w.push_back(wi + off);
            }
        }
        std::sort(w.begin() + logSpaced, w.end());
        std::inplace_merge(w.begin(), w.begin() + logSpaced, w.end());
    }
    std::vector<double> out;
    out.reserve(w.size());
    for (double v : w) {
        if (v < wLow * (1 - 1e-12) || v > kPi) {
            continue;
        }
        if (!out.empty() && v - out.back() <= 1e-13 * v) {
            continue;
        }
        out.push_back(v);
    }
    return out;
}

Peak peakOnGrid(const std::vector<double>& w, const std::function<double(double)>& f, double fs) {
    std::size_t best = 0;
    double bv = -1;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const double v = f(w[i]);
        if (std::isfinite(v) && v > bv) {
            bv = v;
            best = i;
        }
    }
    if (bv < 0) {
        // No finite value anywhere on the grid: there is no peak to report, and a number here
        // (the -1 it used to be) would pass for one.
        return {std::numeric_limits<double>::quiet_NaN(), toHz(w[0], fs)};
    }
    if (best == 0 || best + 1 == w.size()) {
        // The largest value at an end of the grid: a maximum of f over [w_0, w_n]; the golden
        // section between the end and its neighbour would only walk back to the end (about 50
        // evaluations, and the band requirements of the tuner, whose |1 - z^-m Q| is largest at
        // a band's edges, were a third of a tune on them).
        return {bv, toHz(w[best], fs)};
    }
    const double a = w[best - 1], b = w[best + 1];
    auto [x, v] = refineMax(f, a, b);
    if (!(v >= bv)) {
        x = w[best];
        v = bv;
    }
    return {v, toHz(x, fs)};
}

}  // namespace waterbed
