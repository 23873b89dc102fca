// Factored polynomials and transfer functions (core/factored.h), and D~ of the band
// polynomials against a 100-digit computation (Boost.Multiprecision, tests only).
#include "core/factored.h"

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/design.h"
#include "core/errors.h"

using namespace waterbed;
using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<100>>;

namespace {

double relErr(cplx a, cplx b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

void expectField(const std::function<void()>& f, const std::string& field) {
    try {
        f();
        ADD_FAILURE() << "accepted invalid " << field;
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), field) << e.what();
    }
}

/// (A_r1 - A_r2) / (r1 - r2) in 100 digits, from the expanded products (expansion costs nothing
/// there).
std::vector<Real> bandDifferenceHp(const std::vector<double>& w, double r1, double r2) {
    auto band = [&](double r) {
        std::vector<Real> p{Real(1)};
        for (double wi : w) {
            const Real c = cos(Real(wi)), rr(r);
            std::vector<Real> n(p.size() + 2, Real(0));
            for (std::size_t i = 0; i < p.size(); ++i) {
                n[i] += p[i];
                n[i + 1] -= 2 * rr * c * p[i];
                n[i + 2] += rr * rr * p[i];
            }
            p = n;
        }
        return p;
    };
    const auto a = band(r1), b = band(r2);
    std::vector<Real> d(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        d[i] = (a[i] - b[i]) / (Real(r1) - Real(r2));
    }
    return d;
}

double maxRelCoeffError(const Polynomial& p, const std::vector<Real>& ref) {
    Real num(0), den(0);
    for (std::size_t i = 0; i < ref.size(); ++i) {
        num = std::max(num, Real(abs(Real(p[i]) - ref[i])));
        den = std::max(den, Real(abs(ref[i])));
    }
    return static_cast<double>(num / den);
}

std::vector<double> cosines(const std::vector<double>& w) {
    std::vector<double> c;
    for (double wi : w) {
        c.push_back(std::cos(wi));
    }
    return c;
}

}  // namespace

TEST(FactoredPoly, EvaluationDerivativeAndExpansionAgree) {
    FactoredPoly p;
    p.gain = -1.5;
    p.factors = {Polynomial{1.0, -0.5}, Polynomial{1.0, 0.2, 0.3}, Polynomial{0.0, 1.0}};
    const Polynomial e = p.expand();
    EXPECT_EQ(p.degree(), 4);
    EXPECT_EQ(e.degree(), 4);
    Polynomial de;  // d/dx of the expansion
    for (std::size_t k = 1; k < e.size(); ++k) {
        de.coeffs().push_back(static_cast<double>(k) * e[k]);
    }
    for (const cplx x : {cplx(0.3, 0.4), cplx(-1.2, 0.0), cplx(0.0, 2.0)}) {
        EXPECT_LT(relErr(p.evalX(x), e.evalX(x)), 1e-15) << x;
        EXPECT_LT(relErr(p.derivX(x), de.evalX(x)), 1e-14) << x;
    }
}

TEST(FactoredPoly, BandPolyHasItsZerosAtTheBands) {
    const std::vector<double> w{0.2, 1.1, 2.9};
    const FactoredPoly p = FactoredPoly::bandPoly(w, 0.97);
    ASSERT_EQ(p.factors.size(), 3u);
    const auto r = p.zRoots();
    ASSERT_EQ(r.size(), 6u);
    for (std::size_t i = 0; i < w.size(); ++i) {
        // Each factor 1 - 2 r cos(w) z^-1 + r^2 z^-2 vanishes at z = r e^{+-jw}.
        EXPECT_LT(std::abs(r[2 * i] - std::polar(0.97, w[i])) *
                      std::abs(r[2 * i] - std::polar(0.97, -w[i])),
                  1e-15);
        EXPECT_NEAR(std::abs(r[2 * i]), 0.97, 1e-15);
        EXPECT_LT(std::abs(p.evalX(1.0 / std::polar(0.97, w[i]))), 1e-14);
    }
}

