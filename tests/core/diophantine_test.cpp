// The Diophantine equation K A_beta + z^-m B0 B'_Q = A_alpha (Y eq. 11/15, O eq. 11): the
// structured solver (BandDiophantine) against the paper's closed form, against the dense
// Sylvester solver in double precision and against an independent solution of the Sylvester
// system in 100-digit arithmetic (Boost.Multiprecision, tests only).
#include "core/diophantine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "core/design.h"
#include "core/errors.h"

using namespace waterbed;
using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<100>>;
using RPoly = std::vector<Real>;

namespace {

RPoly mul(const RPoly& a, const RPoly& b) {
    RPoly c(a.size() + b.size() - 1, Real(0));
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j) {
            c[i + j] += a[i] * b[j];
        }
    }
    return c;
}

RPoly toReal(const Polynomial& p) {
    RPoly r;
    for (double c : p.coeffs()) {
        r.push_back(Real(c));
    }
    return r.empty() ? RPoly{Real(0)} : r;
}

/// A_r = prod_i (1 - 2 r cos(w_i) z^-1 + r^2 z^-2) with cos evaluated in 100 digits at the
/// double w_i.
RPoly bandPolyHp(const std::vector<double>& w, double r) {
    RPoly p{Real(1)};
    const Real rr(r);
    for (double wi : w) {
        p = mul(p, {Real(1), -2 * rr * cos(Real(wi)), rr * rr});
    }
    return p;
}

struct HpSolution {
    RPoly k, y;
};

/// Solves K A + z^-m B Y = C for K = z^-tK (k_0 + ... + k_{nK-1} z^-(nK-1)) and Y with nY
/// coefficients, as a square Sylvester system of nK + nY equations, by Gaussian elimination with
/// partial pivoting in 100 digits.
HpSolution solveSylvesterHp(const RPoly& a, const RPoly& b, int m, const RPoly& c, int tK, int nK,
                            int nY) {
    const int na = static_cast<int>(a.size()) - 1, nb = static_cast<int>(b.size()) - 1;
    const int n = nK + nY;
    std::vector<RPoly> s(static_cast<std::size_t>(n),
                         RPoly(static_cast<std::size_t>(n + 1), Real(0)));
    auto at = [&](int r, int col) -> Real& {
        return s[static_cast<std::size_t>(r)][static_cast<std::size_t>(col)];
    };
    for (int j = 0; j < nK; ++j) {
        for (int i = 0; i <= na && tK + i + j < n; ++i) {
            at(tK + i + j, j) = a[static_cast<std::size_t>(i)];
        }
    }
    for (int j = 0; j < nY; ++j) {
        for (int i = 0; i <= nb && m + i + j < n; ++i) {
            at(m + i + j, nK + j) = b[static_cast<std::size_t>(i)];
        }
    }
    for (int i = 0; i < n && i < static_cast<int>(c.size()); ++i) {
        at(i, n) = c[static_cast<std::size_t>(i)];
    }
    for (int col = 0; col < n; ++col) {
        int piv = col;
        for (int r = col + 1; r < n; ++r) {
            if (abs(at(r, col)) > abs(at(piv, col))) {
                piv = r;
            }
        }
        std::swap(s[static_cast<std::size_t>(col)], s[static_cast<std::size_t>(piv)]);
        for (int r = 0; r < n; ++r) {
            if (r == col || at(r, col) == 0) {
                continue;
            }
            const Real f = at(r, col) / at(col, col);
            for (int cc = col; cc <= n; ++cc) {
                at(r, cc) -= f * at(col, cc);
            }
        }
    }
    HpSolution out;
    out.k.assign(static_cast<std::size_t>(tK), Real(0));
    for (int j = 0; j < nK; ++j) {
        out.k.push_back(at(j, n) / at(j, j));
    }
    for (int j = 0; j < nY; ++j) {
        out.y.push_back(at(nK + j, n) / at(nK + j, nK + j));
    }
    return out;
}

