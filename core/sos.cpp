#include "core/sos.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/errors.h"

namespace waterbed {

cplx Sos::evalX(cplx x) const {
    // The numerator and denominator products, one division at the end (a division per section
    // was most of the cost of evaluating Q on a grid). Where either product leaves the safe
    // range of double (many sections of extreme gain) the sections are divided one by one.
    cplx num = m_gain, den = 1.0;
    for (const Biquad& s : m_sections) {
        num *= s.b0 + x * (s.b1 + x * s.b2);
        den *= s.a0 + x * (s.a1 + x * s.a2);
    }
    const double nn = std::norm(num), nd = std::norm(den);
    if (nd > 1e-280 && nd < 1e280 && (nn == 0.0 || (nn > 1e-280 && nn < 1e280))) {
        return divFast(num, den);
    }
    cplx h = m_gain;
    for (const Biquad& s : m_sections) {
        h *= s.evalX(x);
    }
    return h;
}

namespace {

/// Groups z-plane roots into real second-order factors 1 - (r1 + r2) x + r1 r2 x^2.
/// Complex roots are matched with their conjugates; real roots are paired in order of magnitude.
std::vector<std::array<double, 3>> quadFactors(std::vector<cplx> roots) {
    std::vector<std::array<double, 3>> out;
    std::vector<double> reals;
    std::vector<bool> used(roots.size(), false);
    for (std::size_t i = 0; i < roots.size(); ++i) {
        if (used[i]) {
            continue;
        }
        const cplx r = roots[i];
        if (r.imag() == 0.0) {
            reals.push_back(r.real());
            used[i] = true;
            continue;
        }
        // Find the conjugate partner (closest to conj(r)).
        std::size_t best = roots.size();
        double bestDist = INFINITY;
        for (std::size_t j = i + 1; j < roots.size(); ++j) {
            if (used[j]) {
                continue;
            }
            const double d = std::norm(roots[j] - std::conj(r));  // the order of |.|, no hypot
            if (d < bestDist) {
                bestDist = d;
                best = j;
            }
        }
        used[i] = true;
        if (best < roots.size()) {
            used[best] = true;
        }
        // Average the pair so the factor is exactly real.
        const cplx p = best < roots.size() ? 0.5 * (r + std::conj(roots[best])) : r;
        out.push_back({1.0, -2.0 * p.real(), std::norm(p)});
    }
    std::sort(reals.begin(), reals.end(),
              [](double a, double b) { return std::abs(a) > std::abs(b); });
    for (std::size_t i = 0; i < reals.size(); i += 2) {
        if (i + 1 < reals.size()) {
            out.push_back({1.0, -(reals[i] + reals[i + 1]), reals[i] * reals[i + 1]});
        } else {
            out.push_back({1.0, -reals[i], 0.0});
        }
    }
    return out;
}

}  // namespace

std::vector<Polynomial> Sos::rootFactors(const std::vector<cplx>& roots) {
    std::vector<Polynomial> out;
    out.reserve(roots.size() / 2 + 1);
    for (const auto& q : quadFactors(roots)) {
        out.push_back(Polynomial{q[0], q[1], q[2]});
    }
    return out;
}

Sos Sos::fromZeroPole(const std::vector<cplx>& zeros, const std::vector<cplx>& poles, double gain) {
    return fromFactors(rootFactors(zeros), rootFactors(poles), gain);
}

Sos Sos::fromFactors(std::vector<Polynomial> zq, std::vector<Polynomial> pq, double gain) {
    // Poles closest to the unit circle first, each with the zero factor nearest to it (the
    // usual ordering that keeps intermediate gains moderate). Every factor's roots are computed
    // once (the sort and the pairing used to recompute them for every comparison).
    // Every factor has degree <= 2: its roots without an allocation each (smallZRoots).
    struct Pole {
        Polynomial f;
        Polynomial::SmallRoots roots;
        double radius;
    };
    std::vector<Pole> poles;
    poles.reserve(pq.size());
    for (Polynomial& f : pq) {
        const Polynomial::SmallRoots r = f.smallZRoots();
        double radius = 0.0;
        for (const cplx& z : r) {
            radius = std::max(radius, std::abs(z));  // maxAbs, as before: the same order
        }
        poles.push_back({std::move(f), r, radius});
    }
    std::stable_sort(poles.begin(), poles.end(),
                     [](const Pole& a, const Pole& b) { return a.radius > b.radius; });
    std::vector<Polynomial::SmallRoots> zr;
    zr.reserve(zq.size());
    for (const Polynomial& f : zq) {
        zr.push_back(f.smallZRoots());
    }
    std::vector<Biquad> secs;
    std::vector<bool> zUsed(zq.size(), false);
    for (const Pole& pole : poles) {
        const Polynomial& p = pole.f;
        Biquad s{1, 0, 0, p[0], p[1], p[2]};
        std::size_t best = zq.size();
        double bestDist = INFINITY;
        for (std::size_t j = 0; j < zq.size(); ++j) {
            if (zUsed[j]) {
                continue;
            }
            // Squared distances: the same order as the distances, without a hypot per pair (the
            // pairing was a fifth of a 10-band design).
            double d = zr[j].empty() ? 1e300 : INFINITY;
            for (const auto& a : pole.roots) {
                for (const auto& b : zr[j]) {
                    d = std::min(d, std::norm(a - b));
                }
            }
            if (d < bestDist) {
                bestDist = d;
                best = j;
            }
        }
        if (best < zq.size()) {
            zUsed[best] = true;
            s.b0 = zq[best][0];
            s.b1 = zq[best][1];
            s.b2 = zq[best][2];
        }
        secs.push_back(s);
    }
    for (std::size_t j = 0; j < zq.size(); ++j) {
        if (!zUsed[j]) {
            secs.push_back(Biquad{zq[j][0], zq[j][1], zq[j][2], 1, 0, 0});
        }
    }
    return Sos(gain, std::move(secs));
}

FactoredPoly Sos::splitFactor(const Polynomial& f) {
    auto quad = [](const Polynomial& p) { return Polynomial{p[0], p[1], p[2]}; };
    FactoredPoly out;
    if (f.degree() <= 2) {
        out.factors.push_back(quad(f));
        return out;
    }
    std::size_t lead = 0;
    while (f[lead] == 0.0) {
        ++lead;
    }
    for (std::size_t i = 0; i + 1 < lead; i += 2) {
        out.factors.push_back(Polynomial{0.0, 0.0, 1.0});
    }
    if (lead % 2 == 1) {
        out.factors.push_back(Polynomial{0.0, 1.0, 0.0});
    }
    const Polynomial r(std::vector<double>(f.coeffs().begin() + static_cast<std::ptrdiff_t>(lead),
                                           f.coeffs().end()));
    if (r.degree() <= 2) {
        out.factors.push_back(quad(r));
        return out;
    }
    const FactoredPoly split = FactoredPoly::fromZRoots(r.zRoots(), r[0]);
    out.gain = split.gain;
    for (const Polynomial& q : split.factors) {
        out.factors.push_back(quad(q));
    }
    return out;
}

Sos Sos::fromTransferFunction(const TransferFunction& tf) {
    double gain = tf.num.gain / tf.den.gain;
    std::vector<Polynomial> num, den;
    for (const Polynomial& f : tf.num.factors) {
        const FactoredPoly s = splitFactor(f);
        gain *= s.gain;  // exactly 1 unless the factor was split through its roots
        num.insert(num.end(), s.factors.begin(), s.factors.end());
    }
    double denGain = 1.0;
    for (const Polynomial& f : tf.den.factors) {
        const FactoredPoly s = splitFactor(f);
        denGain *= s.gain;
        den.insert(den.end(), s.factors.begin(), s.factors.end());
    }
    gain /= denGain;
    const std::size_t n = std::max(num.size(), den.size());
    const Polynomial one{1.0, 0.0, 0.0};
    std::vector<Biquad> sections;
    for (std::size_t i = 0; i < n; ++i) {
        const Polynomial& b = i < num.size() ? num[i] : one;
        const Polynomial& a = i < den.size() ? den[i] : one;
        sections.push_back({b[0], b[1], b[2], a[0], a[1], a[2]});
    }
    return Sos(gain, std::move(sections));
}

std::vector<SosRow> Sos::rows() const {
    std::vector<SosRow> rows;
    for (const Biquad& q : m_sections) {
        if (q.a0 == 0.0) {
            throw NumericError("a second-order section has a0 = 0 and cannot be normalized");
        }
        if (q.a0 == 1.0) {
            rows.push_back({q.b0, q.b1, q.b2, 1.0, q.a1, q.a2});
        } else {
            rows.push_back({q.b0 / q.a0, q.b1 / q.a0, q.b2 / q.a0, 1.0, q.a1 / q.a0, q.a2 / q.a0});
        }
    }
    if (rows.empty()) {
        rows.push_back({m_gain, 0.0, 0.0, 1.0, 0.0, 0.0});
    } else if (m_gain != 1.0) {
        for (std::size_t c = 0; c < 3; ++c) {
            rows.front()[c] *= m_gain;
        }
    }
    return rows;
}

Polynomial Sos::numerator() const {
    // In place, one allocation: times b0 + b1 x + b2 x^2 from the top coefficient down, each new
    // coefficient summed in operator*'s order ((p[k-2] b2 + p[k-1] b1) + p[k] b0), so the result
    // is the same to the bit as the product of the sections (a design checks its numerator
    // against the sections on every edit; the allocating products were a twentieth of it).
    std::vector<double> c;
    c.reserve(2 * m_sections.size() + 1);
    c.push_back(m_gain);
    for (const auto& s : m_sections) {
        const std::size_t n = c.size();
        c.resize(n + 2, 0.0);
        for (std::size_t k = n + 2; k-- > 0;) {
            double v = 0.0;
            if (k >= 2 && k - 2 < n) {
                v += c[k - 2] * s.b2;
            }
            if (k >= 1 && k - 1 < n) {
                v += c[k - 1] * s.b1;
            }
            if (k < n) {
                v += c[k] * s.b0;
            }
            c[k] = v;
        }
    }
    Polynomial p(std::move(c));
    return p.trim();
}

Polynomial Sos::denominator() const {
    Polynomial p{1.0};
    for (const auto& s : m_sections) {
        p = p * Polynomial{s.a0, s.a1, s.a2};
    }
    return p.trim();
}

std::vector<cplx> Sos::zeros() const {
    std::vector<cplx> z;
    z.reserve(2 * m_sections.size());
    for (const auto& s : m_sections) {
        const auto r = Polynomial{s.b0, s.b1, s.b2}.smallZRoots();
        z.insert(z.end(), r.begin(), r.end());
    }
    return z;
}

std::vector<cplx> Sos::poles() const {
    std::vector<cplx> p;
    p.reserve(2 * m_sections.size());
    for (const auto& s : m_sections) {
        const auto r = Polynomial{s.a0, s.a1, s.a2}.smallZRoots();
        p.insert(p.end(), r.begin(), r.end());
    }
    return p;
}

Sos Sos::operator*(const Sos& other) const {
    Sos r = *this;
    r.m_gain *= other.m_gain;
    r.m_sections.insert(r.m_sections.end(), other.m_sections.begin(), other.m_sections.end());
    return r;
}

}  // namespace waterbed
