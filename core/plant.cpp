#include "core/plant.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/design.h"
#include "core/errors.h"

namespace waterbed {

namespace {

std::string fmtZ(cplx z) {
    char buf[96];
    if (z.imag() == 0.0) {
        std::snprintf(buf, sizeof buf, "%.6g", z.real());
    } else {
        std::snprintf(buf, sizeof buf, "%.6g%+.6gj", z.real(), z.imag());
    }
    return buf;
}

int leadingZeros(const Polynomial& p) {
    int i = 0;
    while (i < static_cast<int>(p.size()) && p[static_cast<std::size_t>(i)] == 0.0) {
        ++i;
    }
    return i;
}

}  // namespace

NominalInverse nominalInverse(const TransferFunction& plant, double fs, const InverseRule& rule,
                              const std::string& field) {
    if (rule.kind == InverseRule::Kind::Given || rule.kind == InverseRule::Kind::Selective) {
        throw InputError(field + ".kind", field +
                                              ".kind: given and selective inverses are built "
                                              "by givenInverse / selectiveInverse");
    }
    requireRange(field + ".rho", rule.rho, 0.0, 1.0, false, false);
    requireRange(field + ".matchHz", rule.matchHz, 0.0, fs / 2, true, false);
    requireRange(field + ".minRelativeGain", rule.minRelativeGain, 0.0, 1.0, true, false);
    {
        // Refuse a match frequency on (or next to) a plant zero: the gain there is the
        // numerator's, relative to its peak on the unit circle (the poles do not enter the
        // re-match). A double zero at z = 1 with matchHz = 0 gave |B(1)| ~ 1e-17 relative, an
        // inverse denominator of ~3.6e-17 and "peak |S| -142 dB" (issue 15).
        const double w0 = toRad(rule.matchHz, fs);
        const double at = std::abs(plant.num.evalW(w0));
        // The peak over 4097 points of the upper unit circle, e^{-j pi i / 4096} tabulated once
        // and |.|^2 compared (a sincos and a hypot per point were a fifth of a project build).
        constexpr int kGrid = 4096;
        static const std::vector<cplx> circle = [] {
            std::vector<cplx> c(kGrid + 1);
            for (int i = 0; i <= kGrid; ++i) {
                c[static_cast<std::size_t>(i)] =
                    std::polar(1.0, -3.14159265358979323846 * i / kGrid);
            }
            return c;
        }();
        // |B| on the unit circle is at most |gain| prod_f sum_k |f_k| (triangle inequality): a
        // gain above that bound's share passes without the grid (the wafer stage's does).
        double bound = std::abs(plant.num.gain);
        for (const Polynomial& f : plant.num.factors) {
            double s = 0.0;
            for (double c : f.coeffs()) {
                s += std::abs(c);
            }
            bound *= s;
        }
        double peak2 = at * at;
        if (!(at > rule.minRelativeGain * bound)) {
            for (const cplx& x : circle) {
                peak2 = std::max(peak2, std::norm(plant.num.evalX(x)));
            }
        }
        const double peak = std::sqrt(peak2);
        if (!(at > rule.minRelativeGain * peak)) {
            char buf[64], tol[32];
            std::snprintf(buf, sizeof buf, "%.3g", peak > 0.0 ? at / peak : 0.0);
            std::snprintf(tol, sizeof tol, "%g", rule.minRelativeGain);
            throw InputError(
                field + ".matchHz",
                field + ".matchHz = " + formatExact(rule.matchHz) +
                    " Hz sits on a zero of the plant: its gain there is " + buf +
                    " of its numerator's peak on the unit circle, below " + field +
                    ".minRelativeGain = " + tol +
                    "; allowed: a frequency in [0, fs/2) where the relative gain is above it, "
                    "or inverse.kind \"selective\" / \"given\"");
        }
    }
    NominalInverse out;
    out.m = plant.relativeDegree();
    if (out.m < 0) {
        throw InputError("plant",
                         "plant is improper (relative degree " + std::to_string(out.m) + ")");
    }
    const Polynomial numX = plant.num.expand();
    const int lead = leadingZeros(numX);
    const double c0 = numX[static_cast<std::size_t>(lead)];
    const std::vector<cplx> zeros = plant.num.zRoots();

    std::vector<cplx> moved;
    double ratio = 1.0;
    const cplx x0 = std::polar(1.0, -toRad(rule.matchHz, fs));
    cplx oldV = 1.0, newV = 1.0;
    for (const cplx& z : zeros) {
        const double r = std::abs(z);
        cplx nz = z;
        if (r >= 1.0 - 1e-9) {
            const bool onCircle = std::abs(r - 1.0) <= 1e-9;
            if (rule.kind == InverseRule::Kind::Mirror && !onCircle) {
                nz = 1.0 / std::conj(z);
            } else {
                nz = rule.rho * z / r;
            }
            out.warnings.push_back(
                "nominal inverse: plant zero at z = " + fmtZ(z) +
                (onCircle ? " (on the unit circle)" : " (outside the unit circle)") + " moved to " +
                fmtZ(nz) + ", gain re-matched at " +
                (rule.matchHz == 0.0 ? std::string("DC") : formatExact(rule.matchHz) + " Hz"));
            oldV *= 1.0 - z * x0;
            newV *= 1.0 - nz * x0;
        }
        moved.push_back(nz);
    }
    if (std::abs(newV) == 0.0) {
        throw InputError(
            field + ".matchHz",
            field + ".matchHz falls on a moved zero: choose another matching frequency");
    }
    if (std::abs(oldV) == 0.0 && !out.warnings.empty()) {
        throw InputError(field + ".matchHz",
                         field + ".matchHz = " + formatExact(rule.matchHz) +
                             " Hz falls on a zero of the plant on the unit circle, where no gain "
                             "can be matched: choose another frequency in [0, fs/2)");
    }
    ratio = rule.matchHz == 0.0 ? (oldV / newV).real() : std::abs(oldV) / std::abs(newV);

    // Phat = c0 ratio z^-m prod(1 - z_i' z^-1) / A_P.
    FactoredPoly nhat = FactoredPoly::fromZRoots(moved, c0 * ratio);
    out.phat.den = plant.den;
    out.phat.num = nhat;
    if (out.m > 0) {
        out.phat.num.factors.insert(out.phat.num.factors.begin(), Polynomial::delay(out.m));
    }
    // z^-m Phat^-1 = A_P / (c0 ratio prod(1 - z_i' z^-1)): proper and stable.
    out.zmPhatInv.num = plant.den;
    out.zmPhatInv.den = nhat;
    return out;
}

NominalInverse selectiveInverse(const TransferFunction& plant, double fs, int m,
                                const InverseRule& rule, const std::string& field) {
    requireRange(field + ".fitLoHz", rule.fitLoHz, 0.0, fs / 2, true, false);
    requireRange(field + ".fitHiHz", rule.fitHiHz, rule.fitLoHz, fs / 2, false, true);
    requireRange(field + ".taps", rule.taps, 1, 512, true, true);
    requireRange(field + ".outsideWeight", rule.outsideWeight, 0.0, 1e6, true, true);
    requireRange(field + ".ridge", rule.ridge, 0.0, 1e6, true, true);
    NominalInverse out;
    out.m = plant.relativeDegree();
    if (out.m < 0) {
        throw InputError("plant",
                         "plant is improper (relative degree " + std::to_string(out.m) + ")");
    }
    // Weighted least squares on a uniform grid of (0, pi): rows sqrt(W_k) [P(w_k) e^{-jlw_k}]_l
    // against sqrt(W_k) e^{-jmw_k} inside the region (target 0 outside), split into real and
    // imaginary parts, plus sqrt(ridge) I. The relative error F P e^{jmw} - 1 is what the DOB
    // sees (Q acts on z^-m P^-1 P = z^-m), so it is the quantity fitted and reported.
    const int L = rule.taps;
    const int N = std::max(1024, 16 * L);
    const double lo = toRad(rule.fitLoHz, fs), hi = toRad(rule.fitHiHz, fs);
    std::vector<double> ws;
    std::vector<cplx> gs;
    std::vector<bool> in;
    for (int k = 0; k < N; ++k) {
        const double w = 3.14159265358979323846 * (k + 0.5) / N;
        const cplx g = plant.evalW(w);
        if (!std::isfinite(g.real()) || !std::isfinite(g.imag())) {
            continue;  // a pole on the circle
        }
        ws.push_back(w);
        gs.push_back(g);
        in.push_back(w >= lo && w <= hi);
    }
    int inCount = 0;
    for (bool b : in) {
        inCount += b ? 1 : 0;
    }
    if (inCount < 4) {
        throw InputError(field + ".fitHiHz", field + ": the fit region [" +
                                                 formatExact(rule.fitLoHz) + ", " +
                                                 formatExact(rule.fitHiHz) +
                                                 "] Hz is narrower than the fit grid; widen it");
    }
    const int rows = static_cast<int>(ws.size());
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * rows + L, L);
    Eigen::VectorXd t = Eigen::VectorXd::Zero(2 * rows + L);
    for (int k = 0; k < rows; ++k) {
        const double sw = in[static_cast<std::size_t>(k)] ? 1.0 : std::sqrt(rule.outsideWeight);
        const double w = ws[static_cast<std::size_t>(k)];
        for (int l = 0; l < L; ++l) {
            const cplx a = sw * gs[static_cast<std::size_t>(k)] * std::polar(1.0, -l * w);
            M(2 * Eigen::Index{k}, l) = a.real();
            M(2 * Eigen::Index{k} + 1, l) = a.imag();
        }
        if (in[static_cast<std::size_t>(k)]) {
            const cplx target = std::polar(1.0, -m * w);
            t(2 * Eigen::Index{k}) = target.real();
            t(2 * Eigen::Index{k} + 1) = target.imag();
        }
    }
    for (int l = 0; l < L; ++l) {
        M(2 * rows + l, l) = std::sqrt(rule.ridge);
    }
    const Eigen::VectorXd f = M.colPivHouseholderQr().solve(t);
    std::vector<double> taps(f.data(), f.data() + L);
    if (!std::all_of(taps.begin(), taps.end(), [](double v) { return std::isfinite(v); })) {
        throw InputError(field, field + ": the selective fit did not give finite taps");
    }
    out.zmPhatInv = TransferFunction::fromX(taps, {1.0}, field);
    out.phat = plant;
    out.delayIncluded = true;
    double maxE = 0.0, sumE = 0.0;
    for (int k = 0; k < rows; ++k) {
        if (!in[static_cast<std::size_t>(k)]) {
            continue;
        }
        const double w = ws[static_cast<std::size_t>(k)];
        const double e = std::abs(out.zmPhatInv.evalW(w) * gs[static_cast<std::size_t>(k)] *
                                      std::polar(1.0, m * w) -
                                  1.0);
        maxE = std::max(maxE, e);
        sumE += e * e;
    }
    out.fitErrorMax = maxE;
    out.fitErrorRms = std::sqrt(sumE / inCount);
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "selective inverse: %d-tap FIR fitted over [%g, %g] Hz, relative error "
                  "max %.3g, rms %.3g",
                  L, rule.fitLoHz, rule.fitHiHz, maxE, out.fitErrorRms);
    out.warnings.push_back(buf);
    return out;
}

