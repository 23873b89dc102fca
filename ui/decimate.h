#pragma once
/// @file
/// Min/max decimation of a uniformly sampled signal for plotting: per pixel column the sample
/// with the smallest and the one with the largest value, in time order. The polyline through
/// them draws, in every column, exactly the vertical extent the full signal would draw, so 10^6
/// samples plot as ~2 points per pixel without losing a peak.

#include <QList>
#include <QPointF>
#include <cstddef>

namespace waterbed::ui {

/// Samples x = t0 + k dt, y = data[k * stride] for k in [0, count).
struct SampledSignal {
    const double* data = nullptr;
    std::size_t count = 0;
    std::size_t stride = 1;
    double t0 = 0.0;
    double dt = 1.0;
};

/// Column of sample k when `count` samples are spread over `columns` equal columns.
std::size_t decimationColumn(std::size_t k, std::size_t count, int columns);

/// Points for plotting `s` over `columns` pixel columns. With count <= 2 * columns every sample
/// is returned; otherwise each column contributes its minimum and maximum sample (one point if
/// they coincide), ordered by time, each at its own sample time. Non-finite samples are skipped
/// (a column with none finite contributes nothing). Output size <= 2 * columns.
/// @pre columns >= 1, dt > 0.
QList<QPointF> decimateMinMax(const SampledSignal& s, int columns);

}  // namespace waterbed::ui
