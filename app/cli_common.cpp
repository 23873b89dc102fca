#include "app/cli_common.h"

#include <QCoreApplication>
#include <QJsonDocument>
#include <cmath>
#include <cstdio>
#include <exception>

#include "app/command.h"
#include "app/loop_options.h"
#include "core/errors.h"
#include "core/presets.h"
#include "io/atomic_file.h"
#include "io/names.h"
#include "io/number_text.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

std::string optionField(const QString& name) {
    return "--" + name.toStdString();
}

}  // namespace

CommandLine::CommandLine(QString command, const QString& description)
    : m_command(std::move(command)) {
    m_parser.setApplicationDescription(description);
    m_parser.addHelpOption();
}

void CommandLine::addSourceOptions() {
    m_parser.addOption(
        {"project", "Project file to read (JSON, see docs/project-format.md).", "FILE"});
    m_parser.addOption({"preset", "Built-in project (see `waterbed presets`).", "NAME"});
}

void CommandLine::addDesignOptions() {
    m_parser.addOption({"fs", "Sample rate in Hz.", "HZ"});
    m_parser.addOption({"m", "Relative degree / delay m, 0..20.", "N"});
    m_parser.addOption(
        {"band", "Band centre in Hz, (0, fs/2); repeat for several bands (replaces the project's).",
         "HZ"});
    m_parser.addOption({"alpha", "Pole radius of A_alpha, (0, 1).", "A"});
    m_parser.addOption(
        {"width", "Notch width in Hz (-3 dB), converted to alpha; excludes --alpha.", "HZ"});
    m_parser.addOption({"beta", "Zero radius of A_beta, (alpha, 1].", "B"});
    m_parser.addOption({"gain", "Detuning g of Q~ = g Q (Y Prop. 5), (0, 1].", "G"});
    m_parser.addOption({"eta", "Cascaded IIR enhancement eta (Y eq. 17), (0, 1], or `off`.", "E"});
    m_parser.addOption({"k", "K = k for m = 0 (Y eq. 11), (0, 1].", "K"});
    m_parser.addOption({"method", "Q design: direct (Diophantine) or multi (multi-Q).", "METHOD"});
    m_parser.addOption({"zero",
                        "Fixed zero of B0 (Y eq. 15): dc | nyquist | real:R | pair:RHO:HZ; "
                        "repeatable (replaces the project's); `none` clears them.",
                        "SPEC"});
}

void CommandLine::addJsonOption() {
    m_parser.addOption({"json", "Print one JSON object instead of the readable summary."});
}

void CommandLine::addOutOption(const QString& description) {
    m_parser.addOption({"out", description, "FILE"});
}

std::optional<int> CommandLine::parse(const QStringList& args) {
    // Drop the command name so that QCommandLineParser sees "program options...".
    QStringList rest = args;
    if (rest.size() >= 2) {
        rest.removeAt(1);
    }
    if (!m_parser.parse(rest)) {
        printError(QStringLiteral("waterbed %1: %2\nRun `waterbed %1 --help` for the options.")
                       .arg(m_command, m_parser.errorText()));
        return kBadInput;
    }
    if (m_parser.isSet(QStringLiteral("help"))) {
        QString text = m_parser.helpText();
        const qsizetype nl = text.indexOf(QLatin1Char('\n'));
        // The parser's usage line names the executable path only; name the subcommand too.
        text.replace(0, nl, QStringLiteral("Usage: waterbed %1 [options]").arg(m_command));
        printOut(text);
        return kOk;
    }
    if (!m_parser.positionalArguments().isEmpty()) {
        printError(QStringLiteral("waterbed %1: unexpected argument '%2'")
                       .arg(m_command, m_parser.positionalArguments().constFirst()));
        return kBadInput;
    }
    return std::nullopt;
}

double parseFiniteDouble(const QString& text, const std::string& field) {
    bool ok = false;
    const double v = text.trimmed().toDouble(&ok);
    // QString::toDouble accepts "nan" and "inf"; both are refused like any non-number.
    if (!ok || !std::isfinite(v)) {
        throw InputError(field, field + " = '" + text.toStdString() + "' is not a finite number");
    }
    return v;
}

