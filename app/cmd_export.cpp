// `waterbed export`: the coefficients of Q, K, 1 - z^-m Q and the nominal inverse in one of
// the formats of docs/export-formats.md.

#include "app/cli_common.h"
#include "app/command.h"
#include "core/errors.h"
#include "io/export.h"

namespace waterbed::app {

namespace {

int runExport(const QStringList& args) {
    CommandLine cl(QStringLiteral("export"),
                   QStringLiteral("Exports the coefficients of Q, K, 1 - z^-m Q and the nominal "
                                  "inverse z^-m Phat^-1 at full precision."));
    cl.addSourceOptions();
    cl.addDesignOptions();
    cl.addOption({"format", "json | csv | matlab | python | c", "FORMAT"});
    cl.addArithOption();
    cl.addOutOption(QStringLiteral("File to write (required; written atomically)."));
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("export"), [&] {
        if (!cl.isSet(QStringLiteral("format"))) {
            throw InputError("--format", "--format is required: json, csv, matlab, python or c");
        }
        const io::ExportFormat format =
            io::parseExportFormat(cl.value(QStringLiteral("format")), "--format");
        const QString out = cl.value(QStringLiteral("out"));
        if (out.isEmpty()) {
            throw InputError("--out", "--out FILE is required");
        }
        const DesignRun run = runDesign(cl, false);
        const std::optional<NominalInverse> inverse =
            run.built ? std::optional<NominalInverse>(run.built->inverse) : std::nullopt;
        const std::string name = run.project ? run.project->name : std::string();
        io::ExportBundle bundle = io::makeExportBundle(name, run.design, inverse, run.warnings);
        if (cl.isSet(QStringLiteral("arith"))) {
            io::quantizeBundle(bundle, implementationReport(run, *implementationOf(cl, run)));
        }
        if (out == QLatin1String("-")) {
            writeOutput(out, io::renderExport(bundle, format));
        } else {
            withOption("--out", [&] { io::writeExport(bundle, format, out); });
        }
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("export"),
     QStringLiteral("Export Q, K, 1 - z^-m Q, z^-m Phat^-1 as json, csv, matlab, python or c."),
     &runExport}};

}  // namespace

}  // namespace waterbed::app
