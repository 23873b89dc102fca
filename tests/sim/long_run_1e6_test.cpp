// Issue 14 at the length: 1e6 samples per case (the matrix of long_run_test.cpp). Built
// and run in the normal suite (label "long"), not under the sanitizers (tests/sim/CMakeLists.txt).
#include <cstdio>

#include "core/sim/target_sim.h"
#include "long_run.h"
#include "sim_test_util.h"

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
// Issue 17: the adaptive DOB with float32 filters (Q re-designed, re-quantized and loaded at
// every sample) holds the double realization's attenuation to the end of 1e6 samples.
TEST(TargetAdaptive1e6, Float32FiltersHoldToTheEnd) {
    Scenario s = testing::paperScenario({60.0, 100.0, 180.0});
    s.seconds = 400.0;
    s.settleSeconds = 10.0;
    s.lastSeconds = 10.0;
    const TargetAdaptiveResult r = simulateTargetAdaptive(
        testing::waferStage(), s, parseArith("float32", ImplementationSpec{}, "--arith"));
    std::printf(
        "float32, %lld samples: 3 sigma baseline %.4g, modal %.4g, sections %.4g, "
        "target %.4g (%.3g dB, last 10 s %.3g dB), floor RMS %.3g, freq err %.4g Hz\n",
        static_cast<long long>(r.samples), r.sigma3Baseline, r.sigma3Modal, r.sigma3Double,
        r.sigma3Target, r.degradationDb, r.degradationLastDb, r.residualRms,
        r.maxFrequencyErrorTarget);
    EXPECT_EQ(r.samples, 1'000'000);
    EXPECT_FALSE(r.failed);
    EXPECT_LT(std::abs(r.degradationLastDb), 1.0);
    EXPECT_LT(r.sigma3TargetLast, 0.01 * r.sigma3Baseline);
    EXPECT_LT(r.maxFrequencyErrorTarget, 0.1);
}

}  // namespace waterbed::sim
