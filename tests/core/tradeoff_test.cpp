// The trade-off of issue 16 sec. 3 (core/tradeoff.h): every point is the figures of its design
// recomputed independently (the evaluator's band margins, the tuner's peak, designMetrics' stop
// bands), the families follow the current design, and the sweep shows the waterbed: a wider
// stop band costs amplification.
#include "core/tradeoff.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/presets.h"
#include "core/project.h"
#include "core/waterbed_metrics.h"

using namespace waterbed;

namespace {

using Kind = TradeoffFamily::Kind;

Requirements thirtyOverTen() {
    Requirements r;
    r.bands = {{100.0, 30.0, 10.0, RequirementResponse::OneMinusZmQ}};
    r.maxAmplificationDb = 3.0;
    return r;
}

DesignSpec waferStage() {
    return preset("wafer-stage").design;
}

DesignSpec withAlpha(DesignSpec s, double alpha) {
    s.alpha = alpha;
    return s;
}

}  // namespace

// #16: each point is its design's figures, recomputed here from the public API.
TEST(Tradeoff, EveryPointIsItsDesignsFigures) {
    Requirements req = thirtyOverTen();
    req.bands.push_back({101.0, 30.0, 2.0, RequirementResponse::OneMinusZmQ});
    req.bands.push_back({300.0, 10.0, 4.0, RequirementResponse::S});  // not on the x axis
    const Tradeoff t = computeTradeoff(waferStage(), req, 7);
    ASSERT_EQ(t.axis, TradeoffAxis::AttenuationDb);
    ASSERT_EQ(t.demandX, 30.0);
    ASSERT_EQ(t.capDb, 3.0);
    Requirements bands = req;
    bands.bands.pop_back();
    bands.maxAmplificationDb.reset();
    for (const TradeoffCurve& c : t.curves) {
        ASSERT_EQ(c.points.size(), 7u);
        for (const TradeoffPoint& p : c.points) {
            const QDesign q = QDesign::design(withAlpha(c.family.spec, p.alpha));
            EXPECT_EQ(p.peakDb, toDb(peakOneMinusZmQ(q).value));
            const RequirementsReport rep =
                evaluateRequirements(LoopModel{q.spec().fs, {}, {}, {}, q}, bands);
            const double worst = std::min(rep.results[0].marginDb, rep.results[1].marginDb);
            EXPECT_EQ(p.x, worst + 30.0);
        }
    }
}

TEST(Tradeoff, WithoutBandRequirementsXIsTheNarrowestStopBand) {
    DesignSpec s = waferStage();
    s.bandsHz = {100.0, 400.0};
    const Tradeoff t = computeTradeoff(s, {}, 5);
    ASSERT_EQ(t.axis, TradeoffAxis::WidthHz);
    EXPECT_FALSE(t.demandX);
    EXPECT_FALSE(t.capDb);
    for (const TradeoffCurve& c : t.curves) {
        for (const TradeoffPoint& p : c.points) {
            const QDesign q = QDesign::design(withAlpha(c.family.spec, p.alpha));
            const WaterbedMetrics mt = designMetrics(q);
            double narrowest = INFINITY;
            for (double hz : s.bandsHz) {
                double w = 0;
                for (const StopBand& b : mt.stopbands) {
                    if (b.loHz <= hz && hz <= b.hiHz) {
                        w = b.hiHz - b.loHz;
                    }
                }
                narrowest = std::min(narrowest, w);
            }
            EXPECT_EQ(p.x, narrowest);
        }
    }
}

// Different demands: x is the worst margin, and x >= 0 is exactly "every band requirement met".
TEST(Tradeoff, DifferentDemandsGiveTheMarginAxis) {
    Requirements req;
    req.bands = {{100.0, 20.0, 4.0, RequirementResponse::OneMinusZmQ},
                 {100.0, 35.0, 1.0, RequirementResponse::OneMinusZmQ}};
    const Tradeoff t = computeTradeoff(waferStage(), req, 21);
    ASSERT_EQ(t.axis, TradeoffAxis::MarginDb);
    ASSERT_EQ(t.demandX, 0.0);
    int met = 0, violated = 0;
    for (const TradeoffPoint& p : t.curves[0].points) {
        const QDesign q = QDesign::design(withAlpha(t.curves[0].family.spec, p.alpha));
        const bool allMet = evaluateRequirements(LoopModel{q.spec().fs, {}, {}, {}, q}, req).allMet;
        EXPECT_EQ(p.x >= 0, allMet) << "alpha " << p.alpha;
        (allMet ? met : violated) += 1;
    }
    EXPECT_GT(met, 0);  // the sweep crosses the boundary
    EXPECT_GT(violated, 0);
}

