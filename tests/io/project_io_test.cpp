// Project file: exact round trips of every preset, and every class of bad input refused with a
// message that names the field (issue #2, "Bad input").

#include "io/project_io.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <cmath>
#include <functional>
#include <limits>

#include "core/errors.h"
#include "core/presets.h"
#include "test_util.h"

namespace waterbed::io {
namespace {

QJsonObject presetJson(const std::string& name = "wafer-stage") {
    return projectToJson(preset(name));
}

QByteArray bytes(const QJsonObject& o) {
    return QJsonDocument(o).toJson();
}

/// Applies `edit` to the wafer-stage project's JSON, parses it, and expects an InputError whose
/// field is `field` and whose message contains the field and every string of `mustContain`.
void expectRefused(const std::function<void(QJsonObject&)>& edit, const std::string& field,
                   std::initializer_list<std::string> mustContain = {}) {
    QJsonObject o = presetJson();
    edit(o);
    try {
        parseProject(bytes(o), QStringLiteral("test.json"));
        ADD_FAILURE() << "accepted, expected an error naming " << field;
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), field) << e.what();
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
        for (const std::string& s : mustContain) {
            EXPECT_NE(std::string(e.what()).find(s), std::string::npos)
                << "message lacks '" << s << "': " << e.what();
        }
    }
}

/// Sets design.<key> = v.
std::function<void(QJsonObject&)> setDesign(const QString& key, const QJsonValue& v) {
    return [key, v](QJsonObject& o) {
        QJsonObject d = o["design"].toObject();
        d[key] = v;
        o["design"] = d;
    };
}

