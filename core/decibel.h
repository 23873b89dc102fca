#pragma once
/// @file
/// Magnitudes in dB as the core reports them: clamped to [kDbFloor, kDbCeil], so no -inf, +inf
/// or NaN ever reaches a plot or a file.

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/polynomial.h"

namespace waterbed {

/// dB value that stands for an exact zero (and for NaN).
constexpr double kDbFloor = -400.0;
/// dB value that stands for an infinite magnitude.
constexpr double kDbCeil = 400.0;

/// 20 log10 |mag|, clamped to [kDbFloor, kDbCeil]; mag <= 0 and NaN give kDbFloor.
double toDb(double mag);
/// 10 log10 of a squared magnitude, clamped like toDb (NaN and <= 0 give kDbFloor, infinity
/// kDbCeil).
inline double powerToDb(double n) {
    if (std::isnan(n) || n <= 0.0) {
        return kDbFloor;
    }
    if (!std::isfinite(n)) {
        return kDbCeil;
    }
    // 10 log10 n as (10 / ln 10) ln n: glibc's log10 is a log and a correction, twice the cost,
    // for a difference of an ulp or two.
    constexpr double k10OverLn10 = 4.3429448190325182765;
    return std::clamp(k10OverLn10 * std::log(n), kDbFloor, kDbCeil);
}
/// 20 log10 |v| computed as 10 log10 |v|^2 (no hypot), clamped like toDb.
inline double normToDb(cplx v) {
    return powerToDb(std::norm(v));
}

/// Phases in radians (wrapped, one per frequency of an ascending grid) -> unwrapped degrees, in
/// place: every jump of more than pi between neighbours is taken as a wrap.
void unwrapRadToDegInPlace(std::vector<double>& v);

}  // namespace waterbed
