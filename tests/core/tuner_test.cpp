// The tuner (core/tuner.h): no worse than a brute-force grid over the same parameters (the
// oracle), its result meets the requirements when recomputed independently, deterministic, and
// the Bode-integral certificate is a true lower bound, tested on both sides.
#include "core/tuner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/decibel.h"
#include "core/errors.h"
#include "core/loop_analysis.h"
#include "core/presets.h"
#include "core/project.h"
#include "core/waterbed_metrics.h"

using namespace waterbed;

namespace {

Requirements bandSpec(double hz, double db, double width) {
    Requirements r;
    r.bands = {{hz, db, width, RequirementResponse::OneMinusZmQ}};
    return r;
}

/// The oracle: every point of a grid over alpha (and beta / g when free), evaluated directly.
/// Returns the smallest peak (dB) of the grid designs that meet `req`; +inf when none does.
double gridBest(const BuiltProject& b, const Requirements& req, const TuneFree& free) {
    std::vector<double> betas{-1}, gs{-1};
    if (free.beta) {
        betas = {0.2, 0.4, 0.6, 0.8, 0.9, 0.95, 1.0};
    }
    if (free.g) {
        gs = {0.3, 0.5, 0.7, 0.8, 0.9, 1.0};
    }
    double best = INFINITY;
    for (int k = 0; k < 160; ++k) {
        const double alpha =
            1 - std::exp(std::log(0.9) + (std::log(1e-4) - std::log(0.9)) * k / 159);
        for (double tb : betas) {
            for (double g : gs) {
                DesignSpec s = b.loop.q.spec();
                s.alpha = alpha;
                if (tb > 0) {
                    s.beta = alpha + tb * (1 - alpha);
                }
                if (g > 0) {
                    s.g = g;
                }
                LoopModel l = b.loop;
                l.q = QDesign::design(s);
                if (evaluateRequirements(l, req).allMet) {
                    best = std::min(best, toDb(designMetrics(l.q).peakAmplification.value));
                }
            }
        }
    }
    return best;
}

/// Independent check of a tuned result: dense sampling of every band interval, designMetrics'
/// peak.
void expectMeets(const BuiltProject& b, const Requirements& req, const TuneResult& t) {
    const QDesign q = QDesign::design(t.spec);
    for (const BandRequirement& br : req.bands) {
        for (int k = 0; k <= 4000; ++k) {
            const double hz = br.hz - br.widthHz / 2 + br.widthHz * k / 4000;
            EXPECT_LE(toDb(std::abs(q.oneMinusZmQ(toRad(hz, t.spec.fs)))), -br.attenuationDb + 1e-6)
                << hz;
        }
    }
    const double peak = toDb(designMetrics(q).peakAmplification.value);
    EXPECT_NEAR(peak, t.peakAmplificationDb, 1e-6);
    if (req.maxAmplificationDb) {
        EXPECT_LE(peak, *req.maxAmplificationDb + 1e-6);
    }
    (void)b;
}

}  // namespace

TEST(Tuner, NoWorseThanTheGridAlphaOnly) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    for (const auto& [db, w] :
         {std::pair{20.0, 4.0}, std::pair{10.0, 20.0}, std::pair{30.0, 1.0}}) {
        const Requirements req = bandSpec(100.0, db, w);
        const TuneResult t = tune(b.loop, req, {});
        ASSERT_TRUE(t.feasible) << db << " dB over " << w << " Hz";
        const double oracle = gridBest(b, req, {});
        ASSERT_TRUE(std::isfinite(oracle));
        EXPECT_LE(t.peakAmplificationDb, oracle + 1e-9) << db << " dB over " << w << " Hz";
        expectMeets(b, req, t);
    }
}

TEST(Tuner, NoWorseThanTheGridWithBetaAndG) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements req = bandSpec(100.0, 15.0, 8.0);
    for (const TuneFree free :
         {TuneFree{true, false, false, false}, TuneFree{false, true, false, false}}) {
        const TuneResult t = tune(b.loop, req, free);
        ASSERT_TRUE(t.feasible);
        const double oracle = gridBest(b, req, free);
        EXPECT_LE(t.peakAmplificationDb, oracle + 1e-9) << free.beta << free.g;
        expectMeets(b, req, t);
    }
}

