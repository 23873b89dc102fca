#pragma once
/// @file
/// Plants, baseline controllers and the stable nominal inverse z^-m Phat^-1 (Y Prop. 3, O Fig. 1).

#include <string>
#include <vector>

#include "core/factored.h"

namespace waterbed {

/// How the nominal inverse z^-m Phat^-1 is formed.
///
/// - Move / Mirror: zeros of the plant on or outside the unit circle are moved to radius `rho`
///   (same angle) or mirrored to 1/conj(z) (zeros on the circle are always moved); the gain is
///   then re-matched at `matchHz` (0 = DC). Refused (InputError on `inverse.matchHz`) when the
///   plant's numerator at matchHz is below `minRelativeGain` times its peak over the unit circle:
///   the match frequency sits on (or next to) a plant zero and the inverse would be numbers of
///   1e13 and more (issue 15).
/// - Given: a user-supplied z^-m Phat^-1 (Project::givenInverse), proper and stable.
/// - Selective: an FIR filter fitted to z^-m P^-1 over [fitLoHz, fitHiHz] by weighted,
///   regularised least squares (docs/simulation.md, "Selective inverse"): stable by
///   construction, m = design.m.
struct InverseRule {
    enum class Kind { Move, Mirror, Given, Selective };
    Kind kind = Kind::Move;
    double rho = 0.8;
    double matchHz = 0.0;
    double minRelativeGain = 1e-6;        ///< refusal tolerance of the gain match (Move / Mirror)
    double fitLoHz = 0.0, fitHiHz = 0.0;  ///< Selective: fit region
    int taps = 32;                        ///< Selective: FIR length L
    double outsideWeight = 1e-3;          ///< Selective: weight of |F P| outside the region
    double ridge = 1e-8;                  ///< Selective: Tikhonov weight on ||f||^2
    friend bool operator==(const InverseRule&, const InverseRule&) = default;
};

struct NominalInverse {
    TransferFunction zmPhatInv;         ///< z^-m Phat^-1, proper and stable
    TransferFunction phat;              ///< Phat, the plant with its unstable zeros moved
    int m = 0;                          ///< relative degree of the plant
    std::vector<std::string> warnings;  ///< what was changed, in words
    /// Selective: relative error |z^m P F - 1| of the fitted inverse F over the fit region (max
    /// and RMS over the fit grid); negative when there is no fit.
    double fitErrorMax = -1.0, fitErrorRms = -1.0;
    bool delayIncluded = false;  ///< zmPhatInv already holds design.m's delay (Given, Selective)
};

/// @throws InputError if the plant has zeros that cannot be handled (e.g. matching frequency at a
/// moved zero) or rule parameters out of range (field prefix `field`).
NominalInverse nominalInverse(const TransferFunction& plant, double fs, const InverseRule& rule,
                              const std::string& field = "inverse");

/// Selective model inversion: the FIR F(z^-1) = sum_l f_l z^-l (L = rule.taps) minimizing
///   sum_{w in region} |F P e^{jmw} - 1|^2 + outsideWeight sum_{w outside} |F P|^2 + ridge |f|^2
/// on a uniform grid of (0, pi) (see docs/simulation.md). @throws InputError naming `field`.
NominalInverse selectiveInverse(const TransferFunction& plant, double fs, int m,
                                const InverseRule& rule, const std::string& field = "inverse");

/// A user-supplied z^-m Phat^-1: checked proper (causal) and stable. @throws InputError.
NominalInverse givenInverse(const TransferFunction& plant, const TransferFunction& given, int m,
                            const std::string& field = "inverse.given");

/// Zeros, poles and gain: k prod(z - z_i) / prod(z - p_i).
struct Zpk {
    std::vector<cplx> zeros, poles;
    double k = 1.0;
};

/// Baseline controller for a double-integrator-like plant: PI-lead
/// C(z) = k (z - z_lead)(z - z_i) / ((z - p_lead)(z - 1)), lead zero/pole at fc/sqrt(ratio) and
/// fc*sqrt(ratio) (matched pole-zero mapping), integral zero at fi, and k set so |P C| = 1 at fc.
Zpk designPiLead(const TransferFunction& plant, double fs, double fcHz, double ratio, double fiHz);

}  // namespace waterbed
