// `waterbed bench-ui`: edit-to-repaint latency of the design window (ui/ui_bench.h).

#include <QApplication>
#include <QJsonObject>

#include "app/cli_common.h"
#include "app/command.h"
#include "core/errors.h"
#include "ui/ui_bench.h"

namespace waterbed::app {

namespace {

QJsonObject statsJson(const ui::LatencyStats& s) {
    return {{"p50Ms", s.p50Ms}, {"p95Ms", s.p95Ms}, {"maxMs", s.maxMs}, {"samples", s.samples}};
}

int parseInt(const CommandLine& cl, const char* name, int lo, int hi) {
    bool ok = false;
    const QString text = cl.value(QString::fromLatin1(name));
    const int v = text.toInt(&ok);
    if (!ok || v < lo || v > hi) {
        throw InputError(std::string("--") + name,
                         std::string("--") + name + " = " + text.toStdString() +
                             " is invalid: expected an integer in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
    }
    return v;
}

int runBenchUi(const QStringList& args) {
    CommandLine cl(
        QStringLiteral("bench-ui"),
        QStringLiteral("Measures the design window's latency from an edit (alpha slider step, "
                       "band-marker drag step) to all visible plots repainted, in an offscreen "
                       "window. Prints p50Ms, p95Ms and maxMs."));
    cl.addJsonOption();
    cl.addOption(
        {"bands", "Number of bands of the benchmark project, 1..24 (default 10).", "N", "10"});
    cl.addOption(
        {"steps", "Slider steps, and as many drag steps, 1..100000 (default 200).", "K", "200"});
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("bench-ui"), [&] {
        ui::UiBenchOptions o;
        o.bands = parseInt(cl, "bands", 1, kMaxBands);
        o.steps = parseInt(cl, "steps", 1, 100000);
        if (!qobject_cast<QApplication*>(QCoreApplication::instance())) {
            printError(QStringLiteral("bench-ui: needs a QApplication (internal error)"));
            return int{kFailure};
        }
        const ui::UiBenchResult r = ui::runUiBench(o);
        if (cl.isSet(QStringLiteral("json"))) {
            QJsonObject j = statsJson(r.all);
            j.insert("bands", r.bands);
            j.insert("visiblePlots", r.visiblePlots);
            j.insert("slider", statsJson(r.slider));
            j.insert("drag", statsJson(r.drag));
            j.insert("recompute", statsJson(r.recompute));
            writeOutput({}, jsonBytes(j));
        } else {
            const auto line = [](const char* what, const ui::LatencyStats& s) {
                return QStringLiteral("%1 p50 %2 ms  p95 %3 ms  max %4 ms  (%5 edits)\n")
                    .arg(QString::fromLatin1(what).leftJustified(10))
                    .arg(s.p50Ms, 0, 'f', 2)
                    .arg(s.p95Ms, 0, 'f', 2)
                    .arg(s.maxMs, 0, 'f', 2)
                    .arg(s.samples);
            };
            printOut(
                QStringLiteral("%1 bands, %2 visible plots\n").arg(r.bands).arg(r.visiblePlots) +
                line("all", r.all) + line("slider", r.slider) + line("drag", r.drag) +
                line("recompute", r.recompute));
        }
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("bench-ui"),
     QStringLiteral("Measure the design window's edit-to-repaint latency (--bands N --steps K)."),
     &runBenchUi}};

}  // namespace

}  // namespace waterbed::app
