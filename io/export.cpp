#include "io/export.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "core/errors.h"
#include "core/target_dob.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "io/number_text.h"
#include "io/project_io.h"

namespace waterbed::io {

namespace {

void requireFiniteOutput(double v, const std::string& field) {
    if (!std::isfinite(v)) {
        throw NumericError(field + " is not finite; nothing was exported");
    }
}

/// The shortest text that reads back as the same double, spelled as the JSON export spells it
/// (io/number_text.h; issue 12 item 9: %.17g wrote alpha = 0.99 as 0.98999999999999999).
std::string exact(double v) {
    return shortestDouble(v);
}

/// A C floating literal: exact() plus ".0" where the text would otherwise be an integer.
std::string cDouble(double v) {
    std::string s = exact(v);
    if (s.find_first_of(".eE") == std::string::npos) {
        s += ".0";
    }
    return s;
}

/// A C float literal: the shortest digits that read back as the same float.
std::string cFloat(double v) {
    std::string s = shortestFloat(static_cast<float>(v));
    if (s.find_first_of(".eE") == std::string::npos) {
        s += ".0";
    }
    return s + "f";
}

/// Header text must stay inside its comment: no line breaks, no C comment terminators.
std::string commentSafe(std::string s) {
    for (char& c : s) {
        if (c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    std::string::size_type pos = 0;
    while ((pos = s.find("*/", pos)) != std::string::npos) {
        s.replace(pos, 2, "* /");
    }
    return s;
}

std::string fixedZeroText(const FixedZero& z) {
    std::string kind = nameOf(kFixedZeroKindNames, z.kind);
    switch (z.kind) {
        case FixedZero::Kind::Dc:
        case FixedZero::Kind::Nyquist:
            return kind;
        case FixedZero::Kind::Real:
            return kind + ":" + exact(z.value);
        case FixedZero::Kind::Pair:
            return kind + ":" + exact(z.value) + ":" + exact(z.hz);
    }
    return {};
}

Polynomial trimmed(Polynomial p) {
    p.trim(0.0);
    return p;
}

ExportFilter filterFrom(std::string id, std::string snake, std::string matlab,
                        std::string description, const Sos& sos) {
    return {std::move(id),
            std::move(snake),
            std::move(matlab),
            std::move(description),
            trimmed(sos.numerator()),
            trimmed(sos.denominator()),
            sos.rows(),
            std::nullopt};
}

void checkBundle(const ExportBundle& b) {
    for (const ExportFilter& f : b.filters) {
        for (std::size_t i = 0; i < f.num.size(); ++i) {
            requireFiniteOutput(f.num[i], f.id + ".num[" + std::to_string(i) + "]");
        }
        for (std::size_t i = 0; i < f.den.size(); ++i) {
            requireFiniteOutput(f.den[i], f.id + ".den[" + std::to_string(i) + "]");
        }
        for (std::size_t r = 0; r < f.sos.size(); ++r) {
            for (std::size_t c = 0; c < 6; ++c) {
                requireFiniteOutput(f.sos[r][c], f.id + ".sos[" + std::to_string(r) + "][" +
                                                     std::to_string(c) + "]");
            }
        }
    }
}

// ---- JSON -----------------------------------------------------------------------------------

QJsonArray jsonArray(const Polynomial& p) {
    QJsonArray a;
    for (double c : p.coeffs()) {
        a.append(c);
    }
    return a;
}

QByteArray renderJson(const ExportBundle& b) {
    QJsonObject root;
    root["format"] = "waterbed-export";
    root["version"] = 1;
    root["generator"] = QStringLiteral("waterbed " WATERBED_VERSION);
    root["project"] = utf8String(b.projectName);
    root["convention"] =
        "polynomials in z^-1, ascending powers; sos rows [b0, b1, b2, a0, a1, a2] with a0 = 1 "
        "and the gain folded into the first row";
    root["design"] = designToJson(b.spec);
    QJsonObject params;
    for (const auto& [k, v] : b.parameters) {
        params[QString::fromStdString(k)] = QString::fromStdString(v);
    }
    root["parameters"] = params;
    QJsonObject filters;
    for (const ExportFilter& f : b.filters) {
        QJsonObject o;
        o["description"] = utf8String(f.description);
        o["num"] = jsonArray(f.num);
        o["den"] = jsonArray(f.den);
        QJsonArray rows;
        for (const SosRow& r : f.sos) {
            rows.append(QJsonArray{r[0], r[1], r[2], r[3], r[4], r[5]});
        }
        o["sos"] = rows;
        filters[QString::fromStdString(f.id)] = o;
    }
    root["filters"] = filters;
    QJsonArray warnings;
    for (const std::string& w : b.warnings) {
        warnings.append(QString::fromStdString(w));
    }
    root["warnings"] = warnings;
    // The shortest digits that read back as the same double (tests/io/export_test.cpp compares
    // bit for bit), numeric arrays on one line (io/json_text.h).
    return jsonText(root);
}

// ---- text formats ---------------------------------------------------------------------------

/// The header comment shared by the text formats, each line prefixed by `lead`.
std::string headerComment(const ExportBundle& b, const std::string& lead) {
    std::string s;
    s += lead + "Waterbed coefficient export (waterbed " WATERBED_VERSION ")\n";
    s += lead + "Convention: polynomials in z^-1, ascending powers (p[0] + p[1] z^-1 + ...);\n";
    s += lead + "SOS rows [b0, b1, b2, a0, a1, a2], a0 = 1, gain folded into the first row.\n";
    for (const auto& [k, v] : b.parameters) {
        s += lead + commentSafe(k) + " = " + commentSafe(v) + "\n";
    }
    for (const ExportFilter& f : b.filters) {
        s += lead + f.id + ": " + commentSafe(f.description) + "\n";
    }
    for (const std::string& w : b.warnings) {
        s += lead + "warning: " + commentSafe(w) + "\n";
    }
    return s;
}

std::string joinNumbers(const std::vector<double>& v, const char* sep) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) {
        s += (i ? sep : "") + exact(v[i]);
    }
    return s;
}

std::string joinRow(const SosRow& r, const char* sep) {
    return joinNumbers(std::vector<double>(r.begin(), r.end()), sep);
}

QByteArray renderCsv(const ExportBundle& b) {
    // Tidy (long) layout: one value per line, so polynomials of any length and SOS matrices
    // share one table with a fixed header.
    std::string s = headerComment(b, "# ");
    s += "filter,kind,row,col,value\n";
    for (const ExportFilter& f : b.filters) {
        for (std::size_t i = 0; i < f.num.size(); ++i) {
            s += f.id + ",num,0," + std::to_string(i) + "," + exact(f.num[i]) + "\n";
        }
        for (std::size_t i = 0; i < f.den.size(); ++i) {
            s += f.id + ",den,0," + std::to_string(i) + "," + exact(f.den[i]) + "\n";
        }
        for (std::size_t r = 0; r < f.sos.size(); ++r) {
            for (std::size_t c = 0; c < 6; ++c) {
                s += f.id + ",sos," + std::to_string(r) + "," + std::to_string(c) + "," +
                     exact(f.sos[r][c]) + "\n";
            }
        }
    }
    return QByteArray::fromStdString(s);
}

QByteArray renderMatlab(const ExportBundle& b) {
    std::string s = headerComment(b, "% ");
    s += "\nif exist('OCTAVE_VERSION', 'builtin')\n"
         "  pkg load control  % tf and filt come from Octave's control package\n"
         "end\n\n";
    s += "Ts = " + exact(1.0 / b.spec.fs) + ";  % sample time, s (fs = " + exact(b.spec.fs) +
         " Hz)\n";
    for (const ExportFilter& f : b.filters) {
        const std::string& n = f.matlabName;
        s += "\n% " + commentSafe(f.description) + "\n";
        s += n + "_num = [" + joinNumbers(f.num.coeffs(), ", ") + "];  % ascending in z^-1\n";
        s += n + "_den = [" + joinNumbers(f.den.coeffs(), ", ") + "];\n";
        s += n + "_sos = [\n";
        for (const SosRow& r : f.sos) {
            s += "  " + joinRow(r, ", ") + ";\n";
        }
        s += "];  % rows [b0 b1 b2 a0 a1 a2], for sosfilt / sos2tf\n";
        // filt takes ascending powers of z^-1 directly; tf(num, den, Ts) reads descending powers
        // of z, which is the same list once both are padded to equal length.
        s += n + " = filt(" + n + "_num, " + n + "_den, Ts);\n";
        s += "n_ = max(numel(" + n + "_num), numel(" + n + "_den));\n";
        s += n + "_tf = tf([" + n + "_num, zeros(1, n_ - numel(" + n + "_num))], [" + n +
             "_den, zeros(1, n_ - numel(" + n + "_den))], Ts);\n";
    }
    s += "clear n_\n";
    return QByteArray::fromStdString(s);
}

const ExportFilter* findFilter(const ExportBundle& b, const std::string& id) {
    for (const ExportFilter& f : b.filters) {
        if (f.id == id) {
            return &f;
        }
    }
    return nullptr;
}

/// The DOB step in Python (issue 17), for a quantized double or float32 bundle: the filters as
/// realised (sections with a0 = 1 and a separate output gain, as the C step runs them) and a
/// class doing one step per call in the dtype it is given, every operation in that dtype.
constexpr const char* kPythonDobStep = R"PY(

class Dob:
    """One step of the fixed DOB of O Fig. 1 / 7 per call, as the exported C step runs it:
    d_r = z^-m Phat^-1 y - z^-m u, d_hat = Q d_r, u = u_c - d_hat (for m = 0:
    d_r = Phat^-1 y - (u_c - d_hat(k-1))). Each filter is its cascade of sections
    [b0, b1, b2, 1, a1, a2] in direct form II transposed (direct form I if dob_df1), then its
    output gain. dtype=np.float32 runs every operation in single precision, as on the target."""

