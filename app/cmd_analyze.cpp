// `waterbed analyze`: the closed loop with the DOB: stability (Y eq. 6), baseline margins,
// robust stability and the peak sensitivity; the loop gain's margins with and without the DOB
// and the analysis with a measured plant (issue 13).

#include <QJsonArray>
#include <QJsonObject>
#include <cmath>
#include <string>

#include "app/cli_common.h"
#include "app/command.h"
#include "app/loop_options.h"
#include "core/decibel.h"
#include "core/errors.h"
#include "core/loop_analysis.h"
#include "core/measured_analysis.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

QJsonValue finiteOrNull(const std::optional<double>& v, const std::string& field) {
    return v ? io::finiteJson(*v, field) : QJsonValue(QJsonValue::Null);
}

QJsonObject peakJson(const Peak& p, const char* valueKey, const std::string& field) {
    return QJsonObject{{valueKey, io::finiteJson(p.value, field + "." + valueKey)},
                       {"hz", io::finiteJson(p.hz, field + ".hz")}};
}

constexpr const char* kUnstableReason = "the closed loop is unstable: margins are not meaningful";

/// Margins of one loop as engineers read them (issue 13, section 2): upper and lower gain
/// margins, every crossover, the modulus margin; null plus a reason where there is no number
/// (no crossover, an infinite margin, an unstable loop).
void addMargins(QJsonObject& o, const LoopMargins& m, const std::string& f) {
    o["stable"] = m.stable;
    if (!m.stable) {
        for (const char* k : {"gainMarginDb", "lowerGainMarginDb", "phaseMarginDeg", "crossoverHz",
                              "modulusMargin"}) {
            o[k] = QJsonValue(QJsonValue::Null);
        }
        o["gainMarginInfinite"] = false;
        o["marginsReason"] = kUnstableReason;
        return;
    }
    const auto& up = m.upperGainMargin;
    const auto& low = m.lowerGainMargin;
    o["gainMarginDb"] =
        finiteOrNull(up ? std::optional(up->gainMarginDb) : std::nullopt, f + ".gainMarginDb");
    o["gainMarginHz"] =
        finiteOrNull(up ? std::optional(up->hz) : std::nullopt, f + ".gainMarginHz");
    o["gainMarginInfinite"] = !up;
    o["lowerGainMarginDb"] = finiteOrNull(low ? std::optional(low->gainMarginDb) : std::nullopt,
                                          f + ".lowerGainMarginDb");
    o["lowerGainMarginHz"] =
        finiteOrNull(low ? std::optional(low->hz) : std::nullopt, f + ".lowerGainMarginHz");
    const auto& pm = m.phaseMargin;
    o["phaseMarginDeg"] =
        finiteOrNull(pm ? std::optional(pm->phaseMarginDeg) : std::nullopt, f + ".phaseMarginDeg");
    o["crossoverHz"] = finiteOrNull(pm ? std::optional(pm->hz) : std::nullopt, f + ".crossoverHz");
    if (!pm) {
        o["noCrossoverReason"] = QString::fromStdString(m.noCrossoverReason);
    }
    QJsonArray gc, pc;
    for (const GainCrossover& g : m.gainCrossovers) {
        gc.append(
            QJsonObject{{"hz", io::finiteJson(g.hz, f + ".crossovers.hz")},
                        {"phaseMarginDeg",
                         io::finiteJson(g.phaseMarginDeg, f + ".crossovers.phaseMarginDeg")}});
    }
    for (const PhaseCrossover& p : m.phaseCrossovers) {
        pc.append(QJsonObject{
            {"hz", io::finiteJson(p.hz, f + ".phaseCrossovers.hz")},
            {"gainMarginDb", io::finiteJson(p.gainMarginDb, f + ".phaseCrossovers.gainMarginDb")}});
    }
    o["crossovers"] = gc;
    o["phaseCrossovers"] = pc;
    o["modulusMargin"] = io::finiteJson(m.modulusMargin, f + ".modulusMargin");
}

