// The C reference implementation of one DOB step (io/export.h, issue 17), compiled with
// -std=c99 -Wall -Wextra -Werror -pedantic by gcc and clang, closed around the wafer-stage plant
// for 1e5 samples of a tone + noise, against the core's FixedDob in the same loop (the fixed-point
// round-off bound also on the five-band and active-suspension loops, which do not saturate).
#include <gtest/gtest.h>

#include <QStandardPaths>
#include <QTemporaryDir>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/presets.h"
#include "core/project.h"
#include "core/quantize.h"
#include "core/sim/lti_filter.h"
#include "core/target_dob.h"
#include "io/export.h"
#include "io/number_text.h"
#include "test_util.h"

namespace waterbed::io {
namespace {

constexpr int kSamples = 100000;

struct Loop {
    sim::LtiCoeffs plant, ctrl;
    std::vector<double> d;  ///< output disturbance: a unit tone + Gaussian noise
};

/// Which loop a case closes: a preset's plant and controller, and the output disturbance
/// sin(2 pi toneHz k / fs) + N(0, noise^2) (seed 17), fs the preset's. The default is the
/// wafer-stage loop with its 100 Hz band.
struct LoopSpec {
    std::string preset = "wafer-stage";
    double toneHz = 100.0;
    double noise = 0.1;
};

Loop makeLoop(const BuiltProject& b, double fs, double toneHz, double noise) {
    Loop l;
    l.plant = sim::LtiCoeffs::fromTransferFunction(b.loop.plant, "plant");
    l.ctrl = sim::LtiCoeffs::fromTransferFunction(b.loop.controller, "controller");
    std::mt19937_64 rng(17);
    std::normal_distribution<double> n(0.0, noise);
    for (int k = 0; k < kSamples; ++k) {
        l.d.push_back(std::sin(2.0 * 3.14159265358979323846 * toneHz * k / fs) + n(rng));
    }
    return l;
}

Loop makeLoop(const BuiltProject& b, const LoopSpec& s) {
    return makeLoop(b, preset(s.preset).design.fs, s.toneHz, s.noise);
}

Loop waferLoop(const BuiltProject& b) {
    return makeLoop(b, LoopSpec{});
}

/// y of the loop with the core's FixedDob; `inject` (optional) puts an impulse into the DOB.
std::vector<double> coreRun(const Loop& l, FixedDob dob, int injectFilter = -1,
                            std::size_t injectK = 0, std::vector<double>* peaks = nullptr,
                            double* maxU = nullptr) {
    sim::Df2tFilter plant(l.plant), ctrl(l.ctrl);
    std::vector<double> ys;
    for (int k = 0; k < kSamples; ++k) {
        if (k == 10 && injectFilter >= 0) {
            dob.inject(injectFilter, injectK, 1.0);
        }
        const double y = plant.peek() + l.d[static_cast<std::size_t>(k)];
        const double uc = ctrl.step(-y);
        const double u = dob.step(y, uc);
        plant.step(u);
        ys.push_back(y);
        if (maxU) {
            *maxU = std::max({*maxU, std::abs(u), std::abs(uc), std::abs(dob.dHat())});
        }
    }
    if (peaks) {
        *peaks = dob.peaks();
    }
    return ys;
}

std::string cArray(const std::vector<double>& v) {
    std::string s = "{";
    for (std::size_t i = 0; i < v.size(); ++i) {
        s += (i ? ", " : "") + shortestDouble(v[i]);
    }
    return s + "}";
}

/// The C driver: the same loop (plant and controller DF2T in double as sim::Df2tFilter), the
/// DOB in the header's arithmetic; reads d from stdin, prints y.
std::string driver(const Loop& l, const char* t) {
    const std::string n = std::to_string(l.plant.b.size());
    const std::string nc = std::to_string(l.ctrl.b.size());
    return "#include <stdio.h>\n#include \"dob.h\"\n"
           "static const double pb[" +
           n + "] = " + cArray(l.plant.b) + ";\n" + "static const double pa[" + n +
           "] = " + cArray(l.plant.a) + ";\n" + "static const double cb[" + nc +
           "] = " + cArray(l.ctrl.b) + ";\n" + "static const double ca[" + nc +
           "] = " + cArray(l.ctrl.a) + ";\n" +
           R"(static double df2t(const double *b, const double *a, double *s, size_t n, double x)
{
    const double y = b[0] * x + s[0];
    size_t i;
    for (i = 0; i + 1 < n; ++i) {
        s[i] = s[i + 1] + b[i + 1] * x - a[i + 1] * y;
    }
    return y;
}
int main(void)
{
    double sp[)" +
           n + "] = {0}, sc[" + nc + R"(] = {0}, d;
    waterbed_dob_state dob;
    waterbed_dob_init(&dob);
    while (scanf("%lf", &d) == 1) {
        const double y = sp[0] + d;
        const double uc = df2t(cb, ca, sc, )" +
           nc + R"(, -y);
        const double u = (double)waterbed_dob_step(&dob, ()" +
           t + R"()y, ()" + t + R"()uc);
        df2t(pb, pa, sp, )" +
           n + R"(, u);
        printf("%.17g\n", y);
    }
    return 0;
}
)";
}

struct CRun {
    std::vector<double> y;
    bool ok = false;
};

CRun compileAndRun(const QString& cc, const QTemporaryDir& dir, const Loop& l) {
    const QString exe = dir.filePath("dob_" + QFileInfo(cc).fileName());
    const test::ProcessResult c =
        test::runProgram(cc, {"-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O1", "-o",
                              exe, dir.filePath("main.c")});
    EXPECT_EQ(c.exitCode, 0) << cc.toStdString() << ": " << c.err.toStdString();
    if (c.exitCode != 0) {
        return {};
    }
    QProcess p;
    p.start(exe, {});
    p.waitForStarted();
    QByteArray in;
    for (double v : l.d) {
        in += QByteArray::fromStdString(shortestDouble(v)) + "\n";
    }
    p.write(in);
    p.closeWriteChannel();
    p.waitForFinished(60000);
    CRun r;
    for (const QByteArray& line : p.readAllStandardOutput().split('\n')) {
        if (!line.isEmpty()) {
            r.y.push_back(line.toDouble());
        }
    }
    r.ok = r.y.size() == l.d.size();
    return r;
}

QStringList compilers() {
    QStringList c{QStringLiteral(WATERBED_TEST_CC)};
    const QString clang = QStandardPaths::findExecutable("clang");
    if (!clang.isEmpty()) {
        c << clang;
    }
    return c;
}

double maxAbs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) {
        m = std::max(m, std::abs(x));
    }
    return m;
}

