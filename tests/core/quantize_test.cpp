// Target arithmetic (core/quantize.h, issue 17): coefficient quantization of the DOB's sections,
// the fraction length chosen per section, and the notch shift / attenuation of the realised
// 1 - z^-m Q against an independent 100-digit evaluation of the quantized coefficients
// (Boost.Multiprecision, tests only).
#include "core/quantize.h"

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/presets.h"
#include "core/project.h"

using namespace waterbed;
using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<100>>;

namespace {

struct C {
    Real re, im;
};
C mul(const C& a, const C& b) {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
C cdiv(const C& a, const C& b) {
    const Real d = b.re * b.re + b.im * b.im;
    return {(a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d};
}

/// |1 - z^-m Q_quantized(e^{jw})| in 100 digits from the quantized rows and gain (exact doubles),
/// the frequency given in Hz and converted to an angle in 100 digits too.
double oracleMag(const QuantizedFilter& q, int m, double hz, double fs) {
    const Real pi = boost::multiprecision::default_ops::get_constant_pi<Real::backend_type>();
    const Real w = 2 * pi * Real(hz) / Real(fs);
    const C x{cos(w), -sin(w)};  // z^-1
    C h{Real(q.gain), Real(0)};
    for (const QuantizedSection& s : q.sections) {
        const C x2 = mul(x, x);
        const C n{Real(s.row[0]) + Real(s.row[1]) * x.re + Real(s.row[2]) * x2.re,
                  Real(s.row[1]) * x.im + Real(s.row[2]) * x2.im};
        const C d{1 + Real(s.row[4]) * x.re + Real(s.row[5]) * x2.re,
                  Real(s.row[4]) * x.im + Real(s.row[5]) * x2.im};
        h = mul(h, cdiv(n, d));
    }
    C xm{Real(1), Real(0)};
    for (int i = 0; i < m; ++i) {
        xm = mul(xm, x);
    }
    const C zq = mul(xm, h);
    const Real re = 1 - zq.re, im = -zq.im;
    return static_cast<double>(sqrt(re * re + im * im));
}

/// Six bands clustered at 1.0 .. 1.5 kHz, fs = 26.4 kHz, alpha = 0.9995, m = 2 (issue 17).
QDesign sixBandCluster() {
    DesignSpec s;
    s.fs = 26400.0;
    s.m = 2;
    s.bandsHz = {1000, 1100, 1200, 1300, 1400, 1500};
    s.alpha = 0.9995;
    return QDesign::design(s);
}

ImplementationSpec arith(const std::string& text) {
    return parseArith(text, ImplementationSpec{}, "--arith");
}

}  // namespace

TEST(Quantize, ParsesArithmeticNames) {
    EXPECT_EQ(arith("double").arithmetic, Arithmetic::Double);
    EXPECT_EQ(arith("float32").arithmetic, Arithmetic::Float32);
    const ImplementationSpec q15 = arith("q15");
    EXPECT_EQ(q15.arithmetic, Arithmetic::Fixed);
    EXPECT_EQ(q15.wordLength, 16);
    EXPECT_FALSE(q15.fractionLength);
    EXPECT_EQ(arith("q31").wordLength, 32);
    EXPECT_EQ(arith("q23").wordLength, 24);
    const ImplementationSpec q214 = arith("q2.14");
    EXPECT_EQ(q214.wordLength, 16);
    EXPECT_EQ(*q214.fractionLength, 14);
    EXPECT_EQ(arithmeticLabel(q214), "Q2.14");
    EXPECT_EQ(arithmeticLabel(q15), "Q16 auto");
    for (const char* bad : {"q3.14", "q0.16", "q16", "float", "q1.", "q.15", "q1.15x", ""}) {
        try {
            arith(bad);
            ADD_FAILURE() << bad;
        } catch (const InputError& e) {
            EXPECT_EQ(e.field(), "--arith");
            EXPECT_NE(std::string(e.what()).find("qM.N"), std::string::npos);
        }
    }
}

TEST(Quantize, ValidatesFieldsByName) {
    ImplementationSpec s;
    s.wordLength = 20;
    EXPECT_THROW(validate(s), InputError);
    s.wordLength = 24;
    s.fractionLength = 24;
    try {
        validate(s);
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "implementation.fractionLength");
        EXPECT_NE(std::string(e.what()).find("0 .. 23"), std::string::npos);
    }
    s.fractionLength.reset();
    s.marginDb = 0.0;
    EXPECT_THROW(validate(s), InputError);
}

TEST(Quantize, AutomaticFractionLengthIsTheLargestThatFits) {
    const QDesign d = sixBandCluster();
    const QuantizedFilter exact = quantizeSos(d.qSos(), ImplementationSpec{}, "q");
    for (int w : {16, 24, 32}) {
        ImplementationSpec s;
        s.arithmetic = Arithmetic::Fixed;
        s.wordLength = w;
        const QuantizedFilter q = quantizeSos(d.qSos(), s, "q");
        const double lim = std::ldexp(1.0, w - 1);
        ASSERT_EQ(q.sections.size(), exact.sections.size());
        for (std::size_t k = 0; k < q.sections.size(); ++k) {
            const QuantizedSection& sec = q.sections[k];
            bool nextOverflows = sec.fractionLength == w - 1;
            for (std::size_t c = 0; c < 6; ++c) {
                if (c == 3) {
                    continue;
                }
                EXPECT_LT(static_cast<double>(sec.code[c]), lim);
                EXPECT_GE(static_cast<double>(sec.code[c]), -lim);
                EXPECT_EQ(sec.row[c],
                          std::ldexp(static_cast<double>(sec.code[c]), -sec.fractionLength));
                const double next =
                    std::round(std::ldexp(exact.sections[k].row[c], sec.fractionLength + 1));
                nextOverflows = nextOverflows || next >= lim || next < -lim;
            }
            EXPECT_TRUE(nextOverflows) << "section " << k << " at " << w << " bits";
        }
    }
}

TEST(Quantize, RoundingErrorIsHalfAnLsbAndFloorIsBelow) {
    const QDesign d = sixBandCluster();
    ImplementationSpec round, floor;
    round.arithmetic = floor.arithmetic = Arithmetic::Fixed;
    round.fractionLength = floor.fractionLength = 13;
    floor.rounding = Rounding::Floor;
    const QuantizedFilter ref = quantizeSos(d.qSos(), ImplementationSpec{}, "q");
    const QuantizedFilter qr = quantizeSos(d.qSos(), round, "q");
    const QuantizedFilter qf = quantizeSos(d.qSos(), floor, "q");
    const double lsb = std::ldexp(1.0, -13);
    for (std::size_t k = 0; k < ref.sections.size(); ++k) {
        for (std::size_t c = 0; c < 6; ++c) {
            const double exact = ref.sections[k].row[c];
            EXPECT_LE(std::abs(qr.sections[k].row[c] - exact), 0.5 * lsb);
            EXPECT_LE(qf.sections[k].row[c], exact);
            EXPECT_LT(exact - qf.sections[k].row[c], lsb);
        }
    }
    // The realised filter in double is the design: same response.
    for (double w : {0.1, 0.2381, 1.0, 3.0}) {
        EXPECT_LT(std::abs(ref.evalW(w) - d.q(w)), 1e-12 * std::abs(d.q(w)));
    }
}

TEST(Quantize, SetFractionLengthThatCannotHoldACoefficientIsRefused) {
    ImplementationSpec s;
    s.arithmetic = Arithmetic::Fixed;
    s.fractionLength = 15;  // Q1.15 cannot hold a1 = -2 r cos w near -2
    try {
        quantizeSos(sixBandCluster().qSos(), s, "q");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "implementation.fractionLength");
        EXPECT_NE(std::string(e.what()).find("q section 0"), std::string::npos);
    }
}

