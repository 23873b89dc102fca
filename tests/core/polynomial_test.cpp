#include "core/polynomial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <vector>

using namespace waterbed;

TEST(Polynomial, MultiplyAndEvaluate) {
    const Polynomial a{1.0, -1.0}, b{1.0, 1.0};
    EXPECT_EQ(a * b, (Polynomial{1.0, 0.0, -1.0}));
    EXPECT_NEAR(std::abs((a * b).evalX(0.5) - 0.75), 0.0, 1e-15);
}

TEST(Polynomial, ZRootsOfQuadraticAreExactConjugates) {
    const auto r = Polynomial{1.0, -2 * 0.9 * std::cos(0.3), 0.81}.zRoots();
    ASSERT_EQ(r.size(), 2u);
    EXPECT_NEAR(std::abs(r[0]), 0.9, 1e-15);
    EXPECT_EQ(r[0], std::conj(r[1]));
}

// argFast against the long-double atan2 (64-bit mantissa, an independent and more precise
// computation): the table, every octant and quadrant, the k / 16 split points, small angles
// (relative accuracy) and the operands it hands to std::arg.
TEST(ArgFast, TableIsTheNearestDoubleOfAtan) {
    // Reproduce the table through argFast itself: arg(16 + j k) = atan(k / 16) exactly at the
    // split points (u = 0 there).
    for (int k = 0; k <= 16; ++k) {
        const double want = static_cast<double>(std::atan(static_cast<long double>(k) / 16.0L));
        EXPECT_EQ(argFast(cplx(16.0, k)), want) << "k = " << k;
    }
}

TEST(ArgFast, WithinOneEMinus15OfTheLongDoubleAtan2) {
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    auto next = [&state] {  // splitmix64: deterministic, no <random> distribution differences
        state += 0x9E3779B97F4A7C15ull;
        std::uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    double worstAbs = 0, worstRel = 0;
    auto check = [&](double re, double im) {
        const long double want =
            std::atan2(static_cast<long double>(im), static_cast<long double>(re));
        const double got = argFast(cplx(re, im));
        const double err = static_cast<double>(std::abs(static_cast<long double>(got) - want));
        worstAbs = std::max(worstAbs, err);
        if (re > 0 && std::abs(im) < re / 32 && want != 0) {
            worstRel = std::max(worstRel, err / static_cast<double>(std::abs(want)));
        }
    };
    for (int i = 0; i < 200000; ++i) {
        const double a = (2 * next() - 1) * 3.14159265358979;
        const double mag = std::pow(10.0, 400 * next() - 200);
        check(mag * std::cos(a), mag * std::sin(a));
    }
    for (int k = 0; k < 16; ++k) {  // both sides of every split point, in all eight octants
        for (double d : {-1e-15, 0.0, 1e-15}) {
            const double t = (k + 0.5) / 16 + d;
            for (double sx : {1.0, -1.0}) {
                for (double sy : {1.0, -1.0}) {
                    check(sx, sy * t);
                    check(sx * t, sy);
                }
            }
        }
    }
    for (double small : {1e-300, 1e-200, 1e-30, 1e-17, 1e-8, 1e-3}) {
        check(1.0, small);
        check(1.0, -small);
        check(-1.0, small);
        check(small, 1.0);
    }
    std::cout << "argFast: worst absolute error " << worstAbs << ", worst relative error near the "
              << "positive real axis " << worstRel << "\n";
    EXPECT_LE(worstAbs, 1e-15);
    EXPECT_LE(worstRel, 4e-16);
}

TEST(ArgFast, AgreesWithStdArgOnZerosAxesAndNonFiniteValues) {
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (cplx v : {cplx(0.0, 0.0), cplx(-0.0, 0.0), cplx(0.0, -0.0), cplx(-0.0, -0.0),
                   cplx(1.0, 0.0), cplx(-1.0, 0.0), cplx(-1.0, -0.0), cplx(0.0, 2.0),
                   cplx(0.0, -2.0), cplx(inf, 1.0), cplx(-inf, 1.0), cplx(1.0, -inf),
                   cplx(inf, inf), cplx(1e-310, 1e-310), cplx(1e300, 1e-300)}) {
        EXPECT_EQ(argFast(v), std::arg(v)) << v;
    }
    EXPECT_TRUE(std::isnan(argFast(cplx(nan, 1.0))));
    EXPECT_TRUE(std::isnan(argFast(cplx(1.0, nan))));
}

// smallZRoots is zRoots without the allocation, for factors of degree <= 2: the same values in
// the same order, and a refusal (not a silent truncation) above degree 2.
TEST(Polynomial, SmallZRootsAreZRootsForFactorsUpToDegreeTwo) {
    const std::vector<Polynomial> factors = {
        Polynomial{1.0, -1.8, 0.81},  // double real root
        Polynomial{1.0, -1.2, 0.95},  // conjugate pair
        Polynomial{2.0, 0.5, -3.0},   // two real roots, non-monic
        Polynomial{1.0, -0.5},        // degree 1
        Polynomial{0.0, 1.0, -0.25},  // a leading z^-1 factor
        Polynomial{1.0, 0.0, 0.0},    // trailing zeros: no finite root beyond the constant
        Polynomial{3.0},              // constant
    };
    for (const Polynomial& f : factors) {
        const std::vector<cplx> want = f.zRoots();
        const Polynomial::SmallRoots got = f.smallZRoots();
        ASSERT_EQ(got.n, want.size());
        for (std::size_t i = 0; i < want.size(); ++i) {
            EXPECT_EQ(got.z[i], want[i]);
        }
    }
    EXPECT_THROW((Polynomial{1.0, 0.1, 0.2, 0.3}.smallZRoots()), std::invalid_argument);
}