double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
        m = std::max(m, std::abs(a[i] - b[i]));
    }
    return m;
}

struct DobCase {
    BuiltProject built = buildProject(preset("wafer-stage"));
    Loop loop = waferLoop(built);
    QTemporaryDir dir;
    ImplementationReport report;
    FixedDob dob{QuantizedFilter{}, QuantizedFilter{}, 0};

    explicit DobCase(const std::string& arith,
                     SectionStructure structure = SectionStructure::Df2t) {
        ImplementationSpec s = parseArith(arith, ImplementationSpec{}, "--arith");
        s.structure = structure;
        report = analyzeImplementation(built.loop.q, built.loop.zmPhatInv, s);
        ExportBundle b = makeExportBundle("wafer-stage", built.loop.q, built.inverse, {});
        quantizeBundle(b, report);
        EXPECT_TRUE(test::writeFile(dir.filePath("dob.h"), renderExport(b, ExportFormat::C)));
        EXPECT_TRUE(test::writeFile(
            dir.filePath("main.c"),
            QByteArray::fromStdString(driver(loop, arith == "double" ? "double" : "float"))));
        dob = FixedDob(report.filters[0], report.filters[2], b.dobDelay, structure);
    }
};

}  // namespace

TEST(ExportDob, DoubleDf1CAgreesWithTheCoreLoop) {
    DobCase s("double", SectionStructure::Df1);
    const std::vector<double> ref = coreRun(s.loop, s.dob);
    DobCase t("double");
    EXPECT_GT(maxDiff(ref, coreRun(t.loop, t.dob)), 0.0);  // DF1 is not DF2T's arithmetic
    EXPECT_LE(maxDiff(ref, coreRun(t.loop, t.dob)), 1e-6 * maxAbs(ref));
    for (const QString& cc : compilers()) {
        SCOPED_TRACE(cc.toStdString());
        const CRun r = compileAndRun(cc, s.dir, s.loop);
        ASSERT_TRUE(r.ok);
        EXPECT_LE(maxDiff(r.y, ref), 1e-9 * maxAbs(ref));
    }
}

TEST(ExportDob, DoubleCAgreesWithTheCoreLoop) {
    DobCase s("double");
    const std::vector<double> ref = coreRun(s.loop, s.dob);
    // The loop is the DOB's: the 100 Hz tone (RMS 0.707 of d's 0.714) is gone from y's tail.
    double yy = 0.0, dd = 0.0;
    for (std::size_t i = kSamples / 2; i < ref.size(); ++i) {
        yy += ref[i] * ref[i];
        dd += s.loop.d[i] * s.loop.d[i];
    }
    EXPECT_LT(yy, 0.1 * dd);
    for (const QString& cc : compilers()) {
        SCOPED_TRACE(cc.toStdString());
        const CRun r = compileAndRun(cc, s.dir, s.loop);
        ASSERT_TRUE(r.ok);
        EXPECT_LE(maxDiff(r.y, ref), 1e-9 * maxAbs(ref));
    }
}

