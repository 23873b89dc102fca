#include "io/project_io.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonParseError>
#include <QSet>
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/errors.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "io/names.h"

namespace waterbed::io {

namespace {

std::string join(const std::string& path, const QString& key) {
    // An empty key (legal JSON: {"": 1}) is named "" so that the error still names a field (the
    // project fuzzer found `: unknown key` with an empty field).
    const std::string k = key.isEmpty() ? std::string("\"\"") : key.toStdString();
    return path.empty() ? k : path + "." + k;
}

std::string indexed(const std::string& path, qsizetype i) {
    return path + "[" + std::to_string(i) + "]";
}

const char* typeName(const QJsonValue& v) {
    switch (v.type()) {
        case QJsonValue::Null:
            return "null";
        case QJsonValue::Bool:
            return "a boolean";
        case QJsonValue::Double:
            return "a number";
        case QJsonValue::String:
            return "a string";
        case QJsonValue::Array:
            return "an array";
        case QJsonValue::Object:
            return "an object";
        case QJsonValue::Undefined:
            break;
    }
    return "nothing";
}

[[noreturn]] void typeError(const std::string& field, const char* expected, const QJsonValue& v) {
    throw InputError(field, field + ": expected " + expected + ", got " + typeName(v));
}

double numberValue(const QJsonValue& v, const std::string& field) {
    if (!v.isDouble()) {
        typeError(field, "a number", v);
    }
    const double d = v.toDouble();
    // QJsonDocument already refuses literals that overflow a double; this keeps the rule
    // independent of the parser ("NaN or infinite numbers anywhere" are refused).
    requireFinite(field, d);
    return d;
}

std::vector<double> numberArray(const QJsonValue& v, const std::string& field) {
    if (!v.isArray()) {
        typeError(field, "an array of numbers", v);
    }
    const QJsonArray a = v.toArray();
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(a.size()));
    for (qsizetype i = 0; i < a.size(); ++i) {
        out.push_back(numberValue(a[i], indexed(field, i)));
    }
    return out;
}

std::vector<cplx> complexArray(const QJsonValue& v, const std::string& field) {
    if (!v.isArray()) {
        typeError(field, "an array of [re, im] pairs", v);
    }
    const QJsonArray a = v.toArray();
    std::vector<cplx> out;
    out.reserve(static_cast<std::size_t>(a.size()));
    for (qsizetype i = 0; i < a.size(); ++i) {
        const std::string f = indexed(field, i);
        if (!a[i].isArray() || a[i].toArray().size() != 2) {
            typeError(f, "a [re, im] pair of numbers", a[i]);
        }
        const QJsonArray pair = a[i].toArray();
        out.emplace_back(numberValue(pair[0], f + "[0]"), numberValue(pair[1], f + "[1]"));
    }
    return out;
}

/// One JSON object being read: typed accessors with the field path in every error, and a
/// final check that no key was left unread (unknown keys are refused, so typos do not pass as
/// defaults).
class ObjectReader {
public:
    ObjectReader(const QJsonValue& v, std::string path) : m_path(std::move(path)) {
        if (!v.isObject()) {
            typeError(m_path.empty() ? std::string("(top level)") : m_path, "an object", v);
        }
        m_obj = v.toObject();
    }

    bool has(const char* key) const { return m_obj.contains(QLatin1String(key)); }
    std::string field(const char* key) const { return join(m_path, QLatin1String(key)); }

    QJsonValue value(const char* key) {
        m_used.insert(QLatin1String(key));
        if (!has(key)) {
            throw InputError(field(key), field(key) + ": required key is missing");
        }
        return m_obj.value(QLatin1String(key));
    }
    double number(const char* key) { return numberValue(value(key), field(key)); }
    double number(const char* key, double fallback) { return has(key) ? number(key) : fallback; }
    std::optional<double> optionalNumber(const char* key) {
        if (!has(key)) {
            return std::nullopt;
        }
        return number(key);
    }
    /// An integral number; the range is checked by the caller's validate().
    int integer(const char* key) {
        const double d = number(key);
        if (d != std::floor(d) || std::abs(d) > 1e9) {
            throw InputError(field(key),
                             field(key) + " = " + formatExact(d) + " must be an integer");
        }
        return static_cast<int>(d);
    }
    QString string(const char* key) {
        const QJsonValue v = value(key);
        if (!v.isString()) {
            typeError(field(key), "a string", v);
        }
        return v.toString();
    }
    QString string(const char* key, const QString& fallback) {
        return has(key) ? string(key) : fallback;
    }
    /// A word of a name table (io/names.h); the message lists the allowed words.
    template <typename E, std::size_t N>
    E choice(const char* key, const EnumName<E> (&table)[N]) {
        const QString s = string(key);
        if (const std::optional<E> v = fromName(table, s.toStdString())) {
            return *v;
        }
        throw InputError(field(key), field(key) + " = \"" + s.toStdString() +
                                         "\" is not allowed: expected one of " +
                                         nameList(table, ", ", ", ", "\""));
    }

