// The loop on the command line (issue 13): --plant / --controller as MATLAB lines, --plant-mat,
// --plant-file, --save-project, the withDob margins of `analyze`, --frf for analyze and
// response; bad input exits with 2 and names the option.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <cmath>
#include <numbers>

#include "core/loop_analysis.h"
#include "core/measured_analysis.h"
#include "core/presets.h"
#include "io/project_io.h"
#include "test_util.h"

namespace waterbed::app {
namespace {

using test::ProcessResult;
using test::readFile;
using test::runWaterbed;
using test::writeFile;

const char* kHddPlant = "tf([1.448 3.685 0.1836], [1 -1.978 0.9788 0], 1/26400)";
// designPiLead(P, 26400, 800, 10, 80), as tests/core/hdd_servo_test.cpp: printed with %.17g.
QString hddController() {
    const TransferFunction p =
        TransferFunction::fromZ({1.448, 3.685, 0.1836}, {1, -1.978, 0.9788, 0}, "plant");
    const Zpk c = designPiLead(p, 26400.0, 800.0, 10.0, 80.0);
    auto num = [](double v) { return QString::number(v, 'g', 17); };
    return QStringLiteral("zpk([%1 %2], [%3 %4], %5, 1/26400)")
        .arg(num(c.zeros[0].real()), num(c.zeros[1].real()), num(c.poles[0].real()),
             num(c.poles[1].real()), num(c.k));
}

QJsonObject json(const ProcessResult& r) {
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    return QJsonDocument::fromJson(r.out).object();
}

TEST(CliLoop, HddPlantAndControllerFromTheCommandLine) {
    QTemporaryDir dir;
    const QString saved = dir.filePath("hdd.json");
    const QJsonObject o = json(
        runWaterbed({"analyze", "--plant", kHddPlant, "--controller", hddController(), "--band",
                     "4000", "--alpha", "0.98", "--m", "1", "--json", "--save-project", saved}));
    EXPECT_TRUE(o["stable"].toBool());
    const QJsonObject b = o["baseline"].toObject();
    EXPECT_TRUE(b["stable"].toBool());
    EXPECT_NEAR(b["crossoverHz"].toDouble(), 800.0, 1.0);
    const QJsonObject w = o["withDob"].toObject();
    for (const char* k : {"gainMarginDb", "phaseMarginDeg", "crossoverHz", "modulusMargin"}) {
        EXPECT_TRUE(w[k].isDouble()) << k;
    }
    // The warning about the zero outside the unit circle reaches the user.
    EXPECT_TRUE(
        QJsonDocument(o["warnings"].toArray()).toJson().contains("outside the unit circle"));
    // The saved project is the loop that was analysed.
    const Project p = io::loadProject(saved);
    EXPECT_EQ(p.design.fs, 26400.0);
    EXPECT_EQ(p.plant.num, (std::vector<double>{1.448, 3.685, 0.1836}));
    const LoopAnalysis a = analyzeLoop(buildProject(p).loop);
    EXPECT_EQ(w["phaseMarginDeg"].toDouble(), a.withDob.phaseMargin->phaseMarginDeg);
    EXPECT_EQ(w["modulusMargin"].toDouble(), a.withDob.modulusMargin);
}

TEST(CliLoop, OpenBaselineSaysNoCrossover) {  // issue 13: null plus a reason, not 0
    const QJsonObject o = json(runWaterbed({"analyze", "--preset", "o-sec2.3-direct", "--json"}));
    const QJsonObject b = o["baseline"].toObject();
    EXPECT_TRUE(b["phaseMarginDeg"].isNull());
    EXPECT_TRUE(b["crossoverHz"].isNull());
    EXPECT_TRUE(b["noCrossoverReason"].toString().contains("no crossover"));
    const ProcessResult t = runWaterbed({"analyze", "--preset", "o-sec2.3-direct"});
    EXPECT_TRUE(t.out.contains("no crossover")) << t.out.toStdString();
    EXPECT_FALSE(t.out.contains("phase margin 0 deg"));
}

TEST(CliLoop, WaferStageLowerGainMargin) {
    const QJsonObject b =
        json(runWaterbed({"analyze", "--preset", "wafer-stage", "--json"}))["baseline"].toObject();
    EXPECT_NEAR(b["lowerGainMarginDb"].toDouble(), -20.9, 0.05);
    EXPECT_NEAR(b["lowerGainMarginHz"].toDouble(), 7.5, 0.05);
    EXPECT_GE(b["phaseCrossovers"].toArray().size(), 2);
}

TEST(CliLoop, UnstableLoopGetsNoMarginsAndIsNotRobustlyStable) {
    // The wafer stage with its controller gain times 100: the baseline loop is unstable.
    Project p = preset("wafer-stage");
    p.controller.k *= 100;
    QTemporaryDir dir;
    const QString f = dir.filePath("u.json");
    io::saveProject(p, f);
    const QJsonObject o = json(runWaterbed({"analyze", "--project", f, "--json"}));
    EXPECT_FALSE(o["stable"].toBool());
    EXPECT_FALSE(o["robustlyStable"].toBool());
    const QJsonObject b = o["baseline"].toObject();
    EXPECT_FALSE(b["stable"].toBool());
    EXPECT_TRUE(b["gainMarginDb"].isNull());
    EXPECT_TRUE(b["phaseMarginDeg"].isNull());
    EXPECT_TRUE(b["marginsReason"].toString().contains("unstable"));
    const ProcessResult t = runWaterbed({"analyze", "--project", f});
    EXPECT_FALSE(t.out.contains("robustly stable")) << t.out.toStdString();
    EXPECT_FALSE(t.out.contains("gain margin")) << t.out.toStdString();
}

TEST(CliLoop, MeasuredFrfSampledFromTheModel) {
    const BuiltProject built = buildProject(preset("wafer-stage"));
    QByteArray csv = "# sampled from the model\nhz, re, im\n";
    for (double f = 2.0; f < 1400.0; f *= 1.05) {  // the last few above fs/2 = 1250 Hz
        const std::complex<double> v =
            built.loop.plant.evalW(2 * std::numbers::pi * f / built.loop.fs);
        csv += QByteArray::number(f, 'g', 17) + "," + QByteArray::number(v.real(), 'g', 17) + "," +
               QByteArray::number(v.imag(), 'g', 17) + "\n";
    }
    QTemporaryDir dir;
    const QString frf = dir.filePath("m.csv");
    writeFile(frf, csv);
    const QJsonObject o =
        json(runWaterbed({"analyze", "--preset", "wafer-stage", "--frf", frf, "--json"}));
    const QJsonObject m = o["measured"].toObject();
    ASSERT_FALSE(m.isEmpty());
    EXPECT_GT(m["dropped"].toInt(), 0);
    // A model-sampled FRF: the measured ratio and peak are the model's at those points, below the
    // model's (refined) maxima.
    EXPECT_LE(m["peakSensitivity"].toObject()["value"].toDouble(),
              o["peakSensitivity"].toObject()["value"].toDouble() * (1 + 1e-9));
    EXPECT_LE(m["robustMargin"].toObject()["ratio"].toDouble(),
              o["robustMargin"].toObject()["ratio"].toDouble() * (1 + 1e-9));
    EXPECT_TRUE(QJsonDocument(o["warnings"].toArray()).toJson().contains("fs/2"));

    const ProcessResult r = runWaterbed({"response", "--preset", "wafer-stage", "--frf", frf});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QList<QByteArray> lines = r.out.trimmed().split('\n');
    EXPECT_EQ(lines.size() - 1, m["points"].toInt());
    EXPECT_TRUE(lines[1].startsWith("2,"));
}

TEST(CliLoop, MatAndCoefficientFiles) {
    const QString mat =
        QStringLiteral(WATERBED_SOURCE_DIR "/tests/io/data/active-suspension/model_sec.mat");
    // The benchmark's secondary path (zinv), 800 Hz from the file's Ts; C = 0. Its double zero at
    // DC is read: the default nominal inverse (gain matched at DC) is refused, naming the field.
    const ProcessResult dc = runWaterbed({"design", "--plant-mat", mat + ":B,A", "--mat-form",
                                          "zinv", "--band", "70", "--alpha", "0.95", "--json"});
    EXPECT_EQ(dc.exitCode, 2);
    EXPECT_TRUE(dc.err.contains("inverse.matchHz")) << dc.err.toStdString();
    EXPECT_TRUE(dc.err.contains("1.73e-17")) << dc.err.toStdString();
    // On the active-suspension preset (a selective inverse) the same .mat plant designs at 800 Hz.
    const QJsonObject o =
        json(runWaterbed({"design", "--preset", "active-suspension", "--plant-mat", mat + ":B,A",
                          "--mat-form", "zinv", "--band", "70", "--alpha", "0.95", "--json"}));
    EXPECT_EQ(o["design"].toObject()["fs"].toDouble(), 800.0);
    QTemporaryDir dir;
    const QString coef = dir.filePath("p.txt");
    writeFile(coef, "num: 1.448 3.685 0.1836\nden: 1 -1.978 0.9788 0\nfs: 26400\n");
    EXPECT_EQ(runWaterbed(
                  {"design", "--plant-file", coef, "--band", "4000", "--alpha", "0.98", "--m", "1"})
                  .exitCode,
              0);
}

TEST(CliLoop, ContinuousPlantDiscretizedAsAskedAndSaved) {
    QTemporaryDir dir;
    const QString saved = dir.filePath("s.json");
    const ProcessResult r =
        runWaterbed({"design", "--plant", "tf(3.5e7, [1 0 0])", "--fs", "26400", "--discretize",
                     "tustin", "--prewarp", "1000", "--band", "900", "--alpha", "0.99", "--m", "0",
                     "--save-project", saved});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const Project p = io::loadProject(saved);
    EXPECT_EQ(p.plant.form, TfSpec::Form::S);
    EXPECT_EQ(p.plant.den, (std::vector<double>{1, 0, 0}));
    EXPECT_EQ(p.plant.discretize.method, DiscretizeMethod::Tustin);
    ASSERT_TRUE(p.plant.discretize.prewarpHz);
    EXPECT_EQ(*p.plant.discretize.prewarpHz, 1000.0);
    EXPECT_EQ(p.design.fs, 26400.0);
    // Prewarp at or above fs/2 names the project field it lands in.
    const ProcessResult bad =
        runWaterbed({"design", "--plant", "tf(3.5e7, [1 0 0])", "--fs", "26400", "--discretize",
                     "tustin", "--prewarp", "13200", "--band", "900", "--alpha", "0.99"});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_TRUE(bad.err.contains("plant.discretize.prewarpHz")) << bad.err.toStdString();
}

TEST(CliLoop, BadInputNamesTheOption) {
    auto bad = [](const QStringList& args, const char* needle) {
        const ProcessResult r = runWaterbed(args);
        EXPECT_EQ(r.exitCode, 2) << args.join(' ').toStdString();
        EXPECT_TRUE(r.err.contains(needle)) << r.err.toStdString();
    };
    bad({"analyze", "--plant", "tf([1 2], [1 x], 1e-3)", "--band", "100", "--alpha", "0.9"},
        "--plant");
    bad({"analyze", "--plant", "tf(1, [1 -0.5], 1e-3)", "--fs", "2000", "--band", "100", "--alpha",
         "0.9"},
        "--plant");  // Ts disagrees with --fs
    bad({"analyze", "--plant", "tf(1, [1 1])", "--band", "100", "--alpha", "0.9"},
        "--fs");  // continuous, no rate
    bad({"analyze", "--preset", "wafer-stage", "--plant-mat", "/nonexistent.mat:B,A"},
        "--plant-mat");
    bad({"analyze", "--preset", "wafer-stage", "--frf", "/nonexistent.csv"}, "--frf");
    bad({"analyze", "--controller", "tf(1, 1, 1e-3)"}, "--plant");
}

}  // namespace
}  // namespace waterbed::app