std::string parseError(const QByteArray& text) {
    try {
        parseProject(text, QStringLiteral("bad.json"));
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}

TEST(ProjectIo, EveryPresetRoundTripsExactly) {
    for (const PresetInfo& info : presetList()) {
        SCOPED_TRACE(info.name);
        const Project p = preset(info.name);
        const QByteArray text = serializeProject(p);
        const Project back = parseProject(text);
        EXPECT_TRUE(back == p);
        // Writing again gives the same bytes: nothing drifts from save to save.
        EXPECT_EQ(serializeProject(back), text);
    }
}

TEST(ProjectIo, ImplementationSectionRoundTripsAndIsValidatedByName) {
    Project p = preset("wafer-stage");
    ImplementationSpec s;
    s.arithmetic = Arithmetic::Fixed;
    s.wordLength = 24;
    s.fractionLength = 21;
    s.rounding = Rounding::Floor;
    s.structure = SectionStructure::Df1;
    s.marginDb = 3.5;
    p.implementation = s;
    EXPECT_EQ(parseProject(serializeProject(p)), p);
    p.implementation->fractionLength.reset();  // automatic: the key is absent
    EXPECT_EQ(parseProject(serializeProject(p)), p);
    EXPECT_FALSE(projectToJson(p)["implementation"].toObject().contains("fractionLength"));

    auto setImpl = [](const QString& key, const QJsonValue& v) {
        return [key, v](QJsonObject& o) {
            QJsonObject i{{"arithmetic", "fixed"}};
            i[key] = v;
            o["implementation"] = i;
        };
    };
    expectRefused(setImpl("wordLength", 20), "implementation.wordLength", {"16, 24 or 32"});
    expectRefused(setImpl("fractionLength", 16), "implementation.fractionLength", {"0 .. 15"});
    expectRefused(setImpl("rounding", "nearest"), "implementation.rounding", {"\"floor\""});
    expectRefused(setImpl("structure", "df2"), "implementation.structure", {"\"df2t\""});
    expectRefused(setImpl("marginDb", -1), "implementation.marginDb", {"(0, 100]"});
    expectRefused(setImpl("depthCapDb", 1000), "implementation.depthCapDb");
    expectRefused(setImpl("bits", 16), "implementation.bits", {"unknown key"});
    // An empty key is still named (the project fuzzer found it refused with an empty field).
    expectRefused(setImpl("", 16), "implementation.\"\"", {"unknown key"});
    expectRefused([](QJsonObject& o) { o[""] = QJsonArray{}; }, "\"\"", {"unknown key"});
    expectRefused(
        [](QJsonObject& o) {
            o["implementation"] = QJsonObject{{"arithmetic", "int"}};
        },
        "implementation.arithmetic", {"\"float32\""});
}

TEST(ProjectIo, DocumentedExampleIsTheWaferStagePreset) {
    // docs/project-format.md shows the wafer-stage project; keep the document true.
    const QString doc = QString::fromUtf8(
        test::readFile(QStringLiteral(WATERBED_SOURCE_DIR "/docs/project-format.md")));
    const qsizetype begin = doc.indexOf(QStringLiteral("```json\n"));
    ASSERT_GE(begin, 0);
    const qsizetype end = doc.indexOf(QStringLiteral("```"), begin + 8);
    ASSERT_GT(end, begin);
    const Project p = parseProject(doc.mid(begin + 8, end - begin - 8).toUtf8(),
                                   QStringLiteral("docs/project-format.md"));
    EXPECT_TRUE(p == preset("wafer-stage"));
}

TEST(ProjectIo, AwkwardDoublesRoundTripBitForBit) {
    Project p = preset("wafer-stage");
    p.design.alpha = std::nextafter(0.99, 1.0);
    p.design.bandsHz = {100.0 / 3.0, std::nextafter(200.0, 0.0), 1249.9999999999998};
    p.design.beta = std::nextafter(1.0, 0.0);
    p.design.g = 0.1 + 0.2;  // 0.30000000000000004
    p.design.eta = 1.0 / 7.0;
    p.plant = TfSpec{};
    p.plant.form = TfSpec::Form::Z;
    p.plant.num = {3.129e-7, 3.129e-7 * (1.0 + 1e-15)};
    p.plant.den = {1.0, -2.0, 1.0 + 1e-16 * 3, 0.0};
    const Project back = parseProject(serializeProject(p));
    EXPECT_TRUE(back == p);
    EXPECT_EQ(back.design.alpha, p.design.alpha);
    EXPECT_EQ(back.design.g, p.design.g);
    EXPECT_EQ(back.plant.num, p.plant.num);
}

TEST(ProjectIo, ComplexZpkAsPairs) {
    // The wafer-stage controller is stored as zeros/poles/gain; every [re, im] must survive.
    Project p = preset("wafer-stage");
    TfSpec t;
    t.form = TfSpec::Form::Zpk;
    t.zeros = {cplx(-0.5, 0.0)};
    t.poles = {cplx(0.9, 0.1), cplx(0.9, -0.1)};
    t.k = 2.5e-3;
    p.truePlant = t;
    const QJsonObject o = projectToJson(p);
    const QJsonArray poles = o["truePlant"].toObject()["poles"].toArray();
    ASSERT_EQ(poles.size(), 2);
    EXPECT_EQ(poles[1].toArray()[1].toDouble(), -0.1);
    EXPECT_TRUE(parseProject(bytes(o)) == p);
}

TEST(ProjectIo, SaveAndLoadFile) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("p.json"));
    const Project p = preset("y-sec4.1-fixed-zeros");
    saveProject(p, path);
    EXPECT_TRUE(loadProject(path) == p);
    EXPECT_TRUE(QJsonDocument::fromJson(test::readFile(path)).object()["format"] ==
                QStringLiteral("waterbed-project"));
}

TEST(ProjectIo, InvalidProjectIsNotSavedAndOldFileSurvives) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("p.json"));
    saveProject(preset("wafer-stage"), path);
    const QByteArray before = test::readFile(path);
    Project bad = preset("wafer-stage");
    bad.design.alpha = 1.5;
    EXPECT_THROW(saveProject(bad, path), InputError);
    EXPECT_EQ(test::readFile(path), before);
    const QString fresh = dir.filePath(QStringLiteral("new.json"));
    EXPECT_THROW(saveProject(bad, fresh), InputError);
    EXPECT_FALSE(QFile::exists(fresh));
    // No temporary file is left behind either.
    EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files).size(), 1);
}

TEST(ProjectIo, NonFiniteValueIsNotWritten) {
    Project p = preset("wafer-stage");
    p.design.alpha = std::numeric_limits<double>::quiet_NaN();
    try {
        projectToJson(p);
        ADD_FAILURE() << "NaN written";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "design.alpha");
    }
    p = preset("wafer-stage");
    p.plant.k = std::numeric_limits<double>::infinity();
    try {
        projectToJson(p);
        ADD_FAILURE() << "inf written";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "plant.k");
    }
}

TEST(ProjectIoBadInput, AlphaOutsideOpenUnitInterval) {
    for (double a : {0.0, 1.0, -0.5, 1.5}) {
        expectRefused(setDesign("alpha", a), "design.alpha", {"(0, 1)"});
    }
}

