// `waterbed tune` end to end (issue 16): JSON keys, the tuned design meeting the requirements
// when recomputed by the core, exit 2 on a malformed requirement (named), exit 0 with
// feasible: false and the certificate for an impossible one, --save-project, and
// `waterbed design --json` reporting a project's requirements.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <cmath>

#include "core/decibel.h"
#include "core/presets.h"
#include "core/waterbed_metrics.h"
#include "io/project_io.h"
#include "test_util.h"

namespace waterbed::app {
namespace {

using test::ProcessResult;
using test::runWaterbed;

QJsonObject run(const QStringList& args, int expectCode = 0) {
    const ProcessResult r = runWaterbed(args);
    EXPECT_EQ(r.exitCode, expectCode) << r.err.toStdString();
    return QJsonDocument::fromJson(r.out).object();
}

}  // namespace

TEST(CliTune, FeasibleSpecificationJson) {
    const QJsonObject o = run({"tune", "--preset", "wafer-stage", "--require-attenuation",
                               "100:20:4", "--max-amplification", "10", "--json"});
    ASSERT_TRUE(o["feasible"].toBool());
    for (const char* k : {"parameters", "design", "metrics", "requirements", "certificate",
                          "worstMarginDb", "evaluations"}) {
        EXPECT_TRUE(o.contains(k)) << k;
    }
    const double alpha = o["parameters"].toObject()["alpha"].toDouble();
    // Recomputed by the core from the printed alpha: the band is 20 dB down over 98..102 Hz.
    DesignSpec s = preset("wafer-stage").design;
    s.alpha = alpha;
    const QDesign q = QDesign::design(s);
    for (int k = 0; k <= 400; ++k) {
        const double hz = 98.0 + 4.0 * k / 400;
        EXPECT_LE(toDb(std::abs(q.oneMinusZmQ(toRad(hz, s.fs)))), -20.0 + 1e-6) << hz;
    }
    EXPECT_NEAR(o["metrics"].toObject()["peakAmplificationDb"].toDouble(),
                toDb(designMetrics(q).peakAmplification.value), 1e-9);
    const QJsonArray req = o["requirements"].toArray();
    ASSERT_EQ(req.size(), 2);
    EXPECT_EQ(req[0].toObject()["name"].toString(), QStringLiteral("bands[0]"));
    EXPECT_TRUE(req[0].toObject()["met"].toBool());
    EXPECT_GE(req[0].toObject()["marginDb"].toDouble(), 0.0);
    // Deterministic: the same bytes twice.
    const ProcessResult a = runWaterbed(
        {"tune", "--preset", "wafer-stage", "--require-attenuation", "100:20:4", "--json"});
    const ProcessResult b = runWaterbed(
        {"tune", "--preset", "wafer-stage", "--require-attenuation", "100:20:4", "--json"});
    EXPECT_EQ(a.out, b.out);
}

TEST(CliTune, InfeasibleIsAnAnswerWithACertificate) {
    const QJsonObject o =
        run({"tune", "--preset", "wafer-stage", "--require-attenuation", "300:40:400",
             "--max-amplification", "10", "--free", "alpha,beta,g,eta,method", "--json"});
    EXPECT_FALSE(o["feasible"].toBool());
    const QJsonObject c = o["certificate"].toObject();
    EXPECT_TRUE(c["proven"].toBool());
    EXPECT_GT(c["minPeakDb"].toDouble(), 10.0);
    EXPECT_LT(o["worstMarginDb"].toDouble(), 0.0);
}

/// m = 0 (a biproper plant) with k = 0.5: the certificate holds with its credit pi ln 2 and
/// proves a cap just below the lowered bound infeasible.
TEST(CliTune, CertificateAtMZeroCountsK) {
    QTemporaryDir dir;
    const QString f = dir.filePath(QStringLiteral("m0.json"));
    run({"design", "--preset", "wafer-stage", "--plant", "tf([1 0.2],[1 -0.5],1/2500)", "--m", "0",
         "-k", "0.5", "--save-project", f});
    const QJsonObject o =
        run({"tune", "--project", f, "--require-attenuation", "300:40:400", "--max-amplification",
             "9.9", "--free", "alpha,beta,g,eta", "--json"});
    EXPECT_FALSE(o["feasible"].toBool());
    const QJsonObject c = o["certificate"].toObject();
    EXPECT_TRUE(c["applies"].toBool());
    EXPECT_TRUE(c["proven"].toBool());
    EXPECT_NEAR(c["zeroDelayCredit"].toDouble(), M_PI * std::log(2.0), 1e-12);
    EXPECT_NEAR(c["minPeakDb"].toDouble(),
                toDb(std::exp(c["attenuationArea"].toDouble() - c["zeroDelayCredit"].toDouble())) /
                    c["remainingRad"].toDouble(),
                1e-9);
    EXPECT_LT(c["minPeakDb"].toDouble(), 10.0);  // 18.8 dB for m >= 1
}

TEST(CliTune, MalformedRequirementsExitTwoNamingThem) {
    const std::vector<std::pair<QStringList, QString>> cases = {
        {{"--require-attenuation", "100:20"}, "--require-attenuation"},
        {{"--require-attenuation", "100:x:4"}, "--require-attenuation"},
        {{"--require-attenuation", "100:20:-4"}, "widthHz"},
        {{"--require-attenuation", "2000:20:4"}, "hz"},
        {{"--max-amplification", "nan"}, "--max-amplification"},
        {{"--min-robust-margin", "1.5"}, "--min-robust-margin"},
        {{"--require-attenuation", "100:20:4", "--free", "alpha,gamma"}, "--free"},
        {{}, "--require-attenuation"},  // nothing to tune to
    };
    for (const auto& [extra, field] : cases) {
        QStringList args{"tune", "--preset", "wafer-stage", "--json"};
        args += extra;
        const ProcessResult r = runWaterbed(args);
        EXPECT_EQ(r.exitCode, 2) << args.join(' ').toStdString();
        EXPECT_TRUE(r.err.contains(field.toUtf8())) << r.err.toStdString();
        EXPECT_TRUE(r.out.isEmpty());
    }
}

TEST(CliTune, SaveProjectWritesTheTunedProjectAndDesignReportsIt) {
    QTemporaryDir dir;
    const QString out = dir.filePath("tuned.json");
    const QJsonObject o =
        run({"tune", "--preset", "wafer-stage", "--require-attenuation", "100:20:4",
             "--max-amplification", "10", "--save-project", out, "--json"});
    ASSERT_TRUE(o["feasible"].toBool());
    const Project p = io::loadProject(out);
    EXPECT_EQ(p.design.alpha, o["parameters"].toObject()["alpha"].toDouble());
    ASSERT_EQ(p.requirements.bands.size(), 1u);
    EXPECT_EQ(p.requirements.bands[0].widthHz, 4.0);
    EXPECT_EQ(p.requirements.maxAmplificationDb, 10.0);
    const QJsonObject d = run({"design", "--project", out, "--json"});
    ASSERT_TRUE(d.contains("requirements"));
    EXPECT_TRUE(d["requirementsMet"].toBool());
    EXPECT_EQ(d["requirements"].toArray().size(), 2);
    // A project without requirements: no key.
    EXPECT_FALSE(run({"design", "--preset", "wafer-stage", "--json"}).contains("requirements"));
    // Re-tuning from the saved project's own requirements.
    EXPECT_TRUE(run({"tune", "--project", out, "--json"})["feasible"].toBool());
}

}  // namespace waterbed::app
