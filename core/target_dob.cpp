#include "core/target_dob.h"

#include <algorithm>
#include <utility>

#include "core/errors.h"

namespace waterbed {

int signalFractionLength(const ImplementationSpec& spec) {
    int e = 0;
    const double m =
        std::frexp(spec.signalFullScale.value_or(1.0), &e);  // FS = m 2^e, m in [0.5, 1)
    const int log2Up = m == 0.5 ? e - 1 : e;                 // ceil(log2 FS)
    return spec.wordLength - 1 - log2Up;
}

double fullScaleFor(double peak) {
    const double lo = std::ldexp(1.0, -20), hi = std::ldexp(1.0, 20);
    if (!(peak > 0.0)) {
        return lo;
    }
    int e = 0;
    const double m = std::frexp(2.0 * peak, &e);
    return std::clamp(m == 0.5 ? std::ldexp(1.0, e - 1) : std::ldexp(1.0, e), lo, hi);
}

std::int64_t toSignalCode(double v, int frac, int wordLength) {
    if (!(v == v)) {
        return 0;
    }
    const double s = std::ldexp(v, frac);
    const double lim = std::ldexp(1.0, wordLength - 1);
    if (s >= lim) {
        return (std::int64_t{1} << (wordLength - 1)) - 1;
    }
    if (s <= -lim) {
        return -(std::int64_t{1} << (wordLength - 1));
    }
    // Half away from zero as the exported C's waterbed_dob_from_double does it (no libm there):
    // the same codes from the same doubles, which the bit-exact C test relies on.
    // NOLINTNEXTLINE(bugprone-incorrect-roundings)
    return s >= 0.0 ? static_cast<std::int64_t>(s + 0.5) : -static_cast<std::int64_t>(-s + 0.5);
}

namespace fixedpoint {

std::int64_t addSat(std::int64_t a, std::int64_t b, std::int64_t& saturations) {
    if (b > 0 && a > kAccMax - b) {
        ++saturations;
        return kAccMax;
    }
    if (b < 0 && a < -kAccMax - b) {
        ++saturations;
        return -kAccMax;
    }
    return a + b;
}

std::int64_t shiftRight(std::int64_t a, int n, Rounding r, std::int64_t& saturations) {
    if (n <= 0) {
        return a;
    }
    if (n >= 63) {  // |a| < 2^63: the quotient is 0 or -1 (floor), 0 (half up, |a| <= 2^62)
        return r == Rounding::Floor && a < 0 ? -1 : 0;
    }
    if (r == Rounding::Round) {
        a = addSat(a, std::int64_t{1} << (n - 1), saturations);
    }
    // floor(a / 2^n) without shifting a negative number (implementation-defined in C99).
    return a >= 0 ? a >> n : -((-a - 1) >> n) - 1;
}

std::int64_t shiftLeftSat(std::int64_t a, int k, std::int64_t& saturations) {
    if (k <= 0 || a == 0) {
        return a;
    }
    if (k >= 63 || a > (kAccMax >> k) || a < -(kAccMax >> k)) {
        ++saturations;
        return a > 0 ? kAccMax : -kAccMax;
    }
    return a * (std::int64_t{1} << k);
}

std::int64_t toWord(std::int64_t v, int wordLength, std::int64_t& saturations) {
    const std::int64_t hi = (std::int64_t{1} << (wordLength - 1)) - 1;
    if (v > hi) {
        ++saturations;
        return hi;
    }
    if (v < -hi - 1) {
        ++saturations;
        return -hi - 1;
    }
    return v;
}

}  // namespace fixedpoint

TargetDob::TargetDob(QuantizedFilter q, QuantizedFilter inverse, int delay,
                     const ImplementationSpec& spec)
    : m_spec(spec),
      m_f{std::move(q), std::move(inverse)},
      m_double(m_f[0], m_f[1], delay, spec.structure),
      m_delay(delay) {
    validate(spec);
    if (delay < 0) {
        throw InputError("delay", "the DOB delay m = " + std::to_string(delay) + " is negative");
    }
    m_sigFrac = spec.arithmetic == Arithmetic::Fixed ? signalFractionLength(spec) : 0;
    const std::size_t hist = static_cast<std::size_t>(std::max(delay, 1));
    for (int i = 0; i < 2; ++i) {
        m_si[i].assign(m_f[i].sections.size(), {0, 0, 0, 0});
        m_sf[i].assign(m_f[i].sections.size(), {0.0f, 0.0f, 0.0f, 0.0f});
    }
    m_uHistCode.assign(hist, 0);
    m_uHistF.assign(hist, 0.0f);
}

void TargetDob::setQ(QuantizedFilter q) {
    if (q.sections.size() != m_f[0].sections.size()) {
        m_si[0].assign(q.sections.size(), {0, 0, 0, 0});
        m_sf[0].assign(q.sections.size(), {0.0f, 0.0f, 0.0f, 0.0f});
    }
    m_f[0] = std::move(q);
    m_double.setQ(m_f[0]);
}

double TargetDob::dHat() const {
    switch (m_spec.arithmetic) {
        case Arithmetic::Double:
            return m_double.dHat();
        case Arithmetic::Float32:
            return m_dHatF;
        case Arithmetic::Fixed:
            break;
    }
    return fromSignalCode(m_dHatCode, m_sigFrac);
}

/// One cascade of O Fig. 1 in fixed point (see the file comment for every operation).
std::int64_t TargetDob::cascadeFixed(int which, std::int64_t x) {
    using fixedpoint::addSat;
    using fixedpoint::shiftRight;
    const Rounding rnd = m_spec.rounding;
    const QuantizedFilter& f = m_f[which];
    for (std::size_t k = 0; k < f.sections.size(); ++k) {
        const std::array<std::int64_t, 6>& c = f.sections[k].code;  // b0 b1 b2 a0 a1 a2
        const int n = f.sections[k].fractionLength;
        std::array<std::int64_t, 4>& s = m_si[which][k];
        const std::int64_t one = std::int64_t{1} << n;
        std::int64_t y = 0;
        if (m_spec.structure == SectionStructure::Df1) {
            std::int64_t acc = c[0] * x;
            acc = addSat(acc, c[1] * s[0], m_accSat);
            acc = addSat(acc, c[2] * s[1], m_accSat);
            acc = addSat(acc, -(c[4] * s[2]), m_accSat);
            acc = addSat(acc, -(c[5] * s[3]), m_accSat);
            y = word(shiftRight(acc, n, rnd, m_accSat));
            s = {x, s[0], y, s[2]};
        } else {
            y = word(shiftRight(addSat(c[0] * x, s[0] * one, m_accSat), n, rnd, m_accSat));
            std::int64_t acc = addSat(c[1] * x, -(c[4] * y), m_accSat);
            acc = addSat(acc, s[1] * one, m_accSat);
            s[0] = word(shiftRight(acc, n, rnd, m_accSat));
            s[1] = word(shiftRight(addSat(c[2] * x, -(c[5] * y), m_accSat), n, rnd, m_accSat));
        }
        x = y;
    }
    const std::int64_t p = f.gainCode * x;
    const int sh = f.gainFractionLength;
    return word(sh >= 0 ? shiftRight(p, sh, rnd, m_accSat)
                        : fixedpoint::shiftLeftSat(p, -sh, m_accSat));
}

float TargetDob::cascadeFloat(int which, float x) {
    const QuantizedFilter& f = m_f[which];
    for (std::size_t k = 0; k < f.sections.size(); ++k) {
        const SosRow& rd = f.sections[k].row;  // float-valued already (quantizeRow)
        const float b0 = static_cast<float>(rd[0]), b1 = static_cast<float>(rd[1]),
                    b2 = static_cast<float>(rd[2]), a1 = static_cast<float>(rd[4]),
                    a2 = static_cast<float>(rd[5]);
        std::array<float, 4>& s = m_sf[which][k];
        float y = 0.0f;
        // The exported C's expressions, left to right, each operation rounded to float.
        if (m_spec.structure == SectionStructure::Df1) {
            y = b0 * x + b1 * s[0] + b2 * s[1] - a1 * s[2] - a2 * s[3];
            s = {x, s[0], y, s[2]};
        } else {
            y = b0 * x + s[0];
            s[0] = b1 * x - a1 * y + s[1];
            s[1] = b2 * x - a2 * y;
        }
        x = y;
    }
    return static_cast<float>(f.gain) * x;
}

std::int64_t TargetDob::stepCode(std::int64_t y, std::int64_t uc) {
    const std::int64_t invY = cascadeFixed(1, y);
    const std::size_t m = static_cast<std::size_t>(m_delay);
    const std::int64_t dr =
        m == 0 ? word(invY - word(uc - m_dHatCode)) : word(invY - m_uHistCode[m - 1]);
    m_dHatCode = cascadeFixed(0, dr);
    const std::int64_t u = word(uc - m_dHatCode);
    for (std::size_t i = m_uHistCode.size() - 1; i > 0; --i) {
        m_uHistCode[i] = m_uHistCode[i - 1];
    }
    m_uHistCode[0] = u;
    return u;
}

double TargetDob::step(double y, double uc) {
    switch (m_spec.arithmetic) {
        case Arithmetic::Double:
            return m_double.step(y, uc);
        case Arithmetic::Float32: {
            const float yf = static_cast<float>(y), ucf = static_cast<float>(uc);
            const float invY = cascadeFloat(1, yf);
            const std::size_t m = static_cast<std::size_t>(m_delay);
            const float dr = m == 0 ? invY - (ucf - m_dHatF) : invY - m_uHistF[m - 1];
            m_dHatF = cascadeFloat(0, dr);
            const float u = ucf - m_dHatF;
            for (std::size_t i = m_uHistF.size() - 1; i > 0; --i) {
                m_uHistF[i] = m_uHistF[i - 1];
            }
            m_uHistF[0] = u;
            return u;
        }
        case Arithmetic::Fixed:
            break;
    }
    const int w = m_spec.wordLength;
    return fromSignalCode(stepCode(toSignalCode(y, m_sigFrac, w), toSignalCode(uc, m_sigFrac, w)),
                          m_sigFrac);
}

}  // namespace waterbed