TEST(ProjectIoBadInput, BetaOutsideAlphaToOne) {
    // wafer-stage has alpha = 0.98.
    expectRefused(setDesign("beta", 0.98), "design.beta", {"(alpha, 1]"});
    expectRefused(setDesign("beta", 0.5), "design.beta", {"(alpha, 1]"});
    expectRefused(setDesign("beta", 1.0000001), "design.beta", {"(alpha, 1]"});
}

TEST(ProjectIoBadInput, BandAtOrBeyondDcAndNyquist) {
    for (double hz : {0.0, -10.0, 1250.0, 1300.0}) {
        expectRefused(setDesign("bands", QJsonArray{hz}), "design.bands[0]", {"allowed"});
    }
    expectRefused(setDesign("bands", QJsonArray{100.0, 1250.0}), "design.bands[1]");
}

TEST(ProjectIoBadInput, DuplicateBands) {
    expectRefused(setDesign("bands", QJsonArray{100.0, 200.0, 100.0}), "design.bands[2]",
                  {"distinct"});
}

TEST(ProjectIoBadInput, NoBandsAndTooManyBands) {
    expectRefused(setDesign("bands", QJsonArray{}), "design.bands");
    QJsonArray many;
    for (int i = 1; i <= 25; ++i) {
        many.append(40.0 * i);
    }
    expectRefused(setDesign("bands", many), "design.bands", {"24"});
}

TEST(ProjectIoBadInput, DelayOutOfRangeOrNotAnInteger) {
    expectRefused(setDesign("m", -1), "design.m", {"20"});
    expectRefused(setDesign("m", 21), "design.m", {"20"});
    expectRefused(setDesign("m", 2.5), "design.m", {"integer"});
}

TEST(ProjectIoBadInput, DetuningAndEtaOutsideZeroToOne) {
    for (double v : {0.0, -0.1, 1.01}) {
        expectRefused(setDesign("g", v), "design.g", {"(0, 1]"});
        expectRefused(setDesign("eta", v), "design.eta", {"(0, 1]"});
    }
}

TEST(ProjectIoBadInput, ZeroDenominator) {
    expectRefused(
        [](QJsonObject& o) {
            QJsonObject p = o["plant"].toObject();
            p["form"] = "z";
            p["num"] = QJsonArray{1.0};
            p.remove("zeros");
            p.remove("poles");
            p.remove("k");
            p["den"] = QJsonArray{0.0, 0.0, 0.0};
            o["plant"] = p;
        },
        "plant.den", {"zero"});
    expectRefused(
        [](QJsonObject& o) {
            o["truePlant"] =
                QJsonObject{{"form", "zinv"}, {"num", QJsonArray{1.0}}, {"den", QJsonArray{}}};
        },
        "truePlant.den");
}

