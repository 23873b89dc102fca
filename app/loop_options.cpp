#include "app/loop_options.h"

#include <cmath>

#include "core/errors.h"
#include "io/loop_import.h"
#include "io/mat_import.h"
#include "io/names.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

struct Role {
    const char* option;  ///< "plant"
    const char* what;    ///< for the help text
};
constexpr Role kRoles[] = {{"plant", "nominal plant P_n"},
                           {"true-plant", "true plant P (model mismatch, Y eq. 9)"},
                           {"controller", "baseline controller C"}};

QString opt(const char* role, const char* suffix = "") {
    return QString::fromLatin1(role) + QString::fromLatin1(suffix);
}

template <typename E, std::size_t N>
E choiceOption(const CommandLine& cl, const QString& name, const io::EnumName<E> (&table)[N]) {
    const std::string v = cl.value(name).toStdString();
    if (const std::optional<E> e = io::fromName(table, v)) {
        return *e;
    }
    const std::string f = "--" + name.toStdString();
    throw InputError(f, f + " = \"" + v + "\" is not allowed: expected one of " +
                            io::nameList(table, ", ", ", ", "\""));
}

/// The TF of one role from its options, or nullopt if none of them was given.
std::optional<ParsedTf> roleTf(const CommandLine& cl, const Role& r) {
    const QString text = opt(r.option), file = opt(r.option, "-file"), mat = opt(r.option, "-mat");
    const int given = int(cl.isSet(text)) + int(cl.isSet(file)) + int(cl.isSet(mat));
    if (given == 0) {
        return std::nullopt;
    }
    if (given > 1) {
        throw InputError("--" + text.toStdString(),
                         "--" + text.toStdString() + ", --" + file.toStdString() + " and --" +
                             mat.toStdString() + " exclude each other; give one");
    }
    if (cl.isSet(text)) {
        const std::string f = "--" + text.toStdString();
        const std::string v = cl.value(text).toStdString();
        // A bare num/den pair ("[1 2] / [1 -0.5]") is not offered: MATLAB's own lines are.
        return parseMatlabTf(v, f);
    }
    std::optional<ParsedTf> out;
    if (cl.isSet(file)) {
        const std::string f = "--" + file.toStdString();
        withOption(f.c_str(), [&] { out = io::readCoefficientFile(cl.value(file)); });
        return out;
    }
    const std::string f = "--" + mat.toStdString();
    // Not a structured binding: clang 14 cannot capture bindings in the lambda below.
    const auto spec = io::splitMatSpec(cl.value(mat), f);
    const auto& path = spec.first;
    const auto& names = spec.second;
    TfSpec::Form form = TfSpec::Form::Z;
    if (cl.isSet(QStringLiteral("mat-form"))) {
        form = choiceOption(cl, QStringLiteral("mat-form"), io::kTfFormNames);
    }
    withOption(f.c_str(), [&] { out = io::importMatTf(path, names, form, f); });
    return out;
}

}  // namespace

void addLoopOptions(CommandLine& cl, bool frf) {
    cl.loopOptions = true;
    cl.frfOption = frf;
    for (const Role& r : kRoles) {
        cl.addOption({opt(r.option),
                      QStringLiteral("The %1 as a MATLAB/Octave line: tf(num, den, Ts), "
                                     "zpk(z, p, k, Ts), filt(num, den, Ts), tf(num, den) "
                                     "(continuous). Replaces the project's.")
                          .arg(QString::fromLatin1(r.what)),
                      QStringLiteral("TF")});
        cl.addOption({opt(r.option, "-file"),
                      QStringLiteral("The %1 from a coefficient file (`num: ...`, `den: ...`, "
                                     "docs/project-format.md).")
                          .arg(QString::fromLatin1(r.what)),
                      QStringLiteral("FILE")});
        cl.addOption({opt(r.option, "-mat"),
                      QStringLiteral("The %1 from variables of a MATLAB/Octave .mat file "
                                     "(v5, v7, v7.3): FILE.mat:NUM,DEN or FILE.mat:Z,P,K.")
                          .arg(QString::fromLatin1(r.what)),
                      QStringLiteral("SPEC")});
    }
    cl.addOption({"mat-form",
                  "How NUM,DEN of a .mat file read: z (descending powers of z, MATLAB's tf; "
                  "default), zinv (ascending powers of z^-1, MATLAB's filt) or s (continuous).",
                  "FORM"});
    cl.addOption({"discretize",
                  "How continuous (s) models given on the command line are discretized: zoh "
                  "(default), tustin or matched.",
                  "METHOD"});
    cl.addOption({"prewarp", "Tustin prewarp frequency in Hz, (0, fs/2).", "HZ"});
    cl.addOption({"save-project",
                  "Save the project (with the loop and design options, and --arith where the "
                  "command has it, applied) to FILE.",
                  "FILE"});
    if (frf) {
        cl.addOption({"frf",
                      "Measured plant frequency response, CSV: hz, mag_db, phase_deg or hz, re, "
                      "im (header optional, # comments). Replaces the project's.",
                      "FILE"});
        cl.addOption({"frf-convention",
                      "The columns of an --frf file without a header: re_im or mag_db_phase_deg.",
                      "NAME"});
    }
}

