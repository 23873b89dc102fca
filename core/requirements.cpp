#include "core/requirements.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/loop_analysis.h"

namespace waterbed {

namespace {

constexpr double kPi = std::numbers::pi;
/// Points of the uniform grid over one band requirement's interval (before golden refinement):
/// the largest value of a notched response over an interval is at its ends or on a broad bump
/// between notches.
constexpr int kBandPoints = 33;

std::string bandField(std::size_t i) {
    return "requirements.bands[" + std::to_string(i) + "]";
}

void validateBand(const BandRequirement& b, std::size_t i, double fs) {
    const std::string f = bandField(i);
    const double nyq = fs / 2;
    requireRange(f + ".hz", b.hz, 0.0, nyq, false, false);
    requireRange(f + ".attenuationDb", b.attenuationDb, 0.0, kMaxRequirementDb, false, true);
    requireRange(f + ".widthHz", b.widthHz, 0.0, nyq, false, false);
    if (b.hz - b.widthHz / 2 <= 0 || b.hz + b.widthHz / 2 >= nyq) {
        throw InputError(f + ".widthHz", f + ".widthHz = " + formatExact(b.widthHz) +
                                             " Hz around " + formatExact(b.hz) +
                                             " Hz leaves (0, fs/2 = " + formatExact(nyq) +
                                             ") Hz: allowed (0, " +
                                             formatExact(2 * std::min(b.hz, nyq - b.hz)) + ")");
    }
}

/// The largest f over [lo, hi] (rad): a uniform grid and golden-section refinement.
Peak intervalPeak(double lo, double hi, const std::function<double(double)>& f, double fs) {
    std::vector<double> w(kBandPoints);
    for (int k = 0; k < kBandPoints; ++k) {
        w[static_cast<std::size_t>(k)] = lo + (hi - lo) * k / (kBandPoints - 1);
    }
    return peakOnGrid(w, f, fs);
}

double sensitivityMag(const LoopModel& loop, double w) {
    // Y eq. (9).
    const cplx x = std::polar(1.0, -w);
    const cplx p = loop.plant.evalX(x), c = loop.controller.evalX(x);
    const cplx om = loop.q.oneMinusZmQ(w);
    return std::abs(om / (1.0 + p * c + loop.q.q(w) * loop.zmPhatInv.evalX(x) * p - (1.0 - om)));
}

double robustRatio(const LoopModel& loop, double w) {
    const cplx x = std::polar(1.0, -w);
    const cplx p = loop.plant.evalX(x);
    const cplx num = loop.q.q(w) * (loop.zmPhatInv.evalX(x) * p - std::pow(x, loop.q.spec().m));
    return std::abs(num) / std::abs(1.0 + p * loop.controller.evalX(x));
}

/// The loop's grid: as analyzeLoop's (4000 log points from fs 1e-5, refined at the bands).
std::vector<double> loopGrid(const LoopModel& loop) {
    return bandRefinedGrid(loop.q.bandsRad(), loop.q.spec().alpha, toRad(loop.fs * 1e-5, loop.fs),
                           4000, true);
}

RequirementResult bandResult(const LoopModel& loop, const BandRequirement& b, std::size_t i) {
    const double fs = loop.fs;
    const double lo = toRad(b.hz - b.widthHz / 2, fs), hi = toRad(b.hz + b.widthHz / 2, fs);
    std::function<double(double)> f;
    if (b.response == RequirementResponse::S) {
        f = [&loop](double w) { return sensitivityMag(loop, w); };
    } else {
        f = [&loop](double w) { return loop.q.oneMinusZmQAbs(w); };
    }
    const Peak p = intervalPeak(lo, hi, f, fs);
    RequirementResult r;
    r.name = "bands[" + std::to_string(i) + "]";
    r.value = toDb(p.value);
    r.limit = -b.attenuationDb;
    r.atHz = p.hz;
    r.marginDb = r.limit - r.value;
    return r;
}

RequirementResult capResult(const char* name, const Peak& p, double limitDb) {
    RequirementResult r;
    r.name = name;
    r.value = toDb(p.value);
    r.limit = limitDb;
    r.atHz = p.hz;
    r.marginDb = limitDb - r.value;
    return r;
}

void loopResults(const LoopModel& loop, const Requirements& req, RequirementsReport& out) {
    std::vector<double> grid;
    if (req.maxSensitivityDb || req.minRobustMargin) {
        grid = loopGrid(loop);
    }
    if (req.maxSensitivityDb) {
        const Peak p = peakOnGrid(
            grid, [&loop](double w) { return sensitivityMag(loop, w); }, loop.fs);
        out.results.push_back(capResult("maxSensitivity", p, *req.maxSensitivityDb));
    }
    if (req.minRobustMargin) {
        const Peak p = peakOnGrid(
            grid, [&loop](double w) { return robustRatio(loop, w); }, loop.fs);
        RequirementResult r;
        r.name = "minRobustMargin";
        r.value = 1.0 - p.value;
        r.limit = *req.minRobustMargin;
        r.atHz = p.hz;
        r.marginDb = toDb(1.0 - *req.minRobustMargin) - toDb(p.value);
        out.results.push_back(r);
    }
    if (req.closedLoopStable) {
        const auto roots = characteristicPolynomial(loop).trim(1e-300).zRoots();
        RequirementResult r;
        r.name = "closedLoopStable";
        r.value = maxAbs(roots);
        r.limit = 1.0;
        r.marginDb = -toDb(r.value);
        // Exactly on the unit circle is not stable.
        if (r.value >= 1.0) {
            r.marginDb = std::min(r.marginDb, -1e-12);
        }
        out.results.push_back(r);
    }
}

}  // namespace

bool Requirements::needsLoop() const {
    const bool bandS = std::any_of(bands.begin(), bands.end(), [](const BandRequirement& b) {
        return b.response == RequirementResponse::S;
    });
    return bandS || maxSensitivityDb || minRobustMargin || closedLoopStable;
}

void validateRequirements(const Requirements& r, double fs) {
    if (r.bands.size() > static_cast<std::size_t>(kMaxBandRequirements)) {
        throw InputError("requirements.bands",
                         "requirements.bands has " + std::to_string(r.bands.size()) +
                             " entries: allowed at most " + std::to_string(kMaxBandRequirements));
    }
    for (std::size_t i = 0; i < r.bands.size(); ++i) {
        validateBand(r.bands[i], i, fs);
    }
    const double nyq = fs / 2;
    if (r.maxAmplificationDb) {
        requireRange("requirements.maxAmplificationDb", *r.maxAmplificationDb, -kMaxRequirementDb,
                     kMaxRequirementDb, true, true);
    }
    if (r.amplificationLoHz.has_value() != r.amplificationHiHz.has_value() ||
        (r.amplificationLoHz && !r.maxAmplificationDb)) {
        throw InputError("requirements.amplificationRangeHz",
                         "requirements.amplificationRangeHz needs both ends [loHz, hiHz] and "
                         "requirements.maxAmplificationDb");
    }
    if (r.amplificationLoHz) {
        requireRange("requirements.amplificationRangeHz[0]", *r.amplificationLoHz, 0.0, nyq, true,
                     false);
        requireRange("requirements.amplificationRangeHz[1]", *r.amplificationHiHz,
                     *r.amplificationLoHz, nyq, false, true);
    }
    if (r.maxSensitivityDb) {
        requireRange("requirements.maxSensitivityDb", *r.maxSensitivityDb, -kMaxRequirementDb,
                     kMaxRequirementDb, true, true);
    }
    if (r.minRobustMargin) {
        requireRange("requirements.minRobustMargin", *r.minRobustMargin, 0.0, 1.0, true, false);
    }
}

Peak peakOneMinusZmQ(const QDesign& q, double loHz, double hiHz) {
    const double fs = q.spec().fs;
    const double lo = toRad(std::max(loHz, 0.0), fs);
    const double hi = hiHz < 0 ? kPi : std::min(toRad(hiHz, fs), kPi);
    // As designMetrics (DC belongs to the search: low bands often peak there), with 1000 log
    // points instead of 4000: the amplification peaks are broad (the notches are resolved by
    // the band refinement), and golden-section search refines the best point.
    std::vector<double> grid{lo};
    for (double w : bandRefinedGrid(q.bandsRad(), q.spec().alpha, 1e-5, 1000, true)) {
        if (w > lo && w < hi) {
            grid.push_back(w);
        }
    }
    grid.push_back(hi);
    return peakOnGrid(
        grid, [&q](double w) { return q.oneMinusZmQAbs(w); }, fs);
}

RequirementsReport evaluateRequirements(const LoopModel& loop, const Requirements& req) {
    RequirementsReport out;
    for (std::size_t i = 0; i < req.bands.size(); ++i) {
        out.results.push_back(bandResult(loop, req.bands[i], i));
    }
    if (req.maxAmplificationDb) {
        const Peak p = req.amplificationLoHz
                           ? peakOneMinusZmQ(loop.q, *req.amplificationLoHz, *req.amplificationHiHz)
                           : peakOneMinusZmQ(loop.q);
        out.results.push_back(capResult("maxAmplification", p, *req.maxAmplificationDb));
    }
    loopResults(loop, req, out);
    for (RequirementResult& r : out.results) {
        r.met = r.marginDb >= 0;
        out.allMet = out.allMet && r.met;
    }
    if (!out.results.empty()) {
        out.worstMarginDb =
            std::min_element(out.results.begin(), out.results.end(),
                             [](const RequirementResult& a, const RequirementResult& b) {
                                 return a.marginDb < b.marginDb;
                             })
                ->marginDb;
    }
    return out;
}

}  // namespace waterbed
