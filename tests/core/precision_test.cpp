// Accuracy of clustered narrow-band designs against an independent high-precision computation.
//
// The oracle expands A_alpha and A_beta, solves the Diophantine equation by Gaussian elimination on
// the Sylvester matrix and evaluates 1 - z^-m Q from the expanded polynomials -- everything the
// core avoids -- in 300-digit arithmetic (Boost.Multiprecision, tests only), where expansion
// costs nothing. Issue #2: relative error <= 1e-6 for the frequency-domain evaluation and for the
// exported SOS realization.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <vector>

#include "core/design.h"

using namespace waterbed;
using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<300>>;

namespace {

struct C {  // complex in Real
    Real re, im;
};
C operator*(const C& a, const C& b) {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
C operator+(const C& a, const C& b) {
    return {a.re + b.re, a.im + b.im};
}
C operator-(const C& a, const C& b) {
    return {a.re - b.re, a.im - b.im};
}
C cdiv(const C& a, const C& b) {
    const Real d = b.re * b.re + b.im * b.im;
    return {(a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d};
}
double cabs(const C& a) {
    return static_cast<double>(sqrt(a.re * a.re + a.im * a.im));
}

using Poly = std::vector<Real>;
Poly mul(const Poly& a, const Poly& b) {
    Poly c(a.size() + b.size() - 1, Real(0));
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j) {
            c[i + j] += a[i] * b[j];
        }
    }
    return c;
}
C eval(const Poly& p, const C& x) {
    C acc{Real(0), Real(0)};
    for (std::size_t i = p.size(); i-- > 0;) {
        acc = acc * x + C{p[i], Real(0)};
    }
    return acc;
}

/// High-precision oracle for the direct design (optionally detuned, optionally with eta).
struct Oracle {
    std::vector<Real> w;
    Poly aAlpha, aBeta, a1, k, bq;  // bq = B_Q (no fixed zeros here)
    int m;
    double g;
    double eta;  // 0 = none
    bool multi;

    Oracle(const DesignSpec& s)
        : m(s.m), g(s.g), eta(s.eta.value_or(0.0)), multi(s.method == Method::MultiQ) {
        const Real pi = boost::multiprecision::default_ops::get_constant_pi<Real::backend_type>();
        (void)pi;
        const Real piR = boost::math::constants::pi<Real>();
        aAlpha = aBeta = a1 = {Real(1)};
        const Real alpha(s.alpha), beta(s.beta);
        for (double f : s.bandsHz) {
            const Real wi = 2 * piR * Real(f) / Real(s.fs);
            w.push_back(wi);
            const Real c = cos(wi);
            aAlpha = mul(aAlpha, {Real(1), -2 * alpha * c, alpha * alpha});
            aBeta = mul(aBeta, {Real(1), -2 * beta * c, beta * beta});
            a1 = mul(a1, {Real(1), -2 * c, Real(1)});
        }
        if (multi) {
            return;
        }
        // Sylvester system for K A_beta + z^-m B_Q = A_alpha, deg K = m - 1, deg B_Q = 2n - 1.
        const int na = static_cast<int>(aBeta.size()) - 1, nk = m, ny = na, neq = na + m;
        std::vector<std::vector<Real>> a(
            static_cast<std::size_t>(neq),
            std::vector<Real>(static_cast<std::size_t>(nk + ny + 1), Real(0)));
        for (int j = 0; j < nk; ++j) {
            for (int i = 0; i <= na; ++i) {
                a[static_cast<std::size_t>(i + j)][static_cast<std::size_t>(j)] =
                    aBeta[static_cast<std::size_t>(i)];
            }
        }
        for (int j = 0; j < ny; ++j) {
            a[static_cast<std::size_t>(m + j)][static_cast<std::size_t>(nk + j)] = Real(1);
        }
        for (int i = 0; i < neq; ++i) {
            a[static_cast<std::size_t>(i)][static_cast<std::size_t>(nk + ny)] =
                i <= na ? aAlpha[static_cast<std::size_t>(i)] : Real(0);
        }
        // Gaussian elimination with partial pivoting.
        const int n = nk + ny;
        for (int c = 0; c < n; ++c) {
            int piv = c;
            for (int r = c + 1; r < neq; ++r) {
                if (abs(a[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]) >
                    abs(a[static_cast<std::size_t>(piv)][static_cast<std::size_t>(c)])) {
                    piv = r;
                }
            }
            std::swap(a[static_cast<std::size_t>(c)], a[static_cast<std::size_t>(piv)]);
            for (int r = 0; r < neq; ++r) {
                if (r == c) {
                    continue;
                }
                const Real f = a[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] /
                               a[static_cast<std::size_t>(c)][static_cast<std::size_t>(c)];
                if (f == 0) {
                    continue;
                }
                for (int cc = c; cc <= n; ++cc) {
                    a[static_cast<std::size_t>(r)][static_cast<std::size_t>(cc)] -=
                        f * a[static_cast<std::size_t>(c)][static_cast<std::size_t>(cc)];
                }
            }
        }
        for (int j = 0; j < nk; ++j) {
            k.push_back(a[static_cast<std::size_t>(j)][static_cast<std::size_t>(n)] /
                        a[static_cast<std::size_t>(j)][static_cast<std::size_t>(j)]);
        }
        for (int j = 0; j < ny; ++j) {
            bq.push_back(a[static_cast<std::size_t>(nk + j)][static_cast<std::size_t>(n)] /
                         a[static_cast<std::size_t>(nk + j)][static_cast<std::size_t>(nk + j)]);
        }
    }

