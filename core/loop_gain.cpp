#include "core/loop_gain.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/decibel.h"

namespace waterbed {

namespace {

constexpr double kPi = std::numbers::pi;

bool finite(cplx v) {
    return std::isfinite(v.real()) && std::isfinite(v.imag());
}

double wrapDeg(double deg) {
    while (deg > 180.0) {
        deg -= 360.0;
    }
    while (deg <= -180.0) {
        deg += 360.0;
    }
    return deg;
}

/// Bisection of a sign change of f on [lo, hi] down to adjacent doubles; returns [lo, hi].
template <typename F>
std::pair<double, double> bisect(const F& negative, double lo, double hi) {
    const bool sLo = negative(lo);
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) {
            break;
        }
        (negative(mid) == sLo ? lo : hi) = mid;
    }
    return {lo, hi};
}

void addPhaseCrossover(LoopMargins& out, double hz, double magnitude) {
    out.phaseCrossovers.push_back({hz, -20.0 * std::log10(magnitude)});
}

}  // namespace

cplx baselineLoopGain(const LoopModel& loop, double w) {
    const cplx x = std::polar(1.0, -w);
    return loop.plant.evalX(x) * loop.controller.evalX(x);
}

cplx dobLoopGain(const LoopModel& loop, double w) {
    const cplx x = std::polar(1.0, -w);
    const cplx p = loop.plant.evalX(x);
    const cplx c = loop.controller.evalX(x);
    // Y eq. (5): C~ = (C + z^-m Phat^-1 Q) / (1 - z^-m Q); zmPhatInv is z^-m Phat^-1.
    return p * (c + loop.q.q(w) * loop.zmPhatInv.evalX(x)) / loop.q.oneMinusZmQ(w);
}

void findCrossovers(const std::function<cplx(double)>& loopGain, const std::vector<double>& w,
                    double fs, bool zeroLoop, LoopMargins& out) {
    out.gainCrossovers.clear();
    out.phaseCrossovers.clear();
    out.upperGainMargin.reset();
    out.lowerGainMargin.reset();
    out.phaseMargin.reset();
    out.noCrossoverReason.clear();
    if (zeroLoop) {
        out.noCrossoverReason = "no crossover: the loop gain is zero (C = 0, the loop is open)";
        return;
    }
    const auto hz = [fs](double v) { return v * fs / (2.0 * kPi); };
    // Real L at w = 0 (if finite: no integrator) and w = pi.
    for (double we : {0.0, kPi}) {
        const cplx l = loopGain(we);
        if (finite(l) && l.real() < 0.0) {
            addPhaseCrossover(out, hz(we), -l.real());
        }
    }
    bool anyAbove = false, anyBelow = false;
    std::size_t prev = w.size();
    cplx lPrev;
    for (std::size_t i = 0; i < w.size(); ++i) {
        if (w[i] >= kPi) {
            break;  // handled above
        }
        const cplx l = loopGain(w[i]);
        if (!finite(l) || l == 0.0) {
            continue;  // a pole or zero of L on the unit circle, hit exactly
        }
        (std::abs(l) > 1.0 ? anyAbove : anyBelow) = true;
        if (prev < w.size()) {
            const double a = w[prev], b = w[i];
            if ((std::abs(lPrev) < 1.0) != (std::abs(l) < 1.0)) {
                // ln|L| is continuous across a pole (it tends to +inf on both sides), so the
                // bisection ends at a true crossing.
                const auto [lo, hi] =
                    bisect([&](double v) { return !(std::abs(loopGain(v)) >= 1.0); }, a, b);
                const double wc = 0.5 * (lo + hi);
                const double deg = std::arg(loopGain(wc)) * 180.0 / kPi;
                out.gainCrossovers.push_back({hz(wc), wrapDeg(deg + 180.0)});
            }
            if ((lPrev.imag() < 0.0) != (l.imag() < 0.0)) {
                const auto [lo, hi] =
                    bisect([&](double v) { return loopGain(v).imag() < 0.0; }, a, b);
                const cplx llo = loopGain(lo), lhi = loopGain(hi);
                // A crossing of the negative real axis is continuous: both sides lie just above
                // and below it. Through a pole of L on the circle, L jumps to the opposite side
                // (Re L changes sign too) or stays far from the axis: not a phase crossover.
                const bool onAxis = finite(llo) && finite(lhi) && llo.real() < 0.0 &&
                                    lhi.real() < 0.0 && std::abs(llo.imag()) < -0.5 * llo.real() &&
                                    std::abs(lhi.imag()) < -0.5 * lhi.real();
                if (onAxis) {
                    addPhaseCrossover(out, hz(0.5 * (lo + hi)), -0.5 * (llo.real() + lhi.real()));
                }
            }
        }
        prev = i;
        lPrev = l;
    }
    std::sort(out.phaseCrossovers.begin(), out.phaseCrossovers.end(),
              [](const PhaseCrossover& x, const PhaseCrossover& y) { return x.hz < y.hz; });
    for (const PhaseCrossover& p : out.phaseCrossovers) {
        if (p.gainMarginDb > 0 &&
            (!out.upperGainMargin || p.gainMarginDb < out.upperGainMargin->gainMarginDb)) {
            out.upperGainMargin = p;
        }
        if (p.gainMarginDb < 0 &&
            (!out.lowerGainMargin || p.gainMarginDb > out.lowerGainMargin->gainMarginDb)) {
            out.lowerGainMargin = p;
        }
    }
    for (const GainCrossover& g : out.gainCrossovers) {
        if (!out.phaseMargin ||
            std::abs(g.phaseMarginDeg) < std::abs(out.phaseMargin->phaseMarginDeg)) {
            out.phaseMargin = g;
        }
    }
    if (out.gainCrossovers.empty()) {
        out.noCrossoverReason = anyAbove && !anyBelow ? "no crossover: |L| > 1 at every frequency"
                                                      : "no crossover: |L| < 1 at every frequency";
    }
}