    def __init__(self, dtype=np.float64):
        self.t = dtype
        self.q_sec = q_sections.astype(dtype)
        self.inv_sec = zm_phat_inv_sections.astype(dtype)
        self.q_g = dtype(q_gain)
        self.inv_g = dtype(zm_phat_inv_gain)
        self.q_st = np.zeros((len(self.q_sec), 4), dtype=dtype)
        self.inv_st = np.zeros((len(self.inv_sec), 4), dtype=dtype)
        self.u_hist = [dtype(0)] * max(dob_delay, 1)
        self.dhat = dtype(0)

    def _cascade(self, sec, st, g, x):
        for i in range(len(sec)):
            b0, b1, b2, _, a1, a2 = sec[i]
            s = st[i]
            if dob_df1:
                y = b0 * x + b1 * s[0] + b2 * s[1] - a1 * s[2] - a2 * s[3]
                s[1] = s[0]
                s[0] = x
                s[3] = s[2]
                s[2] = y
            else:
                y = b0 * x + s[0]
                s[0] = b1 * x - a1 * y + s[1]
                s[1] = b2 * x - a2 * y
            x = y
        return g * x

    def step(self, y, uc):
        """y: the measured output, uc: the baseline controller's output; returns u."""
        y, uc = self.t(y), self.t(uc)
        inv_y = self._cascade(self.inv_sec, self.inv_st, self.inv_g, y)
        if dob_delay == 0:
            dr = inv_y - (uc - self.dhat)
        else:
            dr = inv_y - self.u_hist[-1]
        self.dhat = self._cascade(self.q_sec, self.q_st, self.q_g, dr)
        u = uc - self.dhat
        self.u_hist = [u] + self.u_hist[:-1]
        return u
)PY";

std::string pythonDobStep(const ExportBundle& b) {
    const ExportFilter* q = findFilter(b, "q");
    const ExportFilter* inv = findFilter(b, "nominalInverse");
    if (!b.implementation || b.implementation->arithmetic == Arithmetic::Fixed || !q || !inv ||
        !q->quantized || !inv->quantized) {
        return {};
    }
    std::string s = "\n# The DOB's filters as realised in " + arithmeticLabel(*b.implementation) +
                    " (the C step's form): gain * prod(sections),\n# rows [b0, b1, b2, 1, a1, "
                    "a2] with the gain NOT folded in; run the sections in this order.\n";
    for (const ExportFilter* f : {q, inv}) {
        s += f->snakeName + "_sections = np.array([\n";
        for (const QuantizedSection& sec : f->quantized->sections) {
            s += "    [" + joinRow(sec.row, ", ") + "],\n";
        }
        if (f->quantized->sections.empty()) {
            s += "    [1.0, 0.0, 0.0, 1.0, 0.0, 0.0],\n";
        }
        s += "], dtype=float)\n";
        s += f->snakeName + "_gain = " + exact(f->quantized->gain) + "\n";
    }
    s += "dob_delay = " + std::to_string(b.dobDelay) + "  # m of d_r = z^-m Phat^-1 y - z^-m u\n";
    s += std::string("dob_df1 = ") +
         (b.implementation->structure == SectionStructure::Df1 ? "True" : "False") +
         "  # sections in direct form I (else II transposed)\n";
    return s + kPythonDobStep;
}

QByteArray renderPython(const ExportBundle& b) {
    std::string s = headerComment(b, "# ");
    s += "\nimport numpy as np\n\n";
    s += "fs = " + exact(b.spec.fs) + "  # sample rate, Hz\n";
    s += "Ts = " + exact(1.0 / b.spec.fs) + "  # sample time, s\n";
    for (const ExportFilter& f : b.filters) {
        const std::string& n = f.snakeName;
        s += "\n# " + commentSafe(f.description) + "\n";
        s += n + "_num = np.array([" + joinNumbers(f.num.coeffs(), ", ") + "], dtype=float)\n";
        s += n + "_den = np.array([" + joinNumbers(f.den.coeffs(), ", ") + "], dtype=float)\n";
        s += n + "_sos = np.array([\n";
        for (const SosRow& r : f.sos) {
            s += "    [" + joinRow(r, ", ") + "],\n";
        }
        s += "], dtype=float)\n";
    }
    s += "\n# Q in SciPy layout: scipy.signal.sosfilt(sos, x), scipy.signal.sosfreqz(sos, fs=fs)\n";
    s += "sos = q_sos\n";
    s += pythonDobStep(b);
    return QByteArray::fromStdString(s);
}

/// One realised filter as `static const T name_sec[N][5]` ({b0, b1, b2, a1, a2}) and its gain.
std::string cDobFilter(const QuantizedFilter& q, const std::string& name, bool isFloat) {
    const auto lit = [isFloat](double v) { return isFloat ? cFloat(v) : cDouble(v); };
    const char* t = isFloat ? "float" : "double";
    std::string s = "#define " + name + "_SECTIONS " +
                    std::to_string(std::max<std::size_t>(q.sections.size(), 1)) + "\n";
    s += std::string("static const ") + t + " " + name + "_sec[" +
         std::to_string(std::max<std::size_t>(q.sections.size(), 1)) + "][5] = {\n";
    for (const QuantizedSection& sec : q.sections) {
        s += "    {" + lit(sec.row[0]) + ", " + lit(sec.row[1]) + ", " + lit(sec.row[2]) + ", " +
             lit(sec.row[4]) + ", " + lit(sec.row[5]) + "},\n";
    }
    if (q.sections.empty()) {
        s += "    {" + lit(1.0) + ", " + lit(0.0) + ", " + lit(0.0) + ", " + lit(0.0) + ", " +
             lit(0.0) + "},\n";
    }
    s += "};\n";
    s += std::string("static const ") + t + " " + name + "_gain = " + lit(q.gain) + ";\n";
    return s;
}

/// Fixed point: every filter's stored integers, per-section fraction lengths and output gain.
std::string cFixedCoefficients(const ExportBundle& b) {
    if (!b.implementation || b.implementation->arithmetic != Arithmetic::Fixed) {
        return {};
    }
    const int w = b.implementation->wordLength;
    const std::string t = w == 16 ? "int16_t" : "int32_t";
    std::string s = "\n/* ---- " + arithmeticLabel(*b.implementation) + " fixed point (" +
                    std::to_string(w) + "-bit words in " + t +
                    ") ----\n"
                    " * Section i of a filter: {b0, b1, b2, a1, a2} = code[i][.] * 2^-frac[i] "
                    "(Q(W - frac).frac, a0 = 2^frac[i]\n"
                    " * implicit): products are accumulated in 64 bits and shifted right by "
                    "frac[i]. The filter's output\n"
                    " * gain is gain_code * 2^-gain_shift (gain_shift may be negative: a left "
                    "shift). */\n";
    for (const ExportFilter& f : b.filters) {
        if (!f.quantized) {
            continue;
        }
        const QuantizedFilter& q = *f.quantized;
        const std::string base = "waterbed_" + f.snakeName;
        const std::string n = std::to_string(std::max<std::size_t>(q.sections.size(), 1));
        s += "static const " + t + " " + base + "_code[" + n + "][5] = {\n";
        std::string fracs;
        for (const QuantizedSection& sec : q.sections) {
            s += "    {" + std::to_string(sec.code[0]) + ", " + std::to_string(sec.code[1]) + ", " +
                 std::to_string(sec.code[2]) + ", " + std::to_string(sec.code[4]) + ", " +
                 std::to_string(sec.code[5]) + "},\n";
            fracs += (fracs.empty() ? "" : ", ") + std::to_string(sec.fractionLength);
        }
        if (q.sections.empty()) {
            s += "    {1, 0, 0, 0, 0},\n";
            fracs = "0";
        }
        s += "};\n";
        s += "static const int " + base + "_frac[" + n + "] = {" + fracs + "};\n";
        s +=
            "static const " + t + " " + base + "_gain_code = " + std::to_string(q.gainCode) + ";\n";
        s += "static const int " + base + "_gain_shift = " + std::to_string(q.gainFractionLength) +
             ";\n";
    }
    return s;
}

/// The DOB step in C with `T` for the arithmetic's type (replaced by cDobStep).
constexpr const char* kDobStepTemplate = R"(
typedef struct {
    T q[waterbed_dob_q_SECTIONS][4];
    T inv[waterbed_dob_inv_SECTIONS][4];
    T u_hist[WATERBED_DOB_DELAY > 0 ? WATERBED_DOB_DELAY : 1];
    T dhat;
} waterbed_dob_state;

static inline void waterbed_dob_init(waterbed_dob_state *s)
{
    size_t i;
    for (i = 0; i < waterbed_dob_q_SECTIONS; ++i) {
        s->q[i][0] = s->q[i][1] = s->q[i][2] = s->q[i][3] = (T)0;
    }
    for (i = 0; i < waterbed_dob_inv_SECTIONS; ++i) {
        s->inv[i][0] = s->inv[i][1] = s->inv[i][2] = s->inv[i][3] = (T)0;
    }
    for (i = 0; i < (WATERBED_DOB_DELAY > 0 ? WATERBED_DOB_DELAY : 1); ++i) {
        s->u_hist[i] = (T)0;
    }
    s->dhat = (T)0;
}

/* WATERBED_DOB_DF1 1: direct form I (st = x(k-1), x(k-2), y(k-1), y(k-2)); else direct form II
 * transposed (st[0], st[1]). */
static inline T waterbed_dob_cascade(const T sec[][5], size_t n, T gain, T st[][4], T x)
{
    size_t i;
    for (i = 0; i < n; ++i) {
#if WATERBED_DOB_DF1
        const T y = sec[i][0] * x + sec[i][1] * st[i][0] + sec[i][2] * st[i][1] -
                    sec[i][3] * st[i][2] - sec[i][4] * st[i][3];
        st[i][1] = st[i][0];
        st[i][0] = x;
        st[i][3] = st[i][2];
        st[i][2] = y;
#else
        const T y = sec[i][0] * x + st[i][0];
        st[i][0] = sec[i][1] * x - sec[i][3] * y + st[i][1];
        st[i][1] = sec[i][2] * x - sec[i][4] * y;
#endif
        x = y;
    }
    return gain * x;
}

/* One sample: y the measured output, uc the baseline controller's output. Returns the plant
 * input u = uc - d_hat; s->dhat holds d_hat. */
static inline T waterbed_dob_step(waterbed_dob_state *s, T y, T uc)
{
    const T inv_y = waterbed_dob_cascade(waterbed_dob_inv_sec, waterbed_dob_inv_SECTIONS,
                                         waterbed_dob_inv_gain, s->inv, y);
    T dr, u;
    size_t i;
    if (WATERBED_DOB_DELAY == 0) {
        dr = inv_y - (uc - s->dhat);
    } else {
        dr = inv_y - s->u_hist[(WATERBED_DOB_DELAY > 0 ? WATERBED_DOB_DELAY : 1) - 1];
    }
    s->dhat = waterbed_dob_cascade(waterbed_dob_q_sec, waterbed_dob_q_SECTIONS,
                                   waterbed_dob_q_gain, s->q, dr);
    u = uc - s->dhat;
    for (i = (WATERBED_DOB_DELAY > 0 ? WATERBED_DOB_DELAY : 1) - 1; i > 0; --i) {
        s->u_hist[i] = s->u_hist[i - 1];
    }
    s->u_hist[0] = u;
    return u;
}
)";