    void finish() const {
        for (auto it = m_obj.begin(); it != m_obj.end(); ++it) {
            if (!m_used.contains(it.key())) {
                const std::string f = join(m_path, it.key());
                throw InputError(f, f + ": unknown key");
            }
        }
    }

private:
    QJsonObject m_obj;
    std::string m_path;
    QSet<QString> m_used;
};

/// The measured plant, inline: hz plus re/im or magDb/phaseDeg, as imported (core/frf.h).
MeasuredFrf frfFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    MeasuredFrf f;
    f.convention = r.choice("convention", kFrfConventionNames);
    const bool reIm = f.convention == MeasuredFrf::Convention::ReIm;
    f.hz = numberArray(r.value("hz"), r.field("hz"));
    const char* ka = reIm ? "re" : "magDb";
    const char* kb = reIm ? "im" : "phaseDeg";
    f.a = numberArray(r.value(ka), r.field(ka));
    f.b = numberArray(r.value(kb), r.field(kb));
    f.source = r.string("source", QString()).toStdString();
    r.finish();
    return f;  // values: validateFrf in buildProject
}

TfSpec tfFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    TfSpec tf;
    tf.form = r.choice("form", kTfFormNames);
    // Form "s" takes num/den or zeros/poles/k (s-plane, rad/s); the keys say which.
    tf.sFactored = tf.form == TfSpec::Form::S && r.has("zeros");
    if (tf.form == TfSpec::Form::S) {
        if (r.has("discretize")) {
            ObjectReader d(r.value("discretize"), r.field("discretize"));
            if (d.has("method")) {
                tf.discretize.method = d.choice("method", kDiscretizeMethodNames);
            }
            tf.discretize.prewarpHz = d.optionalNumber("prewarpHz");
            d.finish();
        }
    }
    if (r.has("delaySamples")) {
        tf.delaySamples = r.integer("delaySamples");  // range: TfSpec::build
    }
    if (tf.form == TfSpec::Form::Zpk || tf.sFactored) {
        tf.zeros = complexArray(r.value("zeros"), r.field("zeros"));
        tf.poles = complexArray(r.value("poles"), r.field("poles"));
        tf.k = r.number("k");
    } else {
        tf.num = numberArray(r.value("num"), r.field("num"));
        tf.den = numberArray(r.value("den"), r.field("den"));
        const bool zeroDen =
            std::all_of(tf.den.begin(), tf.den.end(), [](double c) { return c == 0.0; });
        if (zeroDen) {
            throw InputError(r.field("den"), r.field("den") +
                                                 " is zero: the denominator needs a nonzero "
                                                 "coefficient");
        }
    }
    r.finish();
    return tf;
}

InverseRule inverseFromJson(const QJsonValue& v, const std::string& path,
                            std::optional<TfSpec>* given) {
    ObjectReader r(v, path);
    InverseRule rule;
    if (r.has("kind")) {
        rule.kind = r.choice("kind", kInverseKindNames);
    }
    rule.rho = r.number("rho", rule.rho);
    rule.matchHz = r.number("matchHz", rule.matchHz);
    // Issue 15: the refusal tolerance, the selective fit, the given z^-m Phat^-1.
    rule.minRelativeGain = r.number("minRelativeGain", rule.minRelativeGain);
    rule.fitLoHz = r.number("fitLoHz", rule.fitLoHz);
    rule.fitHiHz = r.number("fitHiHz", rule.fitHiHz);
    if (r.has("taps")) {
        rule.taps = r.integer("taps");
    }
    rule.outsideWeight = r.number("outsideWeight", rule.outsideWeight);
    rule.ridge = r.number("ridge", rule.ridge);
    if (r.has("given")) {
        *given = tfFromJson(r.value("given"), path + ".given");
    }
    r.finish();
    return rule;
}

FixedZero fixedZeroFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    FixedZero z;
    z.kind = r.choice("kind", kFixedZeroKindNames);
    switch (z.kind) {
        case FixedZero::Kind::Dc:
        case FixedZero::Kind::Nyquist:
            break;
        case FixedZero::Kind::Real:
            z.value = r.number("r");
            break;
        case FixedZero::Kind::Pair:
            z.value = r.number("rho");
            z.hz = r.number("hz");
            break;
    }
    r.finish();
    return z;
}