// The waterbed, checked on the sweep before asserting it: the -3 dB width grows strictly as
// alpha falls in every family, and so does the peak of the direct, eta and detuned families. The
// multi-Q peak does not: at the wafer stage it wanders between 1.24 and 1.31 dB for alpha above
// 0.99 (the peak moves between lobes), so it is only required to grow over the whole sweep.
// The attenuation over a fixed width is not monotone either near alpha = 1 (the notch is
// narrower than the width and its edges dip below 0 dB), so it is checked end to end.
TEST(Tradeoff, WiderNotchesCostAmplification) {
    const Tradeoff w = computeTradeoff(waferStage(), {});
    ASSERT_EQ(w.curves.size(), 4u);
    for (const TradeoffCurve& c : w.curves) {
        ASSERT_EQ(c.points.size(), static_cast<std::size_t>(kTradeoffPoints));
        for (std::size_t k = 1; k < c.points.size(); ++k) {
            EXPECT_LT(c.points[k].alpha, c.points[k - 1].alpha);
            EXPECT_GT(c.points[k].x, c.points[k - 1].x);
            if (c.family.kind != Kind::MultiQ) {
                EXPECT_GT(c.points[k].peakDb, c.points[k - 1].peakDb)
                    << static_cast<int>(c.family.kind) << " alpha " << c.points[k].alpha;
            }
        }
        EXPECT_GT(c.points.back().peakDb, c.points.front().peakDb + 3.0);
    }
    const Tradeoff d = computeTradeoff(waferStage(), thirtyOverTen());
    for (const TradeoffCurve& c : d.curves) {
        EXPECT_GT(c.points.back().x, c.points.front().x + 15.0);
    }
}

TEST(Tradeoff, FamiliesFollowTheCurrentDesign) {
    DesignSpec s = waferStage();  // direct, g = 1, eta off
    std::vector<TradeoffFamily> f = tradeoffFamilies(s);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0].kind, Kind::Direct);
    EXPECT_EQ(f[1].kind, Kind::MultiQ);
    EXPECT_EQ(f[1].spec.method, Method::MultiQ);
    EXPECT_EQ(f[2].kind, Kind::Eta);
    EXPECT_EQ(f[2].spec.eta, 0.5);
    EXPECT_TRUE(f[2].defaulted);
    EXPECT_EQ(f[3].kind, Kind::Detuned);
    EXPECT_EQ(f[3].spec.g, 0.9);
    EXPECT_TRUE(f[3].defaulted);
    EXPECT_EQ(computeTradeoff(s, {}, 3).currentCurve, 0);

    s.eta = 0.7;
    s.g = 0.8;
    s.beta = 0.995;
    f = tradeoffFamilies(s);
    ASSERT_EQ(f.size(), 5u);  // eta and g together: the current family is added
    EXPECT_EQ(f[2].spec.eta, 0.7);
    EXPECT_FALSE(f[2].defaulted);
    EXPECT_EQ(f[2].spec.g, 1.0);
    EXPECT_EQ(f[3].spec.g, 0.8);
    EXPECT_FALSE(f[3].spec.eta);
    EXPECT_EQ(f[4].kind, Kind::Current);
    for (const TradeoffFamily& x : f) {
        EXPECT_EQ(x.spec.beta, 0.995);
    }
    EXPECT_EQ(computeTradeoff(s, {}, 3).currentCurve, 4);

    s.eta.reset();
    s.fixedZeros = {{FixedZero::Kind::Dc, 0, 0}};
    f = tradeoffFamilies(s);
    for (const TradeoffFamily& x : f) {
        EXPECT_NE(x.kind, Kind::MultiQ);  // fixed zeros are the direct method's
    }
}

TEST(Tradeoff, CurrentDesignIsOnItsCurve) {
    DesignSpec s = waferStage();
    // The sweep's 11th of 41 alphas: 1 - exp(ln 1e-4 + (ln 0.5 - ln 1e-4) * 10 / 40).
    s.alpha = 1 - std::exp(std::log(1e-4) + (std::log(0.5) - std::log(1e-4)) * 10 / 40);
    const Tradeoff t = computeTradeoff(s, thirtyOverTen());
    ASSERT_EQ(t.currentCurve, 0);
    const TradeoffPoint& on = t.curves[0].points[10];
    EXPECT_DOUBLE_EQ(on.alpha, s.alpha);
    EXPECT_DOUBLE_EQ(t.current.x, on.x);
    EXPECT_DOUBLE_EQ(t.current.peakDb, on.peakDb);
}

// A fixed beta bounds alpha from above: the designs the core refuses are left out.
TEST(Tradeoff, AlphaStaysBelowAFixedBeta) {
    DesignSpec s = waferStage();
    s.alpha = 0.9;
    s.beta = 0.99;
    const Tradeoff t = computeTradeoff(s, {}, 41);
    for (const TradeoffCurve& c : t.curves) {
        EXPECT_FALSE(c.points.empty());
        EXPECT_LT(c.points.size(), 41u);
        for (const TradeoffPoint& p : c.points) {
            EXPECT_LT(p.alpha, 0.99);
        }
    }
}

TEST(Tradeoff, CapRangeIsTheRangeOfThePeak) {
    Requirements req = thirtyOverTen();
    req.amplificationLoHz = 200.0;
    req.amplificationHiHz = 1000.0;
    const Tradeoff t = computeTradeoff(waferStage(), req, 3);
    ASSERT_EQ(t.capLoHz, 200.0);
    for (const TradeoffPoint& p : t.curves[0].points) {
        const QDesign q = QDesign::design(withAlpha(t.curves[0].family.spec, p.alpha));
        EXPECT_EQ(p.peakDb, toDb(peakOneMinusZmQ(q, 200.0, 1000.0).value));
        EXPECT_GE(p.peakHz, 200.0);
        EXPECT_LE(p.peakHz, 1000.0);
    }
}

TEST(Tradeoff, RefusesTooFewPoints) {
    EXPECT_THROW(computeTradeoff(waferStage(), {}, 1), InputError);
}
