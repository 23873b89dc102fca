// `waterbed design`: designs Q and prints the coefficients and the design figures.

#include <QJsonArray>
#include <QJsonObject>
#include <cmath>

#include "app/cli_common.h"
#include "app/command.h"
#include "app/loop_options.h"
#include "app/requirements_json.h"
#include "core/decibel.h"
#include "core/waterbed_metrics.h"
#include "io/export.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

QJsonArray numbers(const std::vector<double>& v, const std::string& field) {
    QJsonArray a;
    for (std::size_t i = 0; i < v.size(); ++i) {
        a.append(io::finiteJson(v[i], field + "[" + std::to_string(i) + "]"));
    }
    return a;
}

QJsonObject peak(const Peak& p, const std::string& field) {
    return {{"value", io::finiteJson(p.value, field + ".value")},
            {"hz", io::finiteJson(p.hz, field + ".hz")}};
}

QJsonObject designJson(const DesignRun& run, const WaterbedMetrics& m,
                       const std::optional<ImplementationReport>& impl) {
    const QDesign& q = run.design;
    const DesignSpec& spec = q.spec();
    QJsonObject o;
    o["design"] = io::designToJson(spec);
    o["alpha"] = io::finiteJson(spec.alpha, "alpha");
    std::vector<double> widths;
    for (double hz : spec.bandsHz) {
        widths.push_back(alphaToWidthHz(spec.alpha, hz, spec.fs));
    }
    o["widthHz"] = numbers(widths, "widthHz");
    o["diophantineResidual"] = io::finiteJson(q.diophantineResidual(), "diophantineResidual");

    QJsonArray sos;
    const std::vector<io::SosRow> rows = q.qSos().rows();
    for (std::size_t r = 0; r < rows.size(); ++r) {
        sos.append(numbers(std::vector<double>(rows[r].begin(), rows[r].end()),
                           "q.sos[" + std::to_string(r) + "]"));
    }
    o["q"] = QJsonObject{{"num", numbers(q.qNum().coeffs(), "q.num")},
                         {"den", numbers(q.qDen().coeffs(), "q.den")},
                         {"sos", sos}};
    // K is FIR only for the direct method; the multi-Q K of O eq. (14) is IIR.
    o["k"] =
        q.k().empty() ? QJsonValue(QJsonValue::Null) : QJsonValue(numbers(q.k().coeffs(), "k"));

    QJsonObject metrics;
    metrics["peakAmplification"] = peak(m.peakAmplification, "metrics.peakAmplification");
    metrics["bodeIntegral"] = QJsonObject{
        {"numeric", io::finiteJson(m.bodeNumeric, "metrics.bodeIntegral.numeric")},
        {"theory", io::finiteJson(m.bodeTheory, "metrics.bodeIntegral.theory")},
        {"difference",
         io::finiteJson(m.bodeNumeric - m.bodeTheory, "metrics.bodeIntegral.difference")}};
    metrics["bandAttenuationDb"] = numbers(m.bandAttenuationDb, "metrics.bandAttenuationDb");
    QJsonArray stop;
    for (std::size_t i = 0; i < m.stopbands.size(); ++i) {
        const std::string f = "metrics.stopbands[" + std::to_string(i) + "]";
        stop.append(QJsonObject{{"loHz", io::finiteJson(m.stopbands[i].loHz, f + ".loHz")},
                                {"hiHz", io::finiteJson(m.stopbands[i].hiHz, f + ".hiHz")}});
    }
    metrics["stopbands"] = stop;
    metrics["qStable"] = m.qStable;
    metrics["qMaxPoleRadius"] = io::finiteJson(m.qMaxPoleRadius, "metrics.qMaxPoleRadius");
    metrics["hasUnstableQZero"] = m.hasUnstableQZero;
    metrics["corollary6Bound"] = io::finiteJson(m.corollary6Bound, "metrics.corollary6Bound");
    o["metrics"] = metrics;
    if (impl) {
        o["implementation"] = io::implementationJson(*impl);
    }

    QJsonArray warnings;
    for (const std::string& w : run.warnings) {
        warnings.append(QString::fromStdString(w));
    }
    if (impl) {
        for (const std::string& w : impl->warnings) {
            warnings.append(QString::fromStdString(w));
        }
    }
    o["warnings"] = warnings;
    return o;
}

QString implementationText(const ImplementationReport& r) {
    QString t = QStringLiteral("Implementation %1 (%2 sections): %3\n")
                    .arg(QString::fromStdString(r.label),
                         r.spec.structure == SectionStructure::Df1 ? QStringLiteral("DF1")
                                                                   : QStringLiteral("DF2T"),
                         r.stable ? QStringLiteral("every section stable")
                                  : QStringLiteral("UNSTABLE section"));
    for (const BandImplementation& b : r.bands) {
        t += QStringLiteral("  %1 Hz: notch shift %2 Hz, attenuation %3 dB (double %4 dB)\n")
                 .arg(fmtInput(b.hz), fmt(b.shiftHz), fmt(b.attenuationDb),
                      fmt(b.referenceAttenuationDb));
    }
    for (const QuantizedFilter& f : r.filters) {
        double radius = 0.0;
        for (const QuantizedSection& s : f.sections) {
            radius = std::max(radius, s.poleRadius);
        }
        t += QStringLiteral("  %1: %2 sections, max pole radius %3\n")
                 .arg(QString::fromStdString(f.id))
                 .arg(f.sections.size())
                 .arg(fmt(radius));
    }
    for (const std::string& w : r.warnings) {
        t += QStringLiteral("warning: %1\n").arg(QString::fromStdString(w));
    }
    return t;
}