    /// 1 - e^{-jmw} Q(e^{jw}) from expanded polynomials in high precision.
    C oneMinus(double hz, double fs) const { return C{Real(1), Real(0)} - zmq(hz, fs); }

    /// e^{-jmw} Q(e^{jw}) from expanded polynomials in high precision.
    C zmq(double hz, double fs) const {
        const Real piR = boost::math::constants::pi<Real>();
        const Real wr = 2 * piR * Real(hz) / Real(fs);
        const C x{cos(wr), -sin(wr)};
        C xm{Real(1), Real(0)};
        for (int i = 0; i < m; ++i) {
            xm = xm * x;
        }
        const C aa = eval(aAlpha, x);
        C zmq0;
        if (multi) {  // O eq. (13): z^-m Q0 = (1 - A_beta/A_alpha)^m
            const C r = C{Real(1), Real(0)} - cdiv(eval(aBeta, x), aa);
            zmq0 = {Real(1), Real(0)};
            for (int i = 0; i < m; ++i) {
                zmq0 = zmq0 * r;
            }
        } else {
            zmq0 = xm * cdiv(eval(bq, x), aa);
        }
        C v = C{Real(g), Real(0)} * zmq0;
        if (eta != 0.0) {
            v = v * (C{Real(1), Real(0)} - C{Real(eta), Real(0)} * cdiv(eval(a1, x), aa));
        }
        return v;
    }
};

std::vector<double> testGrid(const DesignSpec& s) {
    std::vector<double> hz;
    for (int i = 0; i < 300; ++i) {
        hz.push_back(10.0 * std::pow(s.fs / 2 / 10.0 * 0.999, i / 299.0));
    }
    const double lo = s.bandsHz.front() - 10, hi = s.bandsHz.back() + 10;
    for (double f = lo; f <= hi; f += 0.0371) {
        hz.push_back(f);  // dense, never exactly on a band
    }
    return hz;
}

DesignSpec clustered(int bands, double alpha, int m) {
    DesignSpec s;
    s.fs = 26400.0;
    s.m = m;
    s.alpha = alpha;
    for (int i = 0; i < bands; ++i) {
        s.bandsHz.push_back(1000.0 + 2.0 * i);
    }
    return s;
}

struct Errors {
    double structural = 0, sos = 0, naive = 0;
};

Errors measure(const DesignSpec& s) {
    const QDesign dut = QDesign::design(s);
    const Oracle ref(s);
    // "What freqz users do": expanded numerator and denominator of Q in double precision.
    const Polynomial qn = dut.qNum(), qd = dut.qDen();
    Errors e;
    for (double hz : testGrid(s)) {
        const double truth = cabs(ref.oneMinus(hz, s.fs));
        if (truth == 0) {
            continue;
        }
        const double w = toRad(hz, s.fs);
        const cplx x = std::polar(1.0, -w);
        const double a = std::abs(dut.oneMinusZmQ(w));
        e.structural = std::max(e.structural, std::abs(a - truth) / truth);
        // The SOS realization (the exported coefficients): 1 - z^-m Q_sos.
        const double b = std::abs(1.0 - std::pow(x, s.m) * dut.qSos().evalX(x));
        e.sos = std::max(e.sos, std::abs(b - truth) / std::max(truth, 1e-3));
        const double c = std::abs(1.0 - std::pow(x, s.m) * qn.evalX(x) / qd.evalX(x));
        e.naive = std::max(e.naive, std::abs(c - truth) / truth);
    }
    return e;
}

}  // namespace

TEST(Precision, TwelveClusteredBandsDirect) {
    const auto e = measure(clustered(12, 0.9995, 2));
    RecordProperty("structural", std::to_string(e.structural));
    RecordProperty("sos", std::to_string(e.sos));
    RecordProperty("naive", std::to_string(e.naive));
    std::printf(
        "12 bands 2 Hz apart, alpha 0.9995, m 2: structural %.3g, sos %.3g, expanded %.3g\n",
        e.structural, e.sos, e.naive);
    EXPECT_LE(e.structural, 1e-6);
    EXPECT_LE(e.sos, 1e-6);
    EXPECT_GT(e.naive, 0.1);  // the expanded polynomials are off by tens of percent or more
}