double optionDouble(const CommandLine& cl, const QString& name) {
    return parseFiniteDouble(cl.value(name), optionField(name));
}

int optionInt(const CommandLine& cl, const QString& name) {
    bool ok = false;
    const int v = cl.value(name).trimmed().toInt(&ok);
    if (!ok) {
        throw InputError(
            optionField(name),
            optionField(name) + " = '" + cl.value(name).toStdString() + "' is not an integer");
    }
    return v;
}

FixedZero parseFixedZero(const QString& text, const std::string& field) {
    const QStringList parts = text.trimmed().toLower().split(QLatin1Char(':'));
    FixedZero z;
    const std::optional<FixedZero::Kind> kind =
        io::fromName(io::kFixedZeroKindNames, parts.constFirst().toStdString());
    const auto arity = [](FixedZero::Kind k) {
        return k == FixedZero::Kind::Real ? 2 : k == FixedZero::Kind::Pair ? 3 : 1;
    };
    if (kind && parts.size() == arity(*kind)) {
        z.kind = *kind;
        if (z.kind == FixedZero::Kind::Real) {
            z.value = parseFiniteDouble(parts[1], field + " (real:R, R)");
        } else if (z.kind == FixedZero::Kind::Pair) {
            z.value = parseFiniteDouble(parts[1], field + " (pair:RHO:HZ, RHO)");
            z.hz = parseFiniteDouble(parts[2], field + " (pair:RHO:HZ, HZ)");
        }
    } else {
        throw InputError(field, field + " = '" + text.toStdString() +
                                    "' is not a fixed zero: expected dc, nyquist, real:R or "
                                    "pair:RHO:HZ");
    }
    return z;
}

QString fixedZeroToString(const FixedZero& z) {
    QString kind = QString::fromLatin1(io::nameOf(io::kFixedZeroKindNames, z.kind));
    switch (z.kind) {
        case FixedZero::Kind::Dc:
        case FixedZero::Kind::Nyquist:
            return kind;
        case FixedZero::Kind::Real:
            return kind + QLatin1Char(':') + QString::fromStdString(formatExact(z.value));
        case FixedZero::Kind::Pair:
            return kind + QLatin1Char(':') + QString::fromStdString(formatExact(z.value)) +
                   QLatin1Char(':') + QString::fromStdString(formatExact(z.hz));
    }
    return {};
}

std::optional<Source> loadSource(const CommandLine& cl) {
    const bool file = cl.isSet(QStringLiteral("project"));
    const bool named = cl.isSet(QStringLiteral("preset"));
    if (file && named) {
        throw InputError("--project", "--project and --preset exclude each other; give one");
    }
    if (file) {
        io::LoadedProject loaded = io::loadProjectFile(cl.value(QStringLiteral("project")));
        return Source{std::move(loaded.document.project), std::move(loaded.document.scenario),
                      std::move(loaded.built)};
    }
    if (named) {
        return Source{preset(cl.value(QStringLiteral("preset")).toStdString()), std::nullopt,
                      std::nullopt};
    }
    return std::nullopt;
}

Source requireSource(const CommandLine& cl) {
    std::optional<Source> p = loadSource(cl);
    if (!p) {
        throw InputError("--project",
                         "this command needs a plant and a controller: give --project FILE or "
                         "--preset NAME");
    }
    return *p;
}

namespace {

/// --width HZ as alpha: after the other options, because it depends on fs and the bands.
void applyWidth(const CommandLine& cl, DesignSpec& spec, std::vector<std::string>& notes) {
    const double width = optionDouble(cl, QStringLiteral("width"));
    // The range checks that the conversion needs; the rest is validate()'s job.
    requireRange("--fs", spec.fs, 0.0, INFINITY, false, false);
    requireRange("--width", width, 0.0, spec.fs / 2.0, false, false);
    if (spec.bandsHz.empty()) {
        throw InputError("--width", "--width needs at least one band (--band HZ)");
    }
    if (spec.bandsHz.size() == 1) {
        // Exact -3 dB width of the one-band prototype notch (O eq. 5).
        spec.alpha = widthHzToAlpha(width, spec.bandsHz.front(), spec.fs);
    } else {
        // One alpha serves every band; the centre-independent tan formula is the honest
        // common value.
        spec.alpha = widthHzToAlphaTan(width, spec.fs);
        // The tan formula has a solution only for widths below fs/4 (issue 11 item 8: at
        // exactly fs/4 rounding left alpha a hair above 0 and the width was accepted).
        if (!(width < spec.fs / 4.0 && spec.alpha > 0.0 && spec.alpha < 1.0)) {
            throw InputError("--width", "--width = " + formatExact(width) +
                                            " Hz is out of range for several bands: allowed "
                                            "(0, fs/4) = (0, " +
                                            formatExact(spec.fs / 4.0) + ")");
        }
        notes.push_back(
            "--width with several bands: alpha from the tan formula "
            "(exact for one band only)");
    }
}

}  // namespace

