// Export: every format is read back. JSON and CSV are parsed and compared bit for bit; the
// MATLAB script's arrays are parsed textually (no Octave on the build machine); the Python
// module is executed with Debian's SciPy (sosfreqz); the C header is compiled with the system C
// compiler into a program whose impulse response, transformed in long double, must reproduce
// the core's frequency response.

#include "io/export.h"
#include "io/number_text.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <numbers>

#include "core/presets.h"
#include "io/project_io.h"
#include "test_util.h"

namespace waterbed::io {
namespace {

using test::readFile;
using test::runProgram;
using test::writeFile;

struct Case {
    std::string name;
    BuiltProject built;
    ExportBundle bundle;
};

Case makeCase(const std::string& presetName) {
    const Project p = preset(presetName);
    BuiltProject b = buildProject(p);
    ExportBundle bundle = makeExportBundle(p.name, b.loop.q, b.inverse, b.warnings);
    return {presetName, std::move(b), std::move(bundle)};
}

// Direct with K and a nominal inverse; multi-Q (no FIR K); fixed zeros; five narrow bands.
const char* const kPresets[] = {"wafer-stage", "o-sec2.3-multi", "y-sec4.1-fixed-zeros",
                                "o-fig5-five-band"};

const ExportFilter* findFilter(const ExportBundle& b, const std::string& id) {
    for (const ExportFilter& f : b.filters) {
        if (f.id == id) {
            return &f;
        }
    }
    return nullptr;
}

/// The response each exported filter must have, from the core.
cplx reference(const Case& c, const std::string& id, double w) {
    const QDesign& q = c.built.loop.q;
    if (id == "q")
        return q.qSos().evalW(w);
    if (id == "oneMinusZmQ")
        return q.oneMinusZmQSos().evalW(w);
    if (id == "k")
        return q.k().evalW(w);
    if (id == "nominalInverse")
        return c.built.inverse.zmPhatInv.evalW(w);
    ADD_FAILURE() << "no reference for " << id;
    return 0.0;
}

/// Test frequencies (rad/sample): every band, its neighbourhood, and a log sweep to Nyquist.
std::vector<double> testFrequencies(const DesignSpec& s) {
    std::vector<double> w;
    for (double hz : s.bandsHz) {
        for (double d : {-20.0, -3.0, -0.5, 0.0, 0.5, 3.0, 20.0}) {
            if (hz + d > 0 && hz + d < s.fs / 2)
                w.push_back(toRad(hz + d, s.fs));
        }
    }
    for (int i = 0; i <= 24; ++i) {
        w.push_back(std::numbers::pi * std::pow(10.0, -4.0 + 4.0 * i / 24.0) * 0.999);
    }
    return w;
}

/// |a - ref| / max(|ref|, floor): relative error, absolute near exact zeros of the response.
double relErr(cplx a, cplx ref, double floor = 1e-3) {
    return std::abs(a - ref) / std::max(std::abs(ref), floor);
}

std::vector<double> jsonNumbers(const QJsonValue& v) {
    std::vector<double> out;
    for (const QJsonValue& x : v.toArray())
        out.push_back(x.toDouble());
    return out;
}

std::vector<double> rowsFlat(const std::vector<SosRow>& rows) {
    std::vector<double> out;
    for (const SosRow& r : rows)
        out.insert(out.end(), r.begin(), r.end());
    return out;
}

double parseDouble(const QString& s) {
    bool ok = false;
    const double v = s.trimmed().toDouble(&ok);
    EXPECT_TRUE(ok) << s.toStdString();
    return v;
}

std::vector<double> parseList(const QString& s, const QString& sep) {
    std::vector<double> out;
    for (const QString& x : s.split(sep, Qt::SkipEmptyParts))
        out.push_back(parseDouble(x));
    return out;
}

// Sos::rows() and Sos::fromTransferFunction() (the SOS rows every format writes) are tested in
// tests/core/sos_test.cpp.

TEST(Export, NoPartialFileOnNumericError) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    ExportBundle b = makeCase("wafer-stage").bundle;
    b.filters[0].sos[0][1] = std::numeric_limits<double>::quiet_NaN();
    const QString fresh = dir.filePath(QStringLiteral("fresh.h"));
    EXPECT_THROW(writeExport(b, ExportFormat::C, fresh), NumericError);
    EXPECT_FALSE(QFile::exists(fresh));
    const QString old = dir.filePath(QStringLiteral("old.json"));
    ASSERT_TRUE(writeFile(old, "previous"));
    EXPECT_THROW(writeExport(b, ExportFormat::Json, old), NumericError);
    EXPECT_EQ(readFile(old), QByteArray("previous"));
    EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files).size(), 1);
}