/// The fixed-point DOB step in C: exactly the operations of core/target_dob.h (TargetDob), in
/// the same order; waterbed_dob_code is the type of the coefficient codes.
constexpr const char* kDobStepFixed = R"(
#define WATERBED_DOB_HIST (WATERBED_DOB_DELAY > 0 ? WATERBED_DOB_DELAY : 1)
#define WATERBED_DOB_ACC_MAX INT64_MAX

typedef struct {
    waterbed_dob_word q[WATERBED_Q_SECTIONS][4];
    waterbed_dob_word inv[WATERBED_ZM_PHAT_INV_SECTIONS][4];
    waterbed_dob_word u_hist[WATERBED_DOB_HIST];
    waterbed_dob_word dhat;
    uint32_t word_saturations; /* stores into a word that saturated (wraps after 2^32) */
    uint32_t acc_saturations;  /* 64-bit accumulator additions that saturated */
} waterbed_dob_state;

static inline void waterbed_dob_init(waterbed_dob_state *s)
{
    size_t i, j;
    for (i = 0; i < WATERBED_Q_SECTIONS; ++i) {
        for (j = 0; j < 4; ++j) {
            s->q[i][j] = 0;
        }
    }
    for (i = 0; i < WATERBED_ZM_PHAT_INV_SECTIONS; ++i) {
        for (j = 0; j < 4; ++j) {
            s->inv[i][j] = 0;
        }
    }
    for (i = 0; i < WATERBED_DOB_HIST; ++i) {
        s->u_hist[i] = 0;
    }
    s->dhat = 0;
    s->word_saturations = 0;
    s->acc_saturations = 0;
}

