#include "core/project.h"

#include <cmath>

#include "core/errors.h"

namespace waterbed {

namespace {

void requireDegree(const std::string& field, std::size_t count, bool coefficients) {
    const std::size_t limit = static_cast<std::size_t>(kMaxTfDegree) + (coefficients ? 1 : 0);
    if (count > limit) {
        throw InputError(field, field + " has " + std::to_string(count) +
                                    (coefficients ? " coefficients" : " entries") +
                                    ": allowed at most " + std::to_string(limit) + " (degree " +
                                    std::to_string(kMaxTfDegree) + ")");
    }
}

}  // namespace

TransferFunction TfSpec::build(const std::string& field, bool allowZero) const {
    return build(field, NAN, allowZero, nullptr);
}

namespace {

TransferFunction buildContinuous(const TfSpec& tf, const std::string& field, double fs,
                                 bool allowZero, std::vector<std::string>* warnings) {
    if (!std::isfinite(fs)) {
        throw InputError(field, field +
                                    ": a continuous-time transfer function (form \"s\") needs the "
                                    "sample rate to be discretized");
    }
    SZpk g;
    if (tf.sFactored) {
        g = SZpk{tf.zeros, tf.poles, tf.k};
        validateSZpk(g, field, allowZero);
    } else {
        g = sZpkFromCoefficients(tf.num, tf.den, fs, field, allowZero);
    }
    Discretized d = discretize(g, fs, tf.discretize, field);
    if (warnings) {
        warnings->insert(warnings->end(), d.warnings.begin(), d.warnings.end());
    }
    return d.tf;
}

}  // namespace

TransferFunction TfSpec::build(const std::string& field, double fs, bool allowZero,
                               std::vector<std::string>* warnings) const {
    if (delaySamples < 0 || delaySamples > kMaxDelaySamples) {
        throw InputError(field + ".delaySamples",
                         field + ".delaySamples = " + std::to_string(delaySamples) +
                             " is out of range: allowed 0 to " + std::to_string(kMaxDelaySamples));
    }
    TransferFunction tf = buildUndelayed(field, fs, allowZero, warnings);
    if (delaySamples > 0) {
        tf.num.factors.insert(tf.num.factors.begin(), Polynomial::delay(delaySamples));
    }
    return tf;
}

TransferFunction TfSpec::buildUndelayed(const std::string& field, double fs, bool allowZero,
                                        std::vector<std::string>* warnings) const {
    // Checked first: root finding is cubic in the degree (issue 11 item 3).
    if (form == Form::Zpk || (form == Form::S && sFactored)) {
        requireDegree(field + ".zeros", zeros.size(), false);
        requireDegree(field + ".poles", poles.size(), false);
    } else {
        requireDegree(field + ".num", num.size(), true);
        requireDegree(field + ".den", den.size(), true);
    }
    switch (form) {
        case Form::Z:
            return TransferFunction::fromZ(num, den, field, allowZero);
        case Form::ZInverse:
            return TransferFunction::fromX(num, den, field, allowZero);
        case Form::Zpk:
            if (allowZero && k == 0.0) {
                return TransferFunction::fromX({0.0}, {1.0}, field, true);
            }
            return TransferFunction::fromZpk(zeros, poles, k, field);
        case Form::S:
            return buildContinuous(*this, field, fs, allowZero, warnings);
    }
    throw InputError(field, field + ": unknown form");
}

BuiltProject buildProject(const Project& p) {
    validate(p.design);
    validateRequirements(p.requirements, p.design.fs);
    if (p.implementation) {
        validate(*p.implementation);
    }
    BuiltProject b;
    const double fs = p.design.fs;
    const TransferFunction plant = p.plant.build("plant", fs, false, &b.warnings);
    const int m = p.design.m;
    switch (p.inverse.kind) {
        case InverseRule::Kind::Given:
            if (!p.givenInverse) {
                throw InputError("inverse.given",
                                 "inverse.kind = \"given\" needs inverse.given "
                                 "(the z^-m Phat^-1 filter, num/den)");
            }
            b.inverse = givenInverse(
                plant, p.givenInverse->build("inverse.given", fs, false, &b.warnings), m);
            break;
        case InverseRule::Kind::Selective:
            b.inverse = selectiveInverse(plant, fs, m, p.inverse, "inverse");
            break;
        default:
            b.inverse = nominalInverse(plant, fs, p.inverse, "inverse");
            break;
    }
    if (m < b.inverse.m) {
        throw InputError("design.m", "design.m = " + std::to_string(m) +
                                         " is smaller than the plant's relative degree " +
                                         std::to_string(b.inverse.m) +
                                         ": z^-m Phat^-1 would not be causal");
    }
    if (m > b.inverse.m && !b.inverse.delayIncluded) {
        b.warnings.push_back("design.m = " + std::to_string(m) +
                             " exceeds the plant's relative degree " + std::to_string(b.inverse.m) +
                             ": the nominal inverse gets " + std::to_string(m - b.inverse.m) +
                             " extra delay(s)");
        b.inverse.zmPhatInv.num.factors.push_back(Polynomial::delay(m - b.inverse.m));
    }
    b.warnings.insert(b.warnings.end(), b.inverse.warnings.begin(), b.inverse.warnings.end());
    b.loop.fs = fs;
    b.loop.plant = p.truePlant ? p.truePlant->build("truePlant", fs, false, &b.warnings) : plant;
    b.loop.controller = p.controller.build("controller", fs, true, &b.warnings);
    b.loop.zmPhatInv = b.inverse.zmPhatInv;
    b.loop.q = QDesign::design(p.design);
    b.warnings.insert(b.warnings.end(), b.loop.q.warnings().begin(), b.loop.q.warnings().end());
    if (p.measuredPlant) {
        validateFrf(*p.measuredPlant, "measuredPlant");
        b.measured = usablePoints(*p.measuredPlant, fs);
        if (b.measured.dropped > 0) {
            b.warnings.push_back(frfDroppedWarning(b.measured, fs));
        }
    }
    return b;
}

}  // namespace waterbed
