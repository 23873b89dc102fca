// `waterbed tune`: tunes the design to requirements (issue 16): alpha always, beta, g, eta and
// the method when freed; prints whether the specification is feasible, the chosen parameters,
// the result's metrics, each requirement's margin and the Bode-integral certificate.

#include <QJsonArray>
#include <QJsonObject>

#include "app/cli_common.h"
#include "app/command.h"
#include "app/requirements_json.h"
#include "core/decibel.h"
#include "core/tuner.h"
#include "core/waterbed_metrics.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

/// The project's requirements with the command line's on top: --require-attenuation replaces
/// the band requirements, each cap option replaces the project's value.
Requirements requirementsOf(const CommandLine& cl, const Project& p) {
    Requirements r = p.requirements;
    const double fs = p.design.fs;
    const QStringList bands = cl.parser().values(QStringLiteral("require-attenuation"));
    if (!bands.isEmpty()) {
        r.bands.clear();
        for (const QString& b : bands) {
            r.bands.push_back(parseAttenuationRequirement(b, fs, "--require-attenuation"));
        }
    }
    auto capOption = [&cl](const char* name, std::optional<double>& into, double lo, double hi,
                           bool hiClosed) {
        const QString n = QLatin1String(name);
        if (cl.isSet(n)) {
            into = optionDouble(cl, n);
            requireRange(std::string("--") + name, *into, lo, hi, true, hiClosed);
        }
    };
    capOption("max-amplification", r.maxAmplificationDb, -kMaxRequirementDb, kMaxRequirementDb,
              true);
    capOption("max-sensitivity", r.maxSensitivityDb, -kMaxRequirementDb, kMaxRequirementDb, true);
    capOption("min-robust-margin", r.minRobustMargin, 0.0, 1.0, false);
    return r;
}

/// --free alpha,beta,g,eta,method
TuneFree freeOf(const CommandLine& cl) {
    TuneFree f;
    if (!cl.isSet(QStringLiteral("free"))) {
        return f;
    }
    for (const QString& w : cl.value(QStringLiteral("free")).split(QLatin1Char(','))) {
        const QString t = w.trimmed();
        if (t == QLatin1String("beta")) {
            f.beta = true;
        } else if (t == QLatin1String("g")) {
            f.g = true;
        } else if (t == QLatin1String("eta")) {
            f.eta = true;
        } else if (t == QLatin1String("method")) {
            f.method = true;
        } else if (t != QLatin1String("alpha")) {
            throw InputError("--free", "--free: '" + t.toStdString() +
                                           "' is not a design parameter: allowed a "
                                           "comma-separated list of alpha, beta, g, eta, method");
        }
    }
    return f;
}

QJsonObject parametersJson(const DesignSpec& s) {
    return {{"alpha", io::finiteJson(s.alpha, "parameters.alpha")},
            {"beta", io::finiteJson(s.beta, "parameters.beta")},
            {"g", io::finiteJson(s.g, "parameters.g")},
            {"eta", s.eta ? io::finiteJson(*s.eta, "parameters.eta") : QJsonValue()},
            {"method", s.method == Method::Direct ? "direct" : "multi-q"}};
}

QJsonObject certificateJson(const TuneCertificate& c) {
    const std::string f = "certificate.";
    return {{"applies", c.applies},
            {"proven", c.proven},
            {"attenuationArea", io::finiteJson(c.attenuationArea, f + "attenuationArea")},
            {"zeroDelayCredit", io::finiteJson(c.zeroDelayCredit, f + "zeroDelayCredit")},
            {"remainingRad", io::finiteJson(c.remainingRad, f + "remainingRad")},
            {"remainingHz", io::finiteJson(c.remainingHz, f + "remainingHz")},
            {"capArea", io::finiteJson(c.capArea, f + "capArea")},
            {"minPeakDb", io::finiteJson(c.minPeakDb, f + "minPeakDb")},
            {"capCoversRemainder", c.capCoversRemainder}};
}

QJsonObject tuneJson(const TuneResult& t, const WaterbedMetrics& m) {
    QJsonObject o;
    o["feasible"] = t.feasible;
    o["parameters"] = parametersJson(t.spec);
    o["design"] = io::designToJson(t.spec);
    o["metrics"] = QJsonObject{
        {"peakAmplificationDb",
         io::finiteJson(toDb(m.peakAmplification.value), "metrics.peakAmplificationDb")},
        {"peakAmplificationHz",
         io::finiteJson(m.peakAmplification.hz, "metrics.peakAmplificationHz")},
        {"bodeIntegral", io::finiteJson(m.bodeNumeric, "metrics.bodeIntegral")}};
    QJsonArray att;
    for (std::size_t i = 0; i < m.bandAttenuationDb.size(); ++i) {
        att.append(io::finiteJson(m.bandAttenuationDb[i],
                                  "metrics.bandAttenuationDb[" + std::to_string(i) + "]"));
    }
    QJsonObject metrics = o["metrics"].toObject();
    metrics["bandAttenuationDb"] = att;
    o["metrics"] = metrics;
    o["requirements"] = requirementsJson(t.report);
    o["worstMarginDb"] = io::finiteJson(t.report.worstMarginDb, "worstMarginDb");
    o["evaluations"] = t.evaluations;
    o["certificate"] = certificateJson(t.certificate);
    return o;
}

