// libFuzzer target: the command-line option parser and the design options (issue 11): the
// input is a command line of `waterbed design`, one argument per line. Every command line must
// end in a design, a parse error or an InputError naming its option; a crash, a sanitizer
// report or any other exception is a finding. --project is dropped (the file loader has its own
// target, project_fuzz, and a fuzzer must not read the machine's files).

#include <QByteArray>
#include <QList>
#include <QStringList>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "app/cli_common.h"
#include "core/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace waterbed;
    if (size > 4096) {
        return 0;
    }
    QByteArray text(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    if (text.endsWith('\n')) {
        text.chop(1);  // a file's last line
    }
    QStringList args = {QStringLiteral("waterbed"), QStringLiteral("design")};
    for (const QByteArray& a : text.split('\n')) {
        const QString arg = QString::fromUtf8(a);
        if (arg.startsWith(QLatin1String("--project")) ||
            arg.startsWith(QLatin1String("-project"))) {
            return 0;
        }
        args << arg;
    }
    app::CommandLine cl(QStringLiteral("design"), QStringLiteral("fuzz"));
    cl.addSourceOptions();
    cl.addDesignOptions();
    cl.addJsonOption();
    if (cl.parse(args)) {
        return 0;  // --help, or a parse error reported
    }
    try {
        (void)app::runDesign(cl, false);
    } catch (const InputError& e) {
        if (e.field().empty()) {
            std::fprintf(stderr, "cli_fuzz: an InputError without a field: %s\n", e.what());
            std::abort();
        }
    } catch (const app::IoError&) {
    }
    return 0;
}