TEST(ProjectIoBadInput, HugeNumberIsRefusedWithPosition) {
    // JSON has no NaN or Infinity literal; a number that overflows a double is the way to
    // smuggle one in, and it must be refused (the CLI tests cover `--alpha nan` / `inf`).
    QByteArray text = bytes(presetJson());
    const qsizetype at = text.indexOf("\"alpha\": 0.98");
    ASSERT_GE(at, 0);
    text.replace(at, 13, "\"alpha\": 1e999");
    const std::string msg = parseError(text);
    EXPECT_NE(msg.find("bad.json:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("offset"), std::string::npos) << msg;
    EXPECT_NE(parseError(R"({"format": "waterbed-project", "version": NaN})").find("malformed"),
              std::string::npos);
}

TEST(ProjectIoBadInput, TruncatedJson) {
    const QByteArray text = bytes(presetJson());
    for (qsizetype cut : {qsizetype{1}, text.size() / 3, text.size() / 2, text.size() - 3}) {
        const std::string msg = parseError(text.left(cut));
        EXPECT_NE(msg.find("malformed JSON"), std::string::npos) << cut << ": " << msg;
        EXPECT_NE(msg.find("bad.json:"), std::string::npos) << msg;
    }
    EXPECT_NE(parseError(text.left(text.size() / 2)).find("truncated"), std::string::npos);
    EXPECT_NE(parseError(QByteArray()).find("malformed"), std::string::npos);
}

TEST(ProjectIoBadInput, MalformedJsonReportsLineAndColumn) {
    const std::string msg = parseError("{\n  \"format\": \"waterbed-project\",\n  version: 1\n}");
    EXPECT_NE(msg.find("bad.json:3:"), std::string::npos) << msg;
    EXPECT_NE(parseError("[1, 2, 3]").find("object"), std::string::npos);
}

TEST(ProjectIoBadInput, WrongVersionOrFormat) {
    expectRefused([](QJsonObject& o) { o["version"] = 2; }, "version", {"version 1"});
    expectRefused([](QJsonObject& o) { o["version"] = "1"; }, "version", {"number"});
    expectRefused([](QJsonObject& o) { o["format"] = "something-else"; }, "format",
                  {"waterbed-project"});
    expectRefused([](QJsonObject& o) { o.remove("format"); }, "format", {"missing"});
    // A future version is refused for its version, even with keys this one does not know.
    expectRefused(
        [](QJsonObject& o) {
            o["version"] = 3;
            o["scenario"] = QJsonObject{};
        },
        "version");
}

TEST(ProjectIoBadInput, UnknownKeysAndWrongTypes) {
    expectRefused([](QJsonObject& o) { o["colour"] = "red"; }, "colour", {"unknown"});
    expectRefused(setDesign("alfa", 0.9), "design.alfa", {"unknown"});
    expectRefused(setDesign("alpha", "0.9"), "design.alpha", {"number"});
    expectRefused(setDesign("bands", 100.0), "design.bands", {"array"});
    expectRefused(setDesign("bands", QJsonArray{100.0, "200"}), "design.bands[1]", {"number"});
    expectRefused(setDesign("method", "fancy"), "design.method", {"direct", "multi"});
    expectRefused(setDesign("fixedZeros", QJsonArray{QJsonObject{{"kind", "triple"}}}),
                  "design.fixedZeros[0].kind", {"pair"});
    expectRefused([](QJsonObject& o) { o["design"] = 3; }, "design", {"object"});
    expectRefused(
        [](QJsonObject& o) {
            QJsonObject d = o["design"].toObject();
            d.remove("alpha");
            o["design"] = d;
        },
        "design.alpha", {"missing"});
    expectRefused(
        [](QJsonObject& o) {
            QJsonObject c = o["controller"].toObject();
            c["zeros"] = QJsonArray{QJsonArray{1.0}};
            c["form"] = "zpk";
            c.remove("num");
            c.remove("den");
            if (!c.contains("poles"))
                c["poles"] = QJsonArray{};
            if (!c.contains("k"))
                c["k"] = 1.0;
            o["controller"] = c;
        },
        "controller.zeros[0]", {"[re, im]"});
}

TEST(ProjectIoBadInput, FixedZeroRanges) {
    expectRefused(setDesign("fixedZeros", QJsonArray{QJsonObject{{"kind", "real"}, {"r", 1.5}}}),
                  "design.fixedZeros[0].r", {"allowed"});
    expectRefused(setDesign("fixedZeros",
                            QJsonArray{QJsonObject{{"kind", "pair"}, {"rho", 0.8}, {"hz", 1300}}}),
                  "design.fixedZeros[0].hz", {"allowed"});
}

}  // namespace
}  // namespace waterbed::io

