#pragma once
/// @file
/// What a .mat file holds, read by libmatio in a separate, bounded process (issue 11).
///
/// libmatio 1.5.23 allocates whatever a file's tags claim before it reads them (hostile files of a
/// few hundred bytes made it malloc 2.5-8.5 GB, inside zlib streams too), and Debian's libhdf5
/// 1.10.8 overflows a heap buffer on a malformed v7.3 file: no check Waterbed can make before the
/// libraries read is complete. So the libraries never run in Waterbed's own process: a forked
/// child opens the file, lists its variables and converts the small numeric vectors to doubles,
/// then writes them to a pipe and exits. The child's address space is capped (1 GiB above what it
/// inherits; not under AddressSanitizer, which reserves terabytes), the parent stops it when its
/// resident memory grows 256 MiB past the parent's (this holds under ASan too) or after
/// kMatReadSeconds, and its CPU time is limited. A crash, an exhausted allocation or a hang ends
/// the child only: the caller gets an IoError naming the file, the window keeps running and keeps
/// its work. What the pipe brings back is parsed with every length checked, as untrusted input.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/project.h"

namespace waterbed::io {

/// Longest the child may take (wall clock) before it is killed.
constexpr int kMatReadSeconds = 10;

/// One variable of a .mat file, as the reading process saw it.
struct MatEntry {
    std::string name;
    std::string className;  ///< "double", "single", "int32", ..., "struct", "cell", ...
    bool numeric = false;
    bool complex = false;
    std::vector<std::size_t> dims;
    bool loaded = false;     ///< the data below were read (a numeric vector short enough)
    std::vector<cplx> data;  ///< elements in file order, converted to double
};

/// How a child process is bounded.
struct ChildLimits {
    int seconds = kMatReadSeconds;               ///< wall clock (and CPU) seconds
    std::size_t extraAddressBytes = 1ull << 30;  ///< address space above what it inherits (not
                                                 ///< under ASan)
    /// Resident memory above the parent's, watched: a .mat file is at most 64 MiB.
    std::size_t extraResidentBytes = 256ull << 20;
};

/// What a bounded child process gave back.
struct ChildResult {
    enum class Status { Ok, Refused, Failed } status = Status::Failed;
    std::string reply;    ///< what `work` returned (Ok)
    std::string failure;  ///< why it failed, in words (Failed)
};

/// Runs `work` in a forked child with `limits` and returns its bytes: Refused when it returns
/// nullopt, Failed when it throws, crashes, exceeds its memory or time, or its reply is longer
/// than 64 MiB. Only async-signal-safe-ish work belongs in it (the child of a threaded process):
/// plain computation, malloc and file reads, no locks of the parent's threads.
ChildResult runBounded(const std::function<std::optional<std::string>()>& work,
                       const ChildLimits& limits = {});

/// The variables of `path` in file order; the data of numeric row / column vectors and scalars of
/// at most `maxVectorElements` elements are loaded, others are listed only.
/// @throws IoError (cannot open, not a .mat file, the reader crashed, ran out of its memory or
/// time)
std::vector<MatEntry> readMatEntries(const std::string& path, std::size_t maxVectorElements);

}  // namespace waterbed::io