/* a + b, saturated to +-(2^63 - 1). */
static inline int64_t waterbed_dob_add(int64_t a, int64_t b, waterbed_dob_state *s)
{
    if (b > 0 && a > WATERBED_DOB_ACC_MAX - b) {
        ++s->acc_saturations;
        return WATERBED_DOB_ACC_MAX;
    }
    if (b < 0 && a < -WATERBED_DOB_ACC_MAX - b) {
        ++s->acc_saturations;
        return -WATERBED_DOB_ACC_MAX;
    }
    return a + b;
}

/* a / 2^n rounded half up (WATERBED_DOB_ROUND 1) or floored; no right shift of a negative
 * number (implementation-defined in C99). */
static inline int64_t waterbed_dob_shr(int64_t a, int n, waterbed_dob_state *s)
{
    if (n <= 0) {
        return a;
    }
    if (n >= 63) {
        return (!WATERBED_DOB_ROUND && a < 0) ? -1 : 0;
    }
#if WATERBED_DOB_ROUND
    a = waterbed_dob_add(a, (int64_t)1 << (n - 1), s);
#else
    (void)s;
#endif
    return a >= 0 ? a >> n : -((-a - 1) >> n) - 1;
}

/* a * 2^k, saturated to +-(2^63 - 1). */
static inline int64_t waterbed_dob_shl(int64_t a, int k, waterbed_dob_state *s)
{
    if (k <= 0 || a == 0) {
        return a;
    }
    if (k >= 63 || a > (WATERBED_DOB_ACC_MAX >> k) || a < -(WATERBED_DOB_ACC_MAX >> k)) {
        ++s->acc_saturations;
        return a > 0 ? WATERBED_DOB_ACC_MAX : -WATERBED_DOB_ACC_MAX;
    }
    return a * ((int64_t)1 << k);
}