TEST(Export, MultiQHasNoFirK) {
    const Case c = makeCase("o-sec2.3-multi");
    EXPECT_EQ(findFilter(c.bundle, "k"), nullptr);
    EXPECT_NE(findFilter(c.bundle, "q"), nullptr);
    EXPECT_NE(findFilter(c.bundle, "nominalInverse"), nullptr);
    EXPECT_NE(findFilter(makeCase("wafer-stage").bundle, "k"), nullptr);
}

TEST(Export, SosRealizationsMatchTheCore) {
    // The exported rows are the core's filters: Q and 1 - z^-m Q to rounding, and the SOS of
    // 1 - z^-m Q against the structural evaluation within the issue's 1e-6.
    for (const char* name : kPresets) {
        SCOPED_TRACE(name);
        const Case c = makeCase(name);
        for (const ExportFilter& f : c.bundle.filters) {
            Sos s(1.0, {});
            for (const SosRow& r : f.sos)
                s.sections().push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
            for (double w : testFrequencies(c.bundle.spec)) {
                EXPECT_LT(relErr(s.evalW(w), reference(c, f.id, w)), 1e-12) << f.id << " w=" << w;
                if (f.id == "oneMinusZmQ") {
                    EXPECT_LT(relErr(s.evalW(w), c.built.loop.q.oneMinusZmQ(w)), 1e-6) << w;
                }
            }
        }
    }
}

TEST(Export, JsonReadsBackExactly) {
    for (const char* name : kPresets) {
        SCOPED_TRACE(name);
        const Case c = makeCase(name);
        QJsonParseError err{};
        const QJsonDocument doc =
            QJsonDocument::fromJson(renderExport(c.bundle, ExportFormat::Json), &err);
        ASSERT_EQ(err.error, QJsonParseError::NoError) << err.errorString().toStdString();
        const QJsonObject root = doc.object();
        EXPECT_EQ(root["format"].toString(), QStringLiteral("waterbed-export"));
        EXPECT_EQ(root["design"].toObject()["alpha"].toDouble(), c.bundle.spec.alpha);
        EXPECT_EQ(root["parameters"].toObject()["m"].toString().toInt(), c.bundle.spec.m);
        const QJsonObject filters = root["filters"].toObject();
        EXPECT_EQ(filters.size(), static_cast<qsizetype>(c.bundle.filters.size()));
        for (const ExportFilter& f : c.bundle.filters) {
            const QJsonObject o = filters[QString::fromStdString(f.id)].toObject();
            EXPECT_EQ(jsonNumbers(o["num"]), f.num.coeffs()) << f.id;
            EXPECT_EQ(jsonNumbers(o["den"]), f.den.coeffs()) << f.id;
            std::vector<double> flat;
            for (const QJsonValue& row : o["sos"].toArray()) {
                ASSERT_EQ(row.toArray().size(), 6);
                const std::vector<double> r = jsonNumbers(row);
                flat.insert(flat.end(), r.begin(), r.end());
            }
            EXPECT_EQ(flat, rowsFlat(f.sos)) << f.id;
        }
    }
}

TEST(Export, CsvReadsBackExactly) {
    for (const char* name : kPresets) {
        SCOPED_TRACE(name);
        const Case c = makeCase(name);
        const QString text = QString::fromUtf8(renderExport(c.bundle, ExportFormat::Csv));
        std::map<std::string, std::map<std::string, std::map<std::pair<int, int>, double>>> t;
        bool header = false;
        int comments = 0;
        for (const QString& line : text.split(QLatin1Char('\n'), Qt::SkipEmptyParts)) {
            if (line.startsWith(QLatin1Char('#'))) {
                ++comments;
                ASSERT_FALSE(header) << "comment after the header";
                continue;
            }
            if (!header) {
                EXPECT_EQ(line, QStringLiteral("filter,kind,row,col,value"));
                header = true;
                continue;
            }
            const QStringList cells = line.split(QLatin1Char(','));
            ASSERT_EQ(cells.size(), 5) << line.toStdString();
            t[cells[0].toStdString()][cells[1].toStdString()]
             [{cells[2].toInt(), cells[3].toInt()}] = parseDouble(cells[4]);
        }
        EXPECT_GT(comments, 5);  // the parameter header
        EXPECT_TRUE(text.contains(QStringLiteral("# alpha = ")));
        for (const ExportFilter& f : c.bundle.filters) {
            auto& k = t[f.id];
            ASSERT_EQ(k["num"].size(), f.num.size()) << f.id;
            for (std::size_t i = 0; i < f.num.size(); ++i) {
                EXPECT_EQ((k["num"][{0, static_cast<int>(i)}]), f.num[i]);
            }
            ASSERT_EQ(k["den"].size(), f.den.size()) << f.id;
            for (std::size_t i = 0; i < f.den.size(); ++i) {
                EXPECT_EQ((k["den"][{0, static_cast<int>(i)}]), f.den[i]);
            }
            ASSERT_EQ(k["sos"].size(), 6 * f.sos.size()) << f.id;
            for (std::size_t r = 0; r < f.sos.size(); ++r) {
                for (int col = 0; col < 6; ++col) {
                    EXPECT_EQ((k["sos"][{static_cast<int>(r), col}]),
                              f.sos[r][static_cast<std::size_t>(col)]);
                }
            }
        }
    }
}

