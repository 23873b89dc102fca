#include "core/loop_analysis.h"

#include <cmath>
#include <functional>
#include <numbers>

namespace waterbed {

namespace {

/// The robust-stability margin and the peak sensitivities with and without the DOB.
void peaks(const LoopModel& loop, const std::vector<double>& grid, LoopAnalysis& a) {
    const double fs = loop.fs;
    const int m = loop.q.spec().m;
    auto robust = [&loop, m](double w) {
        const cplx x = std::polar(1.0, -w);
        const cplx p = loop.plant.evalX(x);
        const cplx num = loop.q.q(w) * (loop.zmPhatInv.evalX(x) * p - std::pow(x, m));
        return std::abs(num) / std::abs(1.0 + p * loop.controller.evalX(x));
    };
    a.robustMargin = peakOnGrid(grid, robust, fs);
    // Y eq. (9).
    auto sMag = [&loop](double w) {
        const cplx x = std::polar(1.0, -w);
        const cplx p = loop.plant.evalX(x), c = loop.controller.evalX(x);
        const cplx om = loop.q.oneMinusZmQ(w);
        return std::abs(om /
                        (1.0 + p * c + loop.q.q(w) * loop.zmPhatInv.evalX(x) * p - (1.0 - om)));
    };
    a.peakSensitivity = peakOnGrid(grid, sMag, fs);
    auto s0Mag = [&loop](double w) {
        const cplx x = std::polar(1.0, -w);
        return 1.0 / std::abs(1.0 + loop.plant.evalX(x) * loop.controller.evalX(x));
    };
    a.peakBaselineSensitivity = peakOnGrid(grid, s0Mag, fs);
}

}  // namespace

Polynomial characteristicPolynomial(const LoopModel& loop) {
    // Closed loop of Y Fig. 1 / O Fig. 1 in z^-1: (1 - z^-m Q) + P (C + Q Pn) = 0 with
    // Pn = z^-m Phat^-1, multiplied by all denominators -- Y eq. (6) written in z^-1:
    // A_P A_C D_n (A_Q - z^-m B_Q) + B_P (B_C A_Q D_n + A_C B_Q N_n).
    const Polynomial bq = loop.q.qNum(), aq = loop.q.qDen();
    const Polynomial bp = loop.plant.numX(), ap = loop.plant.denX();
    const Polynomial bc = loop.controller.numX(), ac = loop.controller.denX();
    const Polynomial nn = loop.zmPhatInv.numX(), dn = loop.zmPhatInv.denX();
    const int m = loop.q.spec().m;
    return ap * ac * dn * (aq - Polynomial::delay(m) * bq) + bp * (bc * aq * dn + ac * bq * nn);
}

LoopAnalysis analyzeLoop(const LoopModel& loop) {
    LoopAnalysis a;
    const auto roots = characteristicPolynomial(loop).trim(1e-300).zRoots();
    a.maxPoleRadius = maxAbs(roots);
    a.stable = a.maxPoleRadius < 1.0;

    const double fs = loop.fs;
    // 4000 log points (0.3 % spacing) locate every crossing and peak; bisection and golden-section
    // search then refine them, so a denser grid only costs time on the interactive path.
    const auto grid =
        bandRefinedGrid(loop.q.bandsRad(), loop.q.spec().alpha, toRad(fs * 1e-5, fs), 4000, true);
    loopMargins(loop, grid, a.baseline, a.withDob);
    peaks(loop, grid, a);
    a.withDob.stable = a.stable;
    a.withDob.maxPoleRadius = a.maxPoleRadius;
    a.withDob.peakSensitivity = a.peakSensitivity;
    a.withDob.modulusMargin = 1.0 / a.peakSensitivity.value;
    a.baseline.peakSensitivity = a.peakBaselineSensitivity;
    a.baseline.modulusMargin = 1.0 / a.peakBaselineSensitivity.value;
    a.gainMarginInfinite = !a.baseline.upperGainMargin;
    a.gainMarginDb = a.baseline.upperGainMargin ? a.baseline.upperGainMargin->gainMarginDb : 0.0;
    a.phaseMarginDeg = a.baseline.phaseMargin ? a.baseline.phaseMargin->phaseMarginDeg : 0.0;
    a.crossoverHz = a.baseline.phaseMargin ? a.baseline.phaseMargin->hz : 0.0;
    return a;
}

}  // namespace waterbed
