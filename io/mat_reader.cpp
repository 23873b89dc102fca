#include "io/mat_reader.h"

#include <fcntl.h>
#include <matio.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

#include "io/errors.h"

#if defined(__SANITIZE_ADDRESS__)
#define WATERBED_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WATERBED_ASAN 1
#endif
#endif

namespace waterbed::io {

namespace {

// ---- the child: libmatio, and nothing of it reaches the parent but bytes ----

struct MatCloser {
    void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
    void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

/// Child exit status: the file is not a .mat file libmatio can open.
constexpr int kExitNotMat = 3;
/// Most bytes the parent accepts from the child (far above any transfer-function file's).
constexpr std::size_t kMaxReplyBytes = 64u << 20;
/// Most variables and name length the parent accepts.
constexpr std::uint64_t kMaxEntries = 100000;
constexpr std::uint64_t kMaxText = 4096;
constexpr std::uint64_t kMaxRank = 64;

bool isNumeric(matio_classes c) {
    switch (c) {
        case MAT_C_DOUBLE:
        case MAT_C_SINGLE:
        case MAT_C_INT8:
        case MAT_C_UINT8:
        case MAT_C_INT16:
        case MAT_C_UINT16:
        case MAT_C_INT32:
        case MAT_C_UINT32:
        case MAT_C_INT64:
        case MAT_C_UINT64:
            return true;
        default:
            return false;
    }
}

const char* className(matio_classes c) {
    switch (c) {
        case MAT_C_DOUBLE:
            return "double";
        case MAT_C_SINGLE:
            return "single";
        case MAT_C_INT8:
            return "int8";
        case MAT_C_UINT8:
            return "uint8";
        case MAT_C_INT16:
            return "int16";
        case MAT_C_UINT16:
            return "uint16";
        case MAT_C_INT32:
            return "int32";
        case MAT_C_UINT32:
            return "uint32";
        case MAT_C_INT64:
            return "int64";
        case MAT_C_UINT64:
            return "uint64";
        case MAT_C_CHAR:
            return "char";
        case MAT_C_STRUCT:
            return "struct";
        case MAT_C_CELL:
            return "cell";
        case MAT_C_SPARSE:
            return "sparse (store it as a full vector)";
        default:
            return "other";
    }
}

/// Element i of a real data block of class `c`, as a double.
double element(const void* data, matio_classes c, std::size_t i) {
    switch (c) {
        case MAT_C_DOUBLE:
            return static_cast<const double*>(data)[i];
        case MAT_C_SINGLE:
            return static_cast<const float*>(data)[i];
        case MAT_C_INT8:
            return static_cast<const mat_int8_t*>(data)[i];
        case MAT_C_UINT8:
            return static_cast<const mat_uint8_t*>(data)[i];
        case MAT_C_INT16:
            return static_cast<const mat_int16_t*>(data)[i];
        case MAT_C_UINT16:
            return static_cast<const mat_uint16_t*>(data)[i];
        case MAT_C_INT32:
            return static_cast<const mat_int32_t*>(data)[i];
        case MAT_C_UINT32:
            return static_cast<const mat_uint32_t*>(data)[i];
        case MAT_C_INT64:
            return static_cast<double>(static_cast<const mat_int64_t*>(data)[i]);
        case MAT_C_UINT64:
            return static_cast<double>(static_cast<const mat_uint64_t*>(data)[i]);
        default:
            return NAN;
    }
}

/// The number of elements of a variable with at most one dimension above 1 (nullopt: a matrix,
/// or more elements than a size_t holds).
std::optional<std::size_t> vectorLength(const matvar_t* v) {
    std::size_t n = 1, big = 0;
    for (int i = 0; i < v->rank; ++i) {
        if (v->dims[i] != 0 && n > std::numeric_limits<std::size_t>::max() / v->dims[i]) {
            return std::nullopt;
        }
        n *= v->dims[i];
        big += v->dims[i] > 1 ? 1 : 0;
    }
    if (big > 1) {
        return std::nullopt;
    }
    return n;
}

/// The reply the child writes: little-endian-free native integers (same machine).
class Writer {
public:
    void u64(std::uint64_t v) { bytes(&v, sizeof v); }
    void text(const char* s) {
        const std::size_t n = s ? std::strlen(s) : 0;
        u64(n);
        bytes(s, n);
    }
    void real(double v) { bytes(&v, sizeof v); }
    const std::string& data() const { return out_; }

private:
    void bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
    std::string out_;
};

void loadData(mat_t* f, const matvar_t* info, std::size_t n, Writer& w) {
    const MatVar v(Mat_VarRead(f, info->name));
    const bool ok = v && v->class_type == info->class_type && vectorLength(v.get()) == n &&
                    (n == 0 || v->data != nullptr);
    w.u64(ok ? 1 : 0);
    if (!ok) {
        return;
    }
    w.u64(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (v->isComplex) {
            const auto* s = static_cast<const mat_complex_split_t*>(v->data);
            w.real(element(s->Re, v->class_type, i));
            w.real(element(s->Im, v->class_type, i));
        } else {
            w.real(element(v->data, v->class_type, i));
            w.real(0.0);
        }
    }
}

std::optional<std::string> childRead(const char* path, std::size_t maxVectorElements) {
    MatFile f(Mat_Open(path, MAT_ACC_RDONLY));
    if (!f) {
        return std::nullopt;
    }
    std::vector<MatVar> infos;
    while (matvar_t* raw = Mat_VarReadNextInfo(f.get())) {
        infos.emplace_back(raw);
    }
    Writer w;
    w.u64(infos.size());
    for (const MatVar& v : infos) {
        w.text(v->name);
        w.text(className(v->class_type));
        w.u64(isNumeric(v->class_type) ? 1 : 0);
        w.u64(v->isComplex ? 1 : 0);
        w.u64(static_cast<std::uint64_t>(std::max(v->rank, 0)));
        for (int i = 0; i < v->rank; ++i) {
            w.u64(v->dims[i]);
        }
        const std::optional<std::size_t> n = vectorLength(v.get());
        if (v->name != nullptr && isNumeric(v->class_type) && n && *n <= maxVectorElements) {
            loadData(f.get(), v.get(), *n, w);
        } else {
            w.u64(0);
        }
    }
    return w.data();
}

/// Child exit statuses besides 0 (reply written) and kExitNotMat (refused).
constexpr int kExitThrew = 4;
constexpr int kExitWriteFailed = 5;

// The sanitizers' interface (weak: null when no sanitizer is linked).
// NOLINTNEXTLINE(bugprone-reserved-identifier): the name the sanitizer runtimes export
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

/// The parent's crash handlers (a sanitizer's, a fuzzer's that saves the input as a finding, a
/// crash reporter's) are not the child's: a crash in the libraries ends the child by its signal,
/// and the parent reports it.
void dropCrashHandlers() {
    for (const int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) {
        std::signal(sig, SIG_DFL);
    }
    if (__sanitizer_set_death_callback != nullptr) {
        __sanitizer_set_death_callback(nullptr);
    }
}

/// Caps the child: address space `extra` bytes above what it inherited (not under ASan, whose
/// shadow memory is terabytes of reservations), CPU seconds, no core file.
void limitChild(const ChildLimits& limits) {
    const rlimit noCore{0, 0};
    setrlimit(RLIMIT_CORE, &noCore);
    const auto secs = static_cast<rlim_t>(limits.seconds);
    const rlimit cpu{secs, secs + 1};
    setrlimit(RLIMIT_CPU, &cpu);
#ifndef WATERBED_ASAN
    unsigned long pages = 0;
    if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(statm, "%lu", &pages) != 1) {
            pages = 0;
        }
        std::fclose(statm);
    }
    const rlim_t cap = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) +
                       static_cast<rlim_t>(limits.extraAddressBytes);
    const rlimit as{cap, cap};
    if (pages > 0) {
        setrlimit(RLIMIT_AS, &as);
    }
#endif
}