// Project files must not hold values they cannot read back: refuse non-finite numbers.
QJsonValue num(double v, const std::string& field) {
    requireFinite(field, v);
    return v;
}

QJsonArray numArray(const std::vector<double>& v, const std::string& field) {
    QJsonArray a;
    for (std::size_t i = 0; i < v.size(); ++i) {
        a.append(num(v[i], indexed(field, static_cast<qsizetype>(i))));
    }
    return a;
}

QJsonArray complexJson(const std::vector<cplx>& v, const std::string& field) {
    QJsonArray a;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string f = indexed(field, static_cast<qsizetype>(i));
        a.append(QJsonArray{num(v[i].real(), f + "[0]"), num(v[i].imag(), f + "[1]")});
    }
    return a;
}

QJsonObject tfToJson(const TfSpec& tf, const std::string& path) {
    QJsonObject o;
    o["form"] = nameOf(kTfFormNames, tf.form);
    if (tf.form == TfSpec::Form::S) {
        QJsonObject d;
        d["method"] = nameOf(kDiscretizeMethodNames, tf.discretize.method);
        if (tf.discretize.prewarpHz) {
            d["prewarpHz"] = num(*tf.discretize.prewarpHz, path + ".discretize.prewarpHz");
        }
        o["discretize"] = d;
    }
    if (tf.delaySamples != 0) {
        o["delaySamples"] = tf.delaySamples;
    }
    if (tf.form == TfSpec::Form::Zpk || (tf.form == TfSpec::Form::S && tf.sFactored)) {
        o["zeros"] = complexJson(tf.zeros, path + ".zeros");
        o["poles"] = complexJson(tf.poles, path + ".poles");
        o["k"] = num(tf.k, path + ".k");
    } else {
        o["num"] = numArray(tf.num, path + ".num");
        o["den"] = numArray(tf.den, path + ".den");
    }
    return o;
}

QJsonObject frfToJson(const MeasuredFrf& f, const std::string& path) {
    QJsonObject o;
    const bool reIm = f.convention == MeasuredFrf::Convention::ReIm;
    o["convention"] = nameOf(kFrfConventionNames, f.convention);
    if (!f.source.empty()) {
        o["source"] = utf8String(f.source);
    }
    o["hz"] = numArray(f.hz, path + ".hz");
    o[reIm ? "re" : "magDb"] = numArray(f.a, path + (reIm ? ".re" : ".magDb"));
    o[reIm ? "im" : "phaseDeg"] = numArray(f.b, path + (reIm ? ".im" : ".phaseDeg"));
    return o;
}

QJsonObject fixedZeroToJson(const FixedZero& z, const std::string& path) {
    QJsonObject o;
    o["kind"] = nameOf(kFixedZeroKindNames, z.kind);
    switch (z.kind) {
        case FixedZero::Kind::Dc:
        case FixedZero::Kind::Nyquist:
            break;
        case FixedZero::Kind::Real:
            o["r"] = num(z.value, path + ".r");
            break;
        case FixedZero::Kind::Pair:
            o["rho"] = num(z.value, path + ".rho");
            o["hz"] = num(z.hz, path + ".hz");
            break;
    }
    return o;
}

/// 1-based line and column of a byte offset, for parse-error messages.
/// The "requirements" section (core/requirements.h); values are checked by
/// validateRequirements (through buildProject).
BandRequirement bandRequirementFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    BandRequirement b;
    b.hz = r.number("hz");
    b.attenuationDb = r.number("attenuationDb");
    b.widthHz = r.number("widthHz");
    if (r.has("response")) {
        const QString w = r.string("response");
        if (w == QLatin1String("S")) {
            b.response = RequirementResponse::S;
        } else if (w != QLatin1String("oneMinusZmQ")) {
            throw InputError(r.field("response"), r.field("response") + " = \"" + w.toStdString() +
                                                      "\" is not allowed: expected one of "
                                                      "\"oneMinusZmQ\", \"S\"");
        }
    }
    r.finish();
    return b;
}