/// The 100-digit solution of the band equation, of the same form as BandDiophantine's: minimum
/// order for m >= 1 (deg K = m + n_B0 - 1, deg B'_Q = 2n - 1); for m = 0, K = k0 + z^-1 K1 with
/// deg K1 = n_B0 - 1 and deg B'_Q = 2n (K(0) = k0 is the design's choice, Y Remark 2).
HpSolution solveBandHp(const BandEquation& e) {
    const RPoly aAlpha = bandPolyHp(e.bandsRad, e.alpha), aBeta = bandPolyHp(e.bandsRad, e.beta);
    const RPoly b0 = toReal(e.b0.expand());
    const int nb = static_cast<int>(b0.size()) - 1, n2 = static_cast<int>(aBeta.size()) - 1;
    if (e.m >= 1) {
        return solveSylvesterHp(aBeta, b0, e.m, aAlpha, 0, e.m + nb, n2);
    }
    RPoly c = aAlpha;
    for (std::size_t i = 0; i < c.size(); ++i) {
        c[i] -= Real(e.k0) * aBeta[i];
    }
    HpSolution out = solveSylvesterHp(aBeta, b0, 0, c, 1, nb, n2 + 1);
    out.k[0] = Real(e.k0);
    return out;
}

/// max_i |p_i - ref_i| / max_i |ref_i|.
double relCoeffError(const Polynomial& p, const RPoly& ref) {
    Real num(0), den(0);
    for (std::size_t i = 0; i < std::max(p.size(), ref.size()); ++i) {
        const Real r = i < ref.size() ? ref[i] : Real(0);
        num = std::max(num, Real(abs(Real(p[i]) - r)));
        den = std::max(den, Real(abs(r)));
    }
    return static_cast<double>(num / den);
}

BandEquation equation(const DesignSpec& s) {
    BandEquation e;
    for (double f : s.bandsHz) {
        e.bandsRad.push_back(toRad(f, s.fs));
    }
    e.alpha = s.alpha;
    e.beta = s.beta;
    e.m = s.m;
    e.k0 = s.k0;
    const QDesign d = QDesign::design(s);  // B0's factors exactly as the design forms them
    e.b0 = d.b0();
    for (const FixedZero& z : s.fixedZeros) {
        if (z.kind == FixedZero::Kind::Dc) {
            e.b0XRoots.push_back(1.0);
        } else if (z.kind == FixedZero::Kind::Nyquist) {
            e.b0XRoots.push_back(-1.0);
        } else if (z.kind == FixedZero::Kind::Real) {
            e.b0XRoots.push_back(1.0 / z.value);
        } else {
            const cplx r = std::polar(z.value, toRad(z.hz, s.fs));
            e.b0XRoots.push_back(1.0 / r);
            e.b0XRoots.push_back(1.0 / std::conj(r));
        }
    }
    return e;
}

struct Accuracy {
    double k = 0, bq = 0, residual = 0;  // coefficient errors vs 100 digits; true residual
};

/// The solution's coefficients against the 100-digit solution of the same equation, and its
/// residual evaluated exactly (in 100 digits) on the double coefficients.
Accuracy accuracy(const BandEquation& e, const BandDiophantine& sol) {
    const RPoly aAlpha = bandPolyHp(e.bandsRad, e.alpha), aBeta = bandPolyHp(e.bandsRad, e.beta);
    const RPoly b0 = toReal(e.b0.expand());
    const HpSolution ref = solveBandHp(e);
    Accuracy acc;
    acc.k = relCoeffError(sol.k(), ref.k);
    acc.bq = relCoeffError(sol.bqPrime(), ref.y);
    // K A_beta + z^-m B0 B'_Q - A_alpha with the double K and B'_Q, in 100 digits.
    RPoly lhs = mul(toReal(sol.k()), aBeta);
    const RPoly t = mul(b0, toReal(sol.bqPrime()));
    lhs.resize(std::max(lhs.size(), t.size() + static_cast<std::size_t>(e.m)), Real(0));
    for (std::size_t i = 0; i < t.size(); ++i) {
        lhs[i + static_cast<std::size_t>(e.m)] += t[i];
    }
    Real mx(0), ma(0);
    for (std::size_t i = 0; i < lhs.size(); ++i) {
        const Real a = i < aAlpha.size() ? aAlpha[i] : Real(0);
        mx = std::max(mx, Real(abs(lhs[i] - a)));
        ma = std::max(ma, Real(abs(a)));
    }
    acc.residual = static_cast<double>(mx / ma);
    return acc;
}

/// sum_i |p_i| |x|^i: the size of the terms whose sum p(x) is.
double absEval(const Polynomial& p, cplx x) {
    double v = 0.0, xi = 1.0;
    for (double c : p.coeffs()) {
        v += std::abs(c) * xi;
        xi *= std::abs(x);
    }
    return v;
}

