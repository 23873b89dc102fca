// The waterbed figures of a design (core/waterbed_metrics.h): the Bode integral both ways
// (Y Corollary 4) and the bound of Y Corollary 6 (eq. 16).
#include "core/waterbed_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace waterbed;

namespace {

DesignSpec single(double fs, double hz, int m, double alpha, Method method = Method::Direct) {
    DesignSpec s;
    s.fs = fs;
    s.bandsHz = {hz};
    s.m = m;
    s.alpha = alpha;
    s.method = method;
    return s;
}

}  // namespace

TEST(Waterbed, BodeIntegralMatchesCorollary4WithUnstableZeros) {
    // Wide band: the zero of K leaves the unit disk when |(alpha - 1) 2 cos w| > 1 (Y after Cor.
    // 4).
    DesignSpec s = single(2500.0, 50.0, 2, 0.4);
    const auto dut = QDesign::design(s);
    const WaterbedMetrics mt = designMetrics(dut);
    ASSERT_FALSE(mt.unstableZerosOneMinus.empty());
    EXPECT_GT(mt.bodeTheory, 0.0);
    EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-8 * std::max(1.0, mt.bodeTheory));
}

TEST(Loop, Corollary6BoundHoldsForUnstableQZeros) {
    DesignSpec s;
    s.fs = 2500;
    s.m = 2;
    s.bandsHz = {400.0, 700.0};
    s.alpha = 0.6;
    const QDesign q = QDesign::design(s);
    const WaterbedMetrics mt = designMetrics(q);
    if (mt.hasUnstableQZero) {
        EXPECT_GE(mt.peakAmplification.value, mt.corollary6Bound * (1 - 1e-9));
        EXPECT_GE(mt.corollary6Bound, 1.0);
    }
    EXPECT_GE(mt.peakAmplification.value, 1.0);  // Corollary 4/6: ||1 - z^-m Q|| >= 1
}

// Issue 16: with beta = 1 and g = 1 the quadrature integrates ln|1 - z^-m Q| - ln|A_1| (whose
// integral is 0). Bands at the edges of (0, fs/2), where cos w - cos w_i would cancel to 0 over a
// whole range of w (the first version gave an infinite integral for 1249.9999999 Hz), and ten
// bands at m = 20, alpha 0.9: the numeric integral still equals Y Corollary 4.
TEST(Waterbed, BodeIntegralWithTheBandSingularitiesSubtracted) {
    for (double hz : {1249.9999999, 1e-6, 100.0}) {
        SCOPED_TRACE(hz);
        const WaterbedMetrics mt = designMetrics(QDesign::design(single(2500.0, hz, 2, 0.98)));
        ASSERT_TRUE(std::isfinite(mt.bodeNumeric));
        EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-9);
    }
    DesignSpec s = single(2500.0, 20.0, 20, 0.9);
    for (int i = 1; i < 10; ++i) {
        s.bandsHz.push_back(20.0 + 95.0 * i);
    }
    const WaterbedMetrics mt = designMetrics(QDesign::design(s));
    EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-8 * std::max(1.0, mt.bodeTheory));
    // Multi-Q and the eta cascade take the general path (oneMinusZmQ minus ln|A_1|).
    DesignSpec multi = s;
    multi.method = Method::MultiQ;
    multi.m = 3;
    const WaterbedMetrics mm = designMetrics(QDesign::design(multi));
    EXPECT_NEAR(mm.bodeNumeric, mm.bodeTheory, 1e-8 * std::max(1.0, mm.bodeTheory));
    DesignSpec eta = s;
    eta.eta = 0.9;
    const WaterbedMetrics me = designMetrics(QDesign::design(eta));
    EXPECT_NEAR(me.bodeNumeric, me.bodeTheory, 1e-8 * std::max(1.0, me.bodeTheory));
    // Detuned (g < 1): nothing is subtracted, the same check holds.
    s.g = 0.8;
    const WaterbedMetrics mg = designMetrics(QDesign::design(s));
    EXPECT_NEAR(mg.bodeNumeric, mg.bodeTheory, 1e-8 * std::max(1.0, mg.bodeTheory));
}