TEST(FactoredPoly, FromZRootsPairsConjugatesAndDropsRootsAtTheOrigin) {
    const cplx z = std::polar(0.8, 0.6);
    const FactoredPoly p = FactoredPoly::fromZRoots({z, 0.0, -0.4, std::conj(z)}, 2.0);
    EXPECT_EQ(p.gain, 2.0);
    ASSERT_EQ(p.factors.size(), 2u);  // the root at z = 0 is a pure delay, not a factor
    EXPECT_EQ(p.factors[0], (Polynomial{1.0, -2.0 * z.real(), std::norm(z)}));
    EXPECT_EQ(p.factors[1], (Polynomial{1.0, 0.4}));
}

// A_alpha - A_beta = (alpha - beta) D~ without subtraction (the basis of O eq. 12 being exact).
TEST(BandDifference, MatchesA100DigitExpansionWhereTheSubtractionLosesDigits) {
    std::vector<double> w;
    for (int i = 0; i < 12; ++i) {
        w.push_back(toRad(1000.0 + 2.0 * i, 26400.0));  // issue #2: 12 bands 2 Hz apart
    }
    for (const auto& [r1, r2] : {std::pair{0.9995, 1.0}, std::pair{0.99, 0.995}, {0.5, 1.0}}) {
        const Polynomial dut = bandDifference(cosines(w), r1, r2);
        const auto ref = bandDifferenceHp(w, r1, r2);
        ASSERT_EQ(dut.size(), ref.size());
        EXPECT_LT(maxRelCoeffError(dut, ref), 2e-15) << r1 << " " << r2;
        // What it replaces: (A_r1 - A_r2) / (r1 - r2) in double.
        const Polynomial naive = (1.0 / (r1 - r2)) * (FactoredPoly::bandPoly(w, r1).expand() -
                                                      FactoredPoly::bandPoly(w, r2).expand());
        // Measured: structured 2e-16 in all three cases; the subtraction 4.1e-14 for
        // r1 = 0.9995 (it loses log10(1 / (1 - r1)) digits).
        if (r1 == 0.9995) {
            EXPECT_GT(maxRelCoeffError(naive, ref), 50 * maxRelCoeffError(dut, ref));
        }
    }
}

TEST(BandDifference, FactoredEvaluationAgreesWithTheExpansion) {
    const std::vector<double> c = cosines({0.3, 0.9, 2.0, 2.8});
    const Polynomial d = bandDifference(c, 0.95, 0.999);
    for (const cplx x : {cplx(0.2, 0.1), cplx(std::polar(1.0, -0.3)), cplx(-0.9, 0.3)}) {
        EXPECT_LT(relErr(bandDifferenceX(c, 0.95, 0.999, x), d.evalX(x)), 1e-13) << x;
    }
    // One band: d = -2 cos(w) z^-1 + (r1 + r2) z^-2.
    EXPECT_EQ(bandDifference({0.5}, 0.9, 1.0), (Polynomial{0.0, -1.0, 1.9}));
}

TEST(TransferFunction, FormsAgreeAndDenominatorIsNormalized) {
    // (2 + z^-1) / (4 - 2 z^-1 + z^-2) entered three ways.
    const TransferFunction x = TransferFunction::fromX({2.0, 1.0}, {4.0, -2.0, 1.0}, "p");
    const TransferFunction z = TransferFunction::fromZ({2.0, 1.0, 0.0}, {4.0, -2.0, 1.0}, "p");
    EXPECT_EQ(x.denX()[0], 1.0);
    for (double w : {0.0, 0.4, 3.0}) {
        const cplx v = std::polar(1.0, -w);
        const cplx ref = (2.0 + v) / (4.0 - 2.0 * v + v * v);
        EXPECT_LT(relErr(x.evalW(w), ref), 1e-15);
        EXPECT_LT(relErr(z.evalW(w), ref), 1e-15);
    }
    // b(z)/a(z) with deg a - deg b = 2: two leading delays.
    const TransferFunction d = TransferFunction::fromZ({3.0}, {1.0, -1.0, 0.5}, "p");
    EXPECT_EQ(d.relativeDegree(), 2);
    EXPECT_EQ(x.relativeDegree(), 0);
    // zpk: k (z - 0.5) / ((z - 0.9 e^{j0.3})(z - 0.9 e^{-j0.3})), relative degree 1.
    const cplx p = std::polar(0.9, 0.3);
    const TransferFunction k = TransferFunction::fromZpk({0.5}, {p, std::conj(p)}, 1.5, "c");
    EXPECT_EQ(k.relativeDegree(), 1);
    for (double w : {0.1, 1.0}) {
        const cplx zz = std::polar(1.0, w);
        EXPECT_LT(relErr(k.evalW(w), 1.5 * (zz - 0.5) / ((zz - p) * (zz - std::conj(p)))), 1e-14);
    }
}