[[noreturn]] void runChild(int fd, const std::function<std::optional<std::string>()>& work,
                           const ChildLimits& limits) {
    dropCrashHandlers();
    limitChild(limits);
    std::optional<std::string> reply;
    try {
        reply = work();
    } catch (...) {
        _exit(kExitThrew);  // std::bad_alloc under the address-space cap, or anything else
    }
    if (!reply) {
        _exit(kExitNotMat);
    }
    std::size_t done = 0;
    while (done < reply->size()) {
        const ssize_t k = ::write(fd, reply->data() + done, reply->size() - done);
        if (k < 0 && errno == EINTR) {
            continue;
        }
        if (k <= 0) {
            _exit(kExitWriteFailed);
        }
        done += static_cast<std::size_t>(k);
    }
    _exit(0);  // no atexit handlers, no destructors of the parent's objects
}

// ---- the parent ----

/// Resident bytes of process `pid` ("self" for this one), 0 if unknown.
std::size_t residentBytes(const std::string& pid) {
    unsigned long size = 0, resident = 0;
    if (std::FILE* statm = std::fopen(("/proc/" + pid + "/statm").c_str(), "r")) {
        if (std::fscanf(statm, "%lu %lu", &size, &resident) != 2) {
            resident = 0;
        }
        std::fclose(statm);
    }
    return static_cast<std::size_t>(resident) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

enum class Wait { Eof, Timeout, Memory };

/// Reads the child's reply until EOF, the deadline, kMaxReplyBytes, or the child's resident
/// memory above `maxResident` (checked every 20 ms: the cap that also holds under ASan, where no
/// address-space limit can be set).
Wait readReply(int fd, std::string& out, std::chrono::steady_clock::time_point deadline, pid_t pid,
               std::size_t maxResident) {
    char buf[65536];
    const std::string child = std::to_string(pid);
    auto nextWatch = std::chrono::steady_clock::now();
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            return Wait::Timeout;
        }
        if (std::chrono::steady_clock::now() >= nextWatch) {
            if (residentBytes(child) > maxResident) {
                return Wait::Memory;
            }
            nextWatch = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
        }
        pollfd p{fd, POLLIN, 0};
        const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 20)));
        if (r == 0 || (r < 0 && errno == EINTR)) {
            continue;
        }
        const ssize_t k = r < 0 ? 0 : ::read(fd, buf, sizeof buf);
        if (k < 0 && errno == EINTR) {
            continue;
        }
        if (k <= 0) {
            return Wait::Eof;
        }
        out.append(buf, static_cast<std::size_t>(k));
        if (out.size() > kMaxReplyBytes) {
            return Wait::Eof;  // refused below
        }
    }
}