/// float32: every rounding of a DF2T section enters its first state (directly or a sample
/// later), at most 8 roundings of terms no larger than (1 + max|coef|) M_k per sample, M_k the
/// largest |x|, |y|, |state| of the section; the input and output conversions and the gain enter
/// u (at most 8 roundings of terms up to max |u|, |u_c|, |d_hat|). First order, |y_float -
/// y_double| <= sum_k e_k ||h_k||_1 with e_k = 8 2^-24 (1 + c_k) M_k and h_k the response of y to a
/// unit injection at that point (measured on the core's loop).
TEST(ExportDob, Float32CIsWithinTheRoundOffBound) {
    DobCase s("float32");
    std::vector<double> peaks;
    double maxU = 0.0;
    const std::vector<double> ref = coreRun(s.loop, s.dob, -1, 0, &peaks, &maxU);
    const double eps = std::ldexp(1.0, -24);
    double bound = 0.0;
    std::size_t idx = 0;
    for (int f = 0; f < 2; ++f) {
        const QuantizedFilter& q = s.report.filters[f == 0 ? 0 : 2];
        for (std::size_t k = 0; k < q.sections.size(); ++k, ++idx) {
            double c = 0.0;
            for (double v : q.sections[k].row) {
                c = std::max(c, std::abs(v));
            }
            const std::vector<double> hit = coreRun(s.loop, s.dob, f, k);
            double l1 = 0.0;
            for (std::size_t i = 0; i < hit.size(); ++i) {
                l1 += std::abs(hit[i] - ref[i]);
            }
            bound += 8.0 * eps * (1.0 + c) * peaks[idx] * l1;
        }
    }
    const std::vector<double> hitU = coreRun(s.loop, s.dob, 2, 0);
    double l1u = 0.0;
    for (std::size_t i = 0; i < hitU.size(); ++i) {
        l1u += std::abs(hitU[i] - ref[i]);
    }
    bound += 8.0 * eps * maxU * l1u;  // u - d_hat, the gains, the float <-> double conversions
    for (const QString& cc : compilers()) {
        SCOPED_TRACE(cc.toStdString());
        const CRun r = compileAndRun(cc, s.dir, s.loop);
        ASSERT_TRUE(r.ok);
        const double diff = maxDiff(r.y, ref);
        std::printf("float32: max |y_C - y_core| = %.3g, bound %.3g, max |y| %.3g\n", diff, bound,
                    maxAbs(ref));
        EXPECT_LE(diff, bound);
        EXPECT_GT(diff, 0.0);  // float arithmetic did run
    }
}

}  // namespace waterbed::io

namespace waterbed::io {

/// Fixed point: the header's integers and shifts are the quantized coefficients (the C program
/// rebuilds each value as code / 2^frac and prints it; the core's values must come back exactly).
TEST(ExportDob, FixedPointCodesRebuildTheQuantizedCoefficients) {
    for (const char* a : {"q15", "q23", "q31", "q2.14"}) {
        SCOPED_TRACE(a);
        const BuiltProject built = buildProject(preset("wafer-stage"));
        const ImplementationReport r = analyzeImplementation(
            built.loop.q, built.loop.zmPhatInv, parseArith(a, ImplementationSpec{}, "--arith"));
        ExportBundle b = makeExportBundle("wafer-stage", built.loop.q, built.inverse, {});
        quantizeBundle(b, r);
        QTemporaryDir dir;
        ASSERT_TRUE(test::writeFile(dir.filePath("dob.h"), renderExport(b, ExportFormat::C)));
        const QByteArray main = R"(#include <stdio.h>
#include "dob.h"
static double p2(int n) { double v = 1.0; while (n > 0) { v *= 2.0; --n; } while (n < 0) { v /= 2.0; ++n; } return v; }
int main(void) {
    size_t i, c;
    for (i = 0; i < sizeof waterbed_q_code / sizeof waterbed_q_code[0]; ++i)
        for (c = 0; c < 5; ++c)
            printf("%.17g\n", (double)waterbed_q_code[i][c] / p2(waterbed_q_frac[i]));
    printf("%.17g\n", (double)waterbed_q_gain_code / p2(waterbed_q_gain_shift));
    return 0;
}
)";
        ASSERT_TRUE(test::writeFile(dir.filePath("main.c"), main));
        for (const QString& cc : compilers()) {
            const QString exe = dir.filePath("codes");
            const test::ProcessResult c =
                test::runProgram(cc, {"-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o",
                                      exe, dir.filePath("main.c")});
            ASSERT_EQ(c.exitCode, 0) << c.err.toStdString();
            const test::ProcessResult run = test::runProgram(exe, {});
            std::vector<double> got;
            for (const QByteArray& line : run.out.split('\n')) {
                if (!line.isEmpty()) {
                    got.push_back(line.toDouble());
                }
            }
            std::vector<double> want;
            for (const QuantizedSection& s : r.filters[0].sections) {
                want.insert(want.end(), {s.row[0], s.row[1], s.row[2], s.row[4], s.row[5]});
            }
            want.push_back(r.filters[0].gain);
            EXPECT_EQ(got, want);
        }
    }
}

}  // namespace waterbed::io