void applyDesignOptions(const CommandLine& cl, DesignSpec& spec, std::vector<std::string>& notes) {
    const QCommandLineParser& p = cl.parser();
    if (p.isSet(QStringLiteral("fs"))) {
        spec.fs = optionDouble(cl, QStringLiteral("fs"));
    }
    if (p.isSet(QStringLiteral("m"))) {
        spec.m = optionInt(cl, QStringLiteral("m"));
    }
    if (p.isSet(QStringLiteral("band"))) {
        spec.bandsHz.clear();
        for (const QString& v : p.values(QStringLiteral("band"))) {
            spec.bandsHz.push_back(parseFiniteDouble(v, "--band"));
        }
    }
    if (p.isSet(QStringLiteral("alpha")) && p.isSet(QStringLiteral("width"))) {
        throw InputError("--width", "--alpha and --width exclude each other; give one");
    }
    if (p.isSet(QStringLiteral("alpha"))) {
        spec.alpha = optionDouble(cl, QStringLiteral("alpha"));
    }
    if (p.isSet(QStringLiteral("beta"))) {
        spec.beta = optionDouble(cl, QStringLiteral("beta"));
    }
    if (p.isSet(QStringLiteral("gain"))) {
        spec.g = optionDouble(cl, QStringLiteral("gain"));
    }
    if (p.isSet(QStringLiteral("k"))) {
        spec.k0 = optionDouble(cl, QStringLiteral("k"));
    }
    if (p.isSet(QStringLiteral("eta"))) {
        const QString v = cl.value(QStringLiteral("eta")).trimmed();
        if (v.compare(QLatin1String("off"), Qt::CaseInsensitive) == 0) {
            spec.eta.reset();
        } else {
            spec.eta = parseFiniteDouble(v, "--eta");
        }
    }
    if (p.isSet(QStringLiteral("method"))) {
        const QString v = cl.value(QStringLiteral("method")).trimmed().toLower();
        const std::optional<Method> m = io::fromName(io::kMethodNames, v.toStdString());
        if (!m) {
            throw InputError("--method", "--method = '" + v.toStdString() +
                                             "' is not allowed: expected " +
                                             io::nameList(io::kMethodNames, ", ", " or "));
        }
        spec.method = *m;
    }
    if (p.isSet(QStringLiteral("zero"))) {
        spec.fixedZeros.clear();
        const QStringList values = p.values(QStringLiteral("zero"));
        for (const QString& v : values) {
            if (v.trimmed().compare(QLatin1String("none"), Qt::CaseInsensitive) == 0) {
                if (values.size() > 1) {
                    throw InputError("--zero", "--zero none cannot be combined with other zeros");
                }
                continue;
            }
            spec.fixedZeros.push_back(parseFixedZero(v, "--zero"));
        }
    }
    if (p.isSet(QStringLiteral("width"))) {
        applyWidth(cl, spec, notes);
    }
}

void CommandLine::addArithOption() {
    arithOption = true;
    m_parser.addOption({"arith",
                        "Target arithmetic of the DOB's filters: double, float32, q15, q23, q31 "
                        "(16/24/32-bit fixed point, fraction length per section) or qM.N "
                        "(M + N = 16, 24 or 32 bits, N fraction bits).",
                        "ARITH"});
}

std::optional<ImplementationSpec> implementationOf(const CommandLine& cl, const DesignRun& run) {
    const std::optional<ImplementationSpec> own =
        run.project ? run.project->implementation : std::nullopt;
    if (!cl.isSet(QStringLiteral("arith"))) {
        return own;
    }
    ImplementationSpec s = parseArith(cl.value(QStringLiteral("arith")).trimmed().toStdString(),
                                      own.value_or(ImplementationSpec{}), "--arith");
    validate(s);
    return s;
}

