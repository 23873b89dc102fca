#include "core/measured_analysis.h"

#include <cmath>

#include "core/errors.h"

namespace waterbed {

namespace {

/// The figures at one measured point w with plant value pm.
struct PointFigures {
    double ratio, s, s0, mult, model;
};

PointFigures figures(const LoopModel& loop, double w, cplx pm) {
    const int m = loop.q.spec().m;
    const cplx x = std::polar(1.0, -w);
    const cplx q = loop.q.q(w);
    const cplx om = loop.q.oneMinusZmQ(w);
    const cplx c = loop.controller.evalX(x);
    const cplx pn = loop.zmPhatInv.evalX(x);  // z^-m Phat^-1
    const cplx zm = powi(x, m);
    const cplx onePc = 1.0 + pm * c;
    // |P Phat^-1 - 1| = |z^-m Phat^-1 P - z^-m| on the unit circle.
    const double mult = std::abs(pn * pm - zm);
    PointFigures f{};
    f.ratio = std::abs(q) * mult / std::abs(onePc);
    // Y eq. (9): S = (1 - z^-m Q) / (1 + P C + z^-m Q (Phat^-1 P - 1)).
    f.s = std::abs(om / (onePc + q * (pn * pm - zm)));
    f.s0 = 1.0 / std::abs(onePc);
    f.mult = mult;
    f.model = std::abs(pm / loop.plant.evalX(x) - 1.0);
    return f;
}

void keepMax(Peak& p, double v, double hz) {
    if (std::isfinite(v) && v > p.value) {
        p = {v, hz};
    }
}

}  // namespace

MeasuredAnalysis analyzeMeasured(const LoopModel& loop, const MeasuredPoints& pts) {
    if (pts.empty()) {
        throw InputError("measuredPlant", "measured plant: no point lies below fs/2 = " +
                                              formatExact(loop.fs / 2) + " Hz");
    }
    MeasuredAnalysis a;
    a.points = pts.w.size();
    a.dropped = pts.dropped;
    for (Peak* p : {&a.robustMargin, &a.peakSensitivity, &a.peakBaselineSensitivity,
                    &a.peakMultiplicativeError, &a.peakModelError}) {
        *p = {-1.0, 0.0};
    }
    for (std::size_t i = 0; i < pts.w.size(); ++i) {
        const PointFigures f = figures(loop, pts.w[i], pts.p[i]);
        keepMax(a.robustMargin, f.ratio, pts.hz[i]);
        keepMax(a.peakSensitivity, f.s, pts.hz[i]);
        keepMax(a.peakBaselineSensitivity, f.s0, pts.hz[i]);
        keepMax(a.peakMultiplicativeError, f.mult, pts.hz[i]);
        keepMax(a.peakModelError, f.model, pts.hz[i]);
    }
    for (const Peak* p : {&a.robustMargin, &a.peakSensitivity, &a.peakBaselineSensitivity,
                          &a.peakMultiplicativeError, &a.peakModelError}) {
        if (p->value < 0) {
            throw NumericError("measured analysis: no finite value at any measured point");
        }
    }
    return a;
}

void measuredCurves(const LoopModel& loop, const MeasuredPoints& pts, MeasuredCurves& out) {
    const std::size_t n = pts.w.size();
    out.hz = pts.hz;
    out.robustRatio.resize(n);
    out.sMag.resize(n);
    out.multiplicativeError.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const PointFigures f = figures(loop, pts.w[i], pts.p[i]);
        out.robustRatio[i] = f.ratio;
        out.sMag[i] = f.s;
        out.multiplicativeError[i] = f.mult;
    }
}

}  // namespace waterbed