namespace waterbed::io {
namespace {

/// The loop of `driver` in Python: plant and controller in float64 DF2T, the exported module's
/// Dob in the dtype given (argv[3]); d from a file, one y per line.
constexpr const char* kPythonLoop = R"PY(
import importlib.util, sys
import numpy as np
spec = importlib.util.spec_from_file_location("exported", sys.argv[1])
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
pb, pa, cb, ca = ([float(v) for v in line.split()] for line in open(sys.argv[2]).read().split("\n")[:4])
dtype = {"float64": np.float64, "float32": np.float32}[sys.argv[3]]
d = [float(v) for v in open(sys.argv[4]).read().split()]
def df2t(b, a, s, x):
    y = b[0] * x + s[0]
    for i in range(len(b) - 1):
        s[i] = (s[i + 1] if i + 2 < len(b) else 0.0) + b[i + 1] * x - a[i + 1] * y
    return y
sp, sc = [0.0] * len(pb), [0.0] * len(cb)
dob = m.Dob(dtype)
out = []
for dk in d:
    y = sp[0] + dk
    uc = df2t(cb, ca, sc, -y)
    u = dob.step(y, uc)
    assert type(u) is dtype, type(u)
    df2t(pb, pa, sp, float(u))
    out.append(repr(y))
print("\n".join(out))
)PY";

std::vector<double> runPythonLoop(const DobCase& s, const char* dtype) {
    const auto line = [](const std::vector<double>& v) {
        std::string t;
        for (double x : v) {
            t += shortestDouble(x) + " ";
        }
        return t + "\n";
    };
    std::string d;
    for (double v : s.loop.d) {
        d += shortestDouble(v) + "\n";
    }
    EXPECT_TRUE(test::writeFile(s.dir.filePath("loop.py"), kPythonLoop));
    EXPECT_TRUE(
        test::writeFile(s.dir.filePath("loop.txt"),
                        QByteArray::fromStdString(line(s.loop.plant.b) + line(s.loop.plant.a) +
                                                  line(s.loop.ctrl.b) + line(s.loop.ctrl.a))));
    EXPECT_TRUE(test::writeFile(s.dir.filePath("d.txt"), QByteArray::fromStdString(d)));
    const test::ProcessResult r = test::runProgram(
        QStringLiteral(WATERBED_TEST_PYTHON),
        {s.dir.filePath("loop.py"), s.dir.filePath("dob.py"), s.dir.filePath("loop.txt"),
         QString::fromLatin1(dtype), s.dir.filePath("d.txt")});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    std::vector<double> y;
    for (const QByteArray& l : r.out.split('\n')) {
        if (!l.isEmpty()) {
            y.push_back(l.toDouble());
        }
    }
    EXPECT_EQ(y.size(), s.loop.d.size());
    return y;
}

void writePythonExport(const DobCase& s, const std::string& arith) {
    ImplementationSpec spec = s.report.spec;
    EXPECT_EQ(arithmeticLabel(spec), arith);
    ExportBundle b = makeExportBundle("wafer-stage", s.built.loop.q, s.built.inverse, {});
    quantizeBundle(b, s.report);
    const QByteArray text = renderExport(b, ExportFormat::Python);
    EXPECT_TRUE(text.contains("class Dob:"));
    EXPECT_TRUE(text.contains("q_gain = "));
    EXPECT_TRUE(test::writeFile(s.dir.filePath("dob.py"), text));
}

/// A fixed-point case: the header (coefficients and the integer DOB step), a C driver closing
/// the loop of `ls` (default: the wafer stage) that prints y and the codes of y, u_c and u of
/// every sample, and the core's TargetDob on the same quantized filters.
struct FixedCase {
    LoopSpec loopSpec;
    BuiltProject built;
    Loop loop;
    QTemporaryDir dir;
    ImplementationReport report;
    ImplementationSpec spec;
    int delay = 0;
    double largestSignal = 0.0;  ///< of the double loop: max |y|, |u|, |u_c|, |d_hat|, peaks

