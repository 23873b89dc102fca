#pragma once
/// @file
/// The whole design a user saves: sample rate, plant, inverse rule, controller and Q design.
/// (Serialization lives outside core/, in app/project_io.*, on QJsonDocument.)

#include <optional>
#include <string>
#include <vector>

#include "core/continuous.h"
#include "core/design.h"
#include "core/frf.h"
#include "core/loop_model.h"
#include "core/plant.h"
#include "core/quantize.h"
#include "core/requirements.h"

namespace waterbed {

/// The highest degree of a transfer function's numerator or denominator (coefficients beyond
/// degree + 1, or more zeros or poles, are refused). Physical plant and controller models are of
/// degree ~2-30 (a wafer stage with a dozen resonances is ~30); 100 leaves ample room, and keeps
/// every root finding and analysis of a project well under a second (issue 11 item 3: the dense
/// eigen-solver took 13.7 s at degree 180 and minutes at 1000).
inline constexpr int kMaxTfDegree = 100;

/// How a transfer function was entered; kept so that saving writes back what the user typed.
struct TfSpec {
    /// S: continuous time, discretized at the project's fs (core/continuous.h).
    enum class Form { Z, ZInverse, Zpk, S };
    Form form = Form::Z;
    /// Z: descending powers of z; ZInverse: ascending in z^-1; S: descending powers of s.
    std::vector<double> num, den;
    std::vector<cplx> zeros, poles;  ///< Zpk (z-plane); S with sFactored (s-plane, rad/s)
    double k = 1.0;                  ///< Zpk / S-factored gain
    bool sFactored = false;          ///< S: zeros/poles/k instead of num/den
    Discretization discretize;       ///< S only: how G(s) becomes G(z) at fs
    int delaySamples = 0;            ///< any form: an extra z^-delaySamples, 0..kMaxDelaySamples
    friend bool operator==(const TfSpec&, const TfSpec&) = default;

    /// @throws InputError naming `field` (".num", ".zeros", ... beyond kMaxTfDegree). `allowZero`
    /// admits a zero numerator (controller C = 0). Form S needs the sample rate: use the overload
    /// with fs (this one refuses it).
    TransferFunction build(const std::string& field, bool allowZero = false) const;
    /// Any form at the sample rate `fs` (form S is discretized, the delay applied). Notes such as
    /// an aliased continuous root are appended to `warnings` when it is given.
    /// @throws InputError naming `field` ("plant.discretize.method", "plant.delaySamples", ...)
    TransferFunction build(const std::string& field, double fs, bool allowZero = false,
                           std::vector<std::string>* warnings = nullptr) const;

private:
    TransferFunction buildUndelayed(const std::string& field, double fs, bool allowZero,
                                    std::vector<std::string>* warnings) const;
};

/// Largest `delaySamples` of a transfer function.
constexpr int kMaxDelaySamples = 100;

struct Project {
    std::string name;
    std::string description;
    TfSpec plant;                     ///< nominal plant model P_n (source of the nominal inverse)
    std::optional<TfSpec> truePlant;  ///< plant used for mismatch analysis; default: P_n
    InverseRule inverse;
    /// inverse.kind = Given: the user's z^-m Phat^-1 (JSON `inverse.given`, any TF form).
    std::optional<TfSpec> givenInverse;
    TfSpec controller;
    DesignSpec design;  ///< design.fs is the project's sample rate
    /// A measured frequency response of the plant (core/frf.h), kept inline in the project.
    std::optional<MeasuredFrf> measuredPlant;
    /// What the design must achieve (core/requirements.h); empty: no requirements.
    Requirements requirements;
    /// The target arithmetic of the DOB's filters (issue 17, core/quantize.h); JSON
    /// `implementation`. Absent: none chosen (the figures are those of double).
    std::optional<ImplementationSpec> implementation;
    friend bool operator==(const Project&, const Project&) = default;
};

/// Builds the loop (nominal inverse, Q) and collects warnings.
/// @throws InputError for any invalid field.
struct BuiltProject {
    LoopModel loop;
    NominalInverse inverse;
    std::vector<std::string> warnings;
    /// The measured plant's points below fs/2 (empty without a measured plant).
    MeasuredPoints measured;
};
BuiltProject buildProject(const Project& p);

}  // namespace waterbed
