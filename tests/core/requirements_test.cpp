// Requirements (core/requirements.h): validation naming the field, and the evaluator against
// independent computations (dense sampling, designMetrics, analyzeLoop).
#include "core/requirements.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/loop_analysis.h"
#include "core/presets.h"
#include "core/project.h"
#include "core/responses.h"
#include "core/waterbed_metrics.h"

using namespace waterbed;

namespace {

Requirements valid() {
    Requirements r;
    r.bands = {{100.0, 30.0, 10.0, RequirementResponse::OneMinusZmQ}};
    r.maxAmplificationDb = 6.0;
    r.maxSensitivityDb = 10.0;
    r.minRobustMargin = 0.5;
    r.closedLoopStable = true;
    return r;
}

struct BadCase {
    const char* what;
    std::function<void(Requirements&)> edit;
    const char* field;
};

/// Dense independent sampling of |1 - z^-m Q| over [lo, hi] Hz: the largest value in dB.
double denseMaxDb(const QDesign& q, double loHz, double hiHz) {
    double worst = -1e300;
    const int n = 20001;
    for (int k = 0; k < n; ++k) {
        const double hz = loHz + (hiHz - loHz) * k / (n - 1);
        worst = std::max(worst, toDb(std::abs(q.oneMinusZmQ(toRad(hz, q.spec().fs)))));
    }
    return worst;
}

}  // namespace

TEST(Requirements, ValidOnesPass) {
    EXPECT_NO_THROW(validateRequirements(valid(), 2500.0));
    EXPECT_NO_THROW(validateRequirements(Requirements{}, 2500.0));
}

TEST(Requirements, BadValuesNameTheField) {
    const std::vector<BadCase> cases = {
        {"hz above Nyquist", [](Requirements& r) { r.bands[0].hz = 1300; },
         "requirements.bands[0].hz"},
        {"hz zero", [](Requirements& r) { r.bands[0].hz = 0; }, "requirements.bands[0].hz"},
        {"negative attenuation", [](Requirements& r) { r.bands[0].attenuationDb = -3; },
         "requirements.bands[0].attenuationDb"},
        {"attenuation too deep", [](Requirements& r) { r.bands[0].attenuationDb = 250; },
         "requirements.bands[0].attenuationDb"},
        {"NaN attenuation", [](Requirements& r) { r.bands[0].attenuationDb = std::nan(""); },
         "requirements.bands[0].attenuationDb"},
        {"zero width", [](Requirements& r) { r.bands[0].widthHz = 0; },
         "requirements.bands[0].widthHz"},
        {"width past DC", [](Requirements& r) { r.bands[0].widthHz = 201; },
         "requirements.bands[0].widthHz"},
        {"cap too high", [](Requirements& r) { r.maxAmplificationDb = 300; },
         "requirements.maxAmplificationDb"},
        {"infinite cap", [](Requirements& r) { r.maxAmplificationDb = INFINITY; },
         "requirements.maxAmplificationDb"},
        {"range without hi", [](Requirements& r) { r.amplificationLoHz = 10; },
         "requirements.amplificationRangeHz"},
        {"range reversed",
         [](Requirements& r) {
             r.amplificationLoHz = 500;
             r.amplificationHiHz = 400;
         },
         "requirements.amplificationRangeHz[1]"},
        {"sensitivity cap", [](Requirements& r) { r.maxSensitivityDb = -1000; },
         "requirements.maxSensitivityDb"},
        {"robust margin 1", [](Requirements& r) { r.minRobustMargin = 1.0; },
         "requirements.minRobustMargin"},
        {"robust margin negative", [](Requirements& r) { r.minRobustMargin = -0.1; },
         "requirements.minRobustMargin"},
    };
    for (const BadCase& c : cases) {
        Requirements r = valid();
        c.edit(r);
        try {
            validateRequirements(r, 2500.0);
            ADD_FAILURE() << c.what << ": accepted";
        } catch (const InputError& e) {
            EXPECT_EQ(e.field(), c.field) << c.what;
            EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << c.what;
        }
    }
}

TEST(Requirements, BuildProjectValidatesThem) {
    Project p = preset("wafer-stage");
    p.requirements = valid();
    p.requirements.bands[0].widthHz = -1;
    try {
        buildProject(p);
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "requirements.bands[0].widthHz");
    }
}