TEST(Tuner, SeveralBandsAndMethods) {
    Project p = preset("wafer-stage");
    p.design.bandsHz = {100.0, 160.0, 420.0};
    const BuiltProject b = buildProject(p);
    Requirements req;
    req.bands = {{100.0, 20.0, 3.0, RequirementResponse::OneMinusZmQ},
                 {160.0, 20.0, 3.0, RequirementResponse::OneMinusZmQ},
                 {420.0, 15.0, 6.0, RequirementResponse::OneMinusZmQ}};
    req.maxAmplificationDb = 12.0;
    TuneFree free;
    free.method = true;
    free.eta = true;
    const TuneResult t = tune(b.loop, req, free);
    ASSERT_TRUE(t.feasible);
    expectMeets(b, req, t);
    // The grid over alpha for each method: the tuner's family search contains both.
    for (const Method m : {Method::Direct, Method::MultiQ}) {
        BuiltProject bm = b;
        DesignSpec s = bm.loop.q.spec();
        s.method = m;
        bm.loop.q = QDesign::design(s);
        EXPECT_LE(t.peakAmplificationDb, gridBest(bm, req, {}) + 1e-9);
    }
}

TEST(Tuner, Deterministic) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements req = bandSpec(100.0, 20.0, 4.0);
    req.maxAmplificationDb = 8.0;
    const TuneFree free{true, true, true, true};
    const TuneResult a = tune(b.loop, req, free), c = tune(b.loop, req, free);
    EXPECT_EQ(a.spec, c.spec);
    EXPECT_EQ(a.peakAmplificationDb, c.peakAmplificationDb);
    EXPECT_EQ(a.evaluations, c.evaluations);
    EXPECT_EQ(a.feasible, c.feasible);
}