Requirements requirementsFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    Requirements q;
    if (r.has("bands")) {
        const QJsonValue b = r.value("bands");
        if (!b.isArray()) {
            typeError(r.field("bands"), "an array of objects", b);
        }
        const QJsonArray a = b.toArray();
        for (qsizetype i = 0; i < a.size(); ++i) {
            q.bands.push_back(bandRequirementFromJson(a[i], indexed(r.field("bands"), i)));
        }
    }
    q.maxAmplificationDb = r.optionalNumber("maxAmplificationDb");
    if (r.has("amplificationRangeHz")) {
        const std::vector<double> range =
            numberArray(r.value("amplificationRangeHz"), r.field("amplificationRangeHz"));
        if (range.size() != 2) {
            throw InputError(r.field("amplificationRangeHz"),
                             r.field("amplificationRangeHz") + " must be two numbers [loHz, hiHz]");
        }
        q.amplificationLoHz = range[0];
        q.amplificationHiHz = range[1];
    }
    q.maxSensitivityDb = r.optionalNumber("maxSensitivityDb");
    q.minRobustMargin = r.optionalNumber("minRobustMargin");
    if (r.has("closedLoopStable")) {
        const QJsonValue s = r.value("closedLoopStable");
        if (!s.isBool()) {
            typeError(r.field("closedLoopStable"), "true or false", s);
        }
        q.closedLoopStable = s.toBool();
    }
    r.finish();
    return q;
}

QJsonObject requirementsToJson(const Requirements& q) {
    const std::string p = "requirements";
    QJsonObject o;
    QJsonArray bands;
    for (std::size_t i = 0; i < q.bands.size(); ++i) {
        const BandRequirement& b = q.bands[i];
        const std::string f = indexed(p + ".bands", static_cast<qsizetype>(i));
        bands.append(
            QJsonObject{{"hz", num(b.hz, f + ".hz")},
                        {"attenuationDb", num(b.attenuationDb, f + ".attenuationDb")},
                        {"widthHz", num(b.widthHz, f + ".widthHz")},
                        {"response", b.response == RequirementResponse::S ? "S" : "oneMinusZmQ"}});
    }
    if (!bands.isEmpty()) {
        o["bands"] = bands;
    }
    if (q.maxAmplificationDb) {
        o["maxAmplificationDb"] = num(*q.maxAmplificationDb, p + ".maxAmplificationDb");
    }
    if (q.amplificationLoHz && q.amplificationHiHz) {
        o["amplificationRangeHz"] =
            QJsonArray{num(*q.amplificationLoHz, p + ".amplificationRangeHz[0]"),
                       num(*q.amplificationHiHz, p + ".amplificationRangeHz[1]")};
    }
    if (q.maxSensitivityDb) {
        o["maxSensitivityDb"] = num(*q.maxSensitivityDb, p + ".maxSensitivityDb");
    }
    if (q.minRobustMargin) {
        o["minRobustMargin"] = num(*q.minRobustMargin, p + ".minRobustMargin");
    }
    if (q.closedLoopStable) {
        o["closedLoopStable"] = true;
    }
    return o;
}

std::pair<int, int> lineColumn(const QByteArray& text, qsizetype offset) {
    int line = 1;
    int column = 1;
    for (qsizetype i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return {line, column};
}

}  // namespace

QJsonValue finiteJson(double v, const std::string& field) {
    if (!std::isfinite(v)) {
        throw NumericError(field + " is not finite (" + (std::isnan(v) ? "NaN" : "infinite") +
                           "); the result is not printed");
    }
    return v;
}

DesignSpec designFromJson(const QJsonObject& o, const std::string& path) {
    ObjectReader r(o, path);
    DesignSpec d;
    d.fs = r.number("fs");
    d.m = r.integer("m");
    d.bandsHz = numberArray(r.value("bands"), r.field("bands"));
    d.alpha = r.number("alpha");
    d.beta = r.number("beta", d.beta);
    d.g = r.number("g", d.g);
    d.k0 = r.number("k", d.k0);
    if (r.has("method")) {
        d.method = r.choice("method", kMethodNames);
    }
    d.eta = r.optionalNumber("eta");
    if (r.has("fixedZeros")) {
        const QJsonValue v = r.value("fixedZeros");
        if (!v.isArray()) {
            typeError(r.field("fixedZeros"), "an array of objects", v);
        }
        const QJsonArray a = v.toArray();
        for (qsizetype i = 0; i < a.size(); ++i) {
            d.fixedZeros.push_back(fixedZeroFromJson(a[i], indexed(r.field("fixedZeros"), i)));
        }
    }
    r.finish();
    return d;
}

QJsonObject designToJson(const DesignSpec& d) {
    const std::string p = "design";
    QJsonObject o;
    o["fs"] = num(d.fs, p + ".fs");
    o["m"] = d.m;
    o["method"] = nameOf(kMethodNames, d.method);
    o["bands"] = numArray(d.bandsHz, p + ".bands");
    o["alpha"] = num(d.alpha, p + ".alpha");
    o["beta"] = num(d.beta, p + ".beta");
    o["g"] = num(d.g, p + ".g");
    o["k"] = num(d.k0, p + ".k");
    if (d.eta) {
        o["eta"] = num(*d.eta, p + ".eta");
    }
    QJsonArray zeros;
    for (std::size_t i = 0; i < d.fixedZeros.size(); ++i) {
        zeros.append(fixedZeroToJson(d.fixedZeros[i],
                                     indexed(p + ".fixedZeros", static_cast<qsizetype>(i))));
    }
    o["fixedZeros"] = zeros;
    return o;
}

