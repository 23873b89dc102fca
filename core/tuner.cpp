#include "core/tuner.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <vector>

#include "core/decibel.h"
#include "core/errors.h"

namespace waterbed {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNeperToDb = 20.0 / std::numbers::ln10;
/// alpha is searched as u = ln(1 - alpha) over [ln 1e-4, ln 0.9]: alpha in [0.1, 0.9999].
const double kULo = std::log(1e-4), kUHi = std::log(0.9);
constexpr int kAlphaScan = 16;
constexpr int kBisections = 14;
constexpr int kGoldenSteps = 12;
/// The local alpha solves of the secondary search: coarser, the winner is polished at the end.
constexpr int kLocalSteps = 7;
/// The secondary parameters s in [0, 1] map to beta = alpha + (0.05 + 0.95 s)(1 - alpha),
/// g = 0.05 + 0.95 s, eta = 0.05 + 0.95 s.
constexpr double kSecondaryFloor = 0.05;

struct Interval {
    double lo, hi, a;  // rad, rad, nepers
};

/// A point of the search: the family (method, eta on/off) and the parameters.
struct Point {
    Method method = Method::Direct;
    bool etaOn = false;
    double u = 0;  // ln(1 - alpha)
    double sBeta = 1, sG = 1, sEta = 1;
};

/// One evaluated design.
struct Candidate {
    bool valid = false;
    Point point;
    DesignSpec spec;
    RequirementsReport report;
    Peak peak;
    double peakDb = 0;
    /// Lower is better: feasible designs by peak, then infeasible ones by worst violation.
    bool betterThan(const Candidate& o) const {
        if (valid != o.valid) {
            return valid;
        }
        if (report.allMet != o.report.allMet) {
            return report.allMet;
        }
        if (report.allMet) {
            return peakDb < o.peakDb;
        }
        return report.worstMarginDb > o.report.worstMarginDb;
    }
};

class Search {
public:
    Search(const LoopModel& loop, const Requirements& req, const TuneFree& free)
        : m_loop(loop), m_req(req), m_free(free) {
        m_bandsOnly.bands = req.bands;
        m_globalOnly = req;
        m_globalOnly.bands.clear();
    }

    /// Designs and evaluates `p`. The band requirements come first; once a feasible design is
    /// known, a design failing one of them cannot win, and is ranked by the bands alone (the
    /// peak and the loop figures, most of the cost, are skipped).
    Candidate evaluate(const Point& p) {
        // The searches come back to points they have seen (the start of a coordinate step, the
        // alpha a local solve returns): each design is evaluated once.
        const Key key{static_cast<int>(p.method), p.etaOn, p.u, p.sBeta, p.sG, p.sEta};
        if (const auto it = m_seen.find(key); it != m_seen.end()) {
            return it->second;
        }
        Candidate c = evaluateNew(p);
        m_seen.emplace(key, c);
        return c;
    }

    Candidate evaluateNew(const Point& p) {
        Candidate c;
        c.point = p;
        c.spec = specOf(p);
        ++m_evaluations;
        try {
            LoopModel l{m_loop.fs, m_loop.plant, m_loop.controller, m_loop.zmPhatInv,
                        QDesign::design(c.spec, DesignParts::Evaluation)};
            c.report = evaluateRequirements(l, m_bandsOnly);
            const bool cannotWin =
                !c.report.allMet && m_haveBest && m_best.valid && m_best.report.allMet;
            if (!cannotWin) {
                appendReport(c.report, evaluateRequirements(l, m_globalOnly));
                objective(l.q, c);
            }
            c.valid = std::isfinite(c.peakDb) && std::isfinite(c.report.worstMarginDb);
        } catch (const InputError&) {
            c.valid = false;
        } catch (const NumericError&) {
            c.valid = false;
        }
        consider(c);
        return c;
    }

    /// The best alpha for the other parameters of `p`: a scan of `n` points of u over
    /// [uLo, uHi], then bisection on the feasibility boundary next to the best point, or a
    /// golden-section search around it.
    Point solveAlpha(Point p, double uLo, double uHi, int n, int steps = kBisections) {
        std::vector<Candidate> c;
        std::vector<double> us;
        for (int k = 0; k < n; ++k) {
            p.u = uLo + (uHi - uLo) * k / (n - 1);
            us.push_back(p.u);
            c.push_back(evaluate(p));
        }
        std::size_t best = 0;
        for (std::size_t k = 1; k < c.size(); ++k) {
            if (c[k].betterThan(c[best])) {
                best = k;
            }
        }
        p.u = us[best];
        const double uL = us[best > 0 ? best - 1 : best];
        const double uR = us[best + 1 < us.size() ? best + 1 : best];
        bool bisected = false;
        for (const std::size_t nb : {best + 1, best - 1}) {
            if (nb < c.size() && c[best].report.allMet && !c[nb].report.allMet) {
                p.u = bisectBoundary(p, us[best], us[nb], steps);
                bisected = true;
            }
        }
        if (!bisected && uR > uL) {
            p.u = golden(p, uL, uR, std::min(steps, kGoldenSteps));
        }
        return p;
    }