bool applyLoopOptions(const CommandLine& cl, std::optional<Source>& source, DesignSpec& spec,
                      std::vector<std::string>& notes) {
    bool changed = false;
    const bool fsGiven = cl.isSet(QStringLiteral("fs")) || source.has_value();
    std::optional<double> tsFs;  // the rate the given TFs carry
    std::optional<ParsedTf> tfs[3];
    for (std::size_t i = 0; i < 3; ++i) {
        tfs[i] = roleTf(cl, kRoles[i]);
        if (!tfs[i] || !tfs[i]->ts) {
            continue;
        }
        const double fs = 1.0 / *tfs[i]->ts;
        const std::string f = "--" + std::string(kRoles[i].option);
        if (fsGiven && std::abs(fs - spec.fs) > 1e-9 * spec.fs) {
            throw InputError(
                f, f + ": the sample time " + formatExact(*tfs[i]->ts) + " s (" + formatExact(fs) +
                       " Hz) differs from the project's fs = " + formatExact(spec.fs) + " Hz");
        }
        if (tsFs && std::abs(fs - *tsFs) > 1e-9 * fs) {
            throw InputError(f, f + ": the sample time differs from the other transfer function's");
        }
        tsFs = fs;
    }
    if (!source) {
        if (!tfs[0]) {
            for (std::size_t i = 1; i < 3; ++i) {
                if (tfs[i]) {
                    throw InputError("--plant", "--" + std::string(kRoles[i].option) +
                                                    " without a project needs the plant too: "
                                                    "give --plant, --plant-file or --plant-mat");
                }
            }
            return false;  // no loop on the command line
        }
        Source s;
        s.project.name = "command line";
        s.project.controller.form = TfSpec::Form::ZInverse;  // C = 0: the open baseline
        s.project.controller.num = {0.0};
        s.project.controller.den = {1.0};
        source = std::move(s);
        if (!cl.isSet(QStringLiteral("fs"))) {
            if (!tsFs) {
                throw InputError("--fs",
                                 "--fs: a plant given on the command line without a "
                                 "sample time needs --fs HZ");
            }
            spec.fs = *tsFs;
        }
        if (!tfs[2]) {
            notes.push_back("no controller given: C = 0 (the baseline loop is open)");
        }
        changed = true;
    }
    Project& p = source->project;
    for (std::size_t i = 0; i < 3; ++i) {
        if (!tfs[i]) {
            continue;
        }
        TfSpec t = tfs[i]->spec;
        if (t.form == TfSpec::Form::S) {
            if (cl.isSet(QStringLiteral("discretize"))) {
                t.discretize.method =
                    choiceOption(cl, QStringLiteral("discretize"), io::kDiscretizeMethodNames);
            }
            if (cl.isSet(QStringLiteral("prewarp"))) {
                t.discretize.prewarpHz = optionDouble(cl, QStringLiteral("prewarp"));
            }
        }
        (i == 0 ? p.plant : i == 1 ? p.truePlant.emplace() : p.controller) = t;
        changed = true;
    }
    if (cl.frfOption && cl.isSet(QStringLiteral("frf"))) {
        std::optional<MeasuredFrf::Convention> c;
        if (cl.isSet(QStringLiteral("frf-convention"))) {
            c = choiceOption(cl, QStringLiteral("frf-convention"), io::kFrfConventionNames);
        }
        withOption("--frf", [&] { p.measuredPlant = io::readFrfFile(cl.value("frf"), c); });
        changed = true;
    }
    if (changed) {
        source->built.reset();
    }
    return changed;
}

void saveProjectIfAsked(const CommandLine& cl, const DesignRun& run) {
    if (!cl.loopOptions || !cl.isSet(QStringLiteral("save-project")) || !run.project) {
        return;
    }
    io::ProjectDocument d;
    d.project = *run.project;
    d.scenario = run.scenario;
    if (cl.arithOption && cl.isSet(QStringLiteral("arith"))) {
        d.project.implementation = implementationOf(cl, run);  // --arith is a project choice too
    }
    withOption("--save-project",
               [&] { io::saveProjectDocument(d, cl.value(QStringLiteral("save-project"))); });
}

}  // namespace waterbed::app