ImplementationSpec implementationFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    ImplementationSpec s;
    s.arithmetic = r.choice("arithmetic", kArithmeticNames);
    if (r.has("wordLength")) {
        s.wordLength = r.integer("wordLength");
    }
    if (r.has("fractionLength")) {
        s.fractionLength = r.integer("fractionLength");
    }
    if (r.has("rounding")) {
        s.rounding = r.choice("rounding", kRoundingNames);
    }
    if (r.has("structure")) {
        s.structure = r.choice("structure", kSectionStructureNames);
    }
    s.marginDb = r.number("marginDb", s.marginDb);
    s.depthCapDb = r.number("depthCapDb", s.depthCapDb);
    if (r.has("signalFullScale")) {
        s.signalFullScale = r.number("signalFullScale", 1.0);
    }
    r.finish();
    return s;
}

QJsonObject implementationToJson(const ImplementationSpec& s) {
    const std::string p = "implementation";
    QJsonObject o;
    o["arithmetic"] = nameOf(kArithmeticNames, s.arithmetic);
    o["wordLength"] = s.wordLength;
    if (s.fractionLength) {
        o["fractionLength"] = *s.fractionLength;
    }
    o["rounding"] = nameOf(kRoundingNames, s.rounding);
    o["structure"] = nameOf(kSectionStructureNames, s.structure);
    o["marginDb"] = num(s.marginDb, p + ".marginDb");
    o["depthCapDb"] = num(s.depthCapDb, p + ".depthCapDb");
    if (s.signalFullScale) {
        o["signalFullScale"] = num(*s.signalFullScale, p + ".signalFullScale");
    }
    return o;
}

namespace {

/// Structure and types only; the values are validateProjectDocument()'s job.
ProjectDocument parseUnchecked(const QByteArray& json, const QString& source) {
    QJsonParseError err{};
    const QByteArray text = escapeRawByteOrderMarks(json);  // keeps a U+FEFF name (issue 11)
    const QJsonDocument doc = QJsonDocument::fromJson(text, &err);
    if (err.error != QJsonParseError::NoError) {
        const auto [line, column] = lineColumn(text, err.offset);
        std::string msg = source.toStdString() + ":" + std::to_string(line) + ":" +
                          std::to_string(column) + " (offset " + std::to_string(err.offset) +
                          "): malformed JSON: " + err.errorString().toStdString();
        if (err.error == QJsonParseError::IllegalNumber) {
            msg +=
                " (numbers must be finite and within the range of a double; JSON has no NaN "
                "or Infinity)";
        }
        if (err.offset >= json.size() || err.error == QJsonParseError::UnterminatedObject ||
            err.error == QJsonParseError::UnterminatedArray ||
            err.error == QJsonParseError::UnterminatedString) {
            msg += " (the file looks truncated)";
        }
        throw InputError("file", msg);
    }
    if (!doc.isObject()) {
        throw InputError("file", source.toStdString() + ": expected a JSON object at top level");
    }

    ObjectReader r(doc.object(), "");
    // Format and version first: a newer file should be refused for its version, not for keys
    // this version does not know.
    const QString format = r.string("format");
    if (format != QLatin1String(kProjectFormat)) {
        throw InputError("format", "format = \"" + format.toStdString() + "\": not a Waterbed " +
                                       "project (expected \"" + kProjectFormat + "\")");
    }
    const double version = r.number("version");
    if (version != kProjectVersion) {
        throw InputError("version", "version = " + formatExact(version) +
                                        ": this Waterbed reads project files of version " +
                                        std::to_string(kProjectVersion) + " only");
    }

    Project p;
    p.name = r.string("name", QString()).toStdString();
    p.description = r.string("description", QString()).toStdString();
    p.plant = tfFromJson(r.value("plant"), "plant");
    if (r.has("truePlant")) {
        p.truePlant = tfFromJson(r.value("truePlant"), "truePlant");
    }
    if (r.has("inverse")) {
        p.inverse = inverseFromJson(r.value("inverse"), "inverse", &p.givenInverse);
    }
    p.controller = tfFromJson(r.value("controller"), "controller");
    {
        const QJsonValue v = r.value("design");
        if (!v.isObject()) {
            typeError("design", "an object", v);
        }
        p.design = designFromJson(v.toObject(), "design");
    }
    if (r.has("measuredPlant")) {
        p.measuredPlant = frfFromJson(r.value("measuredPlant"), "measuredPlant");
    }
    if (r.has("requirements")) {
        p.requirements = requirementsFromJson(r.value("requirements"), "requirements");
    }
    if (r.has("implementation")) {
        p.implementation = implementationFromJson(r.value("implementation"), "implementation");
    }
    ProjectDocument d;
    if (r.has("simulation")) {
        const QJsonValue v = r.value("simulation");
        if (!v.isObject()) {
            typeError("simulation", "an object", v);
        }
        d.scenario = scenarioFromJson(v.toObject(), "simulation");
    }
    r.finish();
    d.project = std::move(p);
    return d;
}

QByteArray readProjectFile(const QString& path) {
    const std::string prefix = "cannot read project file " + path.toStdString() + ": ";
    // Checked before open(): opening a FIFO for reading blocks until a writer appears.
    const QFileInfo info(path);
    if (info.exists() && !info.isFile()) {
        throw IoError(prefix + (info.isDir() ? "it is a directory" : "not a regular file") +
                      "; a project file must be a regular file");
    }
    const auto tooLarge = [&] {
        return IoError(prefix + "larger than the limit of " +
                       std::to_string(kMaxProjectFileBytes >> 20) +
                       " MiB for a project file (a project is a few KiB)");
    };
    if (info.exists() && info.size() > kMaxProjectFileBytes) {
        throw tooLarge();
    }
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        throw IoError(prefix + f.errorString().toStdString());
    }
    // Bounded even if the file grows or was swapped after the check.
    QByteArray bytes = f.read(kMaxProjectFileBytes + 1);
    if (f.error() != QFileDevice::NoError) {
        throw IoError(prefix + f.errorString().toStdString());
    }
    if (bytes.size() > kMaxProjectFileBytes) {
        throw tooLarge();
    }
    return bytes;
}

}  // namespace

