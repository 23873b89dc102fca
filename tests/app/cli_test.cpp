// The `waterbed` executable end to end: outputs parse and carry the keys and the core's
// numbers; every bad input exits with 2, names the field on stderr and leaves no output file.

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <cmath>

#include "core/frequency_grid.h"
#include "core/loop_analysis.h"
#include "core/presets.h"
#include "core/responses.h"
#include "core/waterbed_metrics.h"
#include "io/export.h"
#include "io/project_io.h"
#include "test_util.h"

namespace waterbed::app {
namespace {

using namespace waterbed::io;  // the writers the tests prepare files with

using test::ProcessResult;
using test::readFile;
using test::runWaterbed;
using test::writeFile;

QJsonObject parseObject(const QByteArray& text) {
    QJsonParseError err{};
    const QJsonDocument d = QJsonDocument::fromJson(text, &err);
    EXPECT_EQ(err.error, QJsonParseError::NoError) << err.errorString().toStdString() << "\n"
                                                   << text.toStdString();
    EXPECT_TRUE(d.isObject());
    return d.object();
}

/// Expects exit code 2, a message naming `field` on stderr, nothing on stdout and no file
/// at `out`.
void expectBadInput(QStringList args, const QString& field, const QString& out) {
    SCOPED_TRACE(args.join(' ').toStdString());
    const ProcessResult r = runWaterbed(args);
    EXPECT_EQ(r.exitCode, 2) << r.err.toStdString();
    EXPECT_TRUE(r.err.contains(field.toUtf8())) << "stderr: " << r.err.toStdString();
    EXPECT_TRUE(r.out.isEmpty()) << r.out.toStdString();
    EXPECT_FALSE(QFile::exists(out));
}

TEST(Cli, HelpListsEveryCommand) {
    const ProcessResult r = runWaterbed({"--help"});
    ASSERT_EQ(r.exitCode, 0);
    for (const char* c : {"design", "analyze", "response", "export", "presets"}) {
        EXPECT_TRUE(r.out.contains(QByteArray("  ") + c + " ")) << c << "\n" << r.out.toStdString();
    }
    // No subcommand: help as well (the design window will take this over).
    EXPECT_EQ(runWaterbed({}).out, r.out);
    const ProcessResult d = runWaterbed({"design", "--help"});
    EXPECT_EQ(d.exitCode, 0);
    EXPECT_TRUE(d.out.contains("Usage: waterbed design")) << d.out.toStdString();
    EXPECT_TRUE(d.out.contains("--alpha"));
}

TEST(Cli, Version) {
    const ProcessResult r = runWaterbed({"--version"});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_EQ(r.out.trimmed(), QByteArray("waterbed " WATERBED_VERSION));
}

TEST(Cli, UnknownCommandAndOption) {
    ProcessResult r = runWaterbed({"desing"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("desing"));
    r = runWaterbed({"design", "--preset", "wafer-stage", "--alpah", "0.9"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("alpah")) << r.err.toStdString();
}

TEST(Cli, PresetsListsEveryPreset) {
    const ProcessResult r = runWaterbed({"presets"});
    ASSERT_EQ(r.exitCode, 0);
    for (const PresetInfo& p : presetList()) {
        EXPECT_TRUE(r.out.contains(QByteArray::fromStdString(p.name))) << p.name;
    }
    const QJsonObject j = parseObject(runWaterbed({"presets", "--json"}).out);
    EXPECT_EQ(j["presets"].toArray().size(), static_cast<qsizetype>(presetList().size()));
}

TEST(Cli, DesignJsonHasTheKeysAndTheCoreNumbers) {
    const ProcessResult r = runWaterbed({"design", "--preset", "wafer-stage", "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QJsonObject o = parseObject(r.out);
    const BuiltProject b = buildProject(preset("wafer-stage"));
    const QDesign& q = b.loop.q;

    const QJsonObject jq = o["q"].toObject();
    ASSERT_TRUE(jq["num"].isArray() && jq["den"].isArray() && jq["sos"].isArray());
    std::vector<double> num, den;
    for (const QJsonValue& v : jq["num"].toArray())
        num.push_back(v.toDouble());
    for (const QJsonValue& v : jq["den"].toArray())
        den.push_back(v.toDouble());
    EXPECT_EQ(num, q.qNum().coeffs());
    EXPECT_EQ(den, q.qDen().coeffs());
    const std::vector<SosRow> rows = q.qSos().rows();
    ASSERT_EQ(jq["sos"].toArray().size(), static_cast<qsizetype>(rows.size()));
    for (qsizetype i = 0; i < jq["sos"].toArray().size(); ++i) {
        const QJsonArray row = jq["sos"].toArray()[i].toArray();
        ASSERT_EQ(row.size(), 6);
        for (int c = 0; c < 6; ++c) {
            EXPECT_EQ(row[c].toDouble(),
                      rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)]);
        }
    }
    ASSERT_TRUE(o["k"].isArray());
    EXPECT_EQ(o["k"].toArray().size(), static_cast<qsizetype>(q.k().size()));

    const WaterbedMetrics m = designMetrics(q);
    const QJsonObject jm = o["metrics"].toObject();
    EXPECT_EQ(jm["peakAmplification"].toObject()["value"].toDouble(), m.peakAmplification.value);
    EXPECT_EQ(jm["peakAmplification"].toObject()["hz"].toDouble(), m.peakAmplification.hz);
    EXPECT_EQ(jm["bodeIntegral"].toObject()["numeric"].toDouble(), m.bodeNumeric);
    EXPECT_EQ(jm["bodeIntegral"].toObject()["theory"].toDouble(), m.bodeTheory);
    EXPECT_EQ(jm["bandAttenuationDb"].toArray().size(), 1);
    ASSERT_FALSE(jm["stopbands"].toArray().isEmpty());
    const QJsonObject sb = jm["stopbands"].toArray()[0].toObject();
    EXPECT_LT(sb["loHz"].toDouble(), 100.0);
    EXPECT_GT(sb["hiHz"].toDouble(), 100.0);
    EXPECT_TRUE(jm["qStable"].isBool());
    EXPECT_TRUE(o["warnings"].isArray());
    EXPECT_EQ(o["alpha"].toDouble(), 0.98);
    EXPECT_EQ(o["widthHz"].toArray()[0].toDouble(), alphaToWidthHz(0.98, 100.0, 2500.0));
    EXPECT_TRUE(o["diophantineResidual"].isDouble());
}

/// Issue 17: alpha = 0.9995 at fs = 26.4 kHz is fine in double and short in 16 bits, and
/// `design --json` says so before anything is exported.
TEST(Cli, DesignJsonWarnsAboutTheTargetArithmetic) {
    const QStringList base{"design", "--fs",   "26400",  "--m",     "2",      "--band", "1000",
                           "--band", "1100",   "--band", "1200",    "--band", "1300",   "--band",
                           "1400",   "--band", "1500",   "--alpha", "0.9995", "--json"};
    const ProcessResult d = runWaterbed(base + QStringList{"--arith", "double"});
    ASSERT_EQ(d.exitCode, 0) << d.err.toStdString();
    const QJsonObject od = parseObject(d.out);
    EXPECT_TRUE(od["warnings"].toArray().isEmpty());
    EXPECT_EQ(od["implementation"].toObject()["label"].toString(), "double");
    EXPECT_TRUE(od["implementation"].toObject()["stable"].toBool());

    const ProcessResult q = runWaterbed(base + QStringList{"--arith", "q15"});
    ASSERT_EQ(q.exitCode, 0) << q.err.toStdString();
    const QJsonObject oq = parseObject(q.out);
    const QJsonObject impl = oq["implementation"].toObject();
    EXPECT_EQ(impl["label"].toString(), "Q16 auto");
    EXPECT_EQ(impl["wordLength"].toInt(), 16);
    const QJsonArray bands = impl["bands"].toArray();
    ASSERT_EQ(bands.size(), 6);
    bool anyShort = false;
    for (const QJsonValue& b : bands) {
        anyShort = anyShort || b.toObject()["shortOfMargin"].toBool();
        EXPECT_TRUE(b.toObject().contains("shiftHz"));
        EXPECT_TRUE(b.toObject().contains("attenuationDb"));
    }
    EXPECT_TRUE(anyShort || !impl["stable"].toBool());
    ASSERT_FALSE(oq["warnings"].toArray().isEmpty());
    EXPECT_TRUE(oq["warnings"].toArray()[0].toString().startsWith("implementation Q16 auto"));
    const QJsonArray secs = impl["filters"].toObject()["q"].toObject()["sections"].toArray();
    ASSERT_EQ(secs.size(), 6);
    EXPECT_EQ(secs[0].toObject()["fractionLength"].toInt(), 14);  // |a1| < 2: Q2.14
    EXPECT_GT(secs[0].toObject()["poleRadius"].toDouble(), 0.999);
}

TEST(Cli, CommandLineOverridesTheProject) {
    const QJsonObject o =
        parseObject(runWaterbed({"design", "--preset", "wafer-stage", "--alpha", "0.95", "--band",
                                 "100", "--band", "300", "--method", "multi", "--json"})
                        .out);
    const QJsonObject d = o["design"].toObject();
    EXPECT_EQ(d["alpha"].toDouble(), 0.95);
    EXPECT_EQ(d["bands"].toArray().size(), 2);
    EXPECT_EQ(d["method"].toString(), QStringLiteral("multi"));
    EXPECT_EQ(o["metrics"].toObject()["bandAttenuationDb"].toArray().size(), 2);
    EXPECT_TRUE(o["k"].isNull());  // multi-Q: K is IIR (O eq. 14)

    // No project: the options alone describe the design.
    const QJsonObject z =
        parseObject(runWaterbed({"design", "--fs", "2500", "--m", "2", "--band", "100", "--zero",
                                 "dc", "--zero", "pair:0.85:200", "--eta", "0.9", "--json"})
                        .out);
    EXPECT_EQ(z["design"].toObject()["fixedZeros"].toArray().size(), 2);
    EXPECT_EQ(z["design"].toObject()["eta"].toDouble(), 0.9);
}

TEST(Cli, WidthIsConvertedToAlpha) {
    const ProcessResult r =
        runWaterbed({"design", "--fs", "2500", "--band", "100", "--width", "10", "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QJsonObject o = parseObject(r.out);
    EXPECT_NEAR(o["widthHz"].toArray()[0].toDouble(), 10.0, 1e-9);
    EXPECT_EQ(o["alpha"].toDouble(), widthHzToAlpha(10.0, 100.0, 2500.0));
}

TEST(Cli, DesignTextSummary) {
    const ProcessResult r = runWaterbed({"design", "--preset", "o-sec2.3-multi"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains("multi-Q"));
    EXPECT_TRUE(r.out.contains("stop band"));
    EXPECT_TRUE(r.out.contains("Bode integral"));
}

TEST(Cli, AnalyzeJsonHasTheKeys) {
    const ProcessResult r = runWaterbed({"analyze", "--preset", "wafer-stage", "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QJsonObject o = parseObject(r.out);
    const LoopAnalysis a = analyzeLoop(buildProject(preset("wafer-stage")).loop);
    EXPECT_EQ(o["stable"].toBool(), a.stable);
    EXPECT_EQ(o["maxPoleRadius"].toDouble(), a.maxPoleRadius);
    const QJsonObject b = o["baseline"].toObject();
    EXPECT_EQ(b["gainMarginDb"].toDouble(), a.gainMarginDb);
    EXPECT_EQ(b["phaseMarginDeg"].toDouble(), a.phaseMarginDeg);
    EXPECT_EQ(b["crossoverHz"].toDouble(), a.crossoverHz);
    EXPECT_EQ(o["robustMargin"].toObject()["ratio"].toDouble(), a.robustMargin.value);
    EXPECT_EQ(o["robustMargin"].toObject()["hz"].toDouble(), a.robustMargin.hz);
    EXPECT_EQ(o["peakSensitivity"].toObject()["value"].toDouble(), a.peakSensitivity.value);
    EXPECT_EQ(o["peakSensitivity"].toObject()["hz"].toDouble(), a.peakSensitivity.hz);
    // Text form too.
    EXPECT_TRUE(runWaterbed({"analyze", "--preset", "wafer-stage"}).out.contains("phase margin"));
}

TEST(Cli, ResponseCsv) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString out = dir.filePath(QStringLiteral("r.csv"));
    const ProcessResult r =
        runWaterbed({"response", "--preset", "wafer-stage", "--points", "300", "--csv", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList lines =
        QString::fromUtf8(readFile(out)).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    ASSERT_FALSE(lines.isEmpty());
    EXPECT_EQ(lines[0], QStringLiteral("hz,q_db,q_deg,one_minus_zmq_db,one_minus_zmq_deg,s0_db,"
                                       "s_db,s_deg,t_db,l_db,l_deg"));
    const LoopModel loop = buildProject(preset("wafer-stage")).loop;
    GridOptions g;
    g.points = 300;
    const std::vector<double> hz = frequencyGrid(loop, g);
    const Responses resp = computeResponses(loop, hz);
    ASSERT_EQ(lines.size(), static_cast<qsizetype>(hz.size()) + 1);
    for (std::size_t i = 0; i < hz.size(); ++i) {
        const QStringList cells = lines[static_cast<qsizetype>(i) + 1].split(QLatin1Char(','));
        ASSERT_EQ(cells.size(), 11);
        // 15 significant digits, exactly as the core computed them.
        EXPECT_EQ(cells[0], QString::asprintf("%.15g", hz[i]));
        EXPECT_EQ(cells[1], QString::asprintf("%.15g", resp.qDb[i]));
        EXPECT_EQ(cells[3], QString::asprintf("%.15g", resp.omDb[i]));
        EXPECT_EQ(cells[6], QString::asprintf("%.15g", resp.sDb[i]));
    }
}

TEST(Cli, ExportWritesEveryFormat) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    for (const char* f : {"json", "csv", "matlab", "python", "c"}) {
        const QString out = dir.filePath(QStringLiteral("e.") + f);
        const ProcessResult r =
            runWaterbed({"export", "--preset", "wafer-stage", "--format", f, "--out", out});
        ASSERT_EQ(r.exitCode, 0) << f << ": " << r.err.toStdString();
        const BuiltProject b = buildProject(preset("wafer-stage"));
        const QByteArray expected =
            renderExport(makeExportBundle("wafer-stage", b.loop.q, b.inverse, b.warnings),
                         parseExportFormat(QString::fromLatin1(f), "--format"));
        EXPECT_EQ(readFile(out), expected) << f;
    }
}

TEST(Cli, ProjectFileIsReadAndOverridden) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("p.json"));
    saveProject(preset("o-sec2.3-direct"), path);
    const QJsonObject o =
        parseObject(runWaterbed({"design", "--project", path, "--alpha", "0.99", "--json"}).out);
    EXPECT_EQ(o["design"].toObject()["fs"].toDouble(), 26400.0);
    EXPECT_EQ(o["alpha"].toDouble(), 0.99);
}

class CliBadInput : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_TRUE(m_dir.isValid()); }
    QString out() const { return m_dir.filePath(QStringLiteral("out.json")); }
    /// design --preset wafer-stage <extra> --json --out FILE must fail naming `field`.
    void design(const QStringList& extra, const QString& field) {
        expectBadInput(QStringList{"design", "--preset", "wafer-stage"} + extra +
                           QStringList{"--json", "--out", out()},
                       field, out());
    }
    QTemporaryDir m_dir;
};

TEST_F(CliBadInput, NanAndInfinity) {
    for (const char* v : {"nan", "NaN", "inf", "-inf", "1e999", "abc", ""}) {
        design({"--alpha", v}, "--alpha");
    }
    design({"--fs", "nan"}, "--fs");
    design({"--band", "inf"}, "--band");
    design({"--beta", "nan"}, "--beta");
    design({"--gain", "inf"}, "--gain");
    design({"--eta", "nan"}, "--eta");
    design({"--zero", "pair:nan:200"}, "--zero");
}

TEST_F(CliBadInput, AlphaBetaGainEtaRanges) {
    design({"--alpha", "0"}, "design.alpha");
    design({"--alpha", "1"}, "design.alpha");
    design({"--alpha", "1.5"}, "design.alpha");
    design({"--beta", "0.5"}, "design.beta");
    design({"--beta", "1.1"}, "design.beta");
    design({"--gain", "0"}, "design.g");
    design({"--gain", "1.5"}, "design.g");
    design({"--eta", "0"}, "design.eta");
    design({"--eta", "1.2"}, "design.eta");
    design({"--alpha", "0.9", "--width", "10"}, "--width");
}

TEST_F(CliBadInput, BandsAndDelay) {
    design({"--band", "0"}, "design.bands[0]");
    design({"--band", "-5"}, "design.bands[0]");
    design({"--band", "1250"}, "design.bands[0]");
    design({"--band", "100", "--band", "100"}, "design.bands[1]");
    QStringList many;
    for (int i = 1; i <= 25; ++i)
        many << "--band" << QString::number(40 * i);
    design(many, "design.bands");
    design({"--m", "-1"}, "design.m");
    design({"--m", "21"}, "design.m");
    design({"--m", "2.5"}, "--m");
}

TEST_F(CliBadInput, Arithmetic) {
    design({"--arith", "q3.14"}, "--arith");
    design({"--arith", "float"}, "--arith");
    design({"--arith", "q1.15"}, "implementation.fractionLength");
}

TEST_F(CliBadInput, WordsAndSources) {
    design({"--method", "fancy"}, "--method");
    design({"--zero", "triple"}, "--zero");
    expectBadInput({"design", "--preset", "no-such-preset", "--json", "--out", out()}, "preset",
                   out());
    expectBadInput({"design", "--project", m_dir.filePath("missing.json"), "--out", out()},
                   "missing.json", out());
    expectBadInput({"analyze", "--json", "--out", out()}, "--project", out());
    expectBadInput({"export", "--preset", "wafer-stage", "--format", "xls", "--out", out()},
                   "--format", out());
    expectBadInput({"response", "--preset", "wafer-stage", "--points", "1", "--csv", out()},
                   "--points", out());
    expectBadInput({"response", "--preset", "wafer-stage", "--alpha", "2", "--csv", out()},
                   "design.alpha", out());
}

TEST_F(CliBadInput, BrokenProjectFiles) {
    const QByteArray good = serializeProject(preset("wafer-stage"));
    const QString truncated = m_dir.filePath(QStringLiteral("truncated.json"));
    ASSERT_TRUE(writeFile(truncated, good.left(good.size() / 2)));
    expectBadInput({"design", "--project", truncated, "--json", "--out", out()},
                   "truncated.json:", out());
    const QString malformed = m_dir.filePath(QStringLiteral("malformed.json"));
    ASSERT_TRUE(writeFile(malformed, "{\"format\": \"waterbed-project\", version: 1}"));
    expectBadInput({"analyze", "--project", malformed, "--json", "--out", out()}, "malformed",
                   out());
    const QString v2 = m_dir.filePath(QStringLiteral("v2.json"));
    QJsonObject o = projectToJson(preset("wafer-stage"));
    o["version"] = 2;
    ASSERT_TRUE(writeFile(v2, QJsonDocument(o).toJson()));
    expectBadInput({"export", "--project", v2, "--format", "c", "--out", out()}, "version", out());
    const QString zeroDen = m_dir.filePath(QStringLiteral("zeroden.json"));
    o = projectToJson(preset("o-sec2.3-direct"));
    QJsonObject plant = o["plant"].toObject();
    plant["den"] = QJsonArray{0.0};
    o["plant"] = plant;
    ASSERT_TRUE(writeFile(zeroDen, QJsonDocument(o).toJson()));
    expectBadInput({"design", "--project", zeroDen, "--out", out()}, "plant.den", out());
}

TEST_F(CliBadInput, FailedRunKeepsThePreviousOutput) {
    ASSERT_TRUE(writeFile(out(), "previous"));
    const ProcessResult r = runWaterbed(
        {"design", "--preset", "wafer-stage", "--alpha", "7", "--json", "--out", out()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(readFile(out()), QByteArray("previous"));
}

}  // namespace
}  // namespace waterbed::app

namespace waterbed::app {
namespace {

// Issue #3: `waterbed simulate` -- keys, the project's simulation section, bad input.
TEST(CliSimulate, JsonHasTheKeysAndTheProjectScenarioIsUsed) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    ProjectDocument d;
    d.project = preset("wafer-stage");
    sim::Scenario s;
    sim::Tone t;
    t.hz = 40.0;
    t.amplitude = 1.0;
    s.tones = {t};
    s.seconds = 3.0;
    s.settleSeconds = 1.5;
    s.sensorNoiseStd = 1e-7;
    s.paa.guessHz = {48.0};
    d.scenario = s;
    const QString path = dir.filePath(QStringLiteral("sim.json"));
    saveProjectDocument(d, path);
    const QString csv = dir.filePath(QStringLiteral("ts.csv"));
    const ProcessResult r = runWaterbed(
        {"simulate", "--project", path, "--baseline-3sigma", "2e-4", "--json", "--csv", csv});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QJsonObject o = parseObject(r.out);
    for (const char* k : {"sigma3", "reduction", "frequencies", "globalAttenuationDb",
                          "transientSeconds", "diverged", "warnings"})
        EXPECT_TRUE(o.contains(QLatin1String(k))) << k;
    for (const char* k : {"before", "afterOverall", "afterSteady"})
        EXPECT_TRUE(o["sigma3"].toObject()[QLatin1String(k)].isDouble()) << k;
    EXPECT_GT(o["reduction"].toObject()["steady"].toDouble(), 0.99);
    EXPECT_EQ(o["frequencies"].toObject()["true"].toArray()[0].toDouble(), 40.0);
    EXPECT_NEAR(o["frequencies"].toObject()["estimated"].toArray()[0].toDouble(), 40.0, 0.5);
    EXPECT_NEAR(o["sigma3"].toObject()["before"].toDouble(), 2e-4, 2e-5);
    const QByteArray ts = readFile(csv);
    EXPECT_TRUE(ts.startsWith("t,y_baseline,y,"));
    EXPECT_EQ(ts.count('\n'), 3 * 2500 + 1);
}

TEST(CliSimulate, BadScenariosExitTwoAndWriteNothing) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString csv = dir.filePath(QStringLiteral("ts.csv"));
    auto bad = [&](QStringList extra, const QString& field) {
        expectBadInput(QStringList{"simulate", "--preset", "wafer-stage", "--csv", csv} + extra,
                       field, csv);
    };
    {
        // No disturbance at all: a scenario without tones. (Without --tone and without a
        // "simulation" section the run is the window's starting scenario, issue 10.)
        const QString noTones = dir.filePath(QStringLiteral("no-tones.json"));
        saveProjectDocument(ProjectDocument{preset("wafer-stage"), sim::Scenario{}}, noTones);
        expectBadInput({"simulate", "--project", noTones, "--csv", csv}, "--tone", csv);
    }
    bad({"--tone", "2000:1"}, "simulation.tones[0].hz");  // above Nyquist
    bad({"--tone", "18:1", "--noise", "-1"}, "simulation.sensorNoiseStd");
    bad({"--tone", "18:1", "--paa", "lms"}, "--paa");
    bad({"--tone", "18:nan"}, "--tone");
    bad({"--tone", "18:1", "--seconds", "0"}, "simulation.seconds");
}

}  // namespace
}  // namespace waterbed::app