TEST(Export, MatlabArraysReadBackExactly) {
    for (const char* name : kPresets) {
        SCOPED_TRACE(name);
        const Case c = makeCase(name);
        const QString text = QString::fromUtf8(renderExport(c.bundle, ExportFormat::Matlab));
        const QStringList lines = text.split(QLatin1Char('\n'));
        std::map<std::string, std::vector<double>> vectors;
        std::map<std::string, std::vector<double>> matrices;
        const QRegularExpression vec(QStringLiteral(R"(^(\w+)_(num|den) = \[([^\]]*)\];)"));
        const QRegularExpression mat(QStringLiteral(R"(^(\w+)_sos = \[$)"));
        for (qsizetype i = 0; i < lines.size(); ++i) {
            if (const auto m = vec.match(lines[i]); m.hasMatch()) {
                vectors[(m.captured(1) + "_" + m.captured(2)).toStdString()] =
                    parseList(m.captured(3), QStringLiteral(","));
            } else if (const auto s = mat.match(lines[i]); s.hasMatch()) {
                std::vector<double>& flat = matrices[s.captured(1).toStdString()];
                for (++i; i < lines.size() && !lines[i].startsWith(QLatin1Char(']')); ++i) {
                    QString row = lines[i].trimmed();
                    ASSERT_TRUE(row.endsWith(QLatin1Char(';'))) << row.toStdString();
                    row.chop(1);
                    const std::vector<double> r = parseList(row, QStringLiteral(","));
                    ASSERT_EQ(r.size(), 6u);
                    flat.insert(flat.end(), r.begin(), r.end());
                }
            }
        }
        EXPECT_TRUE(text.contains(QStringLiteral("Ts = ") +
                                  QString::fromStdString(shortestDouble(1.0 / c.bundle.spec.fs)) +
                                  ";"));
        for (const ExportFilter& f : c.bundle.filters) {
            EXPECT_EQ(vectors[f.matlabName + "_num"], f.num.coeffs()) << f.id;
            EXPECT_EQ(vectors[f.matlabName + "_den"], f.den.coeffs()) << f.id;
            EXPECT_EQ(matrices[f.matlabName], rowsFlat(f.sos)) << f.id;
            const QString n = QString::fromStdString(f.matlabName);
            EXPECT_TRUE(text.contains(n + " = filt(" + n + "_num, " + n + "_den, Ts);"));
            EXPECT_TRUE(text.contains(n + "_tf = tf("));
        }
    }
}

constexpr const char* kPythonDriver = R"PY(
import importlib.util, sys
import numpy as np
from scipy.signal import sosfreqz
spec = importlib.util.spec_from_file_location("exported", sys.argv[1])
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
w = np.array([float(x) for x in sys.argv[3].split(",")])
for name in sys.argv[2].split(","):
    sos = getattr(m, name + "_sos")
    assert sos.shape[1] == 6
    _, h = sosfreqz(sos, worN=w)
    for hi in h:
        print("h", name, repr(float(hi.real)), repr(float(hi.imag)))
    for part in ("num", "den"):
        print("c", name, part, " ".join(repr(float(x)) for x in getattr(m, name + "_" + part)))
print("fs", repr(float(m.fs)))
print("alias", bool(np.array_equal(m.sos, m.q_sos)))
)PY";

