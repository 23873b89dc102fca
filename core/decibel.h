#pragma once
/// @file
/// Magnitudes in dB as the core reports them: clamped to [kDbFloor, kDbCeil], so no -inf, +inf
/// or NaN ever reaches a plot or a file.

#include <vector>

#include "core/polynomial.h"

namespace waterbed {

/// dB value that stands for an exact zero (and for NaN).
constexpr double kDbFloor = -400.0;
/// dB value that stands for an infinite magnitude.
constexpr double kDbCeil = 400.0;

/// 20 log10 |mag|, clamped to [kDbFloor, kDbCeil]; mag <= 0 and NaN give kDbFloor.
double toDb(double mag);
/// 20 log10 |v| computed as 10 log10 |v|^2 (no hypot), clamped like toDb.
double normToDb(cplx v);

/// Phases in radians (wrapped, one per frequency of an ascending grid) -> unwrapped degrees, in
/// place: every jump of more than pi between neighbours is taken as a wrap.
void unwrapRadToDegInPlace(std::vector<double>& v);

}  // namespace waterbed