NominalInverse givenInverse(const TransferFunction& plant, const TransferFunction& given, int m,
                            const std::string& field) {
    NominalInverse out;
    out.m = plant.relativeDegree();
    if (given.relativeDegree() < 0) {
        throw InputError(field, field + ": the given inverse is improper (relative degree " +
                                    std::to_string(given.relativeDegree()) +
                                    "); allowed: a proper (causal) z^-m Phat^-1");
    }
    double r = 0.0;
    for (const cplx& p : given.den.zRoots()) {
        r = std::max(r, std::abs(p));
    }
    if (!(r < 1.0)) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%.6g", r);
        throw InputError(field, field + ": the given inverse is unstable (pole radius " + buf +
                                    "); allowed: poles inside the unit circle");
    }
    (void)m;
    out.zmPhatInv = given;
    out.phat = plant;
    out.delayIncluded = true;
    return out;
}

Zpk designPiLead(const TransferFunction& plant, double fs, double fcHz, double ratio, double fiHz) {
    const double t = 1.0 / fs;
    const double wc = 2.0 * 3.14159265358979323846 * fcHz;
    const double zz = std::exp(-wc / std::sqrt(ratio) * t);
    const double zp = std::exp(-wc * std::sqrt(ratio) * t);
    const double zi = std::exp(-2.0 * 3.14159265358979323846 * fiHz * t);
    TransferFunction c = TransferFunction::fromZpk({zz, zi}, {zp, 1.0}, 1.0, "controller");
    const double w = toRad(fcHz, fs);
    const double k = 1.0 / std::abs(plant.evalW(w) * c.evalW(w));
    return Zpk{{zz, zi}, {zp, 1.0}, k};
}

}  // namespace waterbed