/* v saturated to a WATERBED_DOB_WORD_BITS-bit word: no wrap-around. */
static inline waterbed_dob_word waterbed_dob_sat(int64_t v, waterbed_dob_state *s)
{
    const int64_t hi = ((int64_t)1 << (WATERBED_DOB_WORD_BITS - 1)) - 1;
    if (v > hi) {
        ++s->word_saturations;
        return (waterbed_dob_word)hi;
    }
    if (v < -hi - 1) {
        ++s->word_saturations;
        return (waterbed_dob_word)(-hi - 1);
    }
    return (waterbed_dob_word)v;
}

/* Host glue (not needed on the target): a value as a signal code, v 2^S rounded half away from
 * zero and saturated, and back. */
static inline waterbed_dob_word waterbed_dob_from_double(double v)
{
    const double x = v * WATERBED_DOB_SIGNAL_SCALE;
    const double lim = WATERBED_DOB_WORD_LIMIT;
    if (!(v == v)) {
        return 0;
    }
    if (x >= lim) {
        return (waterbed_dob_word)(((int64_t)1 << (WATERBED_DOB_WORD_BITS - 1)) - 1);
    }
    if (x <= -lim) {
        return (waterbed_dob_word)(-((int64_t)1 << (WATERBED_DOB_WORD_BITS - 1)));
    }
    return (waterbed_dob_word)(x >= 0.0 ? (int64_t)(x + 0.5) : -(int64_t)(-x + 0.5));
}

static inline double waterbed_dob_to_double(waterbed_dob_word c)
{
    return (double)c / WATERBED_DOB_SIGNAL_SCALE;
}

/* One cascade: sections {b0, b1, b2, a1, a2} = code * 2^-frac, products in 64 bits, states in
 * words (DF2T: st[0], st[1]; DF1: x(k-1), x(k-2), y(k-1), y(k-2)), then the output gain. */
static inline waterbed_dob_word waterbed_dob_cascade(const waterbed_dob_code code[][5],
                                                     const int frac[], size_t n,
                                                     waterbed_dob_code gain_code, int gain_shift,
                                                     waterbed_dob_word st[][4],
                                                     waterbed_dob_word x, waterbed_dob_state *s)
{
    size_t i;
    int64_t p;
    for (i = 0; i < n; ++i) {
        const int f = frac[i];
        waterbed_dob_word y;
#if WATERBED_DOB_DF1
        int64_t acc = (int64_t)code[i][0] * x;
        acc = waterbed_dob_add(acc, (int64_t)code[i][1] * st[i][0], s);
        acc = waterbed_dob_add(acc, (int64_t)code[i][2] * st[i][1], s);
        acc = waterbed_dob_add(acc, -((int64_t)code[i][3] * st[i][2]), s);
        acc = waterbed_dob_add(acc, -((int64_t)code[i][4] * st[i][3]), s);
        y = waterbed_dob_sat(waterbed_dob_shr(acc, f, s), s);
        st[i][1] = st[i][0];
        st[i][0] = x;
        st[i][3] = st[i][2];
        st[i][2] = y;
#else
        const int64_t one = (int64_t)1 << f;
        int64_t acc;
        y = waterbed_dob_sat(
            waterbed_dob_shr(waterbed_dob_add((int64_t)code[i][0] * x, (int64_t)st[i][0] * one, s),
                             f, s),
            s);
        acc = waterbed_dob_add((int64_t)code[i][1] * x, -((int64_t)code[i][3] * y), s);
        acc = waterbed_dob_add(acc, (int64_t)st[i][1] * one, s);
        st[i][0] = waterbed_dob_sat(waterbed_dob_shr(acc, f, s), s);
        st[i][1] = waterbed_dob_sat(
            waterbed_dob_shr(
                waterbed_dob_add((int64_t)code[i][2] * x, -((int64_t)code[i][4] * y), s), f, s),
            s);
#endif
        x = y;
    }
    p = (int64_t)gain_code * x;
    return waterbed_dob_sat(gain_shift >= 0 ? waterbed_dob_shr(p, gain_shift, s)
                                            : waterbed_dob_shl(p, -gain_shift, s),
                            s);
}

/* One sample on signal codes: y the measured output, uc the baseline controller's output.
 * Returns the plant input u = uc - d_hat; s->dhat holds d_hat. */