namespace waterbed::io {
namespace {

ProjectDocument documentWithScenario() {
    ProjectDocument d;
    d.project = preset("wafer-stage");
    sim::Scenario s;
    sim::Tone t;
    t.hz = 40.0;
    t.amplitude = 0.37;
    t.phaseRad = 0.3;
    t.onSeconds = 0.25;
    t.offSeconds = 7.5;
    t.events = {{2.0, 0.0, 53.0}, {4.0, 1.5, 80.0}};
    s.tones = {t};
    s.sensorNoiseStd = 1e-7;
    s.seconds = 9.0;
    s.settleSeconds = 3.0;
    s.seed = 123456789;
    s.paa.algorithm = sim::PaaAlgorithm::RlsThenOe;
    s.paa.guessHz = {48.0};
    s.paa.lambda = 0.998;
    d.scenario = s;
    return d;
}

void expectSameScenario(const sim::Scenario& a, const sim::Scenario& b) {
    ASSERT_EQ(a.tones.size(), b.tones.size());
    for (std::size_t i = 0; i < a.tones.size(); ++i) {
        EXPECT_EQ(a.tones[i].hz, b.tones[i].hz);
        EXPECT_EQ(a.tones[i].amplitude, b.tones[i].amplitude);
        EXPECT_NEAR(a.tones[i].phaseRad, b.tones[i].phaseRad, 1e-15);
        EXPECT_EQ(a.tones[i].onSeconds, b.tones[i].onSeconds);
        EXPECT_EQ(a.tones[i].offSeconds, b.tones[i].offSeconds);
        ASSERT_EQ(a.tones[i].events.size(), b.tones[i].events.size());
        for (std::size_t k = 0; k < a.tones[i].events.size(); ++k) {
            EXPECT_EQ(a.tones[i].events[k].atSeconds, b.tones[i].events[k].atSeconds);
            EXPECT_EQ(a.tones[i].events[k].durationSeconds, b.tones[i].events[k].durationSeconds);
            EXPECT_EQ(a.tones[i].events[k].hz, b.tones[i].events[k].hz);
        }
    }
    EXPECT_EQ(a.sensorNoiseStd, b.sensorNoiseStd);
    EXPECT_EQ(a.seconds, b.seconds);
    EXPECT_EQ(a.settleSeconds, b.settleSeconds);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.paa.algorithm, b.paa.algorithm);
    EXPECT_EQ(a.paa.guessHz, b.paa.guessHz);
    EXPECT_EQ(a.paa.lambda, b.paa.lambda);
}

TEST(ProjectIo, SimulationSectionRoundTrips) {  // issue #3: the scenario lives in the project file
    const ProjectDocument d = documentWithScenario();
    const ProjectDocument back = parseProjectDocument(serializeProjectDocument(d));
    EXPECT_EQ(back.project, d.project);
    ASSERT_TRUE(back.scenario.has_value());
    expectSameScenario(*back.scenario, *d.scenario);
    // Written again, the bytes are the same.
    EXPECT_EQ(serializeProjectDocument(back), serializeProjectDocument(d));
    // A plain project has no section, and parseProject accepts a file that has one.
    EXPECT_FALSE(parseProjectDocument(serializeProject(d.project)).scenario.has_value());
    EXPECT_EQ(parseProject(serializeProjectDocument(d)), d.project);
}

TEST(ProjectIo, PrimaryPathRoundTripsExactlyAndIsValidated) {  // issue 15
    ProjectDocument d = documentWithScenario();
    d.scenario->injection = sim::Injection::Primary;
    TfSpec path;
    path.form = TfSpec::Form::Z;
    path.num = {0.1, -0.0337, 1.0 / 3.0};
    path.den = {1.0, -0.9, 0.2};
    path.delaySamples = 2;
    d.scenario->primaryPath = path;
    const QByteArray bytes = serializeProjectDocument(d);
    const ProjectDocument back = parseProjectDocument(bytes);
    ASSERT_TRUE(back.scenario.has_value());
    EXPECT_EQ(back.scenario->injection, sim::Injection::Primary);
    ASSERT_TRUE(back.scenario->primaryPath.has_value());
    EXPECT_EQ(*back.scenario->primaryPath, path);  // bit for bit
    EXPECT_EQ(serializeProjectDocument(back), bytes);
    // An unstable path is refused by name.
    QJsonObject o = QJsonDocument::fromJson(bytes).object();
    QJsonObject sim = o["simulation"].toObject();
    QJsonObject pp = sim["primaryPath"].toObject();
    pp["den"] = QJsonArray{1.0, -2.5, 1.0};  // poles at 2 and 0.5
    sim["primaryPath"] = pp;
    o["simulation"] = sim;
    try {
        parseProjectDocument(QJsonDocument(o).toJson());
        ADD_FAILURE() << "an unstable primary path was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "simulation.primaryPath") << e.what();
    }
    sim.remove("primaryPath");
    o["simulation"] = sim;
    try {
        parseProjectDocument(QJsonDocument(o).toJson());
        ADD_FAILURE() << "injection primary without a path was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "simulation.primaryPath") << e.what();
    }
}

TEST(ProjectIo, SimulationSectionIsValidatedWithFieldNames) {
    auto refused = [](const std::function<void(QJsonObject&)>& edit, const std::string& field) {
        QJsonObject o =
            QJsonDocument::fromJson(serializeProjectDocument(documentWithScenario())).object();
        QJsonObject sim = o["simulation"].toObject();
        edit(sim);
        o["simulation"] = sim;
        try {
            parseProjectDocument(QJsonDocument(o).toJson());
            ADD_FAILURE() << "accepted, expected an error naming " << field;
        } catch (const InputError& e) {
            EXPECT_EQ(e.field().substr(0, field.size()), field) << e.what();
        }
    };
    refused(
        [](QJsonObject& s) {
            QJsonArray t = s["tones"].toArray();
            QJsonObject t0 = t[0].toObject();
            t0["hz"] = 2000.0;  // above Nyquist (1250 Hz)
            t[0] = t0;
            s["tones"] = t;
        },
        "simulation.tones[0].hz");
    refused([](QJsonObject& s) { s["sensorNoiseStd"] = -1.0; }, "simulation.sensorNoiseStd");
    refused([](QJsonObject& s) { s["seconds"] = "long"; }, "simulation.seconds");
    refused([](QJsonObject& s) { s["sead"] = 3.0; }, "simulation.sead");
    refused([](QJsonObject& s) { s["seed"] = 1.5; }, "simulation.seed");
    refused(
        [](QJsonObject& s) {
            QJsonObject p = s["paa"].toObject();
            p["algorithm"] = "lms";
            s["paa"] = p;
        },
        "simulation.paa.algorithm");
}

}  // namespace
}  // namespace waterbed::io

