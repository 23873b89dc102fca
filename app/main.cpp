// The `waterbed` executable: subcommands run headless on QCoreApplication (no display needed);
// without any argument it opens the design window on the wafer-stage preset (offering to recover
// a crashed session's work), `waterbed FILE.json` opens the window on a project file. Where no
// window can be shown (offscreen platform, no display) it prints the help instead.

#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>
#include <QIcon>
#include <QStringList>
#include <algorithm>
#include <cstring>
#include <memory>

#include "app/cli_common.h"
#include "app/command.h"
#include "core/presets.h"
#include "ui/design_document.h"
#include "ui/file_controller.h"
#include "ui/main_window.h"

namespace {

QString helpText(const QCommandLineParser& parser) {
    QString text = parser.helpText();
    const qsizetype nl = text.indexOf(QLatin1Char('\n'));
    text.replace(0, nl,
                 QStringLiteral("Usage: waterbed [--help | --version] <command> [options]\n"
                                "       waterbed [FILE.json]   (the design window; no FILE: "
                                "the wafer-stage preset)"));
    text += QStringLiteral("\nCommands:\n");
    qsizetype width = 0;
    for (const waterbed::app::Command& c : waterbed::app::commands()) {
        width = std::max(width, c.name.size());
    }
    for (const waterbed::app::Command& c : waterbed::app::commands()) {
        text += QStringLiteral("  %1  %2\n").arg(c.name.leftJustified(width), c.summary);
    }
    text += QStringLiteral("\nRun `waterbed <command> --help` for the options of a command.\n");
    return text;
}

/// The application object must exist before Qt parses the command line, so the subcommand is
/// found by hand: the top-level options take no value, so it is the first non-option argument.
const char* commandName(int argc, char* argv[]) {
    for (int i = 1; i < argc; ++i) {
        if (argv[i][0] != '-') {
            return argv[i];
        }
    }
    return "";
}

bool canShowWindow() {
    const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
    if (platform == "offscreen" || platform == "minimal") {
        return false;
    }
    return !platform.isEmpty() || qEnvironmentVariableIsSet("DISPLAY") ||
           qEnvironmentVariableIsSet("WAYLAND_DISPLAY");
}

}  // namespace

int main(int argc, char* argv[]) {
    using namespace waterbed::app;
    // Commands that draw widgets: they run on a QApplication, offscreen unless told otherwise.
    const char* name = commandName(argc, argv);
    const bool render = std::strcmp(name, "render") == 0 || std::strcmp(name, "bench-ui") == 0;
    // `waterbed FILE`: a project file (not a command name) opens the window on it.
    const bool fileArgument = argc == 2 && argv[1][0] != '-' &&
                              !waterbed::app::findCommand(QString::fromLocal8Bit(argv[1])) &&
                              QFileInfo(QString::fromLocal8Bit(argv[1])).isFile();
    const bool gui = (argc == 1 || fileArgument) && canShowWindow();
    if (render && !qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    std::unique_ptr<QCoreApplication> appObject;
    if (gui || render) {
        appObject = std::make_unique<QApplication>(argc, argv);
    } else {
        appObject = std::make_unique<QCoreApplication>(argc, argv);
    }
    QCoreApplication::setOrganizationName(QStringLiteral("Waterbed"));
    QCoreApplication::setApplicationName(QStringLiteral("waterbed"));
    QCoreApplication::setApplicationVersion(QStringLiteral(WATERBED_VERSION));
    if (qobject_cast<QApplication*>(appObject.get())) {
        QGuiApplication::setDesktopFileName(QStringLiteral("io.github.waterbed.Waterbed"));
        QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/waterbed.svg")));
    }

    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Waterbed: narrow-band disturbance-observer Q-filter design."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("command"), QStringLiteral("Subcommand to run."));
    // Everything after the command name belongs to the command's own parser.
    parser.setOptionsAfterPositionalArgumentsMode(QCommandLineParser::ParseAsPositionalArguments);

    const QStringList args = QCoreApplication::arguments();
    if (!parser.parse(args)) {
        printError(QStringLiteral("waterbed: %1\nRun `waterbed --help` for the commands.")
                       .arg(parser.errorText()));
        return kBadInput;
    }
    if (parser.isSet(QStringLiteral("version"))) {
        printOut(QStringLiteral("waterbed %1").arg(QCoreApplication::applicationVersion()));
        return kOk;
    }
    if (gui) {
        waterbed::ui::DesignDocument doc(waterbed::preset("wafer-stage"));
        waterbed::ui::MainWindow window(&doc);
        window.show();
        if (fileArgument) {
            // A bad file leaves the preset open and says why in a message box.
            window.files()->openFile(QString::fromLocal8Bit(argv[1]));
        } else {
            window.files()->offerRecovery();
        }
        return QCoreApplication::exec();
    }
    if (fileArgument) {
        printError(QStringLiteral("waterbed: cannot open a window on %1: no display (use a "
                                  "subcommand, e.g. `waterbed analyze --project %1`)")
                       .arg(QString::fromLocal8Bit(argv[1])));
        return kFailure;
    }
    const QStringList positional = parser.positionalArguments();
    if (parser.isSet(QStringLiteral("help")) || positional.isEmpty()) {
        printOut(helpText(parser));
        return kOk;
    }
    const Command* cmd = findCommand(positional.constFirst());
    if (!cmd) {
        printError(QStringLiteral("waterbed: unknown command '%1'\nRun `waterbed --help` for the "
                                  "commands.")
                       .arg(positional.constFirst()));
        return kBadInput;
    }
    // The command sees "program command options..." (see Command::run).
    return cmd->run(QStringList{args.constFirst()} + positional);
}
