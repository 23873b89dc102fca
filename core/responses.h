#pragma once
/// @file
/// The frequency responses of the loop with the DOB (item 4 of issue 1): Q, 1 - z^-m Q, the
/// baseline and DOB sensitivities (Y eq. 9), T, the open loop P C and the robust-stability bound.

#include <vector>

#include "core/decibel.h"
#include "core/loop_model.h"

namespace waterbed {

struct Responses {
    std::vector<double> hz;
    std::vector<double> qDb, qDeg;    ///< Q
    std::vector<double> omDb, omDeg;  ///< 1 - z^-m Q
    std::vector<double> s0Db;         ///< baseline S_o = 1/(1 + P C)
    std::vector<double> sDb, sDeg;    ///< S with the DOB under mismatch, Y eq. (9)
    std::vector<double> tDb;          ///< T = 1 - S
    std::vector<double> lDb, lDeg;    ///< open loop P C
    std::vector<double> boundDb;      ///< robust bound |1 + P C| / |P Phat^-1 - 1|
};
/// All responses on `hz`; phases unwrapped along the grid, magnitudes clamped to
/// [kDbFloor, kDbCeil] (core/decibel.h).
Responses computeResponses(const LoopModel& loop, const std::vector<double>& hz);
/// Same into `out`, reusing its storage (the interactive path recomputes on every edit).
void computeResponses(const LoopModel& loop, const std::vector<double>& hz, Responses& out);
/// The same with the plant's value given at every frequency: `plant[i]` takes the role of the
/// true plant P(e^{jw_i}) (a measured response, core/frf.h) in S_o, S (Y eq. 9), T, P C and the
/// robust bound; the nominal inverse and Q stay the model's.
/// @pre plant.size() == hz.size()
void computeResponses(const LoopModel& loop, const std::vector<double>& hz,
                      const std::vector<cplx>& plant, Responses& out);

}  // namespace waterbed