namespace waterbed::io {
namespace {

/// Sets requirements = `r` (parsed from JSON text) in the wafer-stage project.
std::function<void(QJsonObject&)> setRequirements(const char* json) {
    return [json](QJsonObject& o) { o["requirements"] = QJsonDocument::fromJson(json).object(); };
}

}  // namespace

TEST(ProjectIo, RequirementsRoundTripExactly) {  // issue 16
    Project p = preset("wafer-stage");
    p.requirements.bands = {{100.0, 30.1, 0.1 + 0.2, RequirementResponse::OneMinusZmQ},
                            {300.0, 12.0, 8.0, RequirementResponse::S}};
    p.requirements.maxAmplificationDb = 3.0;
    p.requirements.amplificationLoHz = 10.0;
    p.requirements.amplificationHiHz = 1000.0;
    p.requirements.maxSensitivityDb = 6.0;
    p.requirements.minRobustMargin = 0.5;
    p.requirements.closedLoopStable = true;
    const Project back = parseProject(serializeProject(p));
    EXPECT_EQ(back, p);
    // Without requirements nothing is written (older files stay byte for byte).
    EXPECT_FALSE(projectToJson(preset("wafer-stage")).contains("requirements"));
}

TEST(ProjectIoBadInput, RequirementsAreValidatedWithFieldNames) {
    const std::vector<std::pair<const char*, const char*>> cases = {
        {R"({"bands": [{"hz": 2000, "attenuationDb": 30, "widthHz": 10}]})",
         "requirements.bands[0].hz"},
        {R"({"bands": [{"hz": 100, "attenuationDb": -1, "widthHz": 10}]})",
         "requirements.bands[0].attenuationDb"},
        {R"({"bands": [{"hz": 100, "attenuationDb": 30, "widthHz": 0}]})",
         "requirements.bands[0].widthHz"},
        {R"({"bands": [{"hz": 100, "attenuationDb": 30}]})", "requirements.bands[0].widthHz"},
        {R"({"bands": [{"hz": 100, "attenuationDb": 30, "widthHz": 5, "response": "T"}]})",
         "requirements.bands[0].response"},
        {R"({"bands": [{"hz": 100, "attenuationDb": 30, "widthHz": 5, "wdth": 1}]})",
         "requirements.bands[0].wdth"},
        {R"({"bands": {}})", "requirements.bands"},
        {R"({"maxAmplificationDb": "3"})", "requirements.maxAmplificationDb"},
        {R"({"maxAmplificationDb": 3, "amplificationRangeHz": [10]})",
         "requirements.amplificationRangeHz"},
        {R"({"maxAmplificationDb": 3, "amplificationRangeHz": [500, 100]})",
         "requirements.amplificationRangeHz[1]"},
        {R"({"maxSensitivityDb": 900})", "requirements.maxSensitivityDb"},
        {R"({"minRobustMargin": 1.5})", "requirements.minRobustMargin"},
        {R"({"closedLoopStable": 1})", "requirements.closedLoopStable"},
        {R"({"maxPeak": 1})", "requirements.maxPeak"},
    };
    for (const auto& [json, field] : cases) {
        expectRefused(setRequirements(json), field);
    }
}

}  // namespace waterbed::io