    explicit FixedCase(const std::string& arith,
                       SectionStructure structure = SectionStructure::Df2t,
                       Rounding rounding = Rounding::Round, LoopSpec ls = {})
        : loopSpec(std::move(ls)),
          built(buildProject(preset(loopSpec.preset))),
          loop(makeLoop(built, loopSpec)) {
        spec = parseArith(arith, ImplementationSpec{}, "--arith");
        spec.structure = structure;
        spec.rounding = rounding;
        report = analyzeImplementation(built.loop.q, built.loop.zmPhatInv, spec);
        ExportBundle b = makeExportBundle(loopSpec.preset, built.loop.q, built.inverse, {});
        delay = b.dobDelay;
        // The signal full scale from the double loop's largest signal (as simulate --arith does).
        std::vector<double> peaks;
        double peak = 0.0;
        const std::vector<double> y =
            coreRun(loop, FixedDob(report.filters[0], report.filters[2], delay, structure), -1, 0,
                    &peaks, &peak);
        for (double p : peaks) {
            peak = std::max(peak, p);
        }
        largestSignal = std::max(peak, maxAbs(y));
        spec.signalFullScale = fullScaleFor(largestSignal);
        std::printf("%s %s: largest signal of the double loop %.4g, full scale %.4g\n",
                    loopSpec.preset.c_str(), arith.c_str(), largestSignal, *spec.signalFullScale);
        report.spec = spec;
        quantizeBundle(b, report);
        EXPECT_TRUE(test::writeFile(dir.filePath("dob.h"), renderExport(b, ExportFormat::C)));
        std::string d = driver(loop, "double");
        // The fixed step works on signal codes: convert y and u_c in, u out, and print the codes.
        const std::string call =
            "const double u = (double)waterbed_dob_step(&dob, (double)y, (double)uc);";
        const std::size_t at = d.find(call);
        EXPECT_NE(at, std::string::npos);
        d.replace(at, call.size(),
                  "const waterbed_dob_word yc = waterbed_dob_from_double(y);\n"
                  "        const waterbed_dob_word ucc = waterbed_dob_from_double(uc);\n"
                  "        const waterbed_dob_word uq = waterbed_dob_step(&dob, yc, ucc);\n"
                  "        const double u = waterbed_dob_to_double(uq);\n"
                  "        printf(\"%ld %ld %ld \", (long)yc, (long)ucc, (long)uq);");
        d.replace(d.find("    return 0;\n"), 0,
                  "    fprintf(stderr, \"%lu %lu\\n\", (unsigned long)dob.word_saturations, "
                  "(unsigned long)dob.acc_saturations);\n");
        EXPECT_TRUE(test::writeFile(dir.filePath("main.c"), QByteArray::fromStdString(d)));
    }
    TargetDob target() const { return {report.filters[0], report.filters[2], delay, spec}; }
};

struct FixedRun {
    std::vector<double> y;
    std::vector<std::array<std::int64_t, 3>> codes;  ///< y, u_c, u
    std::int64_t wordSat = 0, accSat = 0;
    bool countsRead = true;  ///< C run: the saturation counters were printed (core: always)
};

/// The loop with the core's integer engine.
FixedRun coreFixedRun(const Loop& l, TargetDob dob) {
    sim::Df2tFilter plant(l.plant), ctrl(l.ctrl);
    FixedRun r;
    const int sf = dob.signalFraction(), w = dob.spec().wordLength;
    for (int k = 0; k < kSamples; ++k) {
        const double y = plant.peek() + l.d[static_cast<std::size_t>(k)];
        const double uc = ctrl.step(-y);
        const std::int64_t yc = toSignalCode(y, sf, w), ucc = toSignalCode(uc, sf, w);
        const std::int64_t uq = dob.stepCode(yc, ucc);
        plant.step(fromSignalCode(uq, sf));
        r.y.push_back(y);
        r.codes.push_back({yc, ucc, uq});
    }
    r.wordSat = dob.wordSaturations();
    r.accSat = dob.accumulatorSaturations();
    return r;
}

FixedRun cFixedRun(const QString& cc, const FixedCase& c) {
    const QString exe = c.dir.filePath("fixed_" + QFileInfo(cc).fileName());
    const test::ProcessResult comp =
        test::runProgram(cc, {"-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O1", "-o",
                              exe, c.dir.filePath("main.c")});
    EXPECT_EQ(comp.exitCode, 0) << cc.toStdString() << ": " << comp.err.toStdString();
    FixedRun r;
    if (comp.exitCode != 0) {
        return r;
    }
    QProcess p;
    p.start(exe, {});
    p.waitForStarted();
    QByteArray in;
    for (double v : c.loop.d) {
        in += QByteArray::fromStdString(shortestDouble(v)) + "\n";
    }
    p.write(in);
    p.closeWriteChannel();
    p.waitForFinished(60000);
    for (const QByteArray& line : p.readAllStandardOutput().split('\n')) {
        const QList<QByteArray> f = line.split(' ');
        if (f.size() == 4) {
            r.codes.push_back({f[0].toLongLong(), f[1].toLongLong(), f[2].toLongLong()});
            r.y.push_back(f[3].toDouble());
        }
    }
    const QList<QByteArray> sat = p.readAllStandardError().trimmed().split(' ');
    r.countsRead = sat.size() == 2;
    if (r.countsRead) {
        r.wordSat = sat[0].toLongLong();
        r.accSat = sat[1].toLongLong();
    }
    return r;
}

/// The double FixedDob loop, optionally with a unit injection at sample 10 (FixedDob::inject).
std::vector<double> doubleRun(const FixedCase& c, int filter = -1, std::size_t k = 0) {
    return coreRun(c.loop,
                   FixedDob(c.report.filters[0], c.report.filters[2], c.delay, c.spec.structure),
                   filter, k);
}

double l1Response(const std::vector<double>& hit, const std::vector<double>& ref) {
    double l1 = 0.0;
    for (std::size_t i = 0; i < hit.size(); ++i) {
        l1 += std::abs(hit[i] - ref[i]);
    }
    return l1;
}

/// Fixed point against the double loop on the same quantized coefficients. The integer products
/// are exact and the coefficients are the quantized values FixedDob uses, so without saturation
/// the integer loop is the double loop plus its roundings, each at most e = 2^-S / 2 (round; 2^-S
/// floor), S the signal fraction length: three per DF2T section (y, s0, s1: each enters the first
/// state, directly or one sample later), the conversions of y (the inverse's input) and of u_c
/// (enters u), the inverse's output gain (enters d_r) and Q's (enters u). The loop is linear, so
/// |y_fixed - y_double| <= e (sum_k 3 ||h_k||_1 + ||h_y||_1 + ||h_dr||_1 + 2 ||h_u||_1), h the
/// response of y to a unit injection there (measured over the run) — exact, not first order.
double fixedBound(const FixedCase& c, const std::vector<double>& ref) {
    double sum = 0.0;
    for (int f = 0; f < 2; ++f) {
        const QuantizedFilter& q = c.report.filters[f == 0 ? 0 : 2];
        for (std::size_t k = 0; k < q.sections.size(); ++k) {
            sum += 3.0 * l1Response(doubleRun(c, f, k), ref);
        }
    }
    sum += l1Response(doubleRun(c, 3), ref) + l1Response(doubleRun(c, 4), ref) +
           2.0 * l1Response(doubleRun(c, 2), ref);
    const int sf = signalFractionLength(c.spec);
    return std::ldexp(c.spec.rounding == Rounding::Round ? 0.5 : 1.0, -sf) * sum;
}

}  // namespace

