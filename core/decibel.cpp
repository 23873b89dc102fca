#include "core/decibel.h"

#include <algorithm>
#include <cmath>

namespace waterbed {

double toDb(double mag) {
    if (std::isnan(mag) || mag <= 0.0) {
        return kDbFloor;
    }
    if (!std::isfinite(mag)) {
        return kDbCeil;
    }
    return std::clamp(20.0 * std::log10(mag), kDbFloor, kDbCeil);
}

void unwrapRadToDegInPlace(std::vector<double>& v) {
    constexpr double kPi = 3.14159265358979323846;
    constexpr double kDegPerRad = 180.0 / kPi;
    double offset = 0, prev = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        double cur = v[i] + offset;
        if (i > 0) {
            while (cur - prev > kPi) {
                offset -= 2 * kPi;
                cur -= 2 * kPi;
            }
            while (cur - prev < -kPi) {
                offset += 2 * kPi;
                cur += 2 * kPi;
            }
        }
        prev = cur;
        v[i] = cur * kDegPerRad;  // a product, not a division per point: an ulp apart
    }
}

}  // namespace waterbed