static inline waterbed_dob_word waterbed_dob_step(waterbed_dob_state *s, waterbed_dob_word y,
                                                  waterbed_dob_word uc)
{
    const waterbed_dob_word inv_y = waterbed_dob_cascade(
        waterbed_zm_phat_inv_code, waterbed_zm_phat_inv_frac, WATERBED_ZM_PHAT_INV_SECTIONS,
        waterbed_zm_phat_inv_gain_code, waterbed_zm_phat_inv_gain_shift, s->inv, y, s);
    waterbed_dob_word dr, u;
    size_t i;
#if WATERBED_DOB_DELAY == 0
    dr = waterbed_dob_sat((int64_t)inv_y - waterbed_dob_sat((int64_t)uc - s->dhat, s), s);
#else
    dr = waterbed_dob_sat((int64_t)inv_y - s->u_hist[WATERBED_DOB_HIST - 1], s);
#endif
    s->dhat = waterbed_dob_cascade(waterbed_q_code, waterbed_q_frac, WATERBED_Q_SECTIONS,
                                   waterbed_q_gain_code, waterbed_q_gain_shift, s->q, dr, s);
    u = waterbed_dob_sat((int64_t)uc - s->dhat, s);
    for (i = WATERBED_DOB_HIST - 1; i > 0; --i) {
        s->u_hist[i] = s->u_hist[i - 1];
    }
    s->u_hist[0] = u;
    return u;
}
)";

/// The fixed-point reference step (after cFixedCoefficients, whose arrays it uses).
std::string cDobStepFixed(const ExportBundle& b) {
    const ExportFilter* q = findFilter(b, "q");
    const ExportFilter* inv = findFilter(b, "nominalInverse");
    if (!b.implementation || b.implementation->arithmetic != Arithmetic::Fixed || !q || !inv ||
        !q->quantized || !inv->quantized) {
        return {};
    }
    const ImplementationSpec& spec = *b.implementation;
    const int w = spec.wordLength;
    const int sf = signalFractionLength(spec);
    const std::string word = w == 16 ? "int16_t" : "int32_t";
    std::string s =
        "\n/* ---- Reference implementation of one DOB step (O Fig. 1 / 7), " +
        arithmeticLabel(spec) +
        " fixed point ----\n"
        " * d_r = z^-m Phat^-1 y - z^-m u, d_hat = Q d_r, u = u_c - d_hat (for m = 0: d_r = "
        "Phat^-1 y - (u_c - d_hat(k-1))).\n"
        " * Signals and states: " +
        std::to_string(w) + "-bit words v = code * 2^-WATERBED_DOB_SIGNAL_FRAC (|v| < " +
        exact(std::ldexp(1.0, w - 1 - sf)) + ", implementation.signalFullScale = " +
        (spec.signalFullScale ? exact(*spec.signalFullScale) : std::string("1 (not set)")) +
        ").\n"
        " * Products code * signal in int64_t, accumulator additions saturate at +-(2^63 - 1), "
        "a right shift by frac\n"
        " * rounds (" +
        (spec.rounding == Rounding::Round ? std::string("half up") : std::string("floor")) +
        "), every store into a word saturates. State in a struct, no allocation, no libm.\n"
        " * Bit-exact with Waterbed's core engine (core/target_dob.h). */\n";
    s += "#define WATERBED_DOB_DELAY " + std::to_string(b.dobDelay) + "\n";
    s += std::string("#define WATERBED_DOB_DF1 ") +
         (spec.structure == SectionStructure::Df1 ? "1" : "0") + "\n";
    s += "#define WATERBED_DOB_WORD_BITS " + std::to_string(w) + "\n";
    s += "#define WATERBED_DOB_SIGNAL_FRAC " + std::to_string(sf) + "\n";
    s += "#define WATERBED_DOB_SIGNAL_SCALE " + cDouble(std::ldexp(1.0, sf)) +
         " /* 2^WATERBED_DOB_SIGNAL_FRAC */\n";
    s += "#define WATERBED_DOB_WORD_LIMIT " + cDouble(std::ldexp(1.0, w - 1)) +
         " /* 2^(WATERBED_DOB_WORD_BITS - 1) */\n";
    s += std::string("#define WATERBED_DOB_ROUND ") +
         (spec.rounding == Rounding::Round ? "1" : "0") + "\n";
    s += "typedef " + word + " waterbed_dob_word;\n";
    s += "typedef " + word + " waterbed_dob_code;\n";
    return s + kDobStepFixed;
}

/// The reference implementation of one DOB step (O Fig. 1 / 7) in double or float.
std::string cDobStep(const ExportBundle& b) {
    const ExportFilter* q = findFilter(b, "q");
    const ExportFilter* inv = findFilter(b, "nominalInverse");
    if (!b.implementation || b.implementation->arithmetic == Arithmetic::Fixed || !q || !inv ||
        !q->quantized || !inv->quantized) {
        return {};
    }
    const bool isFloat = b.implementation->arithmetic == Arithmetic::Float32;
    std::string t = isFloat ? "float" : "double";
    std::string s = "\n/* ---- Reference implementation of one DOB step (O Fig. 1 / 7), in " + t +
                    " ----\n"
                    " * d_r = z^-m Phat^-1 y - z^-m u, d_hat = Q d_r, u = u_c - d_hat (for m = 0: "
                    "d_r = Phat^-1 y - (u_c - d_hat(k-1))).\n"
                    " * Each filter is a cascade of direct form II transposed sections {b0, b1, "
                    "b2, a1, a2} (a0 = 1)\n"
                    " * followed by its output gain. State in a struct, no allocation, no libm. "
                    "*/\n";
    s += "#define WATERBED_DOB_DELAY " + std::to_string(b.dobDelay) + "\n";
    s += std::string("#define WATERBED_DOB_DF1 ") +
         (b.implementation->structure == SectionStructure::Df1 ? "1" : "0") + "\n";
    s += cDobFilter(*q->quantized, "waterbed_dob_q", isFloat);
    s += cDobFilter(*inv->quantized, "waterbed_dob_inv", isFloat);
    const std::string body = kDobStepTemplate;
    std::string out;
    for (std::size_t i = 0; i < body.size(); ++i) {
        if (body[i] == 'T' && (i == 0 || !std::isalnum(static_cast<unsigned char>(body[i - 1]))) &&
            (i + 1 == body.size() || !std::isalnum(static_cast<unsigned char>(body[i + 1])))) {
            out += t;
        } else {
            out += body[i];
        }
    }
    return s + out;
}