TEST(TransferFunction, BadInputNamesTheField) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expectField([] { TransferFunction::fromX({1.0}, {0.0, 0.0}, "plant"); }, "plant.den");
    expectField([] { TransferFunction::fromX({0.0}, {1.0}, "plant"); }, "plant.num");
    expectField([] { TransferFunction::fromX({1.0}, {0.0, 1.0}, "plant"); }, "plant.den");
    expectField([&] { TransferFunction::fromX({1.0, nan}, {1.0}, "plant"); }, "plant.num[1]");
    expectField(
        [] {
            TransferFunction::fromZ({1.0, 0.0, 0.0}, {1.0, 2.0}, "plant");
        },
        "plant.num");  // improper
    expectField([] { TransferFunction::fromZpk({}, {cplx(0.5, 0.5)}, 1.0, "c"); }, "c.poles");
    expectField([] { TransferFunction::fromZpk({}, {0.5}, 0.0, "c"); }, "c.k");
    expectField([] { TransferFunction::fromZpk({0.1, 0.2}, {0.5}, 1.0, "c"); }, "c.zeros");
    // A zero controller is allowed where asked for.
    EXPECT_EQ(TransferFunction::fromX({0.0}, {1.0}, "controller", true).evalW(0.3), cplx(0.0));
}

// evalX multiplies by the textbook product and recomputes with std::complex's where that gives
// a NaN: its value is std::complex's in every case, also where the products overflow (C99's
// recovery of infinities) and for infinite and NaN operands.
TEST(FactoredPoly, EvaluationIsStdComplexsAlsoWhereProductsOverflow) {
    auto reference = [](const FactoredPoly& p, cplx x) {
        cplx v = p.gain;
        for (const Polynomial& f : p.factors) {
            const std::vector<double>& c = f.coeffs();
            if (c.size() == 3) {
                v *= c[0] + x * cplx(c[1] + c[2] * x.real(), c[2] * x.imag());
            } else if (c.size() == 2) {
                v *= cplx(c[0] + c[1] * x.real(), c[1] * x.imag());
            } else {
                v *= f.evalX(x);
            }
        }
        return v;
    };
    auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<FactoredPoly> polys;
    for (double gain : {1.0, 1e300, -1e308, inf, nan}) {
        FactoredPoly p;
        p.gain = gain;
        p.factors = {Polynomial{1e300, 1e300}, Polynomial{1.0, -1.9, 0.95},
                     Polynomial{1e-300, 0.0, 1e308}, Polynomial{1.0, 2.0, 3.0, 4.0}};
        polys.push_back(p);
    }
    int nonFinite = 0;
    for (const FactoredPoly& p : polys) {
        for (cplx x : {cplx(1.0, 0.0), cplx(0.6, -0.8), cplx(-1.0, 0.0), cplx(0.0, 1.0),
                       cplx(1e-3, 2.0), cplx(inf, 0.0), cplx(nan, 1.0)}) {
            const cplx got = p.evalX(x), want = reference(p, x);
            EXPECT_TRUE(same(got.real(), want.real()) && same(got.imag(), want.imag()))
                << "gain " << p.gain << " x " << x << ": " << got << " against " << want;
            nonFinite += std::isfinite(want.real()) && std::isfinite(want.imag()) ? 0 : 1;
        }
    }
    EXPECT_GT(nonFinite, 10);  // the overflow paths were taken
}