TEST(Tuner, CertificateIsALowerBoundOnEveryDesign) {
    // For designs across alpha, method and eta: the attenuation each one achieves over W, as a
    // specification, gives a bound below that design's own peak.
    const BuiltProject b = buildProject(preset("wafer-stage"));
    int checked = 0;
    for (const Method m : {Method::Direct, Method::MultiQ}) {
        for (const double alpha : {0.6, 0.8, 0.9, 0.95, 0.98, 0.995}) {
            for (const double w : {2.0, 10.0, 60.0}) {
                DesignSpec s = b.loop.q.spec();
                s.method = m;
                s.alpha = alpha;
                LoopModel l = b.loop;
                l.q = QDesign::design(s);
                Requirements probe = bandSpec(100.0, 1.0, w);
                const double worst = evaluateRequirements(l, probe).results[0].value;
                if (worst >= 0) {
                    continue;
                }
                const Requirements req = bandSpec(100.0, -worst, w);
                const TuneCertificate c = bodeCertificate(req, s);
                ASSERT_TRUE(c.applies);
                const double peak = toDb(designMetrics(l.q).peakAmplification.value);
                EXPECT_LE(c.minPeakDb, peak) << alpha << " " << w;
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 20);
}

TEST(Tuner, CertificateEitherSideOfTheBound) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements req = bandSpec(300.0, 40.0, 400.0);
    const TuneCertificate c0 = bodeCertificate(req, b.loop.q.spec());
    ASSERT_TRUE(c0.applies);
    // D = 40 dB in nepers times the width in rad; |R| = pi - width.
    const double wRad = toRad(400.0, 2500.0);
    EXPECT_NEAR(c0.attenuationArea, 40.0 / (20 / std::log(10.0)) * wRad, 1e-12);
    EXPECT_NEAR(c0.remainingRad, M_PI - wRad, 1e-12);
    EXPECT_NEAR(c0.minPeakDb, 40.0 * wRad / (M_PI - wRad), 1e-9);
    req.maxAmplificationDb = c0.minPeakDb - 1e-3;
    const TuneResult below = tune(b.loop, req, {true, true, true, true});
    EXPECT_FALSE(below.feasible);
    EXPECT_TRUE(below.certificate.proven);
    EXPECT_LT(below.report.worstMarginDb, 0);
    req.maxAmplificationDb = c0.minPeakDb + 1e-3;
    EXPECT_FALSE(bodeCertificate(req, b.loop.q.spec()).proven);
    // A cap over part of the range only cannot prove anything.
    req.maxAmplificationDb = c0.minPeakDb - 1e-3;
    req.amplificationLoHz = 500.0;
    req.amplificationHiHz = 1250.0;
    EXPECT_FALSE(bodeCertificate(req, b.loop.q.spec()).proven);
    EXPECT_FALSE(bodeCertificate(req, b.loop.q.spec()).capCoversRemainder);
}

TEST(Tuner, CertificateAtMZeroWaivesWhatKAllows) {
    DesignSpec s;
    s.m = 1;
    s.bandsHz = {100};
    const TuneCertificate c1 = bodeCertificate(bandSpec(100, 30, 10), s);
    s.m = 0;
    const TuneCertificate c0 = bodeCertificate(bandSpec(100, 30, 10), s);  // k = 1: F(0) = 1
    ASSERT_TRUE(c0.applies);
    EXPECT_EQ(c0.zeroDelayCredit, 0.0);
    EXPECT_EQ(c0.minPeakDb, c1.minPeakDb);
    s.k0 = 0.5;
    const TuneCertificate ck = bodeCertificate(bandSpec(100, 30, 10), s);
    EXPECT_NEAR(ck.zeroDelayCredit, M_PI * std::log(2.0), 1e-15);
    EXPECT_NEAR(
        ck.minPeakDb,
        (20 / std::log(10.0)) * (ck.attenuationArea - M_PI * std::log(2.0)) / ck.remainingRad,
        1e-12);
    // Attenuation everywhere is possible with m = 0 and k < 1 (the integral may be negative),
    // up to its floor pi ln k.
    Requirements all = bandSpec(625, 1.0, 1250);
    EXPECT_EQ(bodeCertificate(all, s).remainingRad, 0.0);
    EXPECT_FALSE(bodeCertificate(all, s).proven);  // 1 dB everywhere: pi 0.115 < pi ln 2
    all.bands[0].attenuationDb = 7.0;              // 7 dB = 0.806 Np > ln 2 = 0.693 Np
    EXPECT_TRUE(bodeCertificate(all, s).proven);
    s.m = 1;
    all.bands[0].attenuationDb = 1.0;
    EXPECT_TRUE(bodeCertificate(all, s).proven);
}

/// The m = 0 floor F(0) >= k the certificate rests on: F(0) = 1 - g (1 - k)(1 - eta) for every
/// alpha, beta, g, eta, k and fixed zeros (evaluated by the core's structural 1 - x^m Q(x) at
/// x = 0), and the certificate a lower bound on each design's own peak.
TEST(Tuner, CertificateAtMZeroIsALowerBoundOnEveryDesign) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    int checked = 0;
    for (const double k : {1.0, 0.5, 0.2}) {
        for (const double alpha : {0.6, 0.9, 0.98, 0.995}) {
            for (const double g : {0.3, 0.8, 1.0}) {
                for (const double eta : {-1.0, 0.3, 0.9}) {
                    for (const bool zeros : {false, true}) {
                        DesignSpec s;
                        s.fs = 2500;
                        s.m = 0;
                        s.k0 = k;
                        s.bandsHz = {100, 400};
                        s.alpha = alpha;
                        s.beta = alpha + 0.5 * (1 - alpha);
                        s.g = g;
                        if (eta > 0) {
                            s.eta = eta;
                        }
                        if (zeros) {
                            s.fixedZeros = {FixedZero{}};  // a zero at DC (Y Fig. 2)
                        }
                        const QDesign q = QDesign::design(s);
                        const cplx f0 = q.oneMinusZmQX(0.0);
                        const double expect = 1 - g * (1 - k) * (1 - std::max(eta, 0.0));
                        EXPECT_NEAR(f0.real(), expect, 1e-12) << k << " " << alpha << " " << g;
                        EXPECT_NEAR(f0.imag(), 0.0, 1e-12);
                        EXPECT_GE(f0.real(), k - 1e-12);
                        LoopModel l = b.loop;
                        l.q = q;
                        const double worst =
                            evaluateRequirements(l, bandSpec(100.0, 1.0, 20.0)).results[0].value;
                        if (worst >= 0) {
                            continue;
                        }
                        const TuneCertificate c = bodeCertificate(bandSpec(100.0, -worst, 20.0), s);
                        ASSERT_TRUE(c.applies);
                        EXPECT_LE(c.minPeakDb, toDb(designMetrics(q).peakAmplification.value))
                            << k << " " << alpha << " " << g << " " << eta;
                        ++checked;
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 100);
}

/// m = 0 with k = 0.5: the bound with its credit pi ln 2, either side. Below it the tuner, free
/// in alpha, beta, g and eta, finds no design (multi-Q needs m >= 1); above it nothing is proven.
TEST(Tuner, CertificateAtMZeroEitherSideOfTheBound) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    DesignSpec s = b.loop.q.spec();
    s.m = 0;
    s.k0 = 0.5;
    LoopModel l = b.loop;
    l.q = QDesign::design(s);
    Requirements req = bandSpec(300.0, 40.0, 400.0);
    const TuneCertificate c0 = bodeCertificate(req, s);
    const double wRad = toRad(400.0, 2500.0);
    EXPECT_NEAR(c0.minPeakDb,
                (20 / std::log(10.0)) *
                    (40.0 / (20 / std::log(10.0)) * wRad - M_PI * std::log(2.0)) / (M_PI - wRad),
                1e-9);
    req.maxAmplificationDb = c0.minPeakDb - 1e-3;
    const TuneResult below = tune(l, req, {true, true, true, false});
    EXPECT_FALSE(below.feasible);
    EXPECT_TRUE(below.certificate.proven);
    EXPECT_LT(below.report.worstMarginDb, 0);
    req.maxAmplificationDb = c0.minPeakDb + 1e-3;
    EXPECT_FALSE(bodeCertificate(req, s).proven);
    std::printf(
        "m = 0, k = 0.5: bound %.6g dB (m >= 1: %.6g dB), closest design's worst margin "
        "%.4g dB\n",
        c0.minPeakDb, 40.0 * wRad / (M_PI - wRad), below.report.worstMarginDb);
}

TEST(Tuner, InvalidRequirementsAreRefused) {
    const BuiltProject b = buildProject(preset("wafer-stage"));
    EXPECT_THROW(tune(b.loop, bandSpec(100.0, 30.0, -1.0), {}), InputError);
}

TEST(Tuner, LoopRequirementsHoldWhenRecomputed) {
    // Sensitivity cap, robust margin and stability: the tuned design, analysed by analyzeLoop
    // (core/loop_analysis.cpp, its own grid and root finding), meets them.
    const BuiltProject b = buildProject(preset("wafer-stage"));
    Requirements req = bandSpec(100.0, 15.0, 3.0);
    req.maxSensitivityDb = 9.0;
    req.minRobustMargin = 0.2;
    req.closedLoopStable = true;
    const TuneResult t = tune(b.loop, req, {true, true, false, false});
    ASSERT_TRUE(t.feasible);
    LoopModel l = b.loop;
    l.q = QDesign::design(t.spec);
    const LoopAnalysis a = analyzeLoop(l);
    EXPECT_TRUE(a.stable);
    EXPECT_LE(toDb(a.peakSensitivity.value), 9.0 + 1e-6);
    EXPECT_LE(a.robustMargin.value, 0.8 + 1e-9);
    expectMeets(b, req, t);
}
