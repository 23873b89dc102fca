// The integer primitives of the fixed-point DOB step (core/target_dob.h) against exact
// arithmetic, and the engine against the double FixedDob on a filter it can represent exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "core/target_dob.h"

namespace waterbed {
namespace {

using fixedpoint::addSat;
using fixedpoint::shiftLeftSat;
using fixedpoint::shiftRight;
using fixedpoint::toWord;

/// floor(a / 2^n) by long double division (exact for |a| < 2^62 and n < 63 on x86: 64-bit
/// mantissa), checked against the shift.
TEST(TargetDob, ShiftRightFloorsAndRoundsHalfUp) {
    std::mt19937_64 rng(5);
    std::int64_t sat = 0;
    for (int i = 0; i < 20000; ++i) {
        const std::int64_t a =
            static_cast<std::int64_t>(rng() >> (2 + rng() % 60)) * ((rng() & 1) ? 1 : -1);
        const int n = static_cast<int>(rng() % 40);
        const long double q = static_cast<long double>(a) / std::ldexp(1.0L, n);
        EXPECT_EQ(shiftRight(a, n, Rounding::Floor, sat), static_cast<std::int64_t>(std::floor(q)))
            << a << " " << n;
        EXPECT_EQ(shiftRight(a, n, Rounding::Round, sat),
                  static_cast<std::int64_t>(std::floor(q + 0.5L)))
            << a << " " << n;
    }
    EXPECT_EQ(sat, 0);
    EXPECT_EQ(shiftRight(-1, 63, Rounding::Floor, sat), -1);
    EXPECT_EQ(shiftRight(-1, 63, Rounding::Round, sat), 0);
    EXPECT_EQ(shiftRight(-3, 1, Rounding::Round, sat), -1);  // -1.5 rounds half up to -1
    EXPECT_EQ(shiftRight(-3, 1, Rounding::Floor, sat), -2);
}

TEST(TargetDob, AccumulatorAndWordsSaturateInsteadOfWrapping) {
    std::int64_t sat = 0;
    const std::int64_t big = std::int64_t{1} << 62;
    EXPECT_EQ(addSat(big, big, sat), fixedpoint::kAccMax);
    EXPECT_EQ(addSat(-big, -big, sat), -fixedpoint::kAccMax);
    EXPECT_EQ(addSat(big, -big, sat), 0);
    EXPECT_EQ(sat, 2);
    EXPECT_EQ(shiftLeftSat(3, 62, sat), fixedpoint::kAccMax);
    EXPECT_EQ(shiftLeftSat(-3, 4, sat), -48);
    EXPECT_EQ(sat, 3);
    EXPECT_EQ(toWord(40000, 16, sat), 32767);
    EXPECT_EQ(toWord(-40000, 16, sat), -32768);
    EXPECT_EQ(toWord(-32768, 16, sat), -32768);
    EXPECT_EQ(toWord(std::int64_t{1} << 23, 24, sat), (std::int64_t{1} << 23) - 1);
    EXPECT_EQ(sat, 6);
}

TEST(TargetDob, SignalFormat) {
    ImplementationSpec s;
    s.arithmetic = Arithmetic::Fixed;
    s.wordLength = 16;
    EXPECT_EQ(signalFractionLength(s), 15);  // full scale 1: Q1.15
    s.signalFullScale = 16.0;
    EXPECT_EQ(signalFractionLength(s), 11);
    s.signalFullScale = 17.0;
    EXPECT_EQ(signalFractionLength(s), 10);
    EXPECT_EQ(fullScaleFor(3.0), 8.0);
    EXPECT_EQ(fullScaleFor(4.0), 8.0);
    EXPECT_EQ(fullScaleFor(1e-6), std::ldexp(1.0, -18));  // 2^-19 < 2e-6 <= 2^-18
    EXPECT_EQ(fullScaleFor(1e-9), std::ldexp(1.0, -20));  // clamped to the allowed range
    EXPECT_EQ(fullScaleFor(1e9), std::ldexp(1.0, 20));
    EXPECT_EQ(fullScaleFor(0.0), std::ldexp(1.0, -20));
    EXPECT_EQ(toSignalCode(0.5, 15, 16), 16384);
    EXPECT_EQ(toSignalCode(-0.5 / 32768.0, 15, 16), -1);  // half away from zero
    EXPECT_EQ(toSignalCode(1.0, 15, 16), 32767);
    EXPECT_EQ(toSignalCode(-2.0, 15, 16), -32768);
    EXPECT_EQ(toSignalCode(std::nan(""), 15, 16), 0);
}

/// A DOB whose coefficients and signals are all exact in the word (Q = 1 + 0.5 z^-1 FIR with
/// one delay, inverse 1, inputs with 8 fraction bits; the loop adds 1 fraction bit per sample and
/// grows by at most 1.4 per sample, so 8 samples fit the 26 fraction bits and the full scale 16 of
/// a 32-bit word): nothing rounds, and the
/// integer engine equals FixedDob bit for bit.
TEST(TargetDob, FixedPointEqualsDoubleWhenNothingRounds) {
    ImplementationSpec s;
    s.arithmetic = Arithmetic::Fixed;
    s.wordLength = 32;
    s.signalFullScale = 16.0;
    const Sos q(1.0, {Biquad{1.0, 0.5, 0.0, 1.0, 0.0, 0.0}});
    const Sos inv(1.0, {Biquad{1.0, 0.0, 0.0, 1.0, 0.0, 0.0}});
    const QuantizedFilter fq = quantizeSos(q, s, "q"), fi = quantizeSos(inv, s, "nominalInverse");
    TargetDob t(fq, fi, 1, s);
    FixedDob d(fq, fi, 1);
    for (int k = 0; k < 8; ++k) {
        const double y = std::ldexp(static_cast<double>((k * 37) % 64 - 32), -8);
        const double uc = std::ldexp(static_cast<double>((k * 11) % 32 - 16), -8);
        EXPECT_EQ(t.step(y, uc), d.step(y, uc)) << k;
    }
    EXPECT_EQ(t.wordSaturations(), 0);
    EXPECT_EQ(t.accumulatorSaturations(), 0);
}

}  // namespace
}  // namespace waterbed