/// The Python export's Dob in float64 is the core's loop (the same operations in the same order).
TEST(ExportDob, PythonDoubleStepAgreesWithTheCoreLoop) {
    DobCase s("double");
    writePythonExport(s, "double");
    const std::vector<double> ref = coreRun(s.loop, s.dob);
    const std::vector<double> y = runPythonLoop(s, "float64");
    ASSERT_EQ(y.size(), ref.size());
    EXPECT_LE(maxDiff(y, ref), 1e-9 * maxAbs(ref));
}

/// The Python export's Dob with np.float32 does every DOB operation in single precision, in the
/// C step's order: it is the C float step to the bit (x86-64, no FMA contraction in C99 mode), so
/// the C test's round-off bound against the core's double loop holds for it as well.
TEST(ExportDob, PythonFloat32StepIsTheCFloatStep) {
    DobCase s("float32");
    writePythonExport(s, "float32");
    const std::vector<double> ref = coreRun(s.loop, s.dob);
    const std::vector<double> y = runPythonLoop(s, "float32");
    ASSERT_EQ(y.size(), ref.size());
    EXPECT_GT(maxDiff(y, ref), 0.0);  // single precision did run
    const CRun c = compileAndRun(QStringLiteral(WATERBED_TEST_CC), s.dir, s.loop);
    ASSERT_TRUE(c.ok);
    EXPECT_EQ(maxDiff(y, c.y), 0.0);
    std::printf("python float32: max |y_py - y_core| = %.3g, max |y_py - y_C| = %.3g\n",
                maxDiff(y, ref), maxDiff(y, c.y));
}