ImplementationReport implementationReport(const DesignRun& run, const ImplementationSpec& spec) {
    const std::optional<TransferFunction> inverse =
        run.built ? std::optional<TransferFunction>(run.built->loop.zmPhatInv) : std::nullopt;
    return analyzeImplementation(run.design, inverse, spec);
}

DesignRun runDesign(const CommandLine& cl, bool requireProject) {
    DesignRun run;
    std::optional<Source> source = requireProject && !cl.loopOptions
                                       ? std::optional<Source>(requireSource(cl))
                                       : loadSource(cl);
    DesignSpec spec = source ? source->project.design : DesignSpec{};
    applyDesignOptions(cl, spec, run.warnings);
    if (cl.loopOptions) {  // --plant, --controller, --frf, ... (issue 13)
        applyLoopOptions(cl, source, spec, run.warnings);
        if (requireProject && !source) {
            requireSource(cl);  // throws: names --project / --preset
        }
    }
    validate(spec);
    if (source) {
        // A project file was built when it was read: build again only if options changed it.
        const bool unchanged = source->built && spec == source->project.design;
        source->project.design = spec;
        run.built = unchanged ? std::move(*source->built) : buildProject(source->project);
        run.project = std::move(source->project);
        run.scenario = std::move(source->scenario);
        run.design = run.built->loop.q;
        run.warnings.insert(run.warnings.end(), run.built->warnings.begin(),
                            run.built->warnings.end());
    } else {
        run.design = QDesign::design(spec);
        run.warnings.insert(run.warnings.end(), run.design.warnings().begin(),
                            run.design.warnings().end());
    }
    return run;
}

void withOption(const char* option, const std::function<void()>& write) {
    try {
        write();
    } catch (const IoError& e) {
        throw IoError(std::string(option) + ": " + e.what());
    }
}

void writeOutput(const QString& path, const QByteArray& bytes, const char* option) {
    if (path.isEmpty() || path == QLatin1String("-")) {
        if (std::fwrite(bytes.constData(), 1, static_cast<std::size_t>(bytes.size()), stdout) !=
                static_cast<std::size_t>(bytes.size()) ||
            std::fflush(stdout) != 0) {
            throw IoError("cannot write to standard output");
        }
        return;
    }
    withOption(option, [&] { io::writeFileAtomically(path, bytes); });
}

QByteArray jsonBytes(const QJsonObject& o) {
    return QJsonDocument(o).toJson(QJsonDocument::Indented);
}

int guarded(const QString& command, const std::function<int()>& body) {
    const std::string prefix = "waterbed " + command.toStdString() + ": ";
    try {
        return body();
    } catch (const InputError& e) {
        printError(QString::fromStdString(prefix + e.what()));
        return kBadInput;
    } catch (const IoError& e) {
        printError(QString::fromStdString(prefix + e.what()));
        return kBadInput;
    } catch (const NumericError& e) {
        printError(QString::fromStdString(prefix + e.what()));
        return kFailure;
    } catch (const std::exception& e) {
        printError(QString::fromStdString(prefix + "internal error: " + e.what()));
        return kFailure;
    }
}

void printError(const QString& text) {
    std::fputs(text.toUtf8().constData(), stderr);
    if (!text.endsWith(QLatin1Char('\n'))) {
        std::fputc('\n', stderr);
    }
}

void printOut(const QString& text) {
    std::fputs(text.toUtf8().constData(), stdout);
    if (!text.endsWith(QLatin1Char('\n'))) {
        std::fputc('\n', stdout);
    }
}

QString fmt(double v) {
    if (!std::isfinite(v)) {
        throw NumericError("a value of the summary is not finite; nothing is printed");
    }
    return QString::asprintf("%.10g", v);
}

QString fmtInput(double v) {
    if (!std::isfinite(v)) {
        throw NumericError("a value of the summary is not finite; nothing is printed");
    }
    return QString::fromStdString(io::shortestDouble(v));
}

}  // namespace waterbed::app