DesignSpec spec(std::vector<double> bands, double alpha, int m, double fs = 26400.0) {
    DesignSpec s;
    s.fs = fs;
    s.bandsHz = std::move(bands);
    s.alpha = alpha;
    s.m = m;
    return s;
}

}  // namespace

// O eq. (12) = Y eq. (14): m = 2, beta = 1, one band.
TEST(BandDiophantine, MatchesTheClosedFormOfOEq12) {
    for (double alpha : {0.9882, 0.9, 0.5}) {
        const double w = toRad(900.0, 26400.0), a = -2.0 * std::cos(w);
        BandEquation e;
        e.bandsRad = {w};
        e.alpha = alpha;
        e.m = 2;
        const BandDiophantine dut = BandDiophantine::solve(e);
        ASSERT_EQ(dut.k().size(), 2u);
        EXPECT_EQ(dut.k()[0], 1.0);
        EXPECT_NEAR(dut.k()[1], (alpha - 1.0) * a, 1e-15 * std::abs((alpha - 1.0) * a));
        ASSERT_EQ(dut.bqPrime().size(), 2u);
        const double b0 = (alpha - 1.0) * (alpha + 1.0 - a * a), b1 = -(alpha - 1.0) * a;
        EXPECT_NEAR(dut.bqPrime()[0], b0, 1e-15 * std::abs(b0));
        EXPECT_NEAR(dut.bqPrime()[1], b1, 1e-15 * std::abs(b1));
        EXPECT_EQ(dut.scale(), alpha - 1.0);
        // The true residual of the double coefficients (issue 16: evaluated in double-double):
        // one rounding of K and B'_Q.
        EXPECT_LT(dut.residual(), 2e-16);
    }
}

TEST(BandDiophantine, AgreesWithA100DigitSolution) {
    std::vector<std::pair<std::string, DesignSpec>> cases;
    cases.emplace_back("one band", spec({900.0}, 0.9882, 2));
    DesignSpec three = spec({40.0, 100.0, 310.0}, 0.95, 3, 2500.0);
    three.beta = 0.999;
    three.fixedZeros = {{FixedZero::Kind::Pair, 0.85, 200.0}, {FixedZero::Kind::Real, -0.7, 0.0}};
    cases.emplace_back("three bands, beta < 1, B0", three);
    std::vector<double> clustered, spread;
    for (int i = 0; i < 12; ++i) {
        clustered.push_back(1000.0 + 2.0 * i);  // issue #2: 2 Hz apart
    }
    for (int i = 0; i < 10; ++i) {
        spread.push_back(20.0 + 95.0 * i);  // bench/design_bench.cpp
    }
    cases.emplace_back("12 bands 2 Hz apart", spec(clustered, 0.9995, 2));
    cases.emplace_back("10 bands", spec(spread, 0.99, 2, 2500.0));
    DesignSpec m0 = spec({300.0, 900.0, 1700.0, 4000.0}, 0.99, 0);
    m0.k0 = 0.6;
    m0.fixedZeros = {{FixedZero::Kind::Dc, 0, 0}, {FixedZero::Kind::Pair, 0.8, 6000.0}};
    cases.emplace_back("m = 0, k = 0.6, B0", m0);
    for (const auto& [name, s] : cases) {
        SCOPED_TRACE(name);
        const BandEquation e = equation(s);
        const BandDiophantine dut = BandDiophantine::solve(e);
        const Accuracy a = accuracy(e, dut);
        // Measured: at most 1e-15 for every case (coefficients) and 3e-16 (residual).
        EXPECT_LT(a.k, 1e-14);
        EXPECT_LT(a.bq, 1e-14);
        EXPECT_LT(a.residual, 2e-15);
        EXPECT_LT(dut.residual(), 1e-14);
    }
}