TEST(Export, PythonModuleRunsWithScipy) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString driver = dir.filePath(QStringLiteral("driver.py"));
    ASSERT_TRUE(writeFile(driver, kPythonDriver));
    for (const char* name : kPresets) {
        SCOPED_TRACE(name);
        const Case c = makeCase(name);
        const QString module = dir.filePath(QStringLiteral("exported.py"));
        writeExport(c.bundle, ExportFormat::Python, module);
        const std::vector<double> w = testFrequencies(c.bundle.spec);
        QStringList ws, names;
        for (double x : w)
            ws << QString::asprintf("%.17g", x);
        for (const ExportFilter& f : c.bundle.filters)
            names << QString::fromStdString(f.snakeName);
        const test::ProcessResult r = runProgram(QStringLiteral(WATERBED_TEST_PYTHON),
                                                 {driver, module, names.join(','), ws.join(',')});
        ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
        std::map<std::string, std::vector<cplx>> h;
        std::map<std::string, std::vector<double>> coeffs;
        for (const QString& line : QString::fromUtf8(r.out).split('\n', Qt::SkipEmptyParts)) {
            const QStringList p = line.split(' ');
            if (p[0] == "h") {
                h[p[1].toStdString()].emplace_back(parseDouble(p[2]), parseDouble(p[3]));
            } else if (p[0] == "c") {
                coeffs[(p[1] + "_" + p[2]).toStdString()] =
                    parseList(p.mid(3).join(' '), QStringLiteral(" "));
            } else if (p[0] == "fs") {
                EXPECT_EQ(parseDouble(p[1]), c.bundle.spec.fs);
            } else {
                EXPECT_EQ(line, QStringLiteral("alias True"));
            }
        }
        for (const ExportFilter& f : c.bundle.filters) {
            const std::vector<cplx>& hf = h[f.snakeName];
            ASSERT_EQ(hf.size(), w.size()) << f.id;
            for (std::size_t i = 0; i < w.size(); ++i) {
                EXPECT_LT(relErr(hf[i], reference(c, f.id, w[i])), 1e-9)
                    << f.id << " at w = " << w[i];
            }
            EXPECT_EQ(coeffs[f.snakeName + "_num"], f.num.coeffs()) << f.id;
            EXPECT_EQ(coeffs[f.snakeName + "_den"], f.den.coeffs()) << f.id;
        }
    }
}

/// Smallest impulse-response length after which the slowest pole has decayed below 1e-18.
int impulseLength(const std::vector<SosRow>& rows) {
    double r = 0;
    for (const SosRow& s : rows) {
        // Poles: z^2 + a1 z + a2 = 0.
        const std::complex<double> d = std::sqrt(std::complex<double>(s[4] * s[4] - 4 * s[5]));
        r = std::max({r, std::abs((-s[4] + d) / 2.0), std::abs((-s[4] - d) / 2.0)});
    }
    if (r == 0)
        return 16;
    EXPECT_LT(r, 1.0);
    return std::min(400000, static_cast<int>(std::ceil(std::log(1e-18) / std::log(r))) + 64);
}

std::complex<long double> dft(const std::vector<double>& h, double w) {
    std::complex<long double> s = 0;
    for (std::size_t n = 0; n < h.size(); ++n) {
        const long double ph = -static_cast<long double>(w) * static_cast<long double>(n);
        s += static_cast<long double>(h[n]) * std::complex<long double>(std::cos(ph), std::sin(ph));
    }
    return s;
}

