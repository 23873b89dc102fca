// The whole loop on the target (issue 17, section 3): `waterbed simulate --arith` runs the fixed
// DOB with its filters in the target arithmetic, the plant in double. The example: six
// bands at 1.0-1.5 kHz with alpha = 0.9995 at 26.4 kHz is fine in double, float32 and 32-bit
// fixed point, and fails in 16 bits; `waterbed design --arith q15` warns about it before export.

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "test_util.h"

namespace waterbed::app {
namespace {

using test::ProcessResult;
using test::runWaterbed;

/// The cluster on the 26.4 kHz plant of O Fig. 5, 4 s (105,600 samples) of two tones in the
/// bands plus sensor noise. simulate() runs the fixed DOB only (--arith-fixed-only).
QStringList cluster(const QString& command) {
    QStringList a{command, "--preset", "o-fig5-five-band", "--alpha", "0.9995", "--m", "2"};
    for (const char* hz : {"1000", "1100", "1200", "1300", "1400", "1500"}) {
        a << "--band" << hz;
    }
    return a;
}

QJsonObject simulate(const QString& arith) {
    const ProcessResult r = runWaterbed(
        cluster("simulate") + QStringList{"--seconds", "4", "--tone", "1000:1e-4", "--tone",
                                          "1300:1e-4", "--noise", "1e-7", "--arith", arith,
                                          "--arith-fixed-only", "--json"});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    return QJsonDocument::fromJson(r.out).object();
}

bool anyWarningContains(const QJsonObject& o, const QString& text) {
    for (const QJsonValue& w : o["warnings"].toArray()) {
        if (w.toString().contains(text)) {
            return true;
        }
    }
    return false;
}

}  // namespace

TEST(CliArith, DesignWarnsAboutSixteenBitsBeforeExport) {
    const ProcessResult q15 =
        runWaterbed(cluster("design") + QStringList{"--arith", "q15", "--json"});
    ASSERT_EQ(q15.exitCode, 0) << q15.err.toStdString();
    const QJsonObject o = QJsonDocument::fromJson(q15.out).object();
    EXPECT_TRUE(anyWarningContains(o, QStringLiteral("implementation Q16 auto: attenuation at")));
    const QJsonArray bands = o["implementation"].toObject()["bands"].toArray();
    ASSERT_EQ(bands.size(), 6);
    for (const QJsonValue& b : bands) {
        EXPECT_TRUE(b.toObject()["shortOfMargin"].toBool());
    }
    // float32 fills the notches in too (the 6 dB margin counts from the 100 dB depth cap) but
    // keeps them 70 dB deep; 16 bits leave less than 35 dB.
    const ProcessResult f =
        runWaterbed(cluster("design") + QStringList{"--arith", "float32", "--json"});
    ASSERT_EQ(f.exitCode, 0);
    const QJsonArray fb =
        QJsonDocument::fromJson(f.out).object()["implementation"].toObject()["bands"].toArray();
    ASSERT_EQ(fb.size(), 6);
    for (int i = 0; i < 6; ++i) {
        EXPECT_LT(fb[i].toObject()["attenuationDb"].toDouble(), -70.0) << i;
        EXPECT_GT(bands[i].toObject()["attenuationDb"].toDouble(), -35.0) << i;
    }
}

TEST(CliArith, SixteenBitsFailOnTheTargetWhereDoubleAndFloat32DoNot) {
    const QJsonObject d = simulate(QStringLiteral("double"))["target"].toObject();
    const QJsonObject f = simulate(QStringLiteral("float32"))["target"].toObject();
    const QJsonObject q31 = simulate(QStringLiteral("q31"))["target"].toObject();
    const QJsonObject qo = simulate(QStringLiteral("q15"));
    const QJsonObject q = qo["target"].toObject();
    for (const QJsonObject* t : {&d, &f, &q31, &q}) {
        ASSERT_EQ(t->value("samples").toInteger(), 105600);
        // The double DOB takes the two tones out: 3 sigma 60 dB below the baseline's.
        EXPECT_LT(t->value("sigma3Double").toDouble(),
                  1e-3 * t->value("sigma3Baseline").toDouble());
    }
    // double on the target is the reference itself: no round-off floor at all.
    EXPECT_EQ(d["residualRms"].toDouble(), 0.0);
    EXPECT_FALSE(d["failed"].toBool());
    // float32 and 32 bits: a round-off floor far below the residual, nothing else.
    for (const QJsonObject* t : {&f, &q31}) {
        EXPECT_GT(t->value("residualRms").toDouble(), 0.0);
        EXPECT_LT(t->value("residualRms").toDouble(), 0.2 * t->value("sigma3Double").toDouble());
        EXPECT_LT(t->value("degradationDb").toDouble(), 1.0);
        EXPECT_FALSE(t->value("failed").toBool());
        EXPECT_FALSE(t->value("limitCycle").toBool());
        EXPECT_FALSE(t->value("saturated").toBool());
    }
    // 16 bits: the notches fill in (the residual is 40 dB worse than in double) and the DOB keeps
    // oscillating with the input off.
    EXPECT_TRUE(q["failed"].toBool());
    EXPECT_TRUE(q["degraded"].toBool());
    EXPECT_GT(q["degradationDb"].toDouble(), 40.0);
    EXPECT_TRUE(q["limitCycle"].toBool());
    EXPECT_GT(q["tailPeakTarget"].toDouble(), 1e3 * q["tailPeakDouble"].toDouble());
    EXPECT_TRUE(anyWarningContains(qo, QStringLiteral("target Q16 auto: limit cycle")));
    EXPECT_TRUE(anyWarningContains(qo, QStringLiteral("target Q16 auto: steady-state 3 sigma")));
}

/// The adaptive DOB on the target (JSON `targetAdaptive`): two bands of the cluster at alpha
/// 0.9995, tracked by a second-order adaptation from the bands as guesses; Q re-designed and
/// re-quantized at every sample. float32 keeps the double realization's 3 sigma, 16 bits lose it.
TEST(CliArith, TheAdaptiveDobOnTheTargetFailsInSixteenBitsOnly) {
    const auto run = [](const char* arith, bool json) {
        QStringList a{"simulate", "--preset",  "o-fig5-five-band",
                      "--alpha",  "0.9995",    "--m",
                      "2",        "--band",    "1000",
                      "--band",   "1300",      "--seconds",
                      "4",        "--tone",    "1000:1e-4",
                      "--tone",   "1300:1e-4", "--noise",
                      "1e-7",     "--arith",   arith};
        if (json) {
            a << "--json";
        }
        const ProcessResult r = runWaterbed(a);
        EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
        return r;
    };
    const QJsonObject fo = QJsonDocument::fromJson(run("float32", true).out).object();
    const QJsonObject qo = QJsonDocument::fromJson(run("q15", true).out).object();
    const QJsonObject f = fo["targetAdaptive"].toObject(), q = qo["targetAdaptive"].toObject();
    for (const QJsonObject* t : {&f, &q}) {
        EXPECT_EQ(t->value("samples").toInteger(), 105600);
        EXPECT_EQ(t->value("qLoads").toInteger(), 105600);
        // The sections in double converge like the simulator's own (modal) loop.
        EXPECT_NEAR(t->value("sigma3Double").toDouble(), t->value("sigma3Modal").toDouble(),
                    0.1 * t->value("sigma3Modal").toDouble());
        // ... and take the tones out: 3 sigma more than 50 dB below the baseline's.
        EXPECT_LT(t->value("sigma3Double").toDouble(),
                  3e-3 * t->value("sigma3Baseline").toDouble());
        EXPECT_LT(t->value("maxFrequencyErrorTarget").toDouble(), 0.05);
    }
    EXPECT_EQ(f["arithmetic"].toString(), QStringLiteral("float32"));
    EXPECT_GT(f["residualRms"].toDouble(), 0.0);
    EXPECT_LT(f["degradationDb"].toDouble(), 1.0);
    EXPECT_LT(f["degradationLastDb"].toDouble(), 1.0);
    EXPECT_FALSE(f["failed"].toBool());
    EXPECT_TRUE(q["failed"].toBool());
    EXPECT_TRUE(q["degraded"].toBool());
    EXPECT_GT(q["degradationLastDb"].toDouble(), 40.0);  // to the end of the run
    EXPECT_TRUE(anyWarningContains(qo, QStringLiteral("adaptive target Q16 auto: 3 sigma")));
    const QString text = QString::fromUtf8(run("q15", false).out);
    EXPECT_TRUE(text.contains(QStringLiteral("Adaptive DOB on the target (Q16 auto filters")));
    EXPECT_TRUE(text.contains(QStringLiteral("verdict: FAILED, degraded")));
}

/// `design --arith q31 --save-project F` keeps the target arithmetic in F's implementation
/// section, so the saved project designs for that target without --arith.
TEST(CliArith, SaveProjectKeepsTheArithmetic) {
    QTemporaryDir dir;
    const QString f = dir.filePath(QStringLiteral("q31.json"));
    const ProcessResult saved = runWaterbed(
        {"design", "--preset", "wafer-stage", "--arith", "q31", "--save-project", f, "--json"});
    ASSERT_EQ(saved.exitCode, 0) << saved.err.toStdString();
    QFile file(f);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly));
    const QJsonObject impl =
        QJsonDocument::fromJson(file.readAll()).object()["implementation"].toObject();
    EXPECT_EQ(impl["arithmetic"].toString(), QStringLiteral("fixed"));
    EXPECT_EQ(impl["wordLength"].toInt(), 32);
    const ProcessResult again = runWaterbed({"design", "--project", f, "--json"});
    ASSERT_EQ(again.exitCode, 0) << again.err.toStdString();
    const QJsonObject o = QJsonDocument::fromJson(again.out).object();
    EXPECT_EQ(o["implementation"].toObject()["label"].toString(), QStringLiteral("Q32 auto"));
    // Without --arith the saved project has none (double).
    const QString g = dir.filePath(QStringLiteral("plain.json"));
    ASSERT_EQ(runWaterbed({"design", "--preset", "wafer-stage", "--save-project", g}).exitCode, 0);
    QFile plain(g);
    ASSERT_TRUE(plain.open(QIODevice::ReadOnly));
    EXPECT_FALSE(QJsonDocument::fromJson(plain.readAll()).object().contains("implementation"));
}

TEST(CliArith, BadArithIsRefusedByName) {
    const ProcessResult r = runWaterbed(cluster("simulate") + QStringList{"--arith", "q7.3"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--arith")) << r.err.toStdString();
    EXPECT_TRUE(r.out.isEmpty());
}

}  // namespace waterbed::app