/// Parses the reply with every length checked (a child whose heap a hostile file corrupted may
/// write anything).
class Reader {
public:
    explicit Reader(const std::string& s) : s_(s) {}
    bool u64(std::uint64_t& v) { return bytes(&v, sizeof v); }
    bool text(std::string& t) {
        std::uint64_t n = 0;
        if (!u64(n) || n > kMaxText || n > s_.size() - at_) {
            return false;
        }
        t.assign(s_, at_, n);
        at_ += n;
        return true;
    }
    bool real(double& v) { return bytes(&v, sizeof v); }
    bool atEnd() const { return at_ == s_.size(); }

private:
    bool bytes(void* p, std::size_t n) {
        if (n > s_.size() - at_) {
            return false;
        }
        std::memcpy(p, s_.data() + at_, n);
        at_ += n;
        return true;
    }
    const std::string& s_;
    std::size_t at_ = 0;
};

bool parseEntry(Reader& r, std::size_t maxVectorElements, MatEntry& e) {
    std::uint64_t numeric = 0, complex = 0, rank = 0, loaded = 0;
    if (!r.text(e.name) || !r.text(e.className) || !r.u64(numeric) || !r.u64(complex) ||
        !r.u64(rank) || rank > kMaxRank) {
        return false;
    }
    e.numeric = numeric != 0;
    e.complex = complex != 0;
    for (std::uint64_t i = 0; i < rank; ++i) {
        std::uint64_t d = 0;
        if (!r.u64(d)) {
            return false;
        }
        e.dims.push_back(static_cast<std::size_t>(d));
    }
    if (!r.u64(loaded)) {
        return false;
    }
    e.loaded = loaded != 0;
    std::uint64_t n = 0;
    if (e.loaded && (!r.u64(n) || n > maxVectorElements)) {
        return false;
    }
    e.data.resize(static_cast<std::size_t>(n));
    for (cplx& c : e.data) {
        double re = 0, im = 0;
        if (!r.real(re) || !r.real(im)) {
            return false;
        }
        c = {re, im};
    }
    return true;
}

