// Issue 14 at the length: 1e6 samples per case (the matrix of long_run_test.cpp). Built
// and run in the normal suite (label "long"), not under the sanitizers (tests/sim/CMakeLists.txt).
#include "long_run.h"

namespace waterbed::sim {
namespace {

class LongRun1e6 : public ::testing::TestWithParam<std::string> {};

TEST_P(LongRun1e6, OneMillionSamplesHoldTheReduction) {
    testing::runLongRunMatrix(GetParam(), 1'000'000);
}

// Issue 14, n > tones: before the fix (the output error and its filtered regressors started
// from an inconsistent state at k = 2n + 1; the trace bound at the RLS gain) the wafer stage
// with 18 / 40 / 90 Hz + a 200 Hz guess switched the DOB off after ~35k samples.
TEST_P(LongRun1e6, OneGuessMoreThanTonesHoldsTheReduction) {
    testing::runCases(testing::extraGuessMatrix(GetParam()), 1'000'000);
}

INSTANTIATE_TEST_SUITE_P(EveryPreset, LongRun1e6, ::testing::ValuesIn(testing::longRunPresets()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                             std::string n = i.param;
                             for (char& ch : n) {
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) {
                                     ch = '_';
                                 }
                             }
                             return n;
                         });

}  // namespace
}  // namespace waterbed::sim
