#include "core/project.h"

#include "core/errors.h"

namespace waterbed {

TransferFunction TfSpec::build(const std::string& field, bool allowZero) const {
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
    const int m = p.design.m;
    switch (p.inverse.kind) {
        case InverseRule::Kind::Given:
            if (!p.givenInverse) {
                throw InputError("inverse.given",
                                 "inverse.kind = \"given\" needs inverse.given "
                                 "(the z^-m Phat^-1 filter, num/den)");
            }
            b.inverse = givenInverse(plant, p.givenInverse->build("inverse.given"), m);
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
    b.loop.plant = p.truePlant ? p.truePlant->build("truePlant") : plant;
    b.loop.controller = p.controller.build("controller", true);
    b.loop.zmPhatInv = b.inverse.zmPhatInv;
    b.loop.q = QDesign::design(p.design);
    b.warnings.insert(b.warnings.end(), b.loop.q.warnings().begin(), b.loop.q.warnings().end());
    return b;
}

}  // namespace waterbed