QString designText(const DesignRun& run, const WaterbedMetrics& m) {
    const QDesign& q = run.design;
    const DesignSpec& s = q.spec();
    QString t;
    QStringList bands;
    for (double hz : s.bandsHz) {
        bands << fmtInput(hz);
    }
    t += QStringLiteral("Q design: %1, m = %2, fs = %3 Hz, bands (Hz): %4\n")
             .arg(s.method == Method::Direct ? QStringLiteral("direct") : QStringLiteral("multi-Q"))
             .arg(s.m)
             .arg(fmtInput(s.fs), bands.join(QStringLiteral(", ")));
    t += QStringLiteral("  alpha = %1, beta = %2, g = %3, k = %4, eta = %5\n")
             .arg(fmtInput(s.alpha), fmtInput(s.beta), fmtInput(s.g), fmtInput(s.k0),
                  s.eta ? fmtInput(*s.eta) : QStringLiteral("off"));
    QStringList zeros;
    for (const FixedZero& z : s.fixedZeros) {
        zeros << fixedZeroToString(z);
    }
    if (!zeros.isEmpty()) {
        t += QStringLiteral("  fixed zeros: %1\n").arg(zeros.join(QStringLiteral(", ")));
    }
    t += QStringLiteral("  prototype notch width at each band: ");
    QStringList widths;
    for (double hz : s.bandsHz) {
        widths << fmt(alphaToWidthHz(s.alpha, hz, s.fs)) + QStringLiteral(" Hz");
    }
    t += widths.join(QStringLiteral(", ")) + QLatin1Char('\n');
    t += QStringLiteral("Q: %1 sections, %2 (max pole radius %3); Diophantine residual %4\n")
             .arg(q.qSos().sections().size())
             .arg(m.qStable ? QStringLiteral("stable") : QStringLiteral("UNSTABLE"))
             .arg(fmt(m.qMaxPoleRadius), fmt(q.diophantineResidual()));
    t += QStringLiteral("|1 - z^-m Q|: peak %1 (%2 dB) at %3 Hz\n")
             .arg(fmt(m.peakAmplification.value), fmt(toDb(m.peakAmplification.value)),
                  fmt(m.peakAmplification.hz));
    for (std::size_t i = 0; i < s.bandsHz.size() && i < m.bandAttenuationDb.size(); ++i) {
        t += QStringLiteral("  attenuation at %1 Hz: %2 dB\n")
                 .arg(fmtInput(s.bandsHz[i]), fmt(m.bandAttenuationDb[i]));
    }
    for (const StopBand& b : m.stopbands) {
        t += QStringLiteral("  -3 dB stop band: %1 .. %2 Hz (%3 Hz wide)\n")
                 .arg(fmt(b.loHz), fmt(b.hiHz), fmt(b.hiHz - b.loHz));
    }
    t += QStringLiteral(
             "Bode integral of ln|1 - z^-m Q| over [0, pi]: numeric %1, theory %2 "
             "(Y Corollary 4), difference %3\n")
             .arg(fmt(m.bodeNumeric), fmt(m.bodeTheory), fmt(m.bodeNumeric - m.bodeTheory));
    if (m.hasUnstableQZero) {
        t += QStringLiteral("Q has an unstable zero: ||1 - z^-m Q||_inf >= %1 (Y eq. 16)\n")
                 .arg(fmt(m.corollary6Bound));
    }
    for (const std::string& w : run.warnings) {
        t += QStringLiteral("warning: %1\n").arg(QString::fromStdString(w));
    }
    return t;
}

/// Issue 16: the project's requirements, each met or violated with its margin, when it has any.
void addRequirements(const DesignRun& run, QJsonObject& json) {
    if (!run.project || run.project->requirements.empty() || !run.built) {
        return;
    }
    LoopModel loop = run.built->loop;
    loop.q = run.design;
    const RequirementsReport r = evaluateRequirements(loop, run.project->requirements);
    json["requirements"] = requirementsJson(r);
    json["requirementsMet"] = r.allMet;
}

int runDesignCommand(const QStringList& args) {
    CommandLine cl(QStringLiteral("design"),
                   QStringLiteral("Designs the Q filter and prints its coefficients and figures. "
                                  "Command-line values override the project's."));
    cl.addSourceOptions();
    cl.addDesignOptions();
    addLoopOptions(cl, false);
    cl.addJsonOption();
    cl.addArithOption();
    cl.addOutOption(QStringLiteral("Write the output to FILE instead of standard output."));
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("design"), [&] {
        const DesignRun run = runDesign(cl, false);
        const WaterbedMetrics m = designMetrics(run.design);
        std::optional<ImplementationReport> impl;
        if (const std::optional<ImplementationSpec> spec = implementationOf(cl, run)) {
            impl = implementationReport(run, *spec);
        }
        // The JSON form names every field that is not finite; build it for the summary too, so
        // the guard is the same for both outputs.
        QJsonObject json = designJson(run, m, impl);
        addRequirements(run, json);
        const QByteArray out =
            cl.isSet(QStringLiteral("json"))
                ? jsonBytes(json)
                : (designText(run, m) + (impl ? implementationText(*impl) : QString())).toUtf8();
        saveProjectIfAsked(cl, run);
        writeOutput(cl.value(QStringLiteral("out")), out);
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("design"),
     QStringLiteral("Design Q (direct or multi-Q) and print coefficients and figures."),
     &runDesignCommand}};

}  // namespace

}  // namespace waterbed::app