TEST(ExportDob, FixedPointCIsBitExactWithTheCoreEngine) {
    struct Variant {
        const char* arith;
        SectionStructure structure;
        Rounding rounding;
    };
    for (const Variant& v : {Variant{"q31", SectionStructure::Df2t, Rounding::Round},
                             Variant{"q23", SectionStructure::Df2t, Rounding::Floor},
                             Variant{"q15", SectionStructure::Df2t, Rounding::Round},
                             Variant{"q31", SectionStructure::Df1, Rounding::Floor}}) {
        SCOPED_TRACE(std::string(v.arith) + (v.structure == SectionStructure::Df1 ? " df1" : "") +
                     (v.rounding == Rounding::Floor ? " floor" : ""));
        FixedCase c(v.arith, v.structure, v.rounding);
        const FixedRun core = coreFixedRun(c.loop, c.target());
        for (const QString& cc : compilers()) {
            SCOPED_TRACE(cc.toStdString());
            const FixedRun r = cFixedRun(cc, c);
            ASSERT_EQ(r.codes.size(), static_cast<std::size_t>(kSamples));
            // The oracle: the core engine replays the C program's own input codes and must give
            // its u codes bit for bit (independent of the plant's double arithmetic) ...
            TargetDob replay = c.target();
            std::size_t mismatches = 0;
            for (const auto& s : r.codes) {
                mismatches += replay.stepCode(s[0], s[1]) != s[2];
            }
            EXPECT_EQ(mismatches, 0u);
            EXPECT_EQ(r.wordSat, replay.wordSaturations());
            EXPECT_EQ(r.accSat, replay.accumulatorSaturations());
            // ... and the closed loops agree bit for bit (the driver's plant is Df2tFilter's).
            std::size_t first = 0;
            while (first < r.codes.size() && first < core.codes.size() &&
                   r.codes[first] == core.codes[first] && r.y[first] == core.y[first]) {
                ++first;
            }
            EXPECT_EQ(first, r.codes.size()) << "first difference of the closed loops";
            EXPECT_EQ(r.codes, core.codes);
            EXPECT_EQ(r.y, core.y);
        }
    }
}

/// The wafer-stage loop needs 23 bits between its measured y (max 1.5) and its largest internal
/// signal (7.6e6, the double loop's peaks): one signal format cannot hold both, so even 32-bit
/// words saturate, and the engine must say so (saturation counts); the round-off bound
/// (fixedBound) holds only without saturation (FixedPointIsWithinTheDerivedBoundWithoutSaturation
/// checks it on loops that do not saturate).
TEST(ExportDob, FixedPointSaturationOfOneSignalFormatIsReported) {
    for (const char* a : {"q31", "q23"}) {
        SCOPED_TRACE(a);
        FixedCase c(a);
        const std::vector<double> ref = doubleRun(c);
        const FixedRun fx = coreFixedRun(c.loop, c.target());
        const double diff = maxDiff(fx.y, ref);
        std::printf(
            "%s: S = %d, max |y_fixed - y_double| = %.3g, max |y| %.3g, "
            "saturations %lld / %lld\n",
            a, signalFractionLength(c.spec), diff, maxAbs(ref), static_cast<long long>(fx.wordSat),
            static_cast<long long>(fx.accSat));
        if (fx.wordSat + fx.accSat == 0) {
            EXPECT_LE(diff, fixedBound(c, ref));
        } else {
            EXPECT_GT(diff, 0.1 * maxAbs(ref));  // saturation is visible in y, not a rounding
        }
        EXPECT_GT(fx.wordSat, 0);
    }
}

/// The largest |code| of y, u_c and u: the conversions toSignalCode / waterbed_dob_from_double
/// saturate without counting, so a run without saturation also needs these below the word's limit.
std::int64_t maxCode(const FixedRun& r) {
    std::int64_t m = 0;
    for (const auto& c : r.codes) {
        for (std::int64_t v : c) {
            m = std::max(m, v < 0 ? -v : v);
        }
    }
    return m;
}

