// `waterbed analyze`: the closed loop with the DOB: stability (Y eq. 6), baseline margins,
// robust stability and the peak sensitivity.

#include <QJsonArray>
#include <QJsonObject>
#include <cmath>
#include <string>

#include "app/cli_common.h"
#include "app/command.h"
#include "core/decibel.h"
#include "core/errors.h"
#include "core/loop_analysis.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

QJsonObject analysisJson(const LoopAnalysis& a, const std::vector<std::string>& warnings) {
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
    QJsonArray w;
    for (const std::string& s : warnings) {
        w.append(QString::fromStdString(s));
    }
    o["warnings"] = w;
    return o;
}

QString analysisText(const LoopAnalysis& a, const std::vector<std::string>& warnings) {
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
    for (const std::string& w : warnings) {
        t += QStringLiteral("warning: %1\n").arg(QString::fromStdString(w));
    }
    return t;
}

/// Magnitudes beyond this cannot go through the analysis's products and ratios in double
/// precision (|P| |Phat^-1| |Q| / |1 + P C| and the like): 1e150 squared is still finite.
constexpr double kMaxComputableMagnitude = 1e150;

/// After a figure came out non-finite: names the transfer function whose frequency response
/// leaves the computable range (issue 11 item 6: a plant gain of 1e-300 made the nominal
/// inverse 1e300 and "robustMargin.ratio is not finite" exit 1, an internal fault). Throws
/// InputError naming it; returns if every block is within range (a genuine internal fault).
void requireComputableScale(const DesignRun& run) {
    const LoopModel& loop = run.built->loop;
    const bool truePlant = run.project && run.project->truePlant;
    struct Block {
        const TransferFunction* tf;
        const char* field;
        const char* what;
    };
    const Block blocks[] = {{&loop.zmPhatInv, "plant", "the nominal inverse Phat^-1"},
                            {&loop.plant, truePlant ? "truePlant" : "plant", "|P|"},
                            {&loop.controller, "controller", "|C|"}};
    constexpr int kPoints = 512;
    for (const Block& b : blocks) {
        for (int i = 0; i < kPoints; ++i) {
            // Log-spaced from 1e-5 fs to the Nyquist frequency.
            const double w =
                3.14159265358979323846 * std::pow(10.0, -5.0 * (1.0 - i / (kPoints - 1.0)));
            const double mag = std::abs(b.tf->evalW(w));
            const bool zeroOk = b.tf == &loop.controller;  // C = 0: the open baseline loop
            if (!std::isfinite(mag) || mag > kMaxComputableMagnitude ||
                (mag < 1.0 / kMaxComputableMagnitude && !(zeroOk && mag == 0.0))) {
                throw InputError(
                    b.field,
                    std::string(b.field) + ": " + b.what + " reaches " +
                        (std::isfinite(mag) ? fmt(mag).toStdString() : std::string("infinity")) +
                        " at " + fmt(w / (2.0 * 3.14159265358979323846) * loop.fs).toStdString() +
                        " Hz; the analysis needs every block's magnitude within [1e-150, 1e150] "
                        "(rescale the units of the plant or the controller)");
            }
        }
    }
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
        QJsonObject json;
        try {
            json = analysisJson(a, run.warnings);  // names any non-finite field
        } catch (const NumericError&) {
            requireComputableScale(run);  // bad input: InputError naming the block
            throw;
        }
        const QByteArray out = cl.isSet(QStringLiteral("json"))
                                   ? jsonBytes(json)
                                   : analysisText(a, run.warnings).toUtf8();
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
