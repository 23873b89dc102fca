// The bounded child process that runs libmatio / libhdf5 (io/mat_reader.h; issue 11): what a crash,
// an exhausted address space, a hang, a refusal or an oversized reply of the child gives the
// parent, and the hostile files mat_fuzz found, which now end in an error of the child, never in
// the caller's process.
#include "io/mat_reader.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <QString>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "io/errors.h"
#include "io/mat_import.h"

#if defined(__SANITIZE_ADDRESS__)
#define WATERBED_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WATERBED_TEST_ASAN 1
#endif
#endif

namespace waterbed::io {
namespace {

using Status = ChildResult::Status;

TEST(BoundedChild, BytesComeBackUnchanged) {
    const std::string bytes = std::string("a\0b\xff", 4) + std::string(200000, 'x');
    const ChildResult r = runBounded([&] { return std::optional<std::string>(bytes); });
    ASSERT_EQ(r.status, Status::Ok) << r.failure;
    EXPECT_EQ(r.reply, bytes);
}

TEST(BoundedChild, ARefusalIsNotAFailure) {
    const ChildResult r = runBounded([] { return std::optional<std::string>(); });
    EXPECT_EQ(r.status, Status::Refused);
}

TEST(BoundedChild, ACrashEndsOnlyTheChild) {
    const ChildResult r = runBounded([]() -> std::optional<std::string> { std::abort(); });
    ASSERT_EQ(r.status, Status::Failed);
    EXPECT_NE(r.failure.find("crashed (signal " + std::to_string(SIGABRT) + ")"), std::string::npos)
        << r.failure;
    EXPECT_TRUE(r.reply.empty());
}

TEST(BoundedChild, AThrowIsAFailure) {
    const ChildResult r =
        runBounded([]() -> std::optional<std::string> { throw std::runtime_error("x"); });
    ASSERT_EQ(r.status, Status::Failed);
    EXPECT_NE(r.failure.find("out of its memory, 1024 MiB"), std::string::npos) << r.failure;
}

TEST(BoundedChild, AnAllocationBeyondTheCapFailsInTheChild) {
    ChildLimits limits;
    limits.extraAddressBytes = 256u << 20;
    limits.extraResidentBytes = 256u << 20;
    const ChildResult r = runBounded(
        [] {
            std::vector<char> big(std::size_t{2} << 30, 1);  // 2 GiB, touched
            return std::optional<std::string>(std::string(1, big[12345]));
        },
        limits);
    ASSERT_EQ(r.status, Status::Failed);
#ifdef WATERBED_TEST_ASAN
    // No address-space cap under ASan: the parent's watch of the child's resident memory stops it.
    EXPECT_NE(r.failure.find("used more than 256 MiB of memory"), std::string::npos) << r.failure;
#else
    EXPECT_NE(r.failure.find("out of its memory, 256 MiB"), std::string::npos) << r.failure;
#endif
}

TEST(BoundedChild, ResidentMemoryIsWatchedBeyondTheAddressSpaceCap) {
    ChildLimits limits;
    limits.extraAddressBytes = std::size_t{4} << 30;
    limits.extraResidentBytes = 256u << 20;
    // Touches 64 MiB every 50 ms up to 1 GiB, all inside its address space: only the parent's
    // watch of its resident memory (every 20 ms) can stop it.
    const ChildResult r = runBounded(
        [] {
            std::vector<std::vector<char>> blocks;
            for (int i = 0; i < 16; ++i) {
                blocks.emplace_back(std::size_t{64} << 20, 1);
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
            }
            return std::optional<std::string>("survived");  // 1 GiB, 4x the cap
        },
        limits);
    ASSERT_EQ(r.status, Status::Failed);
    EXPECT_NE(r.failure.find("used more than 256 MiB of memory"), std::string::npos) << r.failure;
}

TEST(BoundedChild, AHangIsStoppedAtTheDeadline) {
    ChildLimits limits;
    limits.seconds = 1;
    const ChildResult r = runBounded(
        []() -> std::optional<std::string> {
            std::this_thread::sleep_for(std::chrono::seconds(60));
            return std::string("late");
        },
        limits);
    ASSERT_EQ(r.status, Status::Failed);
    EXPECT_NE(r.failure.find("took longer than 1 s"), std::string::npos) << r.failure;
}

TEST(BoundedChild, AnOversizedReplyIsAFailure) {
    const ChildResult r =
        runBounded([] { return std::optional<std::string>(std::string((64u << 20) + 1, 'x')); });
    ASSERT_EQ(r.status, Status::Failed);
    EXPECT_NE(r.failure.find("more than 64 MiB"), std::string::npos) << r.failure;
    EXPECT_TRUE(r.reply.empty());
}

QString corpus(const char* name) {
    return QStringLiteral(WATERBED_SOURCE_DIR "/tests/fuzz/corpus/mat/") + QLatin1String(name);
}

// The files tests/fuzz/mat_fuzz found on 2026-12-18 that io/mat_import's tag checks did not
// catch: a compressed (v7) variable whose inner tags made libmatio malloc 2.5 GB, a v5 file that
// made it malloc 8.5 GB, and a malformed v7.3 file on which libhdf5 1.10.8 overflowed a heap buffer
// (H5O__msg_iterate_real). Each ends in an error (or an empty list) with nothing allocated or
// overrun in this process; under the sanitizers this test is what shows it.
TEST(MatReader, HostileFilesEndInTheChild) {
    for (const char* name : {"regress-compressed-2gb-claim.mat", "regress-v5-8gb-claim.mat",
                             "regress-v73-hdf5-heap-overflow.mat"}) {
        SCOPED_TRACE(name);
        rusage before{};
        getrusage(RUSAGE_SELF, &before);
        try {
            for (const MatVariable& v : listMatVariables(corpus(name))) {
                (void)readMatVector(corpus(name), v.name, "--plant-mat", true);
            }
        } catch (const IoError&) {
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("--plant-mat"), std::string::npos);
        }
        rusage after{};
        getrusage(RUSAGE_SELF, &after);
        EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 200 * 1024) << "KB of peak RSS";
    }
}

TEST(MatReader, AFileThatIsNotMatIsRefusedByName) {
    const QString f = QStringLiteral(WATERBED_SOURCE_DIR "/tests/fuzz/cli.dict");
    try {
        (void)readMatEntries(f.toStdString(), kMaxMatVectorElements);
        FAIL() << "accepted";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("cli.dict: not a MATLAB/Octave .mat file"),
                  std::string::npos)
            << e.what();
    }
}

TEST(MatReader, DeviceNodesAreRefusedBeforeAnyRead) {
    try {
        (void)listMatVariables(QStringLiteral("/dev/zero"));
        FAIL() << "accepted";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/zero: not a regular file"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace waterbed::io