BuiltProject validateProjectDocument(const ProjectDocument& d) {
    // The core's rules, so the file, the CLI and the GUI accept exactly the same designs.
    validate(d.project.design);
    BuiltProject built = buildProject(d.project);
    if (d.scenario) {
        sim::validateScenario(*d.scenario, d.project.design.fs);
    }
    return built;
}

LoadedProject parseLoadedProject(const QByteArray& json, const QString& source) {
    ProjectDocument d = parseUnchecked(json, source);
    BuiltProject built = validateProjectDocument(d);
    return {std::move(d), std::move(built)};
}

ProjectDocument parseProjectDocument(const QByteArray& json, const QString& source) {
    return parseLoadedProject(json, source).document;
}

Project parseProject(const QByteArray& json, const QString& source) {
    return parseProjectDocument(json, source).project;
}

LoadedProject loadProjectFile(const QString& path) {
    return parseLoadedProject(readProjectFile(path), path);
}

ProjectDocument loadProjectDocument(const QString& path) {
    return loadProjectFile(path).document;
}

QByteArray serializeProjectDocument(const ProjectDocument& d) {
    QJsonObject o = projectToJson(d.project);
    if (d.scenario) {
        o["simulation"] = scenarioToJson(*d.scenario);
    }
    return jsonText(o);
}

void saveProjectDocument(const ProjectDocument& d, const QString& path) {
    writeFileAtomically(path, serializeProjectDocument(d), QStringLiteral("project file"),
                        NonRegular::Refuse);
}

namespace {

constexpr double kPiDeg = 3.14159265358979323846 / 180.0;

sim::Tone toneFromJson(const QJsonValue& v, const std::string& path) {
    ObjectReader r(v, path);
    sim::Tone t;
    t.hz = r.number("hz");
    t.amplitude = r.number("amplitude");
    t.phaseRad = r.number("phaseDeg", 0.0) * kPiDeg;
    t.onSeconds = r.number("onSeconds", t.onSeconds);
    t.offSeconds = r.number("offSeconds", t.offSeconds);
    if (r.has("events")) {
        const QJsonValue ev = r.value("events");
        if (!ev.isArray()) {
            typeError(r.field("events"), "an array of objects", ev);
        }
        const QJsonArray a = ev.toArray();
        for (qsizetype i = 0; i < a.size(); ++i) {
            ObjectReader e(a[i], indexed(r.field("events"), i));
            sim::FrequencyEvent fe;
            fe.atSeconds = e.number("atSeconds");
            fe.durationSeconds = e.number("durationSeconds", 0.0);
            fe.hz = e.number("hz");
            e.finish();
            t.events.push_back(fe);
        }
    }
    r.finish();
    return t;
}

}  // namespace