/// fixedBound on loops whose signals one format holds: the automatic full scale (FixedCase, from
/// the double loop's largest signal) leaves no saturation, so |y_fixed - y_double| must stay
/// within the derived bound, for the core's engine and for the compiled C (bit-exact with it,
/// FixedPointCIsBitExactWithTheCoreEngine, but checked here on its own output). The loops: the
/// five-band preset (C = 0, P = z^-2, Q of five sharp bands at alpha 0.995) with a tone at its
/// 900 Hz band, and the active suspension (25th-order plant, FIR selective inverse, m = 8) with a
/// tone at its 70 Hz band, unit amplitude + N(0, 0.1^2). Measured on both: no saturation for q31,
/// q23 (round and floor) and q15 (docs/export-formats.md has the figures). The bound needs m > 0:
/// FixedDob::inject puts an error of u into u's history, which is where an error of u_c or of
/// Q's gain goes only when d_r uses z^-m u (m = 0 uses u_c - d_hat of the previous sample).
TEST(ExportDob, FixedPointIsWithinTheDerivedBoundWithoutSaturation) {
    struct Variant {
        const char* arith;
        Rounding rounding;
    };
    for (const LoopSpec& ls :
         {LoopSpec{"o-fig5-five-band", 900.0, 0.1}, LoopSpec{"active-suspension", 70.0, 0.1}}) {
        for (const Variant& v :
             {Variant{"q31", Rounding::Round}, Variant{"q23", Rounding::Round},
              Variant{"q23", Rounding::Floor}, Variant{"q15", Rounding::Round}}) {
            const std::string name =
                ls.preset + " " + v.arith + (v.rounding == Rounding::Floor ? " floor" : " round");
            SCOPED_TRACE(name);
            FixedCase c(v.arith, SectionStructure::Df2t, v.rounding, ls);
            ASSERT_GT(c.delay, 0);
            const std::vector<double> ref = doubleRun(c);
            const double bound = fixedBound(c, ref);
            // A bound of 0 or infinity (or NaN) would make the check below meaningless.
            ASSERT_TRUE(std::isfinite(bound));
            ASSERT_GT(bound, 0.0);
            const std::int64_t codeLimit = (std::int64_t{1} << (c.spec.wordLength - 1)) - 1;
            const FixedRun core = coreFixedRun(c.loop, c.target());
            EXPECT_EQ(core.wordSat, 0);
            EXPECT_EQ(core.accSat, 0);
            EXPECT_LT(maxCode(core), codeLimit);
            const double diff = maxDiff(core.y, ref);
            std::printf(
                "%s: S = %d, max |y| %.4g, saturations %lld / %lld, core max |y_fixed - "
                "y_double| = %.4g, bound %.4g, ratio %.4f\n",
                name.c_str(), signalFractionLength(c.spec), maxAbs(ref),
                static_cast<long long>(core.wordSat), static_cast<long long>(core.accSat), diff,
                bound, diff / bound);
            EXPECT_GT(diff, 0.0);  // the integer loop did round
            EXPECT_LE(diff, bound);
            for (const QString& cc : compilers()) {
                SCOPED_TRACE(cc.toStdString());
                const FixedRun r = cFixedRun(cc, c);
                ASSERT_EQ(r.y.size(), static_cast<std::size_t>(kSamples));
                ASSERT_TRUE(r.countsRead);
                EXPECT_EQ(r.wordSat, 0);
                EXPECT_EQ(r.accSat, 0);
                EXPECT_LT(maxCode(r), codeLimit);
                const double cdiff = maxDiff(r.y, ref);
                std::printf("%s: %s max |y_C - y_double| = %.4g, bound %.4g, ratio %.4f\n",
                            name.c_str(), QFileInfo(cc).fileName().toStdString().c_str(), cdiff,
                            bound, cdiff / bound);
                EXPECT_GT(cdiff, 0.0);
                EXPECT_LE(cdiff, bound);
            }
        }
    }
}

/// The float32 engine of the core (TargetDob) against the exported float step: the same
/// operations in the same order, each rounded to float, so the loops agree bit for bit.
TEST(ExportDob, Float32CIsBitExactWithTheCoreFloatEngine) {
    DobCase s("float32");
    ImplementationSpec spec = parseArith("float32", ImplementationSpec{}, "--arith");
    ExportBundle b = makeExportBundle("wafer-stage", s.built.loop.q, s.built.inverse, {});
    TargetDob t(s.report.filters[0], s.report.filters[2], b.dobDelay, spec);
    sim::Df2tFilter plant(s.loop.plant), ctrl(s.loop.ctrl);
    std::vector<double> ys;
    for (int k = 0; k < kSamples; ++k) {
        const double y = plant.peek() + s.loop.d[static_cast<std::size_t>(k)];
        const double uc = ctrl.step(-y);
        plant.step(t.step(y, uc));
        ys.push_back(y);
    }
    for (const QString& cc : compilers()) {
        SCOPED_TRACE(cc.toStdString());
        const CRun r = compileAndRun(cc, s.dir, s.loop);
        ASSERT_TRUE(r.ok);
        EXPECT_EQ(r.y, ys);
    }
}

}  // namespace waterbed::io
