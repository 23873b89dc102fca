#pragma once
/// @file
/// The waterbed trade-off of issue 16 sec. 3: for the current bands, what a design buys in
/// attenuation and pays in amplification as alpha sweeps, one curve per design family the tuner
/// may use (direct, multi-Q, with eta, with detuning g).
///
/// The axes (docs/equations.md, "The trade-off view"):
/// - y: the peak of |1 - z^-m Q| in dB, as the tuner's objective and the amplification cap
///   measure it (peakOneMinusZmQ; over the cap's range when the cap has one);
/// - x, with band requirements on |1 - z^-m Q|: the attenuation over the required widths, as
///   evaluateRequirements measures it: min over those requirements of (-max dB over
///   [hz - W/2, hz + W/2]). When their demands A differ, x is the worst margin (achieved - A)
///   instead, so that "x >= the demand" is still exactly "every band requirement is met";
/// - x, without them: the -3 dB attenuation width (Hz) of the narrowest band, from
///   designMetrics' stop bands (0 when a band has no -3 dB stop band, e.g. g < 1/2).
/// Deeper attenuation over a fixed width (or a wider stop band) needs a wider notch, a smaller
/// alpha, and Y Corollary 4 makes the amplification pay for it: the curves rise to the right.

#include <optional>
#include <string>
#include <vector>

#include "core/design.h"
#include "core/requirements.h"

namespace waterbed {

/// What the x axis measures (see the file comment).
enum class TradeoffAxis {
    AttenuationDb,  ///< attenuation over the required widths, worst band (dB)
    MarginDb,       ///< worst attenuation margin over the required widths (dB)
    WidthHz,        ///< -3 dB attenuation width of the narrowest band (Hz)
};

/// One design family: the current design with the method, eta and g set, alpha swept.
struct TradeoffFamily {
    enum class Kind { Direct, MultiQ, Eta, Detuned, Current };
    Kind kind = Kind::Direct;
    DesignSpec spec;  ///< alpha is the current design's; the sweep replaces it
    /// Eta / Detuned: the value is the default (0.5 / 0.9) because the current design has eta
    /// off / g = 1; otherwise it is the current design's.
    bool defaulted = false;
};

/// One design of a curve.
struct TradeoffPoint {
    double alpha = 0;
    double x = 0;       ///< per TradeoffAxis
    double peakDb = 0;  ///< peak |1 - z^-m Q| (dB)
    double peakHz = 0;
};

struct TradeoffCurve {
    TradeoffFamily family;
    std::vector<TradeoffPoint>
        points;  ///< in the order of the sweep (alpha falling from 0.9999: x rising)
};

struct Tradeoff {
    TradeoffAxis axis = TradeoffAxis::WidthHz;
    /// The specification on the axes: every band requirement is met iff x >= demandX (set for
    /// the dB axes), the cap iff peakDb <= capDb.
    std::optional<double> demandX;
    std::optional<double> capDb;
    /// The cap's range (Hz) when it has one: y is the peak over it.
    std::optional<double> capLoHz, capHiHz;
    std::vector<TradeoffCurve> curves;
    TradeoffPoint current;  ///< the current design
    int currentCurve = -1;  ///< the curve whose family is the current design's
};

/// The sweep: alpha = 1 - exp(u), u uniform over [ln 1e-4, ln 0.5] (alpha 0.5 .. 0.9999), the
/// notch widths that matter, `points` designs per family. Designs the core refuses (alpha not
/// below a fixed beta) are left out.
inline constexpr int kTradeoffPoints = 41;

/// The families for `current`: direct and multi-Q (beta as now, g = 1, eta off; multi-Q only
/// without fixed zeros, which belong to the direct method), with eta (the current method, the
/// current eta or 0.5 when it is off), with detuning (the current method, the current g or 0.9
/// when it is 1), and the current design's own family when it is none of these.
std::vector<TradeoffFamily> tradeoffFamilies(const DesignSpec& current);

/// The point of one design on the axes of `req` (the x axis as tradeoffAxis(req)).
TradeoffPoint tradeoffPoint(const QDesign& q, const Requirements& req);
TradeoffAxis tradeoffAxis(const Requirements& req);

/// The whole trade-off of `current` under `req` (validated by the caller, e.g. buildProject).
/// About 2.5 ms per design at 10 bands with band requirements, 6 ms without (designMetrics);
/// CPU times of bench/tune_bench (tradeoffSweep, tradeoffWaferStage).
/// @pre points >= 2.
Tradeoff computeTradeoff(const DesignSpec& current, const Requirements& req,
                         int points = kTradeoffPoints);

}  // namespace waterbed
