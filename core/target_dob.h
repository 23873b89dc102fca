#pragma once
/// @file
/// The fixed DOB of O Fig. 1 as it runs on the target (issue 17, section 2): the same step as
/// FixedDob (core/quantize.h), d_r = z^-m Phat^-1 y - z^-m u, d_hat = Q d_r, u = u_c - d_hat, with
/// the signals and states in the target arithmetic as well as the coefficients:
/// - double: FixedDob itself;
/// - float32: every signal and state a `float`, every operation rounded to float (the order of
///   operations of the exported C step, io/export.h);
/// - fixed point (word W = 16, 24 or 32 bits): every signal and state a W-bit word
///   v = code 2^-S, one signal fraction length S = W - 1 - ceil(log2 signalFullScale) for y, u_c,
///   d_r, d_hat, u and every section's input, output and state (so |v| < 2^(W-1-S) >=
///   signalFullScale); coefficients are the per-section codes of QuantizedSection (fraction
///   length n_k). A section accumulates its products code * signal in an int64 accumulator
///   (code and signal both W bits: each product has at most 2W - 2 bits, 46 for 24-bit words and
///   62 for 32-bit words), a state enters the accumulator as state 2^n_k; every addition to the
///   accumulator saturates at +-(2^63 - 1) (with 16- and 24-bit words a sum of five products
///   never gets near; with 32-bit words it can, and the saturated accumulator then saturates the
///   word). The accumulator is shifted right by n_k with rounding (round: floor((acc + 2^(n-1)) /
///   2^n), half up; floor: floor(acc / 2^n)), and every store into a W-bit word saturates at
///   [-2^(W-1), 2^(W-1) - 1] (no wrap-around); saturations are counted. A filter's output gain is
///   gain_code * x shifted by gainFractionLength (a negative shift is a saturating left shift).
/// The exported C fixed-point step (io/export.cpp) performs exactly these operations in this
/// order; tests/io/export_dob_test.cpp requires bit-exact agreement.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/quantize.h"

namespace waterbed {

/// S = W - 1 - ceil(log2 spec.signalFullScale), full scale 1 when it is not set (fixed point).
int signalFractionLength(const ImplementationSpec& spec);

/// A full scale for signals up to |peak|: the power of two at or above 2 |peak| (one bit of
/// margin), within the allowed [2^-20, 2^20].
double fullScaleFor(double peak);

/// The W-bit signal code of v: v 2^frac rounded half away from zero (as
/// `v >= 0 ? (int64)(v + 0.5) : -(int64)(-v + 0.5)` in double), saturated to the word; NaN is 0.
std::int64_t toSignalCode(double v, int frac, int wordLength);
inline double fromSignalCode(std::int64_t code, int frac) {
    return std::ldexp(static_cast<double>(code), -frac);
}

/// The integer primitives of the fixed-point step, identical to the exported C helpers.
namespace fixedpoint {
inline constexpr std::int64_t kAccMax = INT64_MAX;  ///< the accumulator saturates at +-kAccMax
/// a + b saturated to [-kAccMax, kAccMax]; counts a saturation.
std::int64_t addSat(std::int64_t a, std::int64_t b, std::int64_t& saturations);
/// a 2^-n, n >= 0, rounded (half up) or floored; a in [-kAccMax, kAccMax].
std::int64_t shiftRight(std::int64_t a, int n, Rounding r, std::int64_t& saturations);
/// a 2^k, k >= 0, saturated to [-kAccMax, kAccMax].
std::int64_t shiftLeftSat(std::int64_t a, int k, std::int64_t& saturations);
/// v saturated to a W-bit word; counts a saturation.
std::int64_t toWord(std::int64_t v, int wordLength, std::int64_t& saturations);
}  // namespace fixedpoint

class TargetDob {
public:
    /// `q` and `inverse` quantized with `spec` (quantizeSos / analyzeImplementation).
    TargetDob(QuantizedFilter q, QuantizedFilter inverse, int delay,
              const ImplementationSpec& spec);

    /// The plant input u for the measured y and the controller output uc (converted into the
    /// target's signals: float, or signal codes), returned as a double; advances the state.
    double step(double y, double uc);
    /// Fixed point: one step on signal codes (y, uc already W-bit codes). @pre fixed point
    std::int64_t stepCode(std::int64_t y, std::int64_t uc);

    /// Replaces Q's coefficients (the adaptive DOB's re-quantized Q); the state is kept when the
    /// number of sections is the same, else zeroed.
    void setQ(QuantizedFilter q);

    double dHat() const;
    /// Double arithmetic: FixedDob::peaks() (every section's largest |x|, |y|, |state|).
    const std::vector<double>& doublePeaks() const { return m_double.peaks(); }
    std::int64_t dHatCode() const { return m_dHatCode; }
    const ImplementationSpec& spec() const { return m_spec; }
    int signalFraction() const { return m_sigFrac; }
    /// Fixed point: stores into a word that saturated; accumulator additions that saturated.
    std::int64_t wordSaturations() const { return m_wordSat; }
    std::int64_t accumulatorSaturations() const { return m_accSat; }

private:
    std::int64_t cascadeFixed(int which, std::int64_t x);
    float cascadeFloat(int which, float x);
    std::int64_t word(std::int64_t v) {
        return fixedpoint::toWord(v, m_spec.wordLength, m_wordSat);
    }

    ImplementationSpec m_spec;
    QuantizedFilter m_f[2];
    FixedDob m_double;
    int m_delay = 0;
    int m_sigFrac = 0;
    // fixed point
    std::vector<std::array<std::int64_t, 4>> m_si[2];
    std::vector<std::int64_t> m_uHistCode;
    std::int64_t m_dHatCode = 0;
    std::int64_t m_wordSat = 0, m_accSat = 0;
    // float32
    std::vector<std::array<float, 4>> m_sf[2];
    std::vector<float> m_uHistF;
    float m_dHatF = 0.0f;
};

}  // namespace waterbed
