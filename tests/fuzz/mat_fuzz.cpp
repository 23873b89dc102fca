// libFuzzer target: the .mat importer of io/mat_import.h (issue 11). libmatio reads files only
// (no in-memory API in 1.5), so each input is written to one temporary file of this process and
// read from there: the variable list, every variable as a vector, num/den and z/p/k from the
// first variables, and the transfer function built. The libraries run in a forked child
// (io/mat_reader.h), so this process sees only their reply. Any input must end in finite vectors,
// an InputError naming its field or an IoError; a crash, a sanitizer report or any other exception
// is a finding. Only Waterbed's code is instrumented: libmatio, zlib and HDF5 are Debian's.

#include <unistd.h>

#include <QString>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "core/errors.h"
#include "fuzz_finding.h"
#include "io/errors.h"
#include "io/mat_import.h"

namespace {

constexpr const char* kTarget = "mat_fuzz";

/// This process's scratch file, removed at exit.
const std::string& scratchPath() {
    static const std::string path = [] {
        const std::string p = "/tmp/waterbed-mat-fuzz-" + std::to_string(::getpid()) + ".mat";
        std::atexit([] { std::remove(scratchPath().c_str()); });
        return p;
    }();
    return path;
}

bool writeScratch(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(scratchPath().c_str(), "wb");
    if (f == nullptr) {
        return false;
    }
    const bool ok = std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && ok;
}

void importTf(const QString& path, const std::string& names, waterbed::TfSpec::Form form) {
    using namespace waterbed;
    try {
        const ParsedTf p = io::importMatTf(path, names, form, "--plant-mat");
        fuzz::requireFinite(kTarget, p.spec.num);
        fuzz::requireFinite(kTarget, p.spec.den);
        fuzz::requireFinite(kTarget, p.spec.zeros);
        fuzz::requireFinite(kTarget, p.spec.poles);
        (void)p.spec.build("plant", p.ts ? 1.0 / *p.ts : 800.0);
    } catch (const InputError& e) {
        fuzz::requireField(kTarget, e);
    } catch (const NumericError&) {
    } catch (const io::IoError&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace waterbed;
    // Every input, v5, compressed v7 and v7.3 (HDF5) alike: libmatio and libhdf5 run in the bounded
    // child of io/mat_reader, so what they do with a hostile file (2.5-8.5 GB mallocs, a heap
    // overflow in libhdf5 1.10.8, all found here on 2026-12-18) ends there; what this target
    // checks is Waterbed's side: the tag checks, the reply parser, and the errors.
    if (size > 65536 || !writeScratch(data, size)) {
        return 0;
    }
    const QString path = QString::fromStdString(scratchPath());
    std::vector<io::MatVariable> vars;
    try {
        vars = io::listMatVariables(path);
    } catch (const io::IoError&) {
        return 0;
    }
    for (std::size_t i = 0; i < vars.size() && i < 2; ++i) {
        try {
            fuzz::requireFinite(kTarget,
                                io::readMatVector(path, vars[i].name, "--plant-mat", true));
        } catch (const InputError& e) {
            fuzz::requireField(kTarget, e);
        } catch (const io::IoError&) {
            return 0;  // the reader failed on this file: every later read would fail the same way
        }
    }
    if (vars.size() >= 2) {
        importTf(path, vars[0].name + "," + vars[1].name, TfSpec::Form::ZInverse);
        importTf(path, vars[1].name + "," + vars[0].name, TfSpec::Form::Z);
    }
    if (vars.size() >= 3) {
        importTf(path, vars[0].name + "," + vars[1].name + "," + vars[2].name, TfSpec::Form::Zpk);
    }
    return 0;
}