// Issue 16: the largest designs (24 bands, m up to 20) within 1e-10 relative of the 100-digit
// solution, K and B'_Q alike. In double (the series on the expanded A_beta, whose coefficients
// reach 1e6 to 1e13 here) the issue measured K off by 6.2e-4 and q.num by 1.8e-3 at m = 20,
// alpha 0.9; the double-double solve measures at most 2.2e-15 (K) and 1.8e-14 (B'_Q), the size
// of the rounding of cos w_i (the oracle's cosines have 100 digits).
TEST(BandDiophantine, TenAndTwentyFourBandsAgreeWithA100DigitSolutionTo1e10) {
    std::vector<std::pair<std::string, DesignSpec>> cases;
    std::vector<double> b10, b24, b24Dense;
    for (int i = 0; i < 10; ++i) {
        b10.push_back(20.0 + 95.0 * i);  // bench/design_bench.cpp
    }
    for (int i = 0; i < kMaxBands; ++i) {
        b24.push_back(100.0 + 500.0 * i);
        b24Dense.push_back(20.0 + 50.0 * i);  // residual 6.5e-7 at m = 20 before issue 16
    }
    for (double alpha : {0.9, 0.999}) {
        for (int m : {1, 5, kMaxDelay}) {
            const std::string tag = " alpha " + std::to_string(alpha) + " m " + std::to_string(m);
            cases.emplace_back("10 bands" + tag, spec(b10, alpha, m, 2500.0));
            cases.emplace_back("24 bands" + tag, spec(b24, alpha, m));
            cases.emplace_back("24 bands at 2500 Hz" + tag, spec(b24Dense, alpha, m, 2500.0));
        }
    }
    double worstK = 0.0, worstBq = 0.0, worstQNum = 0.0, worstSos = 0.0;
    for (const auto& [name, s] : cases) {
        SCOPED_TRACE(name);
        const BandEquation e = equation(s);
        const BandDiophantine dut = BandDiophantine::solve(e);
        const Accuracy a = accuracy(e, dut);
        EXPECT_LT(a.k, 1e-10);
        EXPECT_LT(a.bq, 1e-10);
        // Residual of the Diophantine equation: exact (100 digits, with the 100-digit cosines of
        // the oracle, so it includes the rounding of cos w_i) and as the solver reports it (its
        // own double cosines, in double-double).
        EXPECT_LT(a.residual, 1e-14);
        EXPECT_LT(dut.residual(), 1e-15);
        worstK = std::max(worstK, a.k);
        worstBq = std::max(worstBq, a.bq);
        // The design's q.num (the expanded SOS numerator: its zeros found from B'_Q) and K.
        const QDesign q = QDesign::design(s);
        const HpSolution ref = solveBandHp(e);
        const double qNum = relCoeffError(q.qNum(), ref.y);
        const double sosNum = relCoeffError(q.qSos().numerator(), ref.y);
        EXPECT_LT(relCoeffError(q.k(), ref.k), 1e-10);
        EXPECT_LT(qNum, 1e-10);
        // The sections agree to 1e-10, or the design says that they do not.
        const bool warned =
            std::any_of(q.warnings().begin(), q.warnings().end(), [](const std::string& w) {
                return w.find("numerically delicate") != std::string::npos;
            });
        EXPECT_TRUE(sosNum < 1e-10 || warned) << sosNum;
        if (sosNum < 5e-11) {
            EXPECT_FALSE(warned) << sosNum;  // no false alarm
        }
        worstQNum = std::max(worstQNum, qNum);
        worstSos = std::max(worstSos, sosNum);
    }
    std::printf(
        "24/10 bands, m 1/5/20, alpha 0.9/0.999: K %.2g, B'_Q %.2g, q.num %.2g, SOS numerator "
        "%.2g relative\n",
        worstK, worstBq, worstQNum, worstSos);
}