sim::Scenario scenarioFromJson(const QJsonObject& o, const std::string& path) {
    ObjectReader r(o, path);
    sim::Scenario s;
    if (r.has("tones")) {
        const QJsonValue v = r.value("tones");
        if (!v.isArray()) {
            typeError(r.field("tones"), "an array of objects", v);
        }
        const QJsonArray a = v.toArray();
        for (qsizetype i = 0; i < a.size(); ++i) {
            s.tones.push_back(toneFromJson(a[i], indexed(r.field("tones"), i)));
        }
    }
    if (r.has("injection")) {
        s.injection = r.choice("injection", kInjectionNames);
    }
    if (r.has("primaryPath")) {
        s.primaryPath = tfFromJson(r.value("primaryPath"), r.field("primaryPath"));
    }
    s.sensorNoiseStd = r.number("sensorNoiseStd", s.sensorNoiseStd);
    s.inputNoiseStd = r.number("inputNoiseStd", s.inputNoiseStd);
    s.seconds = r.number("seconds", s.seconds);
    if (r.has("samples")) {
        const double n = r.number("samples");
        if (n != std::floor(n) || n < 0 || n > 9e15) {
            throw InputError(r.field("samples"), r.field("samples") + " = " + formatExact(n) +
                                                     " must be a non-negative integer");
        }
        s.samples = static_cast<std::int64_t>(n);
    }
    s.settleSeconds = r.number("settleSeconds", s.settleSeconds);
    s.prerollSeconds = r.number("prerollSeconds", s.prerollSeconds);
    s.lastSeconds = r.number("lastSeconds", s.lastSeconds);
    if (r.has("seed")) {
        const double n = r.number("seed");
        // JSON numbers are doubles: integers are exact up to 2^53.
        if (n != std::floor(n) || n < 0 || n > 9007199254740992.0) {
            throw InputError(r.field("seed"), r.field("seed") + " = " + formatExact(n) +
                                                  " is out of range: allowed integers 0 to 2^53");
        }
        s.seed = static_cast<std::uint64_t>(n);
    }
    if (r.has("paa")) {
        ObjectReader a(r.value("paa"), r.field("paa"));
        sim::PaaSettings& p = s.paa;
        if (a.has("algorithm")) {
            p.algorithm = a.choice("algorithm", kPaaAlgorithmNames);
        }
        if (a.has("oeVariant")) {
            p.oeVariant = a.choice("oeVariant", kOeVariantNames);
        }
        if (a.has("guessHz")) {
            p.guessHz = numberArray(a.value("guessHz"), a.field("guessHz"));
        }
        p.alpha = a.number("alpha", p.alpha);
        p.lambda = a.number("lambda", p.lambda);
        p.lambdaStart = a.number("lambdaStart", p.lambdaStart);
        p.f0 = a.number("f0", p.f0);
        p.f0Oe = a.number("f0Oe", p.f0Oe);
        if (a.has("qUpdateInterval")) {
            p.qUpdateInterval = a.integer("qUpdateInterval");
        }
        p.prefilterLoHz = a.number("prefilterLoHz", p.prefilterLoHz);
        p.prefilterHiHz = a.number("prefilterHiHz", p.prefilterHiHz);
        p.resetRatio = a.number("resetRatio", p.resetRatio);
        p.resetFloor = a.number("resetFloor", p.resetFloor);
        a.finish();
    }
    r.finish();
    return s;
}

