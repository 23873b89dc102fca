// "Design Q + evaluate all responses of item 4 on the default grid" (issue #2 speed goal:
// at most 1 ms at 10 bands on the 2-core CI machine). Compare with bench/design_scipy.py.
#include <benchmark/benchmark.h>

#include "core/diophantine.h"
#include "core/frequency_grid.h"
#include "core/presets.h"
#include "core/responses.h"
#include "core/waterbed_metrics.h"

namespace {

waterbed::Project projectWithBands(int n) {
    waterbed::Project p = waterbed::preset("wafer-stage");
    p.design.bandsHz.clear();
    for (int i = 0; i < n; ++i)
        p.design.bandsHz.push_back(20.0 + 95.0 * i);
    p.design.alpha = 0.99;
    return p;
}

void designAndResponses(benchmark::State& state) {
    const waterbed::Project p = projectWithBands(static_cast<int>(state.range(0)));
    std::size_t points = 0;
    waterbed::Responses r;  // reused across edits, as the interactive path does
    for (auto _ : state) {
        const waterbed::BuiltProject b = waterbed::buildProject(p);
        const auto hz = waterbed::frequencyGrid(b.loop);
        waterbed::computeResponses(b.loop, hz, r);
        points = hz.size();
        benchmark::DoNotOptimize(r.sDb.data());
    }
    state.counters["gridPoints"] = static_cast<double>(points);
}

// The parts of designAndResponses: the project build (design with every part, plant, controller,
// nominal inverse), the grid, and the six responses on it.
void buildOnly(benchmark::State& state) {
    const waterbed::Project p = projectWithBands(static_cast<int>(state.range(0)));
    for (auto _ : state)
        benchmark::DoNotOptimize(waterbed::buildProject(p));
}

void gridOnly(benchmark::State& state) {
    const waterbed::BuiltProject b =
        waterbed::buildProject(projectWithBands(static_cast<int>(state.range(0))));
    for (auto _ : state)
        benchmark::DoNotOptimize(waterbed::frequencyGrid(b.loop));
}

void responsesOnly(benchmark::State& state) {
    const waterbed::BuiltProject b =
        waterbed::buildProject(projectWithBands(static_cast<int>(state.range(0))));
    const auto hz = waterbed::frequencyGrid(b.loop);
    waterbed::Responses r;
    for (auto _ : state) {
        waterbed::computeResponses(b.loop, hz, r);
        benchmark::DoNotOptimize(r.sDb.data());
    }
}

void designOnly(benchmark::State& state) {
    const waterbed::Project p = projectWithBands(static_cast<int>(state.range(0)));
    for (auto _ : state)
        benchmark::DoNotOptimize(waterbed::QDesign::design(p.design));
}

// The structured Diophantine solve alone (core/diophantine.h): the part design_scipy.py's
// "Diophantine" peer does with np.linalg.solve on the Sylvester matrix.
void diophantineOnly(benchmark::State& state) {
    const waterbed::Project p = projectWithBands(static_cast<int>(state.range(0)));
    waterbed::BandEquation e;
    for (double f : p.design.bandsHz) {
        e.bandsRad.push_back(waterbed::toRad(f, p.design.fs));
    }
    e.alpha = p.design.alpha;
    e.beta = p.design.beta;
    e.m = p.design.m;
    for (auto _ : state) {
        benchmark::DoNotOptimize(waterbed::BandDiophantine::solve(e));
    }
}

void designMetrics(benchmark::State& state) {
    const waterbed::Project p = projectWithBands(static_cast<int>(state.range(0)));
    const auto q = waterbed::QDesign::design(p.design);
    for (auto _ : state)
        benchmark::DoNotOptimize(waterbed::designMetrics(q));
}

}  // namespace

BENCHMARK(designAndResponses)->Arg(1)->Arg(5)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(buildOnly)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(gridOnly)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(responsesOnly)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(designOnly)->Arg(1)->Arg(5)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(diophantineOnly)->Arg(1)->Arg(5)->Arg(10)->Arg(24)->Unit(benchmark::kMicrosecond);
BENCHMARK(designMetrics)->Arg(1)->Arg(5)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