std::optional<std::vector<MatEntry>> parseReply(const std::string& s,
                                                std::size_t maxVectorElements) {
    Reader r(s);
    std::uint64_t count = 0;
    if (!r.u64(count) || count > kMaxEntries) {
        return std::nullopt;
    }
    std::vector<MatEntry> out(static_cast<std::size_t>(count));
    for (MatEntry& e : out) {
        if (!parseEntry(r, maxVectorElements, e)) {
            return std::nullopt;
        }
    }
    if (!r.atEnd()) {
        return std::nullopt;
    }
    return out;
}

/// Why the child failed, in words.
std::string childFailure(int status, Wait wait, const ChildLimits& limits) {
    if (wait == Wait::Timeout) {
        return "took longer than " + std::to_string(limits.seconds) + " s and was stopped";
    }
    if (wait == Wait::Memory) {
        return "used more than " + std::to_string(limits.extraResidentBytes >> 20) +
               " MiB of memory and was stopped";
    }
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        return sig == SIGXCPU ? std::string("ran out of its CPU time")
                              : "crashed (signal " + std::to_string(sig) + ")";
    }
    const int code = WEXITSTATUS(status);
    if (code == kExitThrew) {
        return "failed (out of its memory, " + std::to_string(limits.extraAddressBytes >> 20) +
               " MiB, or an internal error)";
    }
    return "failed (exit status " + std::to_string(code) + ")";
}

}  // namespace

ChildResult runBounded(const std::function<std::optional<std::string>()>& work,
                       const ChildLimits& limits) {
    ChildResult out;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        out.failure = std::string("could not be started (") + std::strerror(errno) + ")";
        return out;
    }
    std::fflush(nullptr);  // nothing buffered is written twice by the child
    const std::size_t parentResident = residentBytes("self");
    const pid_t pid = ::fork();
    if (pid < 0) {
        out.failure = std::string("could not be started (") + std::strerror(errno) + ")";
        ::close(fds[0]);
        ::close(fds[1]);
        return out;
    }
    if (pid == 0) {
        ::close(fds[0]);
        runChild(fds[1], work, limits);
    }
    ::close(fds[1]);
    const Wait wait = readReply(
        fds[0], out.reply, std::chrono::steady_clock::now() + std::chrono::seconds(limits.seconds),
        pid, parentResident + limits.extraResidentBytes);
    ::close(fds[0]);
    const bool inTime = wait == Wait::Eof;
    if (!inTime) {
        ::kill(pid, SIGKILL);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (inTime && WIFEXITED(status) && WEXITSTATUS(status) == kExitNotMat) {
        out.status = ChildResult::Status::Refused;
    } else if (inTime && WIFEXITED(status) && WEXITSTATUS(status) == 0 &&
               out.reply.size() <= kMaxReplyBytes) {
        out.status = ChildResult::Status::Ok;
    } else {
        out.failure = out.reply.size() > kMaxReplyBytes
                          ? std::string("replied with more than 64 MiB")
                          : childFailure(status, wait, limits);
        out.reply.clear();
    }
    return out;
}

std::vector<MatEntry> readMatEntries(const std::string& path, std::size_t maxVectorElements) {
    const std::string intro = "cannot read " + path + ": ";
    const ChildResult r = runBounded([&] { return childRead(path.c_str(), maxVectorElements); });
    if (r.status == ChildResult::Status::Refused) {
        throw IoError(intro +
                      "not a MATLAB/Octave .mat file (v5, v7 or v7.3), or it cannot be "
                      "opened");
    }
    if (r.status == ChildResult::Status::Failed) {
        throw IoError(intro + "the .mat reader (libmatio / libhdf5, run in a separate process) " +
                      r.failure + " on it; the file is damaged or not a .mat file");
    }
    std::optional<std::vector<MatEntry>> out = parseReply(r.reply, maxVectorElements);
    if (!out) {
        throw IoError(intro + "the .mat reader's reply was malformed; the file is damaged");
    }
    return std::move(*out);
}

}  // namespace waterbed::io
