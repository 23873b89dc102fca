// The tuner of issue 16 (core/tuner.h) at 1, 3 and 10 bands: one full tune (alpha free; and
// alpha, beta, g, eta, method free), and the evaluation it repeats (design + peak of
// |1 - z^-m Q| + the requirements). Target: a tune <= 100 ms at 10 bands.
#include <benchmark/benchmark.h>

#include "core/presets.h"
#include "core/project.h"
#include "core/tradeoff.h"
#include "core/tuner.h"

namespace {

struct Case {
    waterbed::BuiltProject built;
    waterbed::Requirements req;
};

/// The wafer stage with n bands 95 Hz apart and 20 dB over 2 Hz demanded at each band.
Case tuneCase(int n) {
    waterbed::Project p = waterbed::preset("wafer-stage");
    p.design.bandsHz.clear();
    waterbed::Requirements req;
    for (int i = 0; i < n; ++i) {
        const double hz = 20.0 + 95.0 * i;
        p.design.bandsHz.push_back(hz);
        req.bands.push_back({hz, 20.0, 2.0, waterbed::RequirementResponse::OneMinusZmQ});
    }
    p.design.alpha = 0.99;
    req.maxAmplificationDb = 20.0;
    return {waterbed::buildProject(p), req};
}

void tuneAlpha(benchmark::State& state) {
    const Case c = tuneCase(static_cast<int>(state.range(0)));
    int evaluations = 0;
    for (auto _ : state) {
        const waterbed::TuneResult r = waterbed::tune(c.built.loop, c.req, {});
        evaluations = r.evaluations;
        benchmark::DoNotOptimize(r.peakAmplificationDb);
    }
    state.counters["evaluations"] = evaluations;
}

void tuneAllFree(benchmark::State& state) {
    const Case c = tuneCase(static_cast<int>(state.range(0)));
    int evaluations = 0;
    for (auto _ : state) {
        const waterbed::TuneResult r =
            waterbed::tune(c.built.loop, c.req, {true, true, true, true});
        evaluations = r.evaluations;
        benchmark::DoNotOptimize(r.peakAmplificationDb);
    }
    state.counters["evaluations"] = evaluations;
}

void evaluateOnce(benchmark::State& state) {
    const Case c = tuneCase(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        waterbed::LoopModel l = c.built.loop;
        l.q = waterbed::QDesign::design(l.q.spec());
        benchmark::DoNotOptimize(waterbed::peakOneMinusZmQ(l.q));
        benchmark::DoNotOptimize(waterbed::evaluateRequirements(l, c.req));
    }
}

}  // namespace

/// The trade-off view's sweep (core/tradeoff.h): every family, kTradeoffPoints designs each.
/// Arg 1: with the band requirements (x: attenuation over their widths); 0: without (x: the
/// -3 dB width from designMetrics).
void tradeoffSweep(benchmark::State& state) {
    const Case c = tuneCase(static_cast<int>(state.range(0)));
    const waterbed::Requirements req = state.range(1) ? c.req : waterbed::Requirements{};
    for (auto _ : state) {
        const waterbed::Tradeoff t = waterbed::computeTradeoff(c.built.loop.q.spec(), req);
        benchmark::DoNotOptimize(t.current.peakDb);
    }
}

/// The wafer-stage preset as it ships (one band at 100 Hz), with and without a band requirement.
void tradeoffWaferStage(benchmark::State& state) {
    const waterbed::Project p = waterbed::preset("wafer-stage");
    waterbed::Requirements req;
    if (state.range(0)) {
        req.bands = {{100.0, 30.0, 10.0, waterbed::RequirementResponse::OneMinusZmQ}};
        req.maxAmplificationDb = 3.0;
    }
    for (auto _ : state) {
        const waterbed::Tradeoff t = waterbed::computeTradeoff(p.design, req);
        benchmark::DoNotOptimize(t.current.peakDb);
    }
}

BENCHMARK(tradeoffSweep)->Args({1, 1})->Args({10, 1})->Args({10, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(tradeoffWaferStage)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(tuneAlpha)->Arg(1)->Arg(3)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(tuneAllFree)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK(evaluateOnce)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
