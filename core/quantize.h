#pragma once
/// @file
/// Target arithmetic (issue 17): the DOB's filters as they run on a DSP or a microcontroller,
/// with coefficients in `double`, `float32` or fixed point, and what survives of the design.
///
/// Every filter (Q, 1 - z^-m Q, z^-m Phat^-1) is realised as a cascade of second-order sections
/// followed by one output gain:
/// - section order: the order of the core's Sos (poles closest to the unit circle first, each
///   with its nearest zeros, Sos::fromFactors), so the sharpest resonances see the least
///   accumulated round-off;
/// - gain distribution: every section is divided by its a0, then its numerator is scaled to a
///   peak coefficient of 1, so b and a share one fraction length at full precision; the product
///   of the scale factors and the filter's gain is one output multiplier after the cascade
///   (quantized with its own binary exponent).
/// Fixed point Qm.n (word W = m + n bits, ARM notation: Q1.15 is 16 bits, 15 fraction bits):
/// a coefficient c is stored as the integer round(c 2^n) (or floor) in [-2^(W-1), 2^(W-1) - 1].
/// The automatic fraction length of a section is the largest n in [0, W - 1] at which all five
/// stored coefficients (b0, b1, b2, a1, a2; a0 = 1 is implicit) fit; a set fraction length that
/// does not fit is refused naming the section.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/design.h"
#include "core/sos.h"

namespace waterbed {

enum class Arithmetic { Double, Float32, Fixed };
enum class Rounding { Round, Floor };
enum class SectionStructure { Df1, Df2t };

struct ImplementationSpec {
    Arithmetic arithmetic = Arithmetic::Double;
    int wordLength = 16;                ///< fixed point: 16, 24 or 32 bits
    std::optional<int> fractionLength;  ///< fixed point: 0 .. wordLength - 1; empty: per section
    Rounding rounding = Rounding::Round;
    SectionStructure structure = SectionStructure::Df2t;
    double marginDb = 6.0;      ///< warn when a band's attenuation is short by more, (0, 100]
    double depthCapDb = 100.0;  ///< deeper reference attenuation counts as this, [20, 300]
    /// Fixed-point signals (core/target_dob.h): |signal| < this, rounded up to a power of two;
    /// [2^-20, 2^20]. Empty: 1 in the exported C; `simulate --arith` measures it (target_sim.h).
    std::optional<double> signalFullScale;
    friend bool operator==(const ImplementationSpec&, const ImplementationSpec&) = default;
};

/// @throws InputError naming the field ("implementation.wordLength", ...) and its range.
void validate(const ImplementationSpec& spec);

/// "double", "float32", "Q2.14" (set fraction length) or "Q16 auto" (automatic per section).
std::string arithmeticLabel(const ImplementationSpec& spec);

/// Parses an --arith value: double | float32 | q15 | q23 | q31 (16/24/32-bit fixed point,
/// automatic fraction length) | qM.N (word M + N in {16, 24, 32}, fraction length N).
/// The other fields of `base` are kept. @throws InputError naming `field`.
ImplementationSpec parseArith(const std::string& text, const ImplementationSpec& base,
                              const std::string& field);

/// One section after quantization.
struct QuantizedSection {
    SosRow row{};                        ///< the quantized coefficients (exact values), a0 = 1
    std::array<std::int64_t, 6> code{};  ///< fixed point: the stored integers (a0's is 2^n)
    int fractionLength = 0;              ///< fixed point: n
    double poleRadius = 0.0;             ///< largest pole radius after quantization
    double referencePoleRadius = 0.0;    ///< the same in double before quantization
    bool stable = true;                  ///< poleRadius < 1
};

/// A filter as realised: gain * prod(sections).
struct QuantizedFilter {
    std::string id;  ///< "q", "oneMinusZmQ", "nominalInverse"
    std::vector<QuantizedSection> sections;
    double gain = 1.0;           ///< the quantized output gain (exact value)
    std::int64_t gainCode = 0;   ///< fixed point: gain = gainCode 2^-gainExponent
    int gainFractionLength = 0;  ///< fixed point: may exceed W - 1 or be negative
    bool stable = true;