TEST(BandDiophantine, RandomEquationsHaveTheMinimumOrderAndAnExactRemainder) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
        DesignSpec s;
        s.fs = 10000.0;
        s.m = static_cast<int>(u(rng) * 7);
        const int n = 1 + static_cast<int>(u(rng) * 8);
        for (int i = 0; i < n; ++i) {
            s.bandsHz.push_back(50.0 + u(rng) * 4800.0);
        }
        s.alpha = 0.5 + 0.499 * u(rng);
        if (u(rng) < 0.5) {
            s.beta = s.alpha + (1.0 - s.alpha) * (0.2 + 0.8 * u(rng));
        }
        s.k0 = 0.2 + 0.8 * u(rng);
        if (u(rng) < 0.5) {
            s.fixedZeros.push_back({FixedZero::Kind::Real, -0.9 + 0.5 * u(rng), 0.0});
        }
        if (u(rng) < 0.3) {
            s.fixedZeros.push_back(
                {FixedZero::Kind::Pair, 0.3 + 0.6 * u(rng), 60.0 + 40.0 * u(rng)});
        }
        SCOPED_TRACE(trial);
        const BandEquation e = equation(s);
        const BandDiophantine dut = BandDiophantine::solve(e);
        const int nb0 = e.b0.degree();
        EXPECT_LT(dut.residual(), 1e-12);
        // Y eq. (13) and after Corollary 6: the minimum order; for m = 0, K(0) = k exactly.
        if (s.m >= 1) {
            EXPECT_LE(dut.k().degree(), s.m + nb0 - 1);
            EXPECT_EQ(dut.k()[0], 1.0);
            EXPECT_LE(dut.bqPrime().degree(), 2 * n - 1);
        } else {
            EXPECT_EQ(dut.k()[0], s.k0);
            EXPECT_LE(dut.k().degree(), nb0);
            EXPECT_LE(dut.bqPrime().degree(), 2 * n);
        }
        const Polynomial aA = FactoredPoly::bandPoly(e.bandsRad, e.alpha).expand();
        const Polynomial aB = FactoredPoly::bandPoly(e.bandsRad, e.beta).expand();
        // Rounding scale of K A_beta - A_alpha at x: the sum of the magnitudes of its terms.
        auto scaleAt = [&](cplx x) {
            return absEval(dut.k(), x) * absEval(aB, x) + absEval(aA, x);
        };
        // The structural remainder (A_alpha - K A_beta)/scale is x^m B0 B'_Q/scale.
        for (const cplx x : {cplx(0.3, 0.2), cplx(-0.7, 0.1), cplx(0.0, 0.9)}) {
            const cplx lhs = dut.scaledRemainderX(x);
            const cplx rhs = powi(x, s.m) * e.b0.evalX(x) * dut.bqScaled().evalX(x);
            EXPECT_LT(std::abs(lhs - rhs) * std::abs(dut.scale()), 1e-13 * scaleAt(x)) << x;
        }
        // At the roots of B0, K A_beta = A_alpha (B0 divides the remainder).
        for (const cplx& x : e.b0XRoots) {
            EXPECT_LT(std::abs(dut.k().evalX(x) * aB.evalX(x) - aA.evalX(x)), 1e-13 * scaleAt(x))
                << x;
        }
    }
}

TEST(DiophantineSylvester, AgreesWithTheStructuredSolver) {
    DesignSpec s = spec({40.0, 100.0, 310.0}, 0.95, 3, 2500.0);
    s.beta = 0.999;
    s.fixedZeros = {{FixedZero::Kind::Pair, 0.85, 200.0}, {FixedZero::Kind::Real, -0.7, 0.0}};
    const auto dut = QDesign::design(s);
    const auto ref = solveDiophantineSylvester(dut.aBeta().expand(), dut.b0().expand(), s.m,
                                               dut.aAlpha().expand());
    ASSERT_EQ(ref.k.size(), dut.k().size());
    for (std::size_t i = 0; i < ref.k.size(); ++i) {
        EXPECT_NEAR(ref.k[i], dut.k()[i], 1e-12);
    }
    for (std::size_t i = 0; i < ref.y.size(); ++i) {
        EXPECT_NEAR(ref.y[i], dut.bqPrime()[i], 1e-11);
    }
    EXPECT_LT(dut.diophantineResidual(), 1e-14);
    EXPECT_LT(ref.residual, 1e-13);
    // Y after Corollary 6: deg K = m + n_B0 - 1, deg B'_Q = 2n - 1.
    EXPECT_EQ(dut.k().degree(), s.m + 3 - 1);
    EXPECT_EQ(dut.bqPrime().degree(), 2 * 3 - 1);
    // Q vanishes at the fixed zeros 0.85 e^{+-j 2 pi 200 Ts} and -0.7.
    EXPECT_LT(std::abs(dut.qSos().evalX(1.0 / std::polar(0.85, toRad(200.0, 2500.0)))), 1e-12);
    EXPECT_LT(std::abs(dut.qSos().evalX(1.0 / -0.7)), 1e-12);
}

TEST(DiophantineSylvester, RefusesASingularSystem) {
    // A = 1 - z^-1 and z^-1 B with B = 1 - z^-1 share the root z = 1.
    EXPECT_THROW(solveDiophantineSylvester(Polynomial{1.0, -1.0}, Polynomial{1.0, -1.0}, 1,
                                           Polynomial{1.0, 0.5}),
                 InputError);
}