    void consider(const Candidate& c) {
        if (!m_haveBest || c.betterThan(m_best)) {
            m_best = c;
            m_haveBest = true;
        }
    }
    Candidate best() const { return m_best; }
    int evaluations() const { return m_evaluations; }
    const TuneFree& free() const { return m_free; }

private:
    DesignSpec specOf(const Point& p) const {
        DesignSpec s = m_loop.q.spec();
        s.method = p.method;
        s.alpha = 1.0 - std::exp(p.u);
        auto lift = [](double v) { return kSecondaryFloor + (1.0 - kSecondaryFloor) * v; };
        if (m_free.beta) {
            s.beta = s.alpha + lift(p.sBeta) * (1.0 - s.alpha);
        }
        if (m_free.g) {
            s.g = lift(p.sG);
        }
        if (m_free.eta) {
            s.eta = p.etaOn ? std::optional<double>(lift(p.sEta)) : std::nullopt;
        }
        return s;
    }

    /// Feasible at uIn, infeasible at uOut: the feasible point next to the boundary.
    double bisectBoundary(Point p, double uIn, double uOut, int steps) {
        for (int i = 0; i < steps; ++i) {
            p.u = 0.5 * (uIn + uOut);
            (evaluate(p).report.allMet ? uIn : uOut) = p.u;
        }
        return uIn;
    }

    double golden(Point p, double a, double b, int steps) {
        const double r = (std::sqrt(5.0) - 1) / 2;
        double x1 = b - r * (b - a), x2 = a + r * (b - a);
        p.u = x1;
        Candidate f1 = evaluate(p);
        p.u = x2;
        Candidate f2 = evaluate(p);
        for (int i = 0; i < steps; ++i) {
            if (f1.betterThan(f2)) {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - r * (b - a);
                p.u = x1;
                f1 = evaluate(p);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + r * (b - a);
                p.u = x2;
                f2 = evaluate(p);
            }
        }
        return f1.betterThan(f2) ? x1 : x2;
    }

    /// The peak of |1 - z^-m Q| over [0, fs/2]: the cap's figure when it has no range.
    void objective(const QDesign& q, Candidate& c) const {
        if (m_req.maxAmplificationDb && !m_req.amplificationLoHz) {
            for (const RequirementResult& r : c.report.results) {
                if (r.name == "maxAmplification") {
                    c.peakDb = r.value;
                    c.peak = {std::pow(10.0, r.value / 20), r.atHz};
                    return;
                }
            }
        }
        c.peak = peakOneMinusZmQ(q);
        c.peakDb = toDb(c.peak.value);
    }

    static void appendReport(RequirementsReport& to, const RequirementsReport& more) {
        for (const RequirementResult& r : more.results) {
            to.worstMarginDb =
                to.results.empty() ? r.marginDb : std::min(to.worstMarginDb, r.marginDb);
            to.allMet = to.allMet && r.met;
            to.results.push_back(r);
        }
    }

    const LoopModel& m_loop;
    const Requirements& m_req;
    Requirements m_bandsOnly, m_globalOnly;
    using Key = std::tuple<int, bool, double, double, double, double>;
    std::map<Key, Candidate> m_seen;
    TuneFree m_free;
    Candidate m_best;
    bool m_haveBest = false;
    int m_evaluations = 0;
};

/// Coordinate search over the free secondary parameters of one family, each solve of alpha
/// local to the last one: steps 1/2, 1/4, 1/8 in each direction, improvements kept.
void refineSecondary(Search& search, Point p) {
    std::vector<double Point::*> coords;
    if (search.free().beta) {
        coords.push_back(&Point::sBeta);
    }
    if (search.free().g) {
        coords.push_back(&Point::sG);
    }
    if (search.free().eta && p.etaOn) {
        coords.push_back(&Point::sEta);
    }
    const double du = (kUHi - kULo) / (kAlphaScan - 1);
    Candidate here = search.evaluate(p);
    for (double step : {0.5, 0.25, 0.125}) {
        for (double Point::*c : coords) {
            for (double dir : {-1.0, 1.0}) {
                Point q = p;
                q.*c = std::clamp(p.*c + dir * step, 0.0, 1.0);
                if (q.*c == p.*c) {
                    continue;
                }
                q = search.solveAlpha(q, std::max(kULo, p.u - du), std::min(kUHi, p.u + du), 3,
                                      kLocalSteps);
                const Candidate cq = search.evaluate(q);
                if (cq.betterThan(here)) {
                    p = q;
                    here = cq;
                }
            }
        }
    }
}

std::vector<Interval> attenuationIntervals(const Requirements& req, double fs) {
    std::vector<Interval> out;
    for (const BandRequirement& b : req.bands) {
        if (b.response == RequirementResponse::OneMinusZmQ) {
            out.push_back({toRad(b.hz - b.widthHz / 2, fs), toRad(b.hz + b.widthHz / 2, fs),
                           b.attenuationDb / kNeperToDb});
        }
    }
    return out;
}

}  // namespace