QJsonObject analysisJson(const LoopAnalysis& a, const std::optional<MeasuredAnalysis>& measured,
                         const std::vector<std::string>& warnings, const NominalInverse& inv) {
    QJsonObject baseline;
    addMargins(baseline, a.baseline, "baseline");
    baseline["peakSensitivity"] =
        peakJson(a.peakBaselineSensitivity, "value", "baseline.peakSensitivity");
    QJsonObject withDob;
    addMargins(withDob, a.withDob, "withDob");
    withDob["maxPoleRadius"] = io::finiteJson(a.maxPoleRadius, "withDob.maxPoleRadius");
    withDob["peakSensitivity"] = peakJson(a.peakSensitivity, "value", "withDob.peakSensitivity");

    QJsonObject o;
    o["stable"] = a.stable;
    o["maxPoleRadius"] = io::finiteJson(a.maxPoleRadius, "maxPoleRadius");
    o["baseline"] = baseline;
    o["withDob"] = withDob;
    o["robustMargin"] = peakJson(a.robustMargin, "ratio", "robustMargin");
    // Robust stability (Y sec. 3) is a statement about a stable nominal loop only.
    o["robustlyStable"] = a.stable && a.robustMargin.value < 1.0;
    o["peakSensitivity"] = peakJson(a.peakSensitivity, "value", "peakSensitivity");
    if (measured) {
        const MeasuredAnalysis& m = *measured;
        o["measured"] = QJsonObject{
            {"points", static_cast<double>(m.points)},
            {"dropped", static_cast<double>(m.dropped)},
            {"robustMargin", peakJson(m.robustMargin, "ratio", "measured.robustMargin")},
            {"robustlyStable", a.stable && m.robustMargin.value < 1.0},
            {"peakSensitivity", peakJson(m.peakSensitivity, "value", "measured.peakSensitivity")},
            {"peakBaselineSensitivity",
             peakJson(m.peakBaselineSensitivity, "value", "measured.peakBaselineSensitivity")},
            {"peakMultiplicativeError",
             peakJson(m.peakMultiplicativeError, "value", "measured.peakMultiplicativeError")},
            {"peakModelError", peakJson(m.peakModelError, "value", "measured.peakModelError")}};
    }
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

QString marginsText(const LoopMargins& m) {
    if (!m.stable) {
        return QStringLiteral("UNSTABLE closed loop: no margins (they are not meaningful)");
    }
    QString t = QStringLiteral("gain margin %1")
                    .arg(m.upperGainMargin
                             ? fmt(m.upperGainMargin->gainMarginDb) + QStringLiteral(" dB at ") +
                                   fmt(m.upperGainMargin->hz) + QStringLiteral(" Hz")
                             : QStringLiteral("infinite"));
    if (m.lowerGainMargin) {
        t += QStringLiteral(", lower gain margin %1 dB at %2 Hz")
                 .arg(fmt(m.lowerGainMargin->gainMarginDb), fmt(m.lowerGainMargin->hz));
    }
    if (m.phaseMargin) {
        t += QStringLiteral(", phase margin %1 deg, crossover %2 Hz")
                 .arg(fmt(m.phaseMargin->phaseMarginDeg), fmt(m.phaseMargin->hz));
        if (m.gainCrossovers.size() > 1) {
            QStringList all;
            for (const GainCrossover& g : m.gainCrossovers) {
                all << QStringLiteral("%1 Hz (%2 deg)").arg(fmt(g.hz), fmt(g.phaseMarginDeg));
            }
            t += QStringLiteral("; crossovers ") + all.join(QStringLiteral(", "));
        }
    } else {
        t += QStringLiteral(", ") + QString::fromStdString(m.noCrossoverReason);
    }
    t += QStringLiteral(", modulus margin %1").arg(fmt(m.modulusMargin));
    return t;
}

QString analysisText(const LoopAnalysis& a, const std::optional<MeasuredAnalysis>& measured,
                     const std::vector<std::string>& warnings, const NominalInverse& inv) {
    QString t;
    t += QStringLiteral("Closed loop with DOB (Y eq. 6): %1, max pole radius %2\n")
             .arg(a.stable ? QStringLiteral("stable") : QStringLiteral("UNSTABLE"),
                  fmt(a.maxPoleRadius));
    t += QStringLiteral("Baseline loop P C: %1\n").arg(marginsText(a.baseline));
    t += QStringLiteral("  peak |S_o| %1 (%2 dB) at %3 Hz\n")
             .arg(fmt(a.peakBaselineSensitivity.value), fmt(toDb(a.peakBaselineSensitivity.value)),
                  fmt(a.peakBaselineSensitivity.hz));
    t += QStringLiteral("Loop with DOB P C~ (Y eq. 5): %1\n").arg(marginsText(a.withDob));
    t += QStringLiteral("Robust stability max |Q (P Phat^-1 - 1)| / |1 + P C| = %1 at %2 Hz (%3)\n")
             .arg(fmt(a.robustMargin.value), fmt(a.robustMargin.hz),
                  !a.stable                    ? QStringLiteral("the loop is unstable")
                  : a.robustMargin.value < 1.0 ? QStringLiteral("< 1: robustly stable")
                                               : QStringLiteral(">= 1: not guaranteed"));
    t += QStringLiteral("Peak |S| with DOB: %1 (%2 dB) at %3 Hz\n")
             .arg(fmt(a.peakSensitivity.value), fmt(toDb(a.peakSensitivity.value)),
                  fmt(a.peakSensitivity.hz));
    if (measured) {
        const MeasuredAnalysis& m = *measured;
        t += QStringLiteral(
                 "Measured plant (%1 points): robust-stability ratio %2 at %3 Hz, "
                 "peak |S| %4 (%5 dB) at %6 Hz\n")
                 .arg(QString::number(m.points), fmt(m.robustMargin.value), fmt(m.robustMargin.hz),
                      fmt(m.peakSensitivity.value), fmt(toDb(m.peakSensitivity.value)),
                      fmt(m.peakSensitivity.hz));
    }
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
    addLoopOptions(cl, true);
    cl.addJsonOption();
    cl.addOutOption(QStringLiteral("Write the output to FILE instead of standard output."));
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("analyze"), [&] {
        const DesignRun run = runDesign(cl, true);
        const LoopAnalysis a = analyzeLoop(run.built->loop);
        const NominalInverse& inv = run.built->inverse;
        std::optional<MeasuredAnalysis> measured;
        if (!run.built->measured.empty()) {
            measured = analyzeMeasured(run.built->loop, run.built->measured);
        }
        QJsonObject json;
        try {
            json = analysisJson(a, measured, run.warnings, inv);  // names any non-finite field
        } catch (const NumericError&) {
            requireComputableScale(run);  // bad input: InputError naming the block
            throw;
        }
        const QByteArray out = cl.isSet(QStringLiteral("json"))
                                   ? jsonBytes(json)
                                   : analysisText(a, measured, run.warnings, inv).toUtf8();
        saveProjectIfAsked(cl, run);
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