    cplx evalX(cplx x) const;
    cplx evalW(double w) const { return evalX(std::polar(1.0, -w)); }
};

/// Quantizes one filter. @throws InputError("implementation.fractionLength") when a set
/// fraction length cannot hold a coefficient; NumericError when the gain does not fit.
QuantizedFilter quantizeSos(const Sos& sos, const ImplementationSpec& spec, std::string id);

/// Per band: where the notch of 1 - z^-m Q went and how deep it still is.
struct BandImplementation {
    double hz = 0.0;                    ///< the band
    double referenceNotchHz = 0.0;      ///< minimum of |1 - z^-m Q| near the band, double design
    double notchHz = 0.0;               ///< the same with the quantized Q
    double shiftHz = 0.0;               ///< notchHz - referenceNotchHz
    double referenceAttenuationDb = 0;  ///< 20 log10 |1 - z^-m Q| at the band, double design
    double attenuationDb = 0.0;         ///< the same with the quantized Q (clamped dB)
    bool shortOfMargin = false;
};

struct ImplementationReport {
    ImplementationSpec spec;
    std::string label;
    std::vector<QuantizedFilter> filters;  ///< q, oneMinusZmQ, nominalInverse (if given)
    std::vector<BandImplementation> bands;
    bool stable = true;  ///< every section of every filter
    std::vector<std::string> warnings;
};

/// Quantizes Q, 1 - z^-m Q and (when given) z^-m Phat^-1 and measures every band of the
/// realised 1 - z^-m Q_quantized (the DOB implements Q; 1 - z^-m Q is what the loop then sees).
ImplementationReport analyzeImplementation(const QDesign& design,
                                           const std::optional<TransferFunction>& zmPhatInv,
                                           const ImplementationSpec& spec);

/// The fixed (non-adaptive) DOB of O Fig. 1 on realised filters, in double: d_r = z^-m Phat^-1 y
/// - z^-m u (m = 0: the controller part of u and the previous d_hat, as the simulator does),
/// d_hat = Q d_r, u = u_c - d_hat. Sections in direct form II transposed, each filter's gain after
/// its cascade (direct form I on request): the reference the exported C (io/export.h) is tested
/// against.
class FixedDob {
public:
    FixedDob(QuantizedFilter q, QuantizedFilter inverse, int delay,
             SectionStructure structure = SectionStructure::Df2t);
    /// The plant input u for the measured y and the controller output uc; advances the state.
    double step(double y, double uc);
    double dHat() const { return m_dHat; }
    /// Replaces Q's coefficients (the adaptive DOB's Q); its state is kept when the number of
    /// sections is the same, else zeroed.
    void setQ(QuantizedFilter q);
    /// Adds `v` to the first state (DF1: y(k-1)) of section k of Q (filter 0) or of the inverse
    /// (filter 1), or
    /// to u (filter 2), to y at the inverse's input (filter 3) or to d_r (filter 4), at the next
    /// step: the round-off injection of an error analysis (every rounding of a DF2T section
    /// enters its first state, directly or one sample later).
    void inject(int filter, std::size_t k, double v) { m_inject = {filter, k, v}; }
    /// Largest |x|, |y| or |state| seen at each section so far (Q's, then the inverse's).
    const std::vector<double>& peaks() const { return m_peaks; }

private:
    double cascade(int which, double x);
    struct Injection {
        int filter = -1;
        std::size_t k = 0;
        double v = 0.0;
    };
    QuantizedFilter m_f[2];
    std::vector<std::array<double, 4>> m_s[2];  ///< DF2T: s0, s1; DF1: x1, x2, y1, y2
    SectionStructure m_structure = SectionStructure::Df2t;
    std::vector<double> m_uHist;
    std::vector<double> m_peaks;
    int m_delay = 0;
    double m_dHat = 0.0;
    Injection m_inject;
};

}  // namespace waterbed
