#pragma once
/// @file
/// The whole design a user saves: sample rate, plant, inverse rule, controller and Q design.
/// (Serialization lives outside core/, in app/project_io.*, on QJsonDocument.)

#include <optional>
#include <string>
#include <vector>

#include "core/design.h"
#include "core/loop_model.h"
#include "core/plant.h"

namespace waterbed {

/// The highest degree of a transfer function's numerator or denominator (coefficients beyond
/// degree + 1, or more zeros or poles, are refused). Physical plant and controller models are of
/// degree ~2-30 (a wafer stage with a dozen resonances is ~30); 100 leaves ample room, and keeps
/// every root finding and analysis of a project well under a second (issue 11 item 3: the dense
/// eigen-solver took 13.7 s at degree 180 and minutes at 1000).
inline constexpr int kMaxTfDegree = 100;

/// How a transfer function was entered; kept so that saving writes back what the user typed.
struct TfSpec {
    enum class Form { Z, ZInverse, Zpk };
    Form form = Form::Z;
    std::vector<double> num, den;    ///< Z: descending powers of z; ZInverse: ascending in z^-1
    std::vector<cplx> zeros, poles;  ///< Zpk
    double k = 1.0;                  ///< Zpk gain
    friend bool operator==(const TfSpec&, const TfSpec&) = default;

    /// @throws InputError naming `field` (".num", ".zeros", ... beyond kMaxTfDegree). `allowZero`
    /// admits a zero numerator (controller C = 0).
    TransferFunction build(const std::string& field, bool allowZero = false) const;
};

struct Project {
    std::string name;
    std::string description;
    TfSpec plant;                     ///< nominal plant model P_n (source of the nominal inverse)
    std::optional<TfSpec> truePlant;  ///< plant used for mismatch analysis; default: P_n
    InverseRule inverse;
    TfSpec controller;
    DesignSpec design;  ///< design.fs is the project's sample rate
    friend bool operator==(const Project&, const Project&) = default;
};

/// Builds the loop (nominal inverse, Q) and collects warnings.
/// @throws InputError for any invalid field.
struct BuiltProject {
    LoopModel loop;
    NominalInverse inverse;
    std::vector<std::string> warnings;
};
BuiltProject buildProject(const Project& p);

}  // namespace waterbed
