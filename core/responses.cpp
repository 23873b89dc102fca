#include "core/responses.h"

#include <cmath>

namespace waterbed {

namespace {

double safeArg(cplx v) {
    return std::isfinite(v.real()) && std::isfinite(v.imag()) ? argFast(v) : 0.0;
}

/// `plant`: the plant's values at hz, or nullptr for the model's.
void responsesImpl(const LoopModel& loop, const std::vector<double>& hz, const cplx* plant,
                   Responses& r) {
    r.hz = hz;
    const std::size_t n = hz.size();
    // Phases are computed wrapped into the *Deg vectors, then unwrapped in place.
    std::vector<double>& qPh = r.qDeg;
    std::vector<double>& omPh = r.omDeg;
    std::vector<double>& sPh = r.sDeg;
    std::vector<double>& lPh = r.lDeg;
    for (auto* v : {&r.qDb, &r.omDb, &r.s0Db, &r.sDb, &r.tDb, &r.lDb, &r.boundDb, &r.qDeg, &r.omDeg,
                    &r.sDeg, &r.lDeg}) {
        v->resize(n);
    }
    const int m = loop.q.spec().m;
    // One set of unit-circle quantities per frequency (x = e^{-jw} and the band half-angle
    // sines, QDesign::unitCircleAngles) serves Q, 1 - z^-m Q, the plant, the controller and the
    // nominal inverse: one sincos per point instead of one per filter.
    QDesign::UnitCircleAngles a;
    for (std::size_t i = 0; i < n; ++i) {
        const double w = toRad(hz[i], loop.fs);
        loop.q.unitCircleAngles(w, a);
        const cplx x = a.x;
        cplx q, om;
        loop.q.qAndOneMinusZmQ(a, q, om);
        const cplx p = plant ? plant[i] : loop.plant.evalX(x);
        const cplx c = loop.controller.evalX(x);
        const cplx pn = loop.zmPhatInv.evalX(x);
        const cplx l = p * c;
        const cplx zmq = 1.0 - om;
        // Y eq. (9): S = (1 - z^-m Q) / (1 + P C + z^-m Q (Phat^-1 P - 1)), with
        // z^-m Q Phat^-1 P = Q (z^-m Phat^-1) P.
        const cplx s = divFast(om, 1.0 + l + q * pn * p - zmq);
        const double onePlusLDb = normToDb(1.0 + l);
        r.qDb[i] = normToDb(q);
        qPh[i] = safeArg(q);
        r.omDb[i] = normToDb(om);
        omPh[i] = safeArg(om);
        r.s0Db[i] = -onePlusLDb;
        r.sDb[i] = normToDb(s);
        sPh[i] = safeArg(s);
        r.tDb[i] = normToDb(1.0 - s);
        r.lDb[i] = normToDb(l);
        lPh[i] = safeArg(l);
        // |P Phat^-1 - 1| = |z^-m Phat^-1 P - z^-m| on the unit circle; z^-m = x^m.
        r.boundDb[i] = onePlusLDb - normToDb(pn * p - powi(x, m));
    }
    for (auto* v : {&r.qDeg, &r.omDeg, &r.sDeg, &r.lDeg}) {
        unwrapRadToDegInPlace(*v);
    }
}

}  // namespace

Responses computeResponses(const LoopModel& loop, const std::vector<double>& hz) {
    Responses r;
    computeResponses(loop, hz, r);
    return r;
}

void computeResponses(const LoopModel& loop, const std::vector<double>& hz, Responses& r) {
    responsesImpl(loop, hz, nullptr, r);
}

void computeResponses(const LoopModel& loop, const std::vector<double>& hz,
                      const std::vector<cplx>& plant, Responses& r) {
    responsesImpl(loop, hz, plant.data(), r);
}

}  // namespace waterbed