TuneCertificate bodeCertificate(const Requirements& req, const DesignSpec& spec) {
    TuneCertificate cert;
    const std::vector<Interval> iv = attenuationIntervals(req, spec.fs);
    if (iv.empty()) {
        return cert;
    }
    cert.applies = true;
    // m = 0: F(0) = 1 - g (1 - k)(1 - eta) >= k whatever the tuner chooses (docs/equations.md).
    cert.zeroDelayCredit = spec.m == 0 ? kPi * std::log(1.0 / spec.k0) : 0.0;
    std::vector<double> brk{0.0, kPi};
    for (const Interval& i : iv) {
        brk.push_back(i.lo);
        brk.push_back(i.hi);
    }
    std::sort(brk.begin(), brk.end());
    const double capLo = req.amplificationLoHz ? toRad(*req.amplificationLoHz, spec.fs) : 0.0;
    const double capHi = req.amplificationHiHz ? toRad(*req.amplificationHiHz, spec.fs) : kPi;
    cert.capCoversRemainder = true;
    for (std::size_t k = 0; k + 1 < brk.size(); ++k) {
        const double len = brk[k + 1] - brk[k], mid = 0.5 * (brk[k] + brk[k + 1]);
        double a = -1;  // the strictest demand on this piece; -1: none
        for (const Interval& i : iv) {
            if (i.lo <= mid && mid <= i.hi) {
                a = std::max(a, i.a);
            }
        }
        if (a >= 0) {
            cert.attenuationArea += a * len;
        } else if (len > 0) {
            cert.remainingRad += len;
            cert.capCoversRemainder =
                cert.capCoversRemainder && capLo <= brk[k] && brk[k + 1] <= capHi;
        }
    }
    cert.remainingHz = toHz(cert.remainingRad, spec.fs);
    const double need = cert.attenuationArea - cert.zeroDelayCredit;  // the area R must carry
    if (cert.remainingRad <= 0) {
        // Attenuation demanded everywhere: the integral would be <= -D, below its floor -C.
        cert.proven = need > 0;
        return cert;
    }
    cert.minPeakDb = kNeperToDb * need / cert.remainingRad;
    if (req.maxAmplificationDb) {
        cert.capArea = *req.maxAmplificationDb / kNeperToDb * cert.remainingRad;
        cert.proven = cert.capCoversRemainder && cert.capArea < need;
    }
    return cert;
}

namespace {

/// The project's values as the starting point of a family (eta at 0.5 when it was off).
Point startPoint(const DesignSpec& base, Method m, bool etaOn) {
    Point p;
    p.method = m;
    p.etaOn = etaOn;
    auto unlift = [](double v) {
        return std::clamp((v - kSecondaryFloor) / (1 - kSecondaryFloor), 0.0, 1.0);
    };
    p.sBeta = unlift((base.beta - base.alpha) / (1 - base.alpha));
    p.sG = unlift(base.g);
    p.sEta = unlift(base.eta.value_or(0.5));
    return p;
}

/// The search of every family in a fixed order, sharing one Search (a family then skips the
/// expensive figures of designs that cannot beat an earlier family's best), and the winner's
/// alpha polished at full resolution (the local solves were coarse).
Candidate searchFamilies(Search& search, const std::vector<Point>& starts) {
    for (const Point& start : starts) {
        refineSecondary(search, search.solveAlpha(start, kULo, kUHi, kAlphaScan));
    }
    const TuneFree& f = search.free();
    if (f.beta || f.g || f.eta) {
        const Point p = search.best().point;
        const double du = (kUHi - kULo) / (kAlphaScan - 1);
        search.solveAlpha(p, std::max(kULo, p.u - du / 4), std::min(kUHi, p.u + du / 4), 3);
    }
    return search.best();
}

}  // namespace

TuneResult tune(const LoopModel& loop, const Requirements& req, const TuneFree& free) {
    const DesignSpec& base = loop.q.spec();
    validateRequirements(req, base.fs);
    TuneFree f = free;
    // Fixed zeros (B0 of Y eq. 15) belong to the direct method only.
    f.method = f.method && base.fixedZeros.empty();
    std::vector<Method> methods{base.method};
    if (f.method) {
        methods = {Method::Direct, Method::MultiQ};
    }
    std::vector<bool> etas{base.eta.has_value()};
    if (f.eta) {
        etas = {false, true};
    }
    std::vector<Point> starts;
    for (const Method m : methods) {
        for (const bool etaOn : etas) {
            starts.push_back(startPoint(base, m, etaOn));
        }
    }
    Search search(loop, req, f);
    const Candidate best = searchFamilies(search, starts);
    TuneResult r;
    r.evaluations = search.evaluations();
    r.feasible = best.valid && best.report.allMet;
    r.spec = best.valid ? best.spec : base;
    r.peakAmplificationDb = best.peakDb;
    r.peakAmplificationHz = best.peak.hz;
    r.report = best.report;
    r.certificate = bodeCertificate(req, base);
    return r;
}

}  // namespace waterbed
