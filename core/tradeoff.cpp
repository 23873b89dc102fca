#include "core/tradeoff.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/waterbed_metrics.h"

namespace waterbed {

namespace {

/// The sweep of u = ln(1 - alpha): the tuner's range stops at alpha = 0.1, whose peaks (tens of
/// dB) would squash the part of the curves a design lives on.
const double kULo = std::log(1e-4), kUHi = std::log(0.5);
constexpr double kDefaultEta = 0.5;  // as the tuner's starting point with eta off
constexpr double kDefaultG = 0.9;

/// The design with alpha (and nothing else) ignored: two specs of one family compare equal.
DesignSpec withoutAlpha(DesignSpec s) {
    s.alpha = 0;
    return s;
}

/// The band requirements the x axis is made of (those on |1 - z^-m Q|).
Requirements bandsOnOneMinus(const Requirements& req) {
    Requirements out;
    for (const BandRequirement& b : req.bands) {
        if (b.response == RequirementResponse::OneMinusZmQ) {
            out.bands.push_back(b);
        }
    }
    return out;
}

/// The common demand A of the band requirements, if they all demand the same.
std::optional<double> commonDemand(const Requirements& bands) {
    if (bands.bands.empty()) {
        return std::nullopt;
    }
    const double a = bands.bands.front().attenuationDb;
    for (const BandRequirement& b : bands.bands) {
        if (b.attenuationDb != a) {
            return std::nullopt;
        }
    }
    return a;
}

/// -3 dB width of the narrowest band: the stop band of designMetrics that holds each band.
double narrowestStopBandHz(const QDesign& q) {
    const WaterbedMetrics mt = designMetrics(q);
    double width = std::numeric_limits<double>::infinity();
    for (const double hz : q.spec().bandsHz) {
        double w = 0;
        for (const StopBand& s : mt.stopbands) {
            if (s.loHz <= hz && hz <= s.hiHz) {
                w = s.hiHz - s.loHz;
            }
        }
        width = std::min(width, w);
    }
    return std::isfinite(width) ? width : 0.0;
}

}  // namespace

TradeoffAxis tradeoffAxis(const Requirements& req) {
    const Requirements bands = bandsOnOneMinus(req);
    if (bands.bands.empty()) {
        return TradeoffAxis::WidthHz;
    }
    return commonDemand(bands) ? TradeoffAxis::AttenuationDb : TradeoffAxis::MarginDb;
}

std::vector<TradeoffFamily> tradeoffFamilies(const DesignSpec& current) {
    using Kind = TradeoffFamily::Kind;
    std::vector<TradeoffFamily> out;
    DesignSpec plain = current;
    plain.g = 1.0;
    plain.eta.reset();
    plain.method = Method::Direct;
    out.push_back({Kind::Direct, plain, false});
    if (current.fixedZeros.empty()) {  // B0 (Y eq. 15) belongs to the direct method
        plain.method = Method::MultiQ;
        out.push_back({Kind::MultiQ, plain, false});
    }
    DesignSpec eta = current;
    eta.g = 1.0;
    eta.eta = current.eta.value_or(kDefaultEta);
    out.push_back({Kind::Eta, eta, !current.eta.has_value()});
    DesignSpec detuned = current;
    detuned.eta.reset();
    detuned.g = current.g < 1.0 ? current.g : kDefaultG;
    out.push_back({Kind::Detuned, detuned, current.g >= 1.0});
    const bool listed = std::any_of(out.begin(), out.end(), [&](const TradeoffFamily& f) {
        return withoutAlpha(f.spec) == withoutAlpha(current);
    });
    if (!listed) {  // eta and g < 1 together
        out.push_back({Kind::Current, current, false});
    }
    return out;
}

TradeoffPoint tradeoffPoint(const QDesign& q, const Requirements& req) {
    TradeoffPoint p;
    p.alpha = q.spec().alpha;
    const Peak peak = req.maxAmplificationDb && req.amplificationLoHz
                          ? peakOneMinusZmQ(q, *req.amplificationLoHz, *req.amplificationHiHz)
                          : peakOneMinusZmQ(q);
    p.peakDb = toDb(peak.value);
    p.peakHz = peak.hz;
    const Requirements bands = bandsOnOneMinus(req);
    if (bands.bands.empty()) {
        p.x = narrowestStopBandHz(q);
        return p;
    }
    // evaluateRequirements reads only Q for band requirements on |1 - z^-m Q|.
    const LoopModel loop{q.spec().fs, {}, {}, {}, q};
    const RequirementsReport report = evaluateRequirements(loop, bands);
    const double common = commonDemand(bands).value_or(0.0);
    p.x = std::numeric_limits<double>::infinity();
    for (const RequirementResult& r : report.results) {
        p.x = std::min(p.x, r.marginDb + common);
    }
    return p;
}

Tradeoff computeTradeoff(const DesignSpec& current, const Requirements& req, int points) {
    if (points < 2) {
        throw InputError("points", "points = " + std::to_string(points) + ": allowed >= 2");
    }
    Tradeoff t;
    t.axis = tradeoffAxis(req);
    if (t.axis == TradeoffAxis::AttenuationDb) {
        t.demandX = commonDemand(bandsOnOneMinus(req));
    } else if (t.axis == TradeoffAxis::MarginDb) {
        t.demandX = 0.0;
    }
    t.capDb = req.maxAmplificationDb;
    if (req.maxAmplificationDb) {
        t.capLoHz = req.amplificationLoHz;
        t.capHiHz = req.amplificationHiHz;
    }
    t.current = tradeoffPoint(QDesign::design(current), req);
    for (const TradeoffFamily& f : tradeoffFamilies(current)) {
        TradeoffCurve c{f, {}};
        for (int k = 0; k < points; ++k) {
            DesignSpec s = f.spec;
            s.alpha = 1.0 - std::exp(kULo + (kUHi - kULo) * k / (points - 1));
            try {
                c.points.push_back(tradeoffPoint(QDesign::design(s), req));
            } catch (const InputError&) {  // alpha not below a fixed beta
            } catch (const NumericError&) {
            }
        }
        if (withoutAlpha(f.spec) == withoutAlpha(current)) {
            t.currentCurve = static_cast<int>(t.curves.size());
        }
        t.curves.push_back(std::move(c));
    }
    return t;
}

}  // namespace waterbed
