#include "core/project.h"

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
    // Checked first: root finding is cubic in the degree (issue 11 item 3).
    if (form == Form::Zpk) {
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
    }
    throw InputError(field, field + ": unknown form");
}

BuiltProject buildProject(const Project& p) {
    validate(p.design);
    BuiltProject b;
    const double fs = p.design.fs;
    const TransferFunction plant = p.plant.build("plant");
    b.inverse = nominalInverse(plant, fs, p.inverse, "inverse");
    const int m = p.design.m;
    if (m < b.inverse.m) {
        throw InputError("design.m", "design.m = " + std::to_string(m) +
                                         " is smaller than the plant's relative degree " +
                                         std::to_string(b.inverse.m) +
                                         ": z^-m Phat^-1 would not be causal");
    }
    if (m > b.inverse.m) {
        b.warnings.push_back("design.m = " + std::to_string(m) +
                             " exceeds the plant's relative degree " + std::to_string(b.inverse.m) +
                             ": the nominal inverse gets " + std::to_string(m - b.inverse.m) +
                             " extra delay(s)");
        b.inverse.zmPhatInv.num.factors.push_back(Polynomial::delay(m - b.inverse.m));
    }
    b.warnings.insert(b.warnings.end(), b.inverse.warnings.begin(), b.inverse.warnings.end());
    b.loop.fs = fs;
    b.loop.plant = p.truePlant ? p.truePlant->build("truePlant") : plant;
    b.loop.controller = p.controller.build("controller", true);
    b.loop.zmPhatInv = b.inverse.zmPhatInv;
    b.loop.q = QDesign::design(p.design);
    b.warnings.insert(b.warnings.end(), b.loop.q.warnings().begin(), b.loop.q.warnings().end());
    return b;
}

}  // namespace waterbed
