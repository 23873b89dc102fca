// Issue 14: long runs must not burst. 2e5 samples per case on every preset plant, 1/2/3 tones,
// noise 0 and the papers' SNR, RLS / OE / RLS->OE (162 runs); the 1e6-sample versions are in
// long_run_1e6_test.cpp (label "long"). Before the fix every run with two or more tones
// diverged after 35k-53k samples.
#include "long_run.h"

namespace waterbed::sim {
namespace {

class LongRun : public ::testing::TestWithParam<std::string> {};

TEST_P(LongRun, TwoHundredThousandSamplesHoldTheReduction) {
    testing::runLongRunMatrix(GetParam(), 200'000);
}

// Issue 14, n > tones: before the fix (the output error and its filtered regressors started
// from an inconsistent state at k = 2n + 1; the trace bound at the RLS gain) the wafer stage
// with 18 / 40 / 90 Hz + a 200 Hz guess switched the DOB off after ~35k samples.
TEST_P(LongRun, OneGuessMoreThanTonesHoldsTheReduction) {
    testing::runCases(testing::extraGuessMatrix(GetParam()), 200'000);
}

INSTANTIATE_TEST_SUITE_P(EveryPreset, LongRun, ::testing::ValuesIn(testing::longRunPresets()),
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