TEST(Precision, ClusteredBandsDetunedWithEta) {
    DesignSpec s = clustered(8, 0.999, 3);
    s.g = 0.8;
    s.eta = 0.7;
    const auto e = measure(s);
    std::printf(
        "8 bands, alpha 0.999, m 3, g 0.8, eta 0.7: structural %.3g, sos %.3g, expanded %.3g\n",
        e.structural, e.sos, e.naive);
    EXPECT_LE(e.structural, 1e-6);
    EXPECT_LE(e.sos, 1e-6);
}

TEST(Precision, ClusteredBandsMultiQ) {
    DesignSpec s = clustered(10, 0.9995, 2);
    s.method = Method::MultiQ;
    const auto e = measure(s);
    std::printf("10 bands, alpha 0.9995, multi-Q m 2: structural %.3g, sos %.3g, expanded %.3g\n",
                e.structural, e.sos, e.naive);
    EXPECT_LE(e.structural, 1e-6);
    EXPECT_LE(e.sos, 1e-6);
}

// The response grids evaluate Q and 1 - z^-m Q together (QDesign::qAndOneMinusZmQ: Q's
// denominator from the band product of the structural evaluation, issue 16's speed pass). On the
// design of bench/design_bench at 10 bands, and detuned, with eta and multi-Q, both agree with
// the 300-digit oracle to 1e-10 relative, as the separate evaluations do.
TEST(Precision, QAndOneMinusTogetherMatchTheOracleAtTenBands) {
    DesignSpec base;
    base.fs = 2500.0;
    base.m = 2;
    base.alpha = 0.99;
    for (int i = 0; i < 10; ++i) {
        base.bandsHz.push_back(20.0 + 95.0 * i);
    }
    DesignSpec detuned = base;
    detuned.g = 0.8;
    detuned.eta = 0.5;
    DesignSpec multi = base;
    multi.method = Method::MultiQ;
    // |Q| small over much of the grid: qAndOneMinusZmQ forms Q from 1 - z^-m Q only where
    // |Q| >= 0.01 max(1, |1 - z^-m Q|), from Q's numerator sections elsewhere; multi-Q and this
    // weak detuning take both paths.
    DesignSpec weak = base;
    weak.g = 0.02;
    int smallQSpecs = 0;
    for (const DesignSpec& s : {base, detuned, multi, weak}) {
        const QDesign dut = QDesign::design(s);
        const Oracle ref(s);
        double qErr = 0, omErr = 0, sosErr = 0;
        int points = 0, smallQ = 0;
        for (double hz : testGrid(s)) {
            const C zt = ref.zmq(hz, s.fs), ot = ref.oneMinus(hz, s.fs);
            const double zAbs = cabs(zt), oAbs = cabs(ot);
            if (zAbs == 0 || oAbs == 0) {
                continue;
            }
            smallQ += zAbs < 0.01 * std::max(1.0, oAbs) ? 1 : 0;
            const double w = toRad(hz, s.fs);
            QDesign::UnitCircleAngles a;
            dut.unitCircleAngles(w, a);
            cplx q, om;
            dut.qAndOneMinusZmQ(a, q, om);
            const cplx xm = std::pow(a.x, s.m);
            const cplx zq = xm * q, zs = xm * dut.qSos().evalX(a.x);
            qErr = std::max(qErr, cabs(zt - C{Real(zq.real()), Real(zq.imag())}) / zAbs);
            sosErr = std::max(sosErr, cabs(zt - C{Real(zs.real()), Real(zs.imag())}) / zAbs);
            omErr = std::max(omErr, cabs(ot - C{Real(om.real()), Real(om.imag())}) / oAbs);
            ++points;
        }
        std::printf(
            "10 bands, g %g, beta %g, eta %s, %s: Q %.3g, 1 - z^-m Q %.3g, Q by sections %.3g "
            "(%d points, %d with |Q| < 0.01 max(1, |1 - z^-m Q|))\n",
            s.g, s.beta, s.eta ? "0.5" : "none", s.method == Method::MultiQ ? "multi-Q" : "direct",
            qErr, omErr, sosErr, points, smallQ);
        smallQSpecs += smallQ > 100 ? 1 : 0;
        EXPECT_GT(points, 1000);
        EXPECT_LE(qErr, 1e-10);
        EXPECT_LE(omErr, 1e-10);
        EXPECT_LE(sosErr, 1e-10);
    }
    EXPECT_GE(smallQSpecs, 1);  // the sections path was exercised
}
