// Simultaneous root refinement (core/root_refinement.h) from starting values as poor as a
// companion matrix gives for clustered roots.
#include "core/root_refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace waterbed;

namespace {

/// The distance from `z` to the nearest of `roots`, relative to |z|.
double nearest(const std::vector<cplx>& roots, cplx z) {
    double best = INFINITY;
    for (const cplx& r : roots) {
        best = std::min(best, std::abs(r - z));
    }
    return best / std::abs(z);
}

}  // namespace

TEST(RootRefinement, ClusteredRootsNearTheUnitCircleFromPerturbedStarts) {
    // 8 conjugate pairs 0.9995 e^{+-j(1 + 0.001 k)}: N(x) = prod (1 - 2 r cos(t) x + r^2 x^2),
    // evaluated from its factors.
    std::vector<cplx> exact, start;
    for (int k = 0; k < 8; ++k) {
        const cplx z = std::polar(0.9995, 1.0 + 0.001 * k);
        exact.push_back(z);
        exact.push_back(std::conj(z));
        const cplx off = std::polar(1e-4, 0.7 * k);  // 10 % of the spacing
        start.push_back(z + off);
        start.push_back(std::conj(z + off));
    }
    auto n = [&exact](cplx x) {
        cplx v = 1.0;
        for (std::size_t i = 0; i < exact.size(); i += 2) {
            v *= 1.0 - 2.0 * exact[i].real() * x + std::norm(exact[i]) * x * x;
        }
        return v;
    };
    const std::vector<cplx> dut = refineZRoots(start, n);
    ASSERT_EQ(dut.size(), exact.size());
    for (const cplx& z : dut) {
        EXPECT_LT(nearest(exact, z), 1e-12) << z;
    }
    // Each root found once.
    for (const cplx& z : exact) {
        EXPECT_LT(nearest(dut, z), 1e-12) << z;
    }
}

// Two unusable starts used to be replaced by the same point, where Aberth's correction stalls
// (both stayed near 1e-3).
TEST(RootRefinement, RealPolynomialsGetExactlyRealRootsAndBadStartsAreReplaced) {
    // N(x) = (1 - 0.5 x)(1 + 0.25 x)(1 - 0.9 x): z = 0.5, -0.25, 0.9.
    auto n = [](cplx x) { return (1.0 - 0.5 * x) * (1.0 + 0.25 * x) * (1.0 - 0.9 * x); };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<cplx> dut = refineZRoots({cplx(0.49, 1e-3), cplx(nan, 0.0), 0.0}, n);
    ASSERT_EQ(dut.size(), 3u);
    for (const cplx& z : dut) {
        EXPECT_EQ(z.imag(), 0.0) << z;
        EXPECT_LT(nearest({0.5, -0.25, 0.9}, z), 1e-14) << z;
    }
    std::vector<double> re;
    for (const cplx& z : dut) {
        re.push_back(z.real());
    }
    std::sort(re.begin(), re.end());
    EXPECT_NEAR(re[0], -0.25, 1e-15);
    EXPECT_NEAR(re[1], 0.5, 1e-15);
    EXPECT_NEAR(re[2], 0.9, 1e-15);
}

TEST(RootRefinement, ComplexCoefficientsKeepTheirComplexRoots) {
    // N(x) = (1 - a x)(1 - b x) with a, b not conjugate: no snapping, no pairing.
    const cplx a(0.3, 0.4), b(-0.6, 1e-14);
    auto n = [&](cplx x) { return (1.0 - a * x) * (1.0 - b * x); };
    const std::vector<cplx> dut = refineZRoots({cplx(0.29, 0.41), cplx(-0.61, 0.01)}, n, false);
    EXPECT_LT(nearest({a, b}, dut[0]), 1e-14);
    EXPECT_LT(nearest({a, b}, dut[1]), 1e-14);
    EXPECT_NE(dut[1].imag(), 0.0);
}

// Issue 16: the roots of B'_Q come from the coefficients by Aberth's iteration (no companion
// matrix). Known roots of moduli 0.3 to 3, real and complex, degree 19.
TEST(AberthZRoots, FindsKnownRootsFromTheCoefficients) {
    std::vector<cplx> exact{0.45, -1.3, 2.5};
    for (int k = 0; k < 8; ++k) {
        const cplx z = std::polar(0.3 + 0.35 * k, 0.2 + 0.37 * k);
        exact.push_back(z);
        exact.push_back(std::conj(z));
    }
    const Polynomial p = polyFromZRoots(exact, 0.7);
    const CoefficientRoots dut = aberthZRoots(p);
    ASSERT_EQ(dut.roots.size(), exact.size());
    for (const cplx& z : exact) {
        EXPECT_LT(nearest(dut.roots, z), 1e-12) << z;
    }
    for (const cplx& z : dut.roots) {
        EXPECT_LT(nearest(exact, z), 1e-12) << z;
    }
    EXPECT_LT(dut.conditionError, 1e-12);
    // Real roots come back exactly real (Sos::rootFactors pairs on that).
    int real = 0;
    for (const cplx& z : dut.roots) {
        real += z.imag() == 0.0;
    }
    EXPECT_EQ(real, 3);
}

// Clustered roots near the unit circle are not fixed by the expanded coefficients: the estimate
// says so (the design then refines on its structural evaluation).
TEST(AberthZRoots, FlagsClusteredRootsAsIllConditioned) {
    std::vector<cplx> exact;
    for (int k = 0; k < 8; ++k) {
        const cplx z = std::polar(0.9995, 1.0 + 0.001 * k);
        exact.push_back(z);
        exact.push_back(std::conj(z));
    }
    const CoefficientRoots dut = aberthZRoots(polyFromZRoots(exact));
    ASSERT_EQ(dut.roots.size(), exact.size());
    EXPECT_GT(dut.conditionError, 1e-8);
    // The estimate is an upper bound of the actual error, not a wild guess.
    double worst = 0.0;
    for (const cplx& z : dut.roots) {
        worst = std::max(worst, nearest(exact, z));
    }
    EXPECT_LT(worst, 100.0 * dut.conditionError);
}
