// The loop analysed with a measured plant (core/measured_analysis.h): an FRF sampled from the
// model itself reproduces the model-based analysis (issue 13, section 5, property test).
#include "core/measured_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "core/presets.h"
#include "core/project.h"
#include "core/responses.h"

using namespace waterbed;

namespace {

MeasuredFrf sampleModel(const LoopModel& loop, const std::vector<double>& hz) {
    MeasuredFrf f;
    f.convention = MeasuredFrf::Convention::ReIm;
    for (double h : hz) {
        const cplx p = loop.plant.evalW(2 * std::numbers::pi * h / loop.fs);
        f.hz.push_back(h);
        f.a.push_back(p.real());
        f.b.push_back(p.imag());
    }
    return f;
}

}  // namespace

TEST(MeasuredAnalysis, ModelSampledFrfReproducesTheModelAnalysis) {
    for (const char* name : {"wafer-stage", "y-sec4.1-fixed-zeros"}) {
        SCOPED_TRACE(name);
        const BuiltProject b = buildProject(preset(name));
        std::vector<double> hz;
        for (double f = 1.0; f < 1250.0; f *= 1.01) {
            hz.push_back(f);
        }
        const MeasuredPoints pts = usablePoints(sampleModel(b.loop, hz), b.loop.fs);
        ASSERT_EQ(pts.dropped, 0u);
        const MeasuredAnalysis m = analyzeMeasured(b.loop, pts);
        Responses model, measured;
        computeResponses(b.loop, hz, model);
        computeResponses(b.loop, hz, pts.p, measured);
        double worstS = 0, worstRatio = 0;
        for (std::size_t i = 0; i < hz.size(); ++i) {
            EXPECT_NEAR(measured.sDb[i], model.sDb[i], 1e-9) << hz[i];
            EXPECT_NEAR(measured.boundDb[i], model.boundDb[i], 1e-9) << hz[i];
            worstS = std::max(worstS, std::pow(10.0, model.sDb[i] / 20));
            const double w = 2 * std::numbers::pi * hz[i] / b.loop.fs;
            const cplx x = std::polar(1.0, -w);
            const cplx p = b.loop.plant.evalX(x);
            // |z^-m| = 1: |Q (P Phat^-1 - 1)| = |Q (P z^-m Phat^-1 - z^-m)|.
            const cplx zm = std::polar(1.0, -b.loop.q.spec().m * w);
            const double ratio = std::abs(b.loop.q.q(w) * (b.loop.zmPhatInv.evalX(x) * p - zm)) /
                                 std::abs(1.0 + p * b.loop.controller.evalX(x));
            worstRatio = std::max(worstRatio, ratio);
        }
        EXPECT_NEAR(m.peakSensitivity.value, worstS, 1e-9 * worstS);
        EXPECT_NEAR(m.robustMargin.value, worstRatio, 1e-9 * std::max(worstRatio, 1e-300));
        EXPECT_NEAR(m.peakModelError.value, 0.0, 1e-12);
        EXPECT_EQ(m.points, hz.size());
    }
}

TEST(MeasuredAnalysis, RefusesAnFrfWithNoPointBelowNyquist) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    MeasuredFrf f = sampleModel(b.loop, {1300.0, 1400.0});
    const MeasuredPoints pts = usablePoints(f, b.loop.fs);
    EXPECT_EQ(pts.dropped, 2u);
    EXPECT_THROW(analyzeMeasured(b.loop, pts), InputError);
}

TEST(MeasuredAnalysis, ProjectWithMeasuredPlantWarnsAboutDroppedPoints) {
    Project p = preset("wafer-stage");
    const BuiltProject b0 = buildProject(p);
    p.measuredPlant = sampleModel(b0.loop, {10.0, 100.0, 1250.0, 2000.0});
    const BuiltProject b = buildProject(p);
    EXPECT_EQ(b.measured.w.size(), 2u);
    bool warned = false;
    for (const auto& w : b.warnings) {
        warned = warned || w.find("2 of 4") != std::string::npos;
    }
    EXPECT_TRUE(warned);
}