QString tuneText(const TuneResult& t, const WaterbedMetrics& m) {
    const DesignSpec& s = t.spec;
    QString out = t.feasible ? QStringLiteral("Feasible: every requirement is met.\n")
                             : QStringLiteral(
                                   "Infeasible: no design found meets every "
                                   "requirement; the closest one:\n");
    out +=
        QStringLiteral("  %1, alpha = %2, beta = %3, g = %4, eta = %5\n")
            .arg(s.method == Method::Direct ? QStringLiteral("direct") : QStringLiteral("multi-Q"),
                 fmtInput(s.alpha), fmtInput(s.beta), fmtInput(s.g),
                 s.eta ? fmtInput(*s.eta) : QStringLiteral("off"));
    out += QStringLiteral("  peak |1 - z^-m Q| %1 dB at %2 Hz\n")
               .arg(fmt(toDb(m.peakAmplification.value)), fmt(m.peakAmplification.hz));
    for (const RequirementResult& r : t.report.results) {
        out +=
            QStringLiteral("  %1: %2, margin %3 dB\n")
                .arg(QString::fromStdString(r.name),
                     r.met ? QStringLiteral("met") : QStringLiteral("VIOLATED"), fmt(r.marginDb));
    }
    const TuneCertificate& c = t.certificate;
    if (c.applies) {
        out +=
            QStringLiteral(
                "Bode integral (Y Corollary 4): the bands need %1 Np rad of attenuation%5; "
                "the remaining %2 Hz must then peak at >= %3 dB%4\n")
                .arg(fmt(c.attenuationArea), fmt(c.remainingHz), fmt(c.minPeakDb),
                     c.proven ? QStringLiteral(" (the cap allows at most %1 Np rad: "
                                               "proven infeasible)")
                                    .arg(fmt(c.capArea))
                              : QString(),
                     c.zeroDelayCredit > 0 ? QStringLiteral(", of which m = 0 with k < 1 waives %1")
                                                 .arg(fmt(c.zeroDelayCredit))
                                           : QString());
    }
    return out;
}

void saveTuned(const CommandLine& cl, const Source& src, const Requirements& req,
               const TuneResult& t) {
    io::ProjectDocument d;
    d.project = src.project;
    d.project.design = t.spec;
    d.project.requirements = req;
    d.scenario = src.scenario;
    io::validateProjectDocument(d);
    withOption("--save-project",
               [&] { io::saveProjectDocument(d, cl.value(QStringLiteral("save-project"))); });
}

int runTuneCommand(const QStringList& args) {
    CommandLine cl(QStringLiteral("tune"),
                   QStringLiteral("Tunes the design to requirements: alpha always, and the "
                                  "parameters --free names; m and the bands stay."));
    cl.addSourceOptions();
    cl.addOption({"require-attenuation",
                  "At least DB dB of attenuation of |1 - z^-m Q| over WIDTH_HZ centred on HZ "
                  "(repeatable; replaces the project's band requirements).",
                  "HZ:DB:WIDTH_HZ"});
    cl.addOption({"max-amplification", "Peak |1 - z^-m Q| at most DB dB.", "DB"});
    cl.addOption({"max-sensitivity", "Peak |S| at most DB dB.", "DB"});
    cl.addOption({"min-robust-margin",
                  "Robust-stability margin at least R in [0, 1): max |Q (P Phat^-1 - 1)| / "
                  "|1 + P C| <= 1 - R.",
                  "R"});
    cl.addOption({"free", "Also let the tuner change these: alpha,beta,g,eta,method.", "LIST"});
    cl.addOption(
        {"save-project", "Write the tuned project (with its requirements) to FILE.", "FILE"});
    cl.addJsonOption();
    cl.addOutOption(QStringLiteral("Write the output to FILE instead of standard output."));
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("tune"), [&] {
        const Source src = requireSource(cl);
        const Requirements req = requirementsOf(cl, src.project);
        const TuneFree free = freeOf(cl);
        if (req.empty()) {
            throw InputError("--require-attenuation",
                             "nothing to tune to: the project has no requirements; give "
                             "--require-attenuation, --max-amplification, --max-sensitivity or "
                             "--min-robust-margin");
        }
        const BuiltProject built = src.built ? *src.built : buildProject(src.project);
        const TuneResult t = tune(built.loop, req, free);
        const WaterbedMetrics m = designMetrics(QDesign::design(t.spec));
        const QJsonObject json = tuneJson(t, m);
        const QByteArray out =
            cl.isSet(QStringLiteral("json")) ? jsonBytes(json) : tuneText(t, m).toUtf8();
        if (cl.isSet(QStringLiteral("save-project"))) {
            saveTuned(cl, src, req, t);
        }
        writeOutput(cl.value(QStringLiteral("out")), out);
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("tune"),
     QStringLiteral("Tune the design to requirements (feasible design or a certificate)."),
     &runTuneCommand}};

}  // namespace

}  // namespace waterbed::app