TEST(Export, CHeaderCompilesAndReproducesTheResponse) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    for (const char* name : kPresets) {
        SCOPED_TRACE(name);
        const Case c = makeCase(name);
        const QString header = dir.filePath(QStringLiteral("exported.h"));
        writeExport(c.bundle, ExportFormat::C, header);

        // The program prints the impulse response of every filter, double and float.
        std::string prog = "#include <stdio.h>\n#include <stdlib.h>\n#include \"exported.h\"\n";
        prog +=
            "static void run(const char *name, const double sos[][6], size_t n, long len) {\n"
            "    double (*st)[2] = calloc(n, sizeof *st);\n    long i;\n"
            "    for (i = 0; i < len; ++i)\n"
            "        printf(\"%s %.17g\\n\", name, waterbed_sos_step(sos, n, st, i == 0 ? 1.0 : "
            "0.0));\n"
            "    free(st);\n}\n";
        prog +=
            "static void runf(const char *name, const float sos[][6], size_t n, long len) {\n"
            "    float (*st)[2] = calloc(n, sizeof *st);\n    long i;\n"
            "    for (i = 0; i < len; ++i)\n"
            "        printf(\"%s %.9g\\n\", name, (double)waterbed_sos_step_f(sos, n, st, i == 0 ? "
            "1.0f : 0.0f));\n"
            "    free(st);\n}\n";
        prog += "int main(void) {\n";
        for (const ExportFilter& f : c.bundle.filters) {
            std::string up = f.snakeName;
            for (char& ch : up)
                ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
            const std::string len = std::to_string(impulseLength(f.sos));
            prog += "    run(\"" + f.snakeName + "\", waterbed_" + f.snakeName + "_sos, WATERBED_" +
                    up + "_SECTIONS, " + len + ");\n";
            prog += "    runf(\"" + f.snakeName + "_f\", waterbed_" + f.snakeName +
                    "_sos_f, WATERBED_" + up + "_SECTIONS, " + len + ");\n";
        }
        prog += "    return 0;\n}\n";
        const QString source = dir.filePath(QStringLiteral("driver.c"));
        const QString exe = dir.filePath(QStringLiteral("driver"));
        ASSERT_TRUE(writeFile(source, QByteArray::fromStdString(prog)));
        const test::ProcessResult cc = runProgram(QStringLiteral(WATERBED_TEST_CC),
                                                  {"-std=c99", "-Wall", "-Wextra", "-Werror",
                                                   "-pedantic", "-O2", source, "-o", exe, "-lm"});
        ASSERT_EQ(cc.exitCode, 0) << cc.err.toStdString() << cc.out.toStdString();
        const test::ProcessResult run = runProgram(exe, {});
        ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();

        std::map<std::string, std::vector<double>> h;
        for (const QByteArray& line : run.out.split('\n')) {
            const qsizetype sp = line.indexOf(' ');
            if (sp < 0)
                continue;
            h[line.left(sp).toStdString()].push_back(
                std::strtod(line.constData() + sp + 1, nullptr));
        }
        for (const ExportFilter& f : c.bundle.filters) {
            const std::vector<double>& hf = h[f.snakeName];
            ASSERT_EQ(hf.size(), static_cast<std::size_t>(impulseLength(f.sos)));
            // Where |H| is far below the impulse response's own scale (the double zero of the
            // nominal inverse at DC), any time-domain realization loses digits to cancellation:
            // the error is then measured against 1e-7 ||h||_1 instead.
            long double l1 = 0;
            for (double x : hf)
                l1 += std::abs(x);
            const double floor = std::max(1e-3, 1e-7 * static_cast<double>(l1));
            for (double w : testFrequencies(c.bundle.spec)) {
                const cplx ref = reference(c, f.id, w);
                const std::complex<long double> H = dft(hf, w);
                const cplx hd(static_cast<double>(H.real()), static_cast<double>(H.imag()));
                EXPECT_LT(relErr(hd, ref, floor), 1e-9) << f.id << " at w = " << w;
                // Single precision: coefficient rounding alone moves narrow notches, so only
                // the passband of Q is checked, loosely.
                if (f.id == "q" && std::abs(ref) > 0.5) {
                    const std::complex<long double> Hf = dft(h[f.snakeName + "_f"], w);
                    const cplx hf(static_cast<double>(Hf.real()), static_cast<double>(Hf.imag()));
                    EXPECT_LT(relErr(hf, ref), 2e-2) << "float q at w = " << w;
                }
            }
        }
    }
}

// Issue 12 item 9: the text exports wrote alpha = 0.98999999999999999 (%.17g) while the JSON
// wrote 0.99; every format now spells a number the same shortest way.
TEST(Export, NumbersAreTheShortestRoundTripTextInEveryFormat) {
    Project p = preset("wafer-stage");
    p.design.alpha = 0.99;
    p.design.beta = 0.999;
    BuiltProject b = buildProject(p);
    const ExportBundle bundle = makeExportBundle(p.name, b.loop.q, b.inverse, b.warnings);
    for (const ExportFormat f : {ExportFormat::Json, ExportFormat::Csv, ExportFormat::Matlab,
                                 ExportFormat::Python, ExportFormat::C}) {
        SCOPED_TRACE(static_cast<int>(f));
        const QByteArray text = renderExport(bundle, f);
        EXPECT_FALSE(text.contains("0.98999999999999999")) << text.toStdString();
        EXPECT_FALSE(text.contains("0.99899999999999999")) << text.toStdString();
        if (f != ExportFormat::Json) {
            EXPECT_TRUE(text.contains("alpha = 0.99")) << text.toStdString();
        }
    }
}

}  // namespace
}  // namespace waterbed::io
