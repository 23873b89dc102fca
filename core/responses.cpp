#include "core/responses.h"

#include <cmath>
#include <utility>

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
    // Two passes: the complex values first (each of Q, 1 - z^-m Q, S and P C parked as real and
    // imaginary part in its dB and phase slots, the magnitude-only responses as squared
    // magnitudes), then the logarithms and arguments in tight loops of their own; interleaved
    // with the evaluation, the libm calls cost a third more.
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
        const cplx pnp = pn * p;
        const cplx s = divFast(om, 1.0 + l + q * pnp - zmq);
        r.qDb[i] = q.real();
        qPh[i] = q.imag();
        r.omDb[i] = om.real();
        omPh[i] = om.imag();
        r.sDb[i] = s.real();
        sPh[i] = s.imag();
        r.lDb[i] = l.real();
        lPh[i] = l.imag();
        r.s0Db[i] = std::norm(1.0 + l);
        r.tDb[i] = std::norm(1.0 - s);
        // |P Phat^-1 - 1| = |z^-m Phat^-1 P - z^-m| on the unit circle; z^-m = x^m.
        r.boundDb[i] = std::norm(pnp - powi(x, m));
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double onePlusLDb = powerToDb(r.s0Db[i]);
        r.s0Db[i] = -onePlusLDb;
        r.tDb[i] = powerToDb(r.tDb[i]);
        r.boundDb[i] = onePlusLDb - powerToDb(r.boundDb[i]);
    }
    for (auto [db, ph] : {std::pair{&r.qDb, &qPh}, std::pair{&r.omDb, &omPh},
                          std::pair{&r.sDb, &sPh}, std::pair{&r.lDb, &lPh}}) {
        for (std::size_t i = 0; i < n; ++i) {
            const cplx v((*db)[i], (*ph)[i]);
            (*db)[i] = normToDb(v);
            (*ph)[i] = safeArg(v);
        }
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
