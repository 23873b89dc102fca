// The project file's loop forms (issue 13): form "s" with discretize and prewarp, delaySamples
// in any form, the measured plant inline; exact round trips and refusals that name the field.
// Also the FRF and coefficient file readers (io/loop_import.h).
#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "core/errors.h"
#include "core/presets.h"
#include "io/errors.h"
#include "io/loop_import.h"
#include "io/project_io.h"

namespace waterbed::io {
namespace {

Project continuousProject() {
    Project p = preset("wafer-stage");
    p.plant = TfSpec{};
    p.plant.form = TfSpec::Form::S;
    p.plant.num = {2.0e4};
    p.plant.den = {1.0, 30.0, 0.0};
    p.plant.discretize = {DiscretizeMethod::Zoh, std::nullopt};
    p.truePlant = TfSpec{};
    p.truePlant->form = TfSpec::Form::S;
    p.truePlant->sFactored = true;
    p.truePlant->zeros = {};
    p.truePlant->poles = {cplx(0, 0), cplx(-30, 0), cplx(-2000, 9000), cplx(-2000, -9000)};
    p.truePlant->k = 2.0e4 * (2000.0 * 2000.0 + 9000.0 * 9000.0);
    p.truePlant->discretize = {DiscretizeMethod::Tustin, 400.0};
    p.truePlant->delaySamples = 1;
    MeasuredFrf f;
    f.convention = MeasuredFrf::Convention::MagDbPhaseDeg;
    f.hz = {1.0, 10.0, 100.0};
    f.a = {40.0, 0.1, -40.25};
    f.b = {-95.0, -135.0, -179.5};
    f.source = "sweep.csv";
    p.measuredPlant = f;
    return p;
}

std::string refusal(const QJsonObject& o) {
    try {
        parseProject(QJsonDocument(o).toJson(), QStringLiteral("t.json"));
    } catch (const InputError& e) {
        return e.field();
    }
    return "(accepted)";
}

void writeFile(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(bytes);
}

TEST(ProjectIoLoop, ContinuousFormsDelaysAndMeasuredPlantRoundTripExactly) {
    const Project p = continuousProject();
    const QByteArray text = serializeProject(p);
    const Project back = parseProject(text, QStringLiteral("t.json"));
    EXPECT_EQ(back, p);
    EXPECT_EQ(serializeProject(back), text);
    const QJsonObject o = QJsonDocument::fromJson(text).object();
    EXPECT_EQ(o["plant"].toObject()["form"].toString(), QStringLiteral("s"));
    EXPECT_EQ(o["plant"].toObject()["discretize"].toObject()["method"].toString(),
              QStringLiteral("zoh"));
    EXPECT_EQ(o["truePlant"].toObject()["discretize"].toObject()["prewarpHz"].toDouble(), 400.0);
    EXPECT_EQ(o["truePlant"].toObject()["delaySamples"].toInt(), 1);
    EXPECT_EQ(o["measuredPlant"].toObject()["convention"].toString(),
              QStringLiteral("mag_db_phase_deg"));
    EXPECT_TRUE(o["measuredPlant"].toObject().contains("magDb"));
}

TEST(ProjectIoLoop, RefusalsNameTheField) {
    const QJsonObject good = projectToJson(continuousProject());
    auto edit = [&](const char* tf, const char* key, const QJsonValue& v) {
        QJsonObject o = good;
        QJsonObject t = o[tf].toObject();
        t[key] = v;
        o[tf] = t;
        return o;
    };
    EXPECT_EQ(refusal(edit("plant", "discretize", QJsonObject{{"method", "euler"}})),
              "plant.discretize.method");
    EXPECT_EQ(refusal(edit("plant", "discretize",
                           QJsonObject{{"method", "tustin"}, {"prewarpHz", 1250.0}})),
              "plant.discretize.prewarpHz");  // not below fs/2
    EXPECT_EQ(refusal(edit("plant", "discretize", QJsonObject{{"method", "zoh"}, {"x", 1}})),
              "plant.discretize.x");
    EXPECT_EQ(refusal(edit("plant", "delaySamples", 101)), "plant.delaySamples");
    EXPECT_EQ(refusal(edit("plant", "delaySamples", 1.5)), "plant.delaySamples");
    EXPECT_EQ(refusal(edit("plant", "num", QJsonArray{1.0, 2.0, 3.0, 4.0})), "plant.num");
    EXPECT_EQ(refusal(edit("measuredPlant", "hz", QJsonArray{1.0, 1.0, 100.0})),
              "measuredPlant.hz[1]");
    EXPECT_EQ(refusal(edit("measuredPlant", "convention", "db")), "measuredPlant.convention");
    EXPECT_EQ(refusal(edit("measuredPlant", "magDb", QJsonArray{1.0})), "measuredPlant.magDb");
}

TEST(LoopImport, FrfAndCoefficientFiles) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString frf = dir.filePath("m.csv");
    writeFile(frf, "# hz, re, im from an analyser\nhz,re,im\n1,0.5,-0.5\n2,0.25,-0.75\n");
    const MeasuredFrf f = readFrfFile(frf);
    EXPECT_EQ(f.source, "m.csv");
    EXPECT_EQ(f.hz, (std::vector<double>{1, 2}));
    writeFile(frf, "hz,re,im\n1,0.5\n");
    try {
        readFrfFile(frf);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field().rfind("m.csv:2", 0), 0u) << e.field();
    }
    EXPECT_THROW(readFrfFile(dir.filePath("absent.csv")), IoError);
    const QString coef = dir.filePath("p.txt");
    writeFile(coef, "num: 1.448 3.685 0.1836\nden: 1 -1.978 0.9788 0\nfs: 26400\n");
    const ParsedTf t = readCoefficientFile(coef);
    EXPECT_EQ(t.spec.den.size(), 4u);
    writeFile(coef, "P = tf([1 2], [1 -0.5 0], 1e-3)\n");
    EXPECT_EQ(readCoefficientFile(coef).spec.num, (std::vector<double>{1, 2}));
}

}  // namespace
}  // namespace waterbed::io
