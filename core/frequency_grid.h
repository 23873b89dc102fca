#pragma once
/// @file
/// Frequency grids for the responses and figures, and the search for a peak over such a grid.
///
/// Frequencies in rad/sample (w in (0, pi]) unless the name says Hz.

#include <functional>
#include <vector>

#include "core/loop_model.h"

namespace waterbed {

struct GridOptions {
    double fLowHz = 0.0;  ///< 0: fs * 1e-4
    int points = 2000;    ///< log-spaced points before refinement
    bool refineBands = true;
};
/// Log grid in Hz from fLow to Nyquist with extra points around every band (resolves notches
/// down to 1e-4 of the notch half-width, and the band frequency itself).
std::vector<double> frequencyGrid(const LoopModel& loop, const GridOptions& opt = {});

/// The same grid in rad/sample: `points` log-spaced frequencies from wLow to pi and, when
/// `refine` is set, the band frequencies themselves and 25 points either side of each at offsets
/// h 10^(k/4), k = -16..8, h = max(1 - alpha, 1e-12) (the notch half-width). Sorted, duplicates
/// (within 1e-13 relative) and points outside [wLow, pi] dropped.
/// @pre points >= 2, 0 < wLow < pi.
std::vector<double> bandRefinedGrid(const std::vector<double>& bandsRad, double alpha, double wLow,
                                    int points, bool refine);

/// A maximum of a magnitude: the value (not dB) and where it is.
struct Peak {
    double value = 0;  ///< magnitude (not dB)
    double hz = 0;
};

/// The largest finite f(w) on the grid `w` (rad/sample), refined by golden-section search
/// between the grid neighbours of the best point (kept only if it improves on the grid value).
/// A best point at either end of the grid is returned as it is: the maximum over the grid's
/// range is then at that end unless f has a local maximum inside the first (last) grid interval,
/// which the grid does not resolve anywhere else either. With no finite value on the grid the
/// value is NaN (the callers' finiteness checks then name the figure).
/// @pre w is sorted and not empty.
Peak peakOnGrid(const std::vector<double>& w, const std::function<double(double)>& f, double fs);

}  // namespace waterbed