QByteArray renderC(const ExportBundle& b) {
    std::string s = "/*\n" + headerComment(b, " * ") + " */\n";
    s += "#ifndef WATERBED_EXPORT_H\n#define WATERBED_EXPORT_H\n\n#include <stddef.h>\n#include "
         "<stdint.h>\n\n";
    s += "static const double waterbed_fs = " + cDouble(b.spec.fs) + ";\n";
    for (const ExportFilter& f : b.filters) {
        const std::string base = "waterbed_" + f.snakeName;
        const std::string n = std::to_string(f.sos.size());
        s += "\n/* " + commentSafe(f.description) + " */\n";
        s += "#define " + std::string("WATERBED_") +
             [&] {
                 std::string up = f.snakeName;
                 for (char& c : up) {
                     c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                 }
                 return up;
             }() +
             "_SECTIONS " + n + "\n";
        s += "static const double " + base + "_sos[" + n + "][6] = {\n";
        for (const SosRow& r : f.sos) {
            s += "    {";
            for (std::size_t c = 0; c < 6; ++c) {
                s += (c ? ", " : "") + cDouble(r[c]);
            }
            s += "},\n";
        }
        s += "};\n";
        bool fitsFloat = true;
        for (const SosRow& r : f.sos) {
            for (double v : r) {
                fitsFloat = fitsFloat && std::abs(v) <= FLT_MAX;
            }
        }
        if (fitsFloat) {
            s += "static const float " + base + "_sos_f[" + n + "][6] = {\n";
            for (const SosRow& r : f.sos) {
                s += "    {";
                for (std::size_t c = 0; c < 6; ++c) {
                    s += (c ? ", " : "") + cFloat(r[c]);
                }
                s += "},\n";
            }
            s += "};\n";
        } else {
            s += "/* no float version of " + base + "_sos: a coefficient exceeds FLT_MAX */\n";
        }
    }
    s += R"(
/* One sample through a cascade of biquads in direct form II transposed. `sos` holds rows
 * [b0, b1, b2, a0, a1, a2] with a0 = 1; `state` holds two values per section, zero-initialized
 * before the first sample. Returns the output sample. */
static inline double waterbed_sos_step(const double sos[][6], size_t sections,
                                       double state[][2], double x)
{
    size_t i;
    for (i = 0; i < sections; ++i) {
        const double y = sos[i][0] * x + state[i][0];
        state[i][0] = sos[i][1] * x - sos[i][4] * y + state[i][1];
        state[i][1] = sos[i][2] * x - sos[i][5] * y;
        x = y;
    }
    return x;
}

/* The same in single precision, for the *_sos_f arrays. */
static inline float waterbed_sos_step_f(const float sos[][6], size_t sections,
                                        float state[][2], float x)
{
    size_t i;
    for (i = 0; i < sections; ++i) {
        const float y = sos[i][0] * x + state[i][0];
        state[i][0] = sos[i][1] * x - sos[i][4] * y + state[i][1];
        state[i][1] = sos[i][2] * x - sos[i][5] * y;
        x = y;
    }
    return x;
}
)";
    s += cFixedCoefficients(b);
    s += cDobStep(b);
    s += cDobStepFixed(b);
    s += "\n#endif /* WATERBED_EXPORT_H */\n";
    return QByteArray::fromStdString(s);
}

}  // namespace

namespace {

/// The quantized filter's rows with its output gain folded into the first row's b's.
std::vector<SosRow> foldedRows(const QuantizedFilter& q) {
    std::vector<SosRow> rows;
    rows.reserve(q.sections.size());
    for (const QuantizedSection& s : q.sections) {
        rows.push_back(s.row);
    }
    if (rows.empty()) {
        rows.push_back({q.gain, 0.0, 0.0, 1.0, 0.0, 0.0});
    } else {
        for (std::size_t c = 0; c < 3; ++c) {
            rows.front()[c] *= q.gain;
        }
    }
    return rows;
}

Sos sosOfRows(const std::vector<SosRow>& rows) {
    std::vector<Biquad> secs;
    secs.reserve(rows.size());
    for (const SosRow& r : rows) {
        secs.push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
    }
    return Sos(1.0, std::move(secs));
}

}  // namespace

void quantizeBundle(ExportBundle& b, const ImplementationReport& report) {
    b.implementation = report.spec;
    for (ExportFilter& f : b.filters) {
        const auto it = std::find_if(report.filters.begin(), report.filters.end(),
                                     [&f](const QuantizedFilter& q) { return q.id == f.id; });
        f.quantized =
            it != report.filters.end() ? *it : quantizeSos(sosOfRows(f.sos), report.spec, f.id);
        f.sos = foldedRows(*f.quantized);
        const Sos realised = sosOfRows(f.sos);
        f.num = trimmed(realised.numerator());
        f.den = trimmed(realised.denominator());
    }
    b.parameters.emplace_back("arithmetic", arithmeticLabel(report.spec) +
                                                " (coefficients quantized; sos rows as realised, "
                                                "output gain folded into the first row)");
    b.warnings.insert(b.warnings.end(), report.warnings.begin(), report.warnings.end());
}

