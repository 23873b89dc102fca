#pragma once
/// @file
/// The tuner of issue 16: searches the design parameters the user frees (alpha always; beta, g,
/// eta and the method optionally; m, the bands and the fixed zeros stay) for a design that meets
/// every requirement and, among those, has the smallest peak of |1 - z^-m Q| over [0, fs/2].
/// When none is found, the closest design (smallest worst violation) and the Bode-integral
/// certificate of Y Corollary 4 (docs/equations.md, "Tuning to requirements").
///
/// Deterministic: a fixed sequence of evaluations, no randomness, no threads.

#include <optional>
#include <string>

#include "core/requirements.h"

namespace waterbed {

/// Which parameters besides alpha the tuner may change.
struct TuneFree {
    bool beta = false, g = false, eta = false, method = false;
};

/// The Bode-integral bound. For a stable Q (every design here: the poles of Q are those of
/// A_alpha), integral_0^pi ln|1 - e^{-jmw} Q| dw >= pi ln|F(0)|, F(x) = 1 - x^m Q(x) (Jensen's
/// formula; equality without zeros of 1 - z^-m Q outside the unit circle, Y Corollary 4).
/// F(0) = 1 for m >= 1; for m = 0 (direct method only) F(0) = 1 - g (1 - k)(1 - eta) >= k for
/// every alpha, beta, g, eta and fixed zeros (K(0) = k, Y eq. 11), so the integral is >= -C with
/// C = pi ln(1/k). The band requirements on |1 - z^-m Q| force ln|1 - z^-m Q| <= -a(w) on their
/// union U, so the rest R = [0, pi] \ U must carry at least area D - C, D = integral_U a(w) dw:
/// max over R of 20 log10 |1 - z^-m Q| >= (20 / ln 10) (D - C) / |R| dB.
struct TuneCertificate {
    bool applies = false;        ///< at least one band requirement on 1 - z^-m Q
    double attenuationArea = 0;  ///< D, neper rad/sample
    /// C = pi ln(1/k) for m = 0 (the most the Bode integral can be below 0), 0 for m >= 1.
    double zeroDelayCredit = 0;
    double remainingRad = 0;          ///< |R|, rad/sample
    double remainingHz = 0;           ///< |R| in Hz
    double capArea = 0;               ///< x |R| for a cap of x nepers (0 without a cap)
    double minPeakDb = 0;             ///< the lower bound on the peak over R, dB (from D - C)
    bool capCoversRemainder = false;  ///< the cap's range holds R (the bound then applies to it)
    bool proven = false;  ///< the cap is below the bound: no design meets the specification
};
TuneCertificate bodeCertificate(const Requirements& req, const DesignSpec& spec);

struct TuneResult {
    bool feasible = false;
    DesignSpec spec;                 ///< the chosen design (closest one when infeasible)
    double peakAmplificationDb = 0;  ///< the objective at spec
    double peakAmplificationHz = 0;
    RequirementsReport report;  ///< the requirements at spec
    TuneCertificate certificate;
    int evaluations = 0;  ///< designs evaluated
};

/// Tunes the design of `loop.q` (plant, controller and nominal inverse stay) to `req`.
/// @throws InputError if `req` is invalid for the design's sample rate.
TuneResult tune(const LoopModel& loop, const Requirements& req, const TuneFree& free);

}  // namespace waterbed
