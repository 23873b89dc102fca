#pragma once
/// @file
/// The loop analysed with a measured plant (core/frf.h) in the role of the true plant P of
/// Y eq. (9): the robust-stability check of Y sec. 3 with the measured multiplicative error
/// |P_meas Phat^-1 - 1| and S with the DOB, both at the measured points (no interpolation
/// between them). The nominal inverse z^-m Phat^-1, C and Q stay the model's.

#include <complex>
#include <vector>

#include "core/frequency_grid.h"
#include "core/frf.h"
#include "core/loop_model.h"

namespace waterbed {

struct MeasuredAnalysis {
    std::size_t points = 0;   ///< measured points used (below fs/2)
    std::size_t dropped = 0;  ///< points at or above fs/2
    /// The worst robust-stability ratio over the points and where:
    /// max |Q (P_meas Phat^-1 - 1)| / |1 + P_meas C| (< 1 at every point: the condition of
    /// Y sec. 3 holds at the measured frequencies).
    Peak robustMargin;
    Peak peakSensitivity;          ///< max |S|, Y eq. (9) with P = P_meas
    Peak peakBaselineSensitivity;  ///< max |1 / (1 + P_meas C)|
    Peak peakMultiplicativeError;  ///< max |P_meas Phat^-1 - 1|
    Peak peakModelError;           ///< max |P_meas / P - 1| against the loop's plant model
};

/// @throws InputError("measuredPlant", ...) if no point lies below fs/2.
MeasuredAnalysis analyzeMeasured(const LoopModel& loop, const MeasuredPoints& pts);

/// The same figures per point (for the plots; the window draws them at the measured
/// frequencies): ratio = |Q (P_meas Phat^-1 - 1)| / |1 + P_meas C|, |S| and |P_meas Phat^-1 - 1|.
struct MeasuredCurves {
    std::vector<double> hz;
    std::vector<double> robustRatio;
    std::vector<double> sMag;
    std::vector<double> multiplicativeError;
};
void measuredCurves(const LoopModel& loop, const MeasuredPoints& pts, MeasuredCurves& out);

}  // namespace waterbed
