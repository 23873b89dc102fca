// libFuzzer target: the project loader and everything a command does with a loaded project
// (issue 11). Any input must end in the project or an InputError naming a field; a loaded
// project builds, designs, analyzes, saves and reads back to the same document. A crash, a
// sanitizer report, an escaping exception (std::bad_alloc included) or a round trip that
// changes the document is a finding.

#include <QByteArray>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"
#include "core/loop_analysis.h"
#include "io/errors.h"
#include "io/project_io.h"
#include "json_mutator.h"

namespace {

[[noreturn]] void finding(const char* what) {
    std::fprintf(stderr, "project_fuzz: %s\n", what);
    std::abort();
}

}  // namespace

#ifdef WATERBED_LIBFUZZER
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t maxSize);

/// Half the mutations structure-aware (json_mutator.h), half libFuzzer's own on the bytes (so
/// the parser's refusals of broken JSON stay covered, and a non-JSON input still mutates).
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t maxSize, unsigned int seed) {
    if ((seed & 1u) == 0) {
        if (const std::size_t n = waterbed::fuzz::mutateJson(data, size, maxSize, seed >> 1)) {
            return n;
        }
    }
    return LLVMFuzzerMutate(data, size, maxSize);
}
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace waterbed;
    // Past this, readProjectFile refuses the file before parsing it.
    if (size > static_cast<std::size_t>(io::kMaxProjectFileBytes)) {
        return 0;
    }
    const QByteArray json(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    io::LoadedProject loaded;
    try {
        loaded = io::parseLoadedProject(json, QStringLiteral("fuzz"));
    } catch (const InputError& e) {
        if (e.field().empty()) {
            finding("an InputError without a field");
        }
        return 0;
    }
    try {
        (void)analyzeLoop(loaded.built.loop);
    } catch (const InputError&) {
    } catch (const NumericError&) {
        // A figure the analysis cannot compute is reported by name (the CLI's exit 2/1), not
        // a crash.
    }
    QByteArray saved;
    try {
        saved = io::serializeProjectDocument(loaded.document);
    } catch (const InputError&) {
        finding("a loaded project cannot be saved");
    }
    io::ProjectDocument back;
    try {
        back = io::parseProjectDocument(saved, QStringLiteral("fuzz round trip"));
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s\n%s\n", e.what(), saved.constData());
        finding("a saved project does not load");
    }
    if (!(back == loaded.document)) {
        std::fprintf(stderr, "%s\n", saved.constData());
        finding("save -> load changed the document");
    }
    return 0;
}