Polynomial baselineCharacteristicPolynomial(const LoopModel& loop) {
    return loop.plant.denX() * loop.controller.denX() + loop.plant.numX() * loop.controller.numX();
}

bool isZeroController(const LoopModel& loop) {
    return loop.controller.num.gain == 0.0 || loop.controller.numX().degree() < 0;
}

void loopMargins(const LoopModel& loop, const std::vector<double>& grid, LoopMargins& baseline,
                 LoopMargins& withDob) {
    const auto roots = baselineCharacteristicPolynomial(loop).trim(1e-300).zRoots();
    baseline.maxPoleRadius = maxAbs(roots);
    baseline.stable = baseline.maxPoleRadius < 1.0;
    findCrossovers([&loop](double w) { return baselineLoopGain(loop, w); }, grid, loop.fs,
                   isZeroController(loop), baseline);
    findCrossovers([&loop](double w) { return dobLoopGain(loop, w); }, grid, loop.fs, false,
                   withDob);
}

void computeLoopGain(const LoopModel& loop, const std::vector<double>& hz, LoopGainCurves& out) {
    const std::size_t n = hz.size();
    out.hz = hz;
    out.baseline.resize(n);
    out.withDob.resize(n);
    for (auto* v : {&out.baselineDb, &out.baselineDeg, &out.withDobDb, &out.withDobDeg}) {
        v->resize(n);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double w = toRad(hz[i], loop.fs);
        const cplx x = std::polar(1.0, -w);
        const cplx p = loop.plant.evalX(x);
        const cplx c = loop.controller.evalX(x);
        out.baseline[i] = p * c;
        out.withDob[i] =
            divFast(p * (c + loop.q.q(w) * loop.zmPhatInv.evalX(x)), loop.q.oneMinusZmQ(w));
    }
    for (auto [values, db, deg] : {std::tuple{&out.baseline, &out.baselineDb, &out.baselineDeg},
                                   std::tuple{&out.withDob, &out.withDobDb, &out.withDobDeg}}) {
        double lastArg = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            cplx& l = (*values)[i];
            if (!finite(l)) {
                // A pole on the circle hit exactly: the direction of the neighbour before it.
                l = std::polar(kLoopGainClamp, lastArg);
            } else if (std::abs(l) > kLoopGainClamp) {
                l = std::polar(kLoopGainClamp, std::arg(l));
            }
            lastArg = std::arg(l);
            (*db)[i] = normToDb(l);
            (*deg)[i] = lastArg;
        }
        unwrapRadToDegInPlace(*deg);
    }
}

LoopGainCurves computeLoopGain(const LoopModel& loop, const std::vector<double>& hz) {
    LoopGainCurves c;
    computeLoopGain(loop, hz, c);
    return c;
}

}  // namespace waterbed