TEST(Quantize, DoubleKeepsTheDesign) {
    const QDesign d = sixBandCluster();
    const ImplementationReport r = analyzeImplementation(d, std::nullopt, ImplementationSpec{});
    EXPECT_TRUE(r.stable);
    EXPECT_TRUE(r.warnings.empty());
    ASSERT_EQ(r.bands.size(), 6U);
    for (const BandImplementation& b : r.bands) {
        // beta = 1: the notch is an exact zero at the band.
        EXPECT_NEAR(b.referenceNotchHz, b.hz, 1e-6);
        EXPECT_NEAR(b.shiftHz, 0.0, 1e-6);
        EXPECT_LT(b.attenuationDb, -150.0);
    }
}

/// The example: alpha = 0.9995 at fs = 26.4 kHz is fine in double and not in 16 bits.
TEST(Quantize, SixBandClusterFailsIn16BitsAndWarns) {
    const QDesign d = sixBandCluster();
    const ImplementationReport r = analyzeImplementation(d, std::nullopt, arith("q15"));
    bool shortOrUnstable = !r.stable;
    for (const BandImplementation& b : r.bands) {
        shortOrUnstable = shortOrUnstable || b.shortOfMargin;
    }
    EXPECT_TRUE(shortOrUnstable);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings.front().find("implementation Q16 auto"), std::string::npos);
}

/// Notch shift and attenuation against the 100-digit evaluation of the same coefficients.
TEST(Quantize, BandFiguresMatchTheHighPrecisionOracle) {
    const QDesign d = sixBandCluster();
    const double fs = d.spec().fs;
    for (const char* a : {"float32", "q23", "q31", "q15"}) {
        SCOPED_TRACE(a);
        const ImplementationReport r = analyzeImplementation(d, std::nullopt, arith(a));
        const QuantizedFilter& q = r.filters.front();
        for (const BandImplementation& b : r.bands) {
            const double atBand = oracleMag(q, d.spec().m, b.hz, fs);
            // Double evaluation of 1 - z^-m Q near a notch cancels: its error is ~1e-13 in
            // magnitude (12 sections, eps 2.2e-16, section gains up to 1 / (1 - alpha)), so the
            // magnitude is compared absolutely (1e-12), not the dB figure.
            EXPECT_NEAR(std::pow(10.0, b.attenuationDb / 20.0), atBand, 1e-12);
            // The reported notch is a minimum of the oracle: 1 mHz either side is not deeper.
            const double atNotch = oracleMag(q, d.spec().m, b.notchHz, fs);
            EXPECT_LE(atNotch, atBand * (1.0 + 1e-9));
            EXPECT_LE(atNotch, oracleMag(q, d.spec().m, b.notchHz + 1e-3, fs) * (1.0 + 1e-9));
            EXPECT_LE(atNotch, oracleMag(q, d.spec().m, b.notchHz - 1e-3, fs) * (1.0 + 1e-9));
        }
    }
}

TEST(Quantize, InverseIsQuantizedToo) {
    const Project p = preset("wafer-stage");
    const BuiltProject b = buildProject(p);
    const ImplementationReport r =
        analyzeImplementation(b.loop.q, b.loop.zmPhatInv, arith("float32"));
    ASSERT_EQ(r.filters.size(), 3U);
    EXPECT_EQ(r.filters[2].id, "nominalInverse");
    const Sos inv = Sos::fromTransferFunction(b.loop.zmPhatInv);
    for (double w : {0.01, 0.3, 2.0}) {
        const cplx ref = inv.evalW(w);
        EXPECT_LT(std::abs(r.filters[2].evalW(w) - ref), 1e-5 * std::abs(ref));
    }
}