QJsonObject scenarioToJson(const sim::Scenario& s) {
    const std::string p = "simulation";
    QJsonArray tones;
    for (std::size_t i = 0; i < s.tones.size(); ++i) {
        const sim::Tone& t = s.tones[i];
        const std::string f = indexed(p + ".tones", static_cast<qsizetype>(i));
        QJsonObject o;
        o["hz"] = num(t.hz, f + ".hz");
        o["amplitude"] = num(t.amplitude, f + ".amplitude");
        o["phaseDeg"] = num(t.phaseRad / kPiDeg, f + ".phaseDeg");
        o["onSeconds"] = num(t.onSeconds, f + ".onSeconds");
        o["offSeconds"] = num(t.offSeconds, f + ".offSeconds");
        QJsonArray ev;
        for (const auto& e : t.events) {
            QJsonObject eo;
            eo["atSeconds"] = num(e.atSeconds, f + ".events.atSeconds");
            eo["durationSeconds"] = num(e.durationSeconds, f + ".events.durationSeconds");
            eo["hz"] = num(e.hz, f + ".events.hz");
            ev.append(eo);
        }
        o["events"] = ev;
        tones.append(o);
    }
    QJsonObject o;
    o["tones"] = tones;
    o["injection"] = nameOf(kInjectionNames, s.injection);
    if (s.primaryPath) {
        o["primaryPath"] = tfToJson(*s.primaryPath, p + ".primaryPath");
    }
    o["sensorNoiseStd"] = num(s.sensorNoiseStd, p + ".sensorNoiseStd");
    o["inputNoiseStd"] = num(s.inputNoiseStd, p + ".inputNoiseStd");
    o["seconds"] = num(s.seconds, p + ".seconds");
    o["samples"] = static_cast<double>(s.samples);
    o["settleSeconds"] = num(s.settleSeconds, p + ".settleSeconds");
    o["prerollSeconds"] = num(s.prerollSeconds, p + ".prerollSeconds");
    o["lastSeconds"] = num(s.lastSeconds, p + ".lastSeconds");
    o["seed"] = static_cast<double>(s.seed);
    const sim::PaaSettings& a = s.paa;
    QJsonObject po;
    po["algorithm"] = nameOf(kPaaAlgorithmNames, a.algorithm);
    po["oeVariant"] = nameOf(kOeVariantNames, a.oeVariant);
    po["guessHz"] = numArray(a.guessHz, p + ".paa.guessHz");
    po["alpha"] = num(a.alpha, p + ".paa.alpha");
    po["lambda"] = num(a.lambda, p + ".paa.lambda");
    po["lambdaStart"] = num(a.lambdaStart, p + ".paa.lambdaStart");
    po["f0"] = num(a.f0, p + ".paa.f0");
    po["f0Oe"] = num(a.f0Oe, p + ".paa.f0Oe");
    po["qUpdateInterval"] = a.qUpdateInterval;
    po["prefilterLoHz"] = num(a.prefilterLoHz, p + ".paa.prefilterLoHz");
    po["prefilterHiHz"] = num(a.prefilterHiHz, p + ".paa.prefilterHiHz");
    po["resetRatio"] = num(a.resetRatio, p + ".paa.resetRatio");
    po["resetFloor"] = num(a.resetFloor, p + ".paa.resetFloor");
    o["paa"] = po;
    return o;
}

Project loadProject(const QString& path) {
    return loadProjectDocument(path).project;
}

QJsonObject projectToJson(const Project& p) {
    QJsonObject o;
    o["format"] = kProjectFormat;
    o["version"] = kProjectVersion;
    o["name"] = utf8String(p.name);
    o["description"] = utf8String(p.description);
    o["plant"] = tfToJson(p.plant, "plant");
    if (p.truePlant) {
        o["truePlant"] = tfToJson(*p.truePlant, "truePlant");
    }
    QJsonObject inv;
    inv["kind"] = nameOf(kInverseKindNames, p.inverse.kind);
    inv["rho"] = num(p.inverse.rho, "inverse.rho");
    inv["matchHz"] = num(p.inverse.matchHz, "inverse.matchHz");
    {
        // Issue 15 fields, written only when they say something (older files stay as they were).
        const InverseRule d;
        if (p.inverse.minRelativeGain != d.minRelativeGain) {
            inv["minRelativeGain"] = num(p.inverse.minRelativeGain, "inverse.minRelativeGain");
        }
        if (p.inverse.kind == InverseRule::Kind::Selective) {
            inv["fitLoHz"] = num(p.inverse.fitLoHz, "inverse.fitLoHz");
            inv["fitHiHz"] = num(p.inverse.fitHiHz, "inverse.fitHiHz");
            inv["taps"] = p.inverse.taps;
            inv["outsideWeight"] = num(p.inverse.outsideWeight, "inverse.outsideWeight");
            inv["ridge"] = num(p.inverse.ridge, "inverse.ridge");
        }
        if (p.givenInverse) {
            inv["given"] = tfToJson(*p.givenInverse, "inverse.given");
        }
    }
    o["inverse"] = inv;
    o["controller"] = tfToJson(p.controller, "controller");
    o["design"] = designToJson(p.design);
    if (p.measuredPlant) {
        o["measuredPlant"] = frfToJson(*p.measuredPlant, "measuredPlant");
    }
    if (!p.requirements.empty()) {
        o["requirements"] = requirementsToJson(p.requirements);
    }
    if (p.implementation) {
        o["implementation"] = implementationToJson(*p.implementation);
    }
    return o;
}

QByteArray serializeProject(const Project& p) {
    // QJsonDocument writes doubles in the shortest form that reads back exactly
    // (tests/io/project_io_test.cpp checks the round trip bit for bit).
    return jsonText(projectToJson(p));
}

void saveProject(const Project& p, const QString& path) {
    validate(p.design);
    buildProject(p);
    writeFileAtomically(path, serializeProject(p), QStringLiteral("project file"),
                        NonRegular::Refuse);
}

}  // namespace waterbed::io