QJsonObject implementationJson(const ImplementationReport& r) {
    const std::string p = "implementation";
    QJsonObject o = implementationToJson(r.spec);
    o["label"] = QString::fromStdString(r.label);
    o["stable"] = r.stable;
    QJsonArray bands;
    for (std::size_t i = 0; i < r.bands.size(); ++i) {
        const BandImplementation& b = r.bands[i];
        const std::string f = p + ".bands[" + std::to_string(i) + "]";
        bands.append(QJsonObject{
            {"hz", finiteJson(b.hz, f + ".hz")},
            {"referenceNotchHz", finiteJson(b.referenceNotchHz, f + ".referenceNotchHz")},
            {"notchHz", finiteJson(b.notchHz, f + ".notchHz")},
            {"shiftHz", finiteJson(b.shiftHz, f + ".shiftHz")},
            {"referenceAttenuationDb",
             finiteJson(b.referenceAttenuationDb, f + ".referenceAttenuationDb")},
            {"attenuationDb", finiteJson(b.attenuationDb, f + ".attenuationDb")},
            {"shortOfMargin", b.shortOfMargin}});
    }
    o["bands"] = bands;
    QJsonObject filters;
    for (const QuantizedFilter& q : r.filters) {
        const std::string f = p + ".filters." + q.id;
        QJsonArray secs;
        for (std::size_t k = 0; k < q.sections.size(); ++k) {
            const QuantizedSection& s = q.sections[k];
            const std::string g = f + ".sections[" + std::to_string(k) + "]";
            QJsonObject so{{"poleRadius", finiteJson(s.poleRadius, g + ".poleRadius")},
                           {"referencePoleRadius",
                            finiteJson(s.referencePoleRadius, g + ".referencePoleRadius")},
                           {"stable", s.stable}};
            if (r.spec.arithmetic == Arithmetic::Fixed) {
                so["fractionLength"] = s.fractionLength;
            }
            secs.append(so);
        }
        filters[QString::fromStdString(q.id)] = QJsonObject{
            {"stable", q.stable}, {"gain", finiteJson(q.gain, f + ".gain")}, {"sections", secs}};
    }
    o["filters"] = filters;
    return o;
}

ExportFormat parseExportFormat(const QString& name, const std::string& field) {
    if (const auto f = fromName(kExportFormatNames, name.trimmed().toLower().toStdString())) {
        return *f;
    }
    throw InputError(field, field + " = '" + name.toStdString() + "' is not allowed: expected " +
                                nameList(kExportFormatNames, ", ", " or "));
}

QString exportFormatName(ExportFormat f) {
    return QString::fromLatin1(nameOf(kExportFormatNames, f));
}

ExportBundle makeExportBundle(const std::string& projectName, const QDesign& design,
                              const std::optional<NominalInverse>& inverse,
                              const std::vector<std::string>& warnings) {
    const DesignSpec& d = design.spec();
    ExportBundle b;
    b.projectName = projectName;
    b.spec = d;
    b.warnings = warnings;
    auto param = [&b](std::string k, std::string v) {
        b.parameters.emplace_back(std::move(k), std::move(v));
    };
    param("project", projectName.empty() ? "(none)" : projectName);
    param("fs", exact(d.fs) + " Hz");
    param("Ts", exact(1.0 / d.fs) + " s");
    param("m", std::to_string(d.m));
    param("method", d.method == Method::Direct ? "direct (Diophantine, Y eq. 11/15, O eq. 11)"
                                               : "multi-Q (O eq. 13-14)");
    std::string bands;
    for (std::size_t i = 0; i < d.bandsHz.size(); ++i) {
        bands += (i ? ", " : "") + exact(d.bandsHz[i]);
    }
    param("bands", bands + " Hz");
    param("alpha", exact(d.alpha));
    param("beta", exact(d.beta));
    param("g", exact(d.g));
    param("k", exact(d.k0));
    param("eta", d.eta ? exact(*d.eta) : std::string("off"));
    std::string zeros;
    for (std::size_t i = 0; i < d.fixedZeros.size(); ++i) {
        zeros += (i ? ", " : "") + fixedZeroText(d.fixedZeros[i]);
    }
    param("fixedZeros", zeros.empty() ? "none" : zeros);
    param("diophantineResidual", exact(design.diophantineResidual()));
    b.dobDelay = inverse && !inverse->delayIncluded ? inverse->m : d.m;

    b.filters.push_back(
        filterFrom("q", "q", "Q", "Q(z^-1), the DOB Q filter (g and eta included)", design.qSos()));
    if (!design.k().empty()) {
        TransferFunction k;
        k.num.factors = {design.k()};
        k.den.factors = {Polynomial{1.0}};
        ExportFilter f = filterFrom("k", "k", "K",
                                    "K(z^-1) of K A_beta + z^-m B0 B_Q' = A_alpha (Y eq. 11/15), "
                                    "FIR, before detuning g",
                                    Sos::fromTransferFunction(k));
        f.num = trimmed(design.k());
        f.den = Polynomial{1.0};
        b.filters.push_back(std::move(f));
    }
    b.filters.push_back(filterFrom("oneMinusZmQ", "one_minus_zmq", "OneMinusZmQ",
                                   "1 - z^-m Q(z^-1), the disturbance-rejection dynamics",
                                   design.oneMinusZmQSos()));
    if (inverse) {
        ExportFilter f =
            filterFrom("nominalInverse", "zm_phat_inv", "ZmPhatInv",
                       "z^-m Phat^-1(z^-1), the stable nominal inverse (Y Prop. 3, O Fig. 1)",
                       Sos::fromTransferFunction(inverse->zmPhatInv));
        f.num = trimmed(inverse->zmPhatInv.numX());
        f.den = trimmed(inverse->zmPhatInv.denX());
        b.filters.push_back(std::move(f));
    }
    return b;
}

QByteArray renderExport(const ExportBundle& bundle, ExportFormat format) {
    checkBundle(bundle);
    switch (format) {
        case ExportFormat::Json:
            return renderJson(bundle);
        case ExportFormat::Csv:
            return renderCsv(bundle);
        case ExportFormat::Matlab:
            return renderMatlab(bundle);
        case ExportFormat::Python:
            return renderPython(bundle);
        case ExportFormat::C:
            return renderC(bundle);
    }
    return {};
}

void writeExport(const ExportBundle& bundle, ExportFormat format, const QString& path) {
    // Render first: a NumericError leaves no file behind.
    writeFileAtomically(path, renderExport(bundle, format));
}

}  // namespace waterbed::io
