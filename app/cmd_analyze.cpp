// `waterbed analyze`: the closed loop with the DOB: stability (Y eq. 6), baseline margins,
// robust stability and the peak sensitivity.

#include <QJsonArray>
#include <QJsonObject>

#include "app/cli_common.h"
#include "app/command.h"
#include "core/decibel.h"
#include "core/loop_analysis.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

QJsonObject analysisJson(const LoopAnalysis& a, const std::vector<std::string>& warnings,
                         const NominalInverse& inv) {
    QJsonObject baseline;
    // An infinite gain margin (the phase never crosses -180 degrees) is not a number: JSON
    // gets null plus an explicit flag.
    baseline["gainMarginDb"] = a.gainMarginInfinite
                                   ? QJsonValue(QJsonValue::Null)
                                   : io::finiteJson(a.gainMarginDb, "baseline.gainMarginDb");
    baseline["gainMarginInfinite"] = a.gainMarginInfinite;
    baseline["phaseMarginDeg"] = io::finiteJson(a.phaseMarginDeg, "baseline.phaseMarginDeg");
    baseline["crossoverHz"] = io::finiteJson(a.crossoverHz, "baseline.crossoverHz");
    baseline["peakSensitivity"] = QJsonObject{
        {"value",
         io::finiteJson(a.peakBaselineSensitivity.value, "baseline.peakSensitivity.value")},
        {"hz", io::finiteJson(a.peakBaselineSensitivity.hz, "baseline.peakSensitivity.hz")}};

    QJsonObject o;
    o["stable"] = a.stable;
    o["maxPoleRadius"] = io::finiteJson(a.maxPoleRadius, "maxPoleRadius");
    o["baseline"] = baseline;
    o["robustMargin"] =
        QJsonObject{{"ratio", io::finiteJson(a.robustMargin.value, "robustMargin.ratio")},
                    {"hz", io::finiteJson(a.robustMargin.hz, "robustMargin.hz")}};
    o["robustlyStable"] = a.robustMargin.value < 1.0;
    o["peakSensitivity"] =
        QJsonObject{{"value", io::finiteJson(a.peakSensitivity.value, "peakSensitivity.value")},
                    {"hz", io::finiteJson(a.peakSensitivity.hz, "peakSensitivity.hz")}};
    if (inv.fitErrorMax >= 0.0) {
        // Issue 15: the selective inverse's relative error |z^m P F - 1| over its fit region.
        o["inverseFit"] = QJsonObject{
            {"maxRelativeError", io::finiteJson(inv.fitErrorMax, "inverseFit.maxRelativeError")},
            {"rmsRelativeError", io::finiteJson(inv.fitErrorRms, "inverseFit.rmsRelativeError")}};
    }
    QJsonArray w;
    for (const std::string& s : warnings) {
        w.append(QString::fromStdString(s));
    }
    o["warnings"] = w;
    return o;
}

QString analysisText(const LoopAnalysis& a, const std::vector<std::string>& warnings,
                     const NominalInverse& inv) {
    QString t;
    t += QStringLiteral("Closed loop with DOB (Y eq. 6): %1, max pole radius %2\n")
             .arg(a.stable ? QStringLiteral("stable") : QStringLiteral("UNSTABLE"),
                  fmt(a.maxPoleRadius));
    t += QStringLiteral("Baseline loop P C: gain margin %1, phase margin %2 deg, crossover %3 Hz\n")
             .arg(a.gainMarginInfinite ? QStringLiteral("infinite")
                                       : fmt(a.gainMarginDb) + QStringLiteral(" dB"),
                  fmt(a.phaseMarginDeg), fmt(a.crossoverHz));
    t += QStringLiteral("  peak |S_o| %1 (%2 dB) at %3 Hz\n")
             .arg(fmt(a.peakBaselineSensitivity.value), fmt(toDb(a.peakBaselineSensitivity.value)),
                  fmt(a.peakBaselineSensitivity.hz));
    t += QStringLiteral("Robust stability max |Q (P Phat^-1 - 1)| / |1 + P C| = %1 at %2 Hz (%3)\n")
             .arg(fmt(a.robustMargin.value), fmt(a.robustMargin.hz),
                  a.robustMargin.value < 1.0 ? QStringLiteral("< 1: robustly stable")
                                             : QStringLiteral(">= 1: not guaranteed"));
    t += QStringLiteral("Peak |S| with DOB: %1 (%2 dB) at %3 Hz\n")
             .arg(fmt(a.peakSensitivity.value), fmt(toDb(a.peakSensitivity.value)),
                  fmt(a.peakSensitivity.hz));
    if (inv.fitErrorMax >= 0.0) {
        t += QStringLiteral(
                 "Selective inverse fit error |z^m P F - 1| over the region: max %1 "
                 "(%2 dB), rms %3\n")
                 .arg(fmt(inv.fitErrorMax), fmt(toDb(inv.fitErrorMax)), fmt(inv.fitErrorRms));
    }
    for (const std::string& w : warnings) {
        t += QStringLiteral("warning: %1\n").arg(QString::fromStdString(w));
    }
    return t;
}

int runAnalyze(const QStringList& args) {
    CommandLine cl(QStringLiteral("analyze"),
                   QStringLiteral("Analyzes the loop P, C, Q: stability, margins, robust "
                                  "stability and peak sensitivity. Needs a project or preset."));
    cl.addSourceOptions();
    cl.addDesignOptions();
    cl.addJsonOption();
    cl.addOutOption(QStringLiteral("Write the output to FILE instead of standard output."));
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("analyze"), [&] {
        const DesignRun run = runDesign(cl, true);
        const LoopAnalysis a = analyzeLoop(run.built->loop);
        const NominalInverse& inv = run.built->inverse;
        const QJsonObject json = analysisJson(a, run.warnings, inv);  // names non-finite fields
        const QByteArray out = cl.isSet(QStringLiteral("json"))
                                   ? jsonBytes(json)
                                   : analysisText(a, run.warnings, inv).toUtf8();
        writeOutput(cl.value(QStringLiteral("out")), out);
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("analyze"),
     QStringLiteral("Loop stability, margins, robust-stability margin and peak |S|."),
     &runAnalyze}};

}  // namespace

}  // namespace waterbed::app
