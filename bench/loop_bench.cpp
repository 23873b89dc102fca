// Issue 13: building and evaluating a project with a 2000-point measured FRF (the window does
// this on every edit), the ZOH discretization of a continuous mechanical plant, and the
// loop-gain margins. Compare the medians with the window's frame budget (16 ms).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "core/continuous.h"
#include "core/loop_analysis.h"
#include "core/measured_analysis.h"
#include "core/presets.h"
#include "core/project.h"
#include "core/responses.h"

using namespace waterbed;

namespace {

Project withMeasuredPlant(int points) {
    Project p = preset("wafer-stage");
    const BuiltProject b = buildProject(p);
    MeasuredFrf f;
    for (int i = 0; i < points; ++i) {
        const double hz = std::pow(10.0, -1.0 + 4.0 * i / points);  // 0.1 Hz .. 1 kHz
        const cplx v = b.loop.plant.evalW(2 * std::numbers::pi * hz / b.loop.fs);
        f.hz.push_back(hz);
        f.a.push_back(v.real());
        f.b.push_back(v.imag());
    }
    p.measuredPlant = f;
    return p;
}

void buildAndEvaluateMeasured(benchmark::State& state) {
    const Project p = withMeasuredPlant(static_cast<int>(state.range(0)));
    Responses r;
    for (auto _ : state) {
        const BuiltProject b = buildProject(p);
        const MeasuredAnalysis m = analyzeMeasured(b.loop, b.measured);
        computeResponses(b.loop, b.measured.hz, b.measured.p, r);
        benchmark::DoNotOptimize(m.robustMargin.value);
        benchmark::DoNotOptimize(r.sDb.data());
    }
}
BENCHMARK(buildAndEvaluateMeasured)->Arg(2000)->Unit(benchmark::kMicrosecond);

void zohMechanicalPlant(benchmark::State& state) {
    // 1/(m s^2) with modes at 5.2 and 9.1 kHz, 26.4 kHz (as tests/core/continuous_test.cpp).
    const double w1 = 2 * std::numbers::pi * 5200, w2 = 2 * std::numbers::pi * 9100;
    const SZpk g{{cplx(-7143, 44152), cplx(-7143, -44152)},
                 {0.0, 0.0, std::polar(w1, std::numbers::pi - std::acos(0.015)),
                  std::polar(w1, -(std::numbers::pi - std::acos(0.015))),
                  std::polar(w2, std::numbers::pi - std::acos(0.008)),
                  std::polar(w2, -(std::numbers::pi - std::acos(0.008)))},
                 3.5e7};
    for (auto _ : state) {
        benchmark::DoNotOptimize(discretize(g, 26400.0, {}, "plant").tf.num.factors.size());
    }
}
BENCHMARK(zohMechanicalPlant)->Unit(benchmark::kMicrosecond);

void analyzeLoopWithMargins(benchmark::State& state) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    for (auto _ : state) {
        benchmark::DoNotOptimize(analyzeLoop(b.loop).withDob.modulusMargin);
    }
}
BENCHMARK(analyzeLoopWithMargins)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
