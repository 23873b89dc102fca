#include "core/quantize.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/decibel.h"
#include "core/errors.h"

namespace waterbed {

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::int64_t toCode(double scaled, Rounding r) {
    return static_cast<std::int64_t>(r == Rounding::Round ? std::round(scaled)
                                                          : std::floor(scaled));
}

bool fitsWord(std::int64_t c, int w) {
    const std::int64_t hi = (std::int64_t{1} << (w - 1)) - 1;
    return c >= -hi - 1 && c <= hi;
}

/// Largest pole radius of 1 + a1 z^-1 + a2 z^-2 (roots of z^2 + a1 z + a2).
double poleRadius(double a1, double a2) {
    const cplx d = std::sqrt(cplx(a1 * a1 - 4.0 * a2, 0.0));
    return std::max(std::abs(0.5 * (-a1 + d)), std::abs(0.5 * (-a1 - d)));
}

/// Codes of b0, b1, b2, a1, a2 at fraction length n; false if one does not fit the word.
bool fixedCodes(const SosRow& r, int n, const ImplementationSpec& s,
                std::array<std::int64_t, 6>& code) {
    for (std::size_t c = 0; c < 6; ++c) {
        code[c] = c == 3 ? std::int64_t{1} << n : toCode(std::ldexp(r[c], n), s.rounding);
        if (c != 3 && !fitsWord(code[c], s.wordLength)) {
            return false;
        }
    }
    return true;
}

QuantizedSection quantizeFixed(const SosRow& r, const ImplementationSpec& s, std::size_t index,
                               const std::string& id) {
    QuantizedSection q;
    if (s.fractionLength) {
        q.fractionLength = *s.fractionLength;
        if (!fixedCodes(r, q.fractionLength, s, q.code)) {
            throw InputError("implementation.fractionLength",
                             "implementation.fractionLength = " + std::to_string(q.fractionLength) +
                                 " cannot hold the coefficients of " + id + " section " +
                                 std::to_string(index) + " in " + std::to_string(s.wordLength) +
                                 " bits: choose a smaller one or leave it automatic");
        }
    } else {
        int n = s.wordLength - 1;
        while (n >= 0 && !fixedCodes(r, n, s, q.code)) {
            --n;
        }
        if (n < 0) {
            throw NumericError(id + " section " + std::to_string(index) +
                               " has a coefficient beyond the range of a " +
                               std::to_string(s.wordLength) + "-bit word");
        }
        q.fractionLength = n;
    }
    for (std::size_t c = 0; c < 6; ++c) {
        q.row[c] = std::ldexp(static_cast<double>(q.code[c]), -q.fractionLength);
    }
    return q;
}

/// The gain as code 2^-n, n as large as the word allows (n may be negative or exceed W - 1).
void quantizeGain(double g, const ImplementationSpec& s, QuantizedFilter& f) {
    if (s.arithmetic == Arithmetic::Double) {
        f.gain = g;
        return;
    }
    if (s.arithmetic == Arithmetic::Float32) {
        f.gain = static_cast<float>(g);
        if (!std::isfinite(f.gain)) {
            throw NumericError(f.id + " gain " + num(g) + " exceeds the float32 range");
        }
        return;
    }
    if (g == 0.0) {
        return;
    }
    int e = 0;
    std::frexp(g, &e);  // |g| in [2^(e-1), 2^e)
    int n = s.wordLength - 1 - e;
    std::int64_t c = toCode(std::ldexp(g, n), s.rounding);
    while (!fitsWord(c, s.wordLength)) {
        --n;
        c = toCode(std::ldexp(g, n), s.rounding);
    }
    f.gainCode = c;
    f.gainFractionLength = n;
    f.gain = std::ldexp(static_cast<double>(c), -n);
}

QuantizedSection quantizeRow(const SosRow& r, const ImplementationSpec& s, std::size_t index,
                             const std::string& id) {
    QuantizedSection q;
    switch (s.arithmetic) {
        case Arithmetic::Double:
            q.row = r;
            break;
        case Arithmetic::Float32:
            for (std::size_t c = 0; c < 6; ++c) {
                q.row[c] = static_cast<float>(r[c]);
            }
            break;
        case Arithmetic::Fixed:
            q = quantizeFixed(r, s, index, id);
            break;
    }
    q.referencePoleRadius = poleRadius(r[4], r[5]);
    q.poleRadius = poleRadius(q.row[4], q.row[5]);
    q.stable = q.poleRadius < 1.0;
    return q;
}

/// Minimum of mag(w) over [lo, hi]: a grid through the centre, then golden sections between the
/// neighbours of the smallest grid value.
template <class F>
double notchSearch(const F& mag, double centre, double half) {
    constexpr int kHalfPoints = 1000;
    double best = centre;
    double bestMag = mag(centre);
    for (int i = -kHalfPoints; i <= kHalfPoints; ++i) {
        const double w = centre + half * i / kHalfPoints;
        const double v = mag(w);
        if (v < bestMag) {
            bestMag = v;
            best = w;
        }
    }
    const double step = half / kHalfPoints;
    double a = best - step, b = best + step;
    const double invPhi = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - invPhi * (b - a), d = a + invPhi * (b - a);
    double fc = mag(c), fd = mag(d);
    for (int it = 0; it < 80 && b - a > 1e-15 * std::max(1.0, std::abs(best)); ++it) {
        if (fc < fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - invPhi * (b - a);
            fc = mag(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + invPhi * (b - a);
            fd = mag(d);
        }
    }
    const double refined = 0.5 * (a + b);
    return mag(refined) <= bestMag ? refined : best;
}

/// Half-width of the notch search window around band i: half the distance to the nearest other
/// band, at most 0.05 rad, inside (0, pi).
double searchHalfWidth(const std::vector<double>& w, std::size_t i) {
    double half = std::min({0.05, 0.999 * w[i], 0.999 * (3.14159265358979323846 - w[i])});
    for (std::size_t j = 0; j < w.size(); ++j) {
        if (j != i) {
            half = std::min(half, 0.5 * std::abs(w[j] - w[i]));
        }
    }
    return half;
}

void sectionWarnings(const ImplementationReport& r, std::vector<std::string>& out) {
    for (const QuantizedFilter& f : r.filters) {
        for (std::size_t k = 0; k < f.sections.size(); ++k) {
            const QuantizedSection& s = f.sections[k];
            if (!s.stable && s.referencePoleRadius < 1.0) {
                out.push_back("implementation " + r.label + ": " + f.id + " section " +
                              std::to_string(k) + " is unstable after quantization (pole radius " +
                              num(s.poleRadius) + ", " + num(s.referencePoleRadius) +
                              " in double)");
            }
        }
    }
}

BandImplementation measureBand(const QDesign& design, const QuantizedFilter& q, std::size_t i,
                               const ImplementationSpec& spec) {
    const double fs = design.spec().fs;
    const int m = design.spec().m;
    const double wi = design.bandsRad()[i];
    const double half = searchHalfWidth(design.bandsRad(), i);
    auto refMag = [&design](double w) { return std::abs(design.oneMinusZmQ(w)); };
    auto qMag = [&q, m](double w) { return std::abs(1.0 - std::polar(1.0, -m * w) * q.evalW(w)); };
    BandImplementation b;
    b.hz = design.spec().bandsHz[i];
    b.referenceNotchHz = toHz(notchSearch(refMag, wi, half), fs);
    b.notchHz = toHz(notchSearch(qMag, wi, half), fs);
    b.shiftHz = b.notchHz - b.referenceNotchHz;
    b.referenceAttenuationDb = toDb(refMag(wi));
    b.attenuationDb = toDb(qMag(wi));
    b.shortOfMargin =
        b.attenuationDb - std::max(b.referenceAttenuationDb, -spec.depthCapDb) > spec.marginDb;
    return b;
}

}  // namespace

void validate(const ImplementationSpec& s) {
    if (s.wordLength != 16 && s.wordLength != 24 && s.wordLength != 32) {
        throw InputError("implementation.wordLength",
                         "implementation.wordLength = " + std::to_string(s.wordLength) +
                             " is not allowed: expected 16, 24 or 32");
    }
    if (s.fractionLength && (*s.fractionLength < 0 || *s.fractionLength > s.wordLength - 1)) {
        throw InputError("implementation.fractionLength",
                         "implementation.fractionLength = " + std::to_string(*s.fractionLength) +
                             " is out of range: allowed 0 .. " + std::to_string(s.wordLength - 1) +
                             " (wordLength - 1)");
    }
    requireRange("implementation.marginDb", s.marginDb, 0.0, 100.0, false, true);
    requireRange("implementation.depthCapDb", s.depthCapDb, 20.0, 300.0, true, true);
    if (s.signalFullScale) {
        requireRange("implementation.signalFullScale", *s.signalFullScale, std::ldexp(1.0, -20),
                     std::ldexp(1.0, 20), true, true);
    }
}

std::string arithmeticLabel(const ImplementationSpec& s) {
    switch (s.arithmetic) {
        case Arithmetic::Double:
            return "double";
        case Arithmetic::Float32:
            return "float32";
        case Arithmetic::Fixed:
            break;
    }
    if (s.fractionLength) {
        return "Q" + std::to_string(s.wordLength - *s.fractionLength) + "." +
               std::to_string(*s.fractionLength);
    }
    return "Q" + std::to_string(s.wordLength) + " auto";
}

ImplementationSpec parseArith(const std::string& text, const ImplementationSpec& base,
                              const std::string& field) {
    ImplementationSpec s = base;
    s.fractionLength.reset();
    if (text == "double" || text == "float32") {
        s.arithmetic = text == "double" ? Arithmetic::Double : Arithmetic::Float32;
        return s;
    }
    s.arithmetic = Arithmetic::Fixed;
    const std::string bad = field + " = '" + text +
                            "' is not allowed: expected double, float32, q15, q23, q31 or qM.N "
                            "with M + N = 16, 24 or 32";
    if (text == "q15" || text == "q23" || text == "q31") {
        s.wordLength = std::stoi(text.substr(1)) + 1;
        return s;
    }
    const std::size_t dot = text.find('.');
    if (text.size() < 4 || (text[0] != 'q' && text[0] != 'Q') || dot == std::string::npos ||
        text.find_first_not_of("0123456789", 1) != dot ||
        text.find_first_not_of("0123456789", dot + 1) != std::string::npos || dot == 1 ||
        dot + 1 == text.size() || text.size() > 8) {
        throw InputError(field, bad);
    }
    const int m = std::atoi(text.substr(1, dot - 1).c_str());
    const int n = std::atoi(text.substr(dot + 1).c_str());
    if (m < 1 || (m + n != 16 && m + n != 24 && m + n != 32)) {
        throw InputError(field, bad);
    }
    s.wordLength = m + n;
    s.fractionLength = n;
    return s;
}

cplx QuantizedFilter::evalX(cplx x) const {
    cplx h = gain;
    for (const QuantizedSection& s : sections) {
        const SosRow& r = s.row;
        h *= divFast(r[0] + x * (r[1] + x * r[2]), 1.0 + x * (r[4] + x * r[5]));
    }
    return h;
}

QuantizedFilter quantizeSos(const Sos& sos, const ImplementationSpec& spec, std::string id) {
    QuantizedFilter f;
    f.id = std::move(id);
    double gain = sos.gain();
    const std::vector<Biquad>& secs = sos.sections();
    for (std::size_t k = 0; k < secs.size(); ++k) {
        const Biquad& s = secs[k];
        if (s.a0 == 0.0) {
            throw NumericError(f.id + " section " + std::to_string(k) + " has a0 = 0");
        }
        const double peak = std::max({std::abs(s.b0), std::abs(s.b1), std::abs(s.b2)});
        const double scale = peak > 0.0 ? peak : 1.0;
        const SosRow r{s.b0 / scale, s.b1 / scale, s.b2 / scale, 1.0, s.a1 / s.a0, s.a2 / s.a0};
        gain *= scale / s.a0;
        f.sections.push_back(quantizeRow(r, spec, k, f.id));
        f.stable = f.stable && f.sections.back().stable;
    }
    if (!std::isfinite(gain)) {
        throw NumericError(f.id + " gain is not finite");
    }
    quantizeGain(gain, spec, f);
    return f;
}

ImplementationReport analyzeImplementation(const QDesign& design,
                                           const std::optional<TransferFunction>& zmPhatInv,
                                           const ImplementationSpec& spec) {
    validate(spec);
    ImplementationReport r;
    r.spec = spec;
    r.label = arithmeticLabel(spec);
    r.filters.push_back(quantizeSos(design.qSos(), spec, "q"));
    r.filters.push_back(quantizeSos(design.oneMinusZmQSos(), spec, "oneMinusZmQ"));
    if (zmPhatInv) {
        r.filters.push_back(
            quantizeSos(Sos::fromTransferFunction(*zmPhatInv), spec, "nominalInverse"));
    }
    for (const QuantizedFilter& f : r.filters) {
        r.stable = r.stable && f.stable;
    }
    for (std::size_t i = 0; i < design.bandsRad().size(); ++i) {
        r.bands.push_back(measureBand(design, r.filters.front(), i, spec));
    }
    sectionWarnings(r, r.warnings);
    for (const BandImplementation& b : r.bands) {
        if (b.shortOfMargin) {
            r.warnings.push_back("implementation " + r.label + ": attenuation at " + num(b.hz) +
                                 " Hz is " + num(b.attenuationDb) + " dB against " +
                                 num(std::max(b.referenceAttenuationDb, -spec.depthCapDb)) +
                                 " dB in double, short by more than " + num(spec.marginDb) + " dB");
        }
    }
    return r;
}

FixedDob::FixedDob(QuantizedFilter q, QuantizedFilter inverse, int delay,
                   SectionStructure structure)
    : m_f{std::move(q), std::move(inverse)}, m_structure(structure), m_delay(delay) {
    for (int i = 0; i < 2; ++i) {
        m_s[i].assign(m_f[i].sections.size(), {0.0, 0.0, 0.0, 0.0});
    }
    m_uHist.assign(static_cast<std::size_t>(std::max(delay, 1)), 0.0);
    m_peaks.assign(m_f[0].sections.size() + m_f[1].sections.size(), 0.0);
}

void FixedDob::setQ(QuantizedFilter q) {
    if (q.sections.size() != m_f[0].sections.size()) {
        m_s[0].assign(q.sections.size(), {0.0, 0.0, 0.0, 0.0});
        m_peaks.assign(q.sections.size() + m_f[1].sections.size(), 0.0);
    }
    m_f[0] = std::move(q);
}

double FixedDob::cascade(int which, double x) {
    const std::size_t offset = which == 0 ? 0 : m_f[0].sections.size();
    const std::vector<QuantizedSection>& secs = m_f[which].sections;
    for (std::size_t k = 0; k < secs.size(); ++k) {
        const SosRow& r = secs[k].row;
        std::array<double, 4>& s = m_s[which][k];
        double y = 0.0;
        if (m_structure == SectionStructure::Df1) {
            y = r[0] * x + r[1] * s[0] + r[2] * s[1] - r[4] * s[2] - r[5] * s[3];
            s = {x, s[0], y, s[2]};
        } else {
            y = r[0] * x + s[0];
            s[0] = r[1] * x - r[4] * y + s[1];
            s[1] = r[2] * x - r[5] * y;
        }
        if (m_inject.filter == which && m_inject.k == k) {
            s[m_structure == SectionStructure::Df1 ? 2 : 0] += m_inject.v;
            m_inject.filter = -1;
        }
        m_peaks[offset + k] =
            std::max({m_peaks[offset + k], std::abs(x), std::abs(y), std::abs(s[0]), std::abs(s[1]),
                      std::abs(s[2]), std::abs(s[3])});
        x = y;
    }
    return m_f[which].gain * x;
}

double FixedDob::step(double y, double uc) {
    if (m_inject.filter == 3) {
        y += m_inject.v;
        m_inject.filter = -1;
    }
    const double invY = cascade(1, y);
    const std::size_t m = static_cast<std::size_t>(m_delay);
    double dr = m == 0 ? invY - (uc - m_dHat) : invY - m_uHist[m - 1];
    if (m_inject.filter == 4) {
        dr += m_inject.v;
        m_inject.filter = -1;
    }
    m_dHat = cascade(0, dr);
    double u = uc - m_dHat;
    if (m_inject.filter == 2) {
        u += m_inject.v;
        m_inject.filter = -1;
    }
    for (std::size_t i = m_uHist.size() - 1; i > 0; --i) {
        m_uHist[i] = m_uHist[i - 1];
    }
    m_uHist[0] = u;
    return u;
}

}  // namespace waterbed