TEST(Requirements, EvaluatorAgreesWithIndependentFigures) {
    Project p = preset("wafer-stage");
    const BuiltProject b = buildProject(p);
    const Requirements req = valid();
    const RequirementsReport rep = evaluateRequirements(b.loop, req);
    ASSERT_EQ(rep.results.size(), 5u);
    // Band: the evaluator's worst value against 20001 samples of the interval.
    const double dense = denseMaxDb(b.loop.q, 95.0, 105.0);
    EXPECT_GE(rep.results[0].value, dense - 1e-9);
    EXPECT_NEAR(rep.results[0].value, dense, 1e-4);
    EXPECT_NEAR(rep.results[0].marginDb, -30.0 - rep.results[0].value, 1e-12);
    // Peak amplification: designMetrics' own search.
    const WaterbedMetrics mt = designMetrics(b.loop.q);
    EXPECT_NEAR(rep.results[1].value, toDb(mt.peakAmplification.value), 1e-6);
    const LoopAnalysis a = analyzeLoop(b.loop);
    EXPECT_NEAR(rep.results[2].value, toDb(a.peakSensitivity.value), 1e-6);
    EXPECT_NEAR(rep.results[3].value, 1.0 - a.robustMargin.value, 1e-6);
    EXPECT_EQ(rep.results[4].met, a.stable);
    EXPECT_NEAR(rep.results[4].value, a.maxPoleRadius, 1e-9);
    bool all = true;
    double worst = 1e300;
    for (const RequirementResult& r : rep.results) {
        EXPECT_EQ(r.met, r.marginDb >= 0) << r.name;
        all = all && r.met;
        worst = std::min(worst, r.marginDb);
    }
    EXPECT_EQ(rep.allMet, all);
    EXPECT_EQ(rep.worstMarginDb, worst);
}

TEST(Requirements, MarginChangesSignWithTheDemand) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements r;
    r.bands = {{100.0, 1.0, 4.0, RequirementResponse::OneMinusZmQ}};
    const double worst = evaluateRequirements(b.loop, r).results[0].value;
    r.bands[0].attenuationDb = -worst - 0.01;
    EXPECT_TRUE(evaluateRequirements(b.loop, r).allMet);
    r.bands[0].attenuationDb = -worst + 0.01;
    EXPECT_FALSE(evaluateRequirements(b.loop, r).allMet);
    EXPECT_NEAR(evaluateRequirements(b.loop, r).worstMarginDb, -0.01, 1e-9);
}

TEST(Requirements, PeakSearchAgreesWithDesignMetrics) {
    // The tuner's objective uses a coarser grid than designMetrics (1000 log points, not 4000;
    // 400 missed a peak of o-sec2.3-multi at 10 bands, alpha 0.999, by 0.045 dB):
    // the two peaks agree on designs across bands, alpha, method, eta and detuning.
    int checked = 0;
    for (const char* name :
         {"wafer-stage", "o-fig5-five-band", "y-fig2-dc-zero", "y-sec4.1-eta", "o-sec2.3-multi"}) {
        for (const double alpha : {0.5, 0.8, 0.9, 0.97, 0.99, 0.999}) {
            for (const int bands : {0, 10}) {
                DesignSpec s = preset(name).design;
                s.alpha = alpha;
                s.beta = 1.0;
                if (bands > 0) {
                    s.bandsHz.clear();
                    s.fixedZeros.clear();
                    for (int i = 0; i < bands; ++i) {
                        s.bandsHz.push_back(s.fs * (0.01 + 0.038 * i));
                    }
                }
                const QDesign q = QDesign::design(s);
                const double ours = toDb(peakOneMinusZmQ(q).value);
                const double theirs = toDb(designMetrics(q).peakAmplification.value);
                EXPECT_NEAR(ours, theirs, 1e-6) << name << " alpha " << alpha << " " << bands;
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, 60);
}

TEST(Requirements, BandOnSAgreesWithTheResponses) {
    // |S| with the DOB over the interval, from computeResponses (core/responses.cpp) on 2001
    // points: the evaluator's worst value is at least the sampled one and close to it.
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements r;
    r.bands = {{100.0, 10.0, 30.0, RequirementResponse::S}};
    const RequirementsReport rep = evaluateRequirements(b.loop, r);
    std::vector<double> hz;
    for (int k = 0; k <= 2000; ++k) {
        hz.push_back(85.0 + 30.0 * k / 2000);
    }
    const Responses resp = computeResponses(b.loop, hz);
    const double sampled = *std::max_element(resp.sDb.begin(), resp.sDb.end());
    EXPECT_GE(rep.results[0].value, sampled - 1e-9);
    EXPECT_NEAR(rep.results[0].value, sampled, 1e-3);
    EXPECT_EQ(rep.results[0].met, rep.results[0].value <= -10.0);
}

TEST(Requirements, AmplificationCapOverARange) {
    // The cap over [300, 1000] Hz against 20001 samples of that range; the global peak of the
    // wafer stage is at 0 Hz, outside it.
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements r;
    r.maxAmplificationDb = 0.1;
    r.amplificationLoHz = 300.0;
    r.amplificationHiHz = 1000.0;
    const RequirementsReport rep = evaluateRequirements(b.loop, r);
    ASSERT_EQ(rep.results.size(), 1u);
    const double dense = denseMaxDb(b.loop.q, 300.0, 1000.0);
    EXPECT_GE(rep.results[0].value, dense - 1e-9);
    EXPECT_NEAR(rep.results[0].value, dense, 1e-6);
    EXPECT_GE(rep.results[0].atHz, 300.0);
    EXPECT_LE(rep.results[0].atHz, 1000.0);
    EXPECT_LT(rep.results[0].value, toDb(peakOneMinusZmQ(b.loop.q).value));
}
