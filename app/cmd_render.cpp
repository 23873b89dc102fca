// `waterbed render`: the design window or its simulation tab as a PNG, without a display
// (offscreen platform).

#include <QApplication>
#include <QBuffer>
#include <QImage>
#include <QRegularExpression>

#include "app/cli_common.h"
#include "app/command.h"
#include "core/errors.h"
#include "io/project_io.h"
#include "ui/render.h"

namespace waterbed::app {

namespace {

constexpr int kMinSide = 200;
constexpr int kMaxSide = 8000;

QSize parseSize(const QString& text) {
    static const QRegularExpression re(QStringLiteral("^(\\d{1,5})x(\\d{1,5})$"));
    const QRegularExpressionMatch m = re.match(text);
    const int w = m.hasMatch() ? m.captured(1).toInt() : 0;
    const int h = m.hasMatch() ? m.captured(2).toInt() : 0;
    if (w < kMinSide || w > kMaxSide || h < kMinSide || h > kMaxSide) {
        throw InputError("--size", "--size = " + text.toStdString() +
                                       " is invalid: expected WxH with each side in [" +
                                       std::to_string(kMinSide) + ", " + std::to_string(kMaxSide) +
                                       "] pixels");
    }
    return {w, h};
}

int runRender(const QStringList& args) {
    CommandLine cl(QStringLiteral("render"),
                   QStringLiteral("Renders the design window on a project, or its simulation "
                                  "tab after running the project's scenario (default: the tab's "
                                  "starting scenario), as a PNG image (no display needed: the "
                                  "offscreen platform is used unless QT_QPA_PLATFORM says "
                                  "otherwise)."));
    cl.addSourceOptions();
    cl.addOutOption(QStringLiteral("Write the PNG image to FILE (required)."));
    cl.addOption({"size", "Window size in pixels (default 1400x900).", "WxH", "1400x900"});
    cl.addOption({"tab", "What to render: design (default), simulation, loop or tradeoff.", "TAB",
                  "design"});
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("render"), [&] {
        const QString out = cl.value(QStringLiteral("out"));
        if (out.isEmpty()) {
            throw InputError("--out", "--out FILE is required");
        }
        const QSize size = parseSize(cl.value(QStringLiteral("size")));
        const QString tab = cl.value(QStringLiteral("tab"));
        if (tab != QLatin1String("design") && tab != QLatin1String("simulation") &&
            tab != QLatin1String("loop") && tab != QLatin1String("tradeoff")) {
            throw InputError("--tab", "--tab = \"" + tab.toStdString() +
                                          "\": allowed design, simulation, loop, tradeoff");
        }
        const Source source = requireSource(cl);
        const Project& project = source.project;
        if (!qobject_cast<QApplication*>(QCoreApplication::instance())) {
            printError(QStringLiteral("render: needs a QApplication (internal error)"));
            return int{kFailure};
        }
        const std::optional<sim::Scenario>& scenario = source.scenario;
        const QImage image =
            tab == QLatin1String("simulation") ? ui::renderSimulationTab(project, scenario, size)
            : tab == QLatin1String("loop")     ? ui::renderLoopTab(project, size)
            : tab == QLatin1String("tradeoff") ? ui::renderTradeoffTab(project, size)
                                               : ui::renderDesignWindow(project, size);
        QByteArray png;
        QBuffer buffer(&png);
        buffer.open(QIODevice::WriteOnly);
        if (image.isNull() || !image.save(&buffer, "PNG")) {
            printError(QStringLiteral("render: could not encode the image"));
            return int{kFailure};
        }
        writeOutput(out, png);
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("render"),
     QStringLiteral("Render the design window or the simulation tab (--tab) as a PNG."),
     &runRender}};

}  // namespace

}  // namespace waterbed::app
