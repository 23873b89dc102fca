#pragma once
/// @file
/// What the subcommands share: option sets, parsing of numbers and fixed zeros with field names
/// in every error, loading the project the user named, and atomic output.

#include <QByteArray>
#include <QCommandLineParser>
#include <QJsonObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/project.h"
#include "core/sim/scenario.h"
#include "io/errors.h"

namespace waterbed::app {

// The I/O layer's exceptions, as every command catches them (guarded()).
using io::IoError;
using io::NumericError;

/// A command's parser with the option groups it needs. Options are added by the add*() calls;
/// parse() then checks the command line.
class CommandLine {
public:
    CommandLine(QString command, const QString& description);

    QCommandLineParser& parser() { return m_parser; }
    const QCommandLineParser& parser() const { return m_parser; }

    /// --project FILE | --preset NAME
    void addSourceOptions();
    /// --fs --m --band... --alpha | --width --beta --gain --eta --k --method --zero...
    void addDesignOptions();
    void addJsonOption();
    /// --arith double | float32 | q15 | q23 | q31 | qM.N (issue 17, core/quantize.h)
    void addArithOption();
    /// --out FILE (`-` or absent: standard output)
    void addOutOption(const QString& description);
    void addOption(const QCommandLineOption& option) { m_parser.addOption(option); }

    /// Parses `args` (program name, command name, options). Returns an exit code if the command
    /// must stop here: 0 after printing --help, kBadInput after printing a parse error.
    std::optional<int> parse(const QStringList& args);

    bool isSet(const QString& name) const { return m_parser.isSet(name); }

    /// Set by addLoopOptions (app/loop_options.h): runDesign then applies them.
    bool loopOptions = false;
    bool frfOption = false;
    bool arithOption = false;  ///< addArithOption() was called
    QString value(const QString& name) const { return m_parser.value(name); }

private:
    QString m_command;
    QCommandLineParser m_parser;
};

/// The value of option `--name` as a finite double. @throws InputError("--name", ...)
double optionDouble(const CommandLine& cl, const QString& name);
/// The value of option `--name` as an integer. @throws InputError("--name", ...)
int optionInt(const CommandLine& cl, const QString& name);
/// A finite double from text. @throws InputError naming `field`
double parseFiniteDouble(const QString& text, const std::string& field);

/// dc | nyquist | real:R | pair:RHO:HZ (the `--zero` syntax). @throws InputError naming `field`
FixedZero parseFixedZero(const QString& text, const std::string& field);
QString fixedZeroToString(const FixedZero& z);

/// What --project or --preset names: the project, the scenario of a project file's
/// "simulation" section, and (for a file) the build that validated it, so that nothing is
/// built twice.
struct Source {
    Project project;
    std::optional<sim::Scenario> scenario;
    std::optional<BuiltProject> built;
};
/// The project of --project or --preset; nullopt if neither was given.
/// @throws InputError (also if both were given), IoError
std::optional<Source> loadSource(const CommandLine& cl);
/// Like loadSource, but one of the two options is required.
Source requireSource(const CommandLine& cl);

/// Applies the design options on top of `spec` (command-line values override the project's).
/// `--band` and `--zero` replace the project's lists; `--zero none` and `--eta off` clear them;
/// `--width` is converted to alpha after the other options (it depends on fs and the bands).
/// Notes about conversions are appended to `notes`. @throws InputError naming the option
void applyDesignOptions(const CommandLine& cl, DesignSpec& spec, std::vector<std::string>& notes);

/// The design the options describe: the project (if any) with the options applied, built with
/// the core rules. `built` is set when a project was given (the plant is needed for it).
/// `scenario` is the project file's "simulation" section, if it has one.
struct DesignRun {
    std::optional<Project> project;
    std::optional<sim::Scenario> scenario;
    std::optional<BuiltProject> built;
    QDesign design;
    std::vector<std::string> warnings;
};
/// @throws InputError
DesignRun runDesign(const CommandLine& cl, bool requireProject);

/// The target arithmetic: --arith (over the project's other `implementation` fields), else the
/// project's `implementation`, else nullopt. @throws InputError("--arith")
std::optional<ImplementationSpec> implementationOf(const CommandLine& cl, const DesignRun& run);
/// Quantizes the run's Q, 1 - z^-m Q and nominal inverse (core/quantize.h).
ImplementationReport implementationReport(const DesignRun& run, const ImplementationSpec& spec);

/// Writes `bytes` to `path` atomically (io/atomic_file.h), or to standard output for "" and "-".
/// On any error the file is left as it was. @throws IoError whose message starts with `option`
/// (the option that named the file: "--out: cannot write ...")
void writeOutput(const QString& path, const QByteArray& bytes, const char* option = "--out");
/// Runs `write` (an io/ writer) and prefixes the message of an IoError it throws with `option`:
/// the I/O layer names the file, the CLI adds which of its options named it.
void withOption(const char* option, const std::function<void()>& write);
QByteArray jsonBytes(const QJsonObject& o);

/// Runs a command body and turns exceptions into messages on stderr and exit codes:
/// InputError, IoError -> kBadInput (the user named a bad value or file), NumericError and
/// anything else -> kFailure.
int guarded(const QString& command, const std::function<int()>& body);

/// Prints to standard error / output (UTF-8).
void printError(const QString& text);
void printOut(const QString& text);

/// `%.10g` for human-readable summaries. @throws NumericError for a non-finite value (commands
/// check their figures by name first; this is the backstop).
QString fmt(double v);
/// A value the user gave (an option or a project field: fs, a band, alpha, ...) as the summary
/// shows it: the shortest text that reads back as the same double (io/number_text.h), so that
/// `--band 1249.9999999` is not shown as 1250 (issue 11 item 8). @throws NumericError as fmt
QString fmtInput(double v);

}  // namespace waterbed::app
