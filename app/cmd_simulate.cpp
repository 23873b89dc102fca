// `waterbed simulate`: the adaptive narrow-band DOB in the time domain (O Fig. 7) on a project
// or preset, with the figures of O Tables I and II.

#include <QJsonArray>
#include <QJsonObject>
#include <QStringList>
#include <cmath>
#include <optional>

#include "app/cli_common.h"
#include "app/command.h"
#include "core/errors.h"
#include "core/sim/default_scenario.h"
#include "core/sim/simulator.h"
#include "core/sim/target_sim.h"
#include "core/tf_text.h"
#include "io/atomic_file.h"
#include "io/names.h"
#include "io/project_io.h"
#include "io/sim_csv.h"

namespace waterbed::app {

namespace {

using sim::PaaAlgorithm;
using sim::Scenario;
using sim::SimResult;
using sim::Tone;

/// `target` of `simulate --arith --json` (core/sim/target_sim.h); a diverged loop's 3 sigma and
/// degradation are null.
QJsonObject targetJson(const sim::TargetSimResult& t) {
    const auto finiteOrNull = [](double v, const std::string& f) {
        return std::isfinite(v) ? io::finiteJson(v, f) : QJsonValue();
    };
    return QJsonObject{
        {"arithmetic", QString::fromStdString(t.label)},
        {"samples", static_cast<qint64>(t.samples)},
        {"tailSamples", static_cast<qint64>(t.tailSamples)},
        {"signalFractionLength", t.signalFractionLength},
        {"signalFullScale", io::finiteJson(t.signalFullScale, "target.signalFullScale")},
        {"sigma3Baseline", io::finiteJson(t.sigma3Baseline, "target.sigma3Baseline")},
        {"sigma3Double", io::finiteJson(t.sigma3Double, "target.sigma3Double")},
        {"sigma3Target", finiteOrNull(t.sigma3Target, "target.sigma3Target")},
        {"residualRms", io::finiteJson(t.residualRms, "target.residualRms")},
        {"residualMax", io::finiteJson(t.residualMax, "target.residualMax")},
        {"degradationDb", finiteOrNull(t.degradationDb, "target.degradationDb")},
        {"wordSaturations", static_cast<qint64>(t.wordSaturations)},
        {"accumulatorSaturations", static_cast<qint64>(t.accumulatorSaturations)},
        {"tailPeakDouble", io::finiteJson(t.tailPeakDouble, "target.tailPeakDouble")},
        {"tailPeakTarget", io::finiteJson(t.tailPeakTarget, "target.tailPeakTarget")},
        {"diverged", t.diverged},
        {"saturated", t.saturated},
        {"degraded", t.degraded},
        {"limitCycle", t.limitCycle},
        {"failed", t.failed}};
}

QString targetText(const sim::TargetSimResult& t) {
    const auto g = [](double v) { return QString::number(v, 'g', 4); };
    QString s = QStringLiteral("\nFixed DOB on the target (%1, plant in double, %2 samples):\n")
                    .arg(QString::fromStdString(t.label))
                    .arg(t.samples);
    s += QStringLiteral("  3 sigma steady: baseline %1, DOB double %2, DOB %3 %4 (%5 dB)\n")
             .arg(g(t.sigma3Baseline), g(t.sigma3Double), QString::fromStdString(t.label),
                  t.diverged ? QStringLiteral("diverged") : g(t.sigma3Target),
                  t.diverged ? QStringLiteral("inf") : g(t.degradationDb));
    s += QStringLiteral("  round-off floor: residual RMS %1, max %2 (y_target - y_double)\n")
             .arg(g(t.residualRms), g(t.residualMax));
    s += QStringLiteral(
             "  saturations: %1 word, %2 accumulator; zero-input tail |d_hat| %3 "
             "(double %4)\n")
             .arg(t.wordSaturations)
             .arg(t.accumulatorSaturations)
             .arg(g(t.tailPeakTarget), g(t.tailPeakDouble));
    s += QStringLiteral("  verdict: %1%2%3%4%5\n")
             .arg(t.failed ? QStringLiteral("FAILED") : QStringLiteral("ok"),
                  t.diverged ? QStringLiteral(", diverged") : QString(),
                  t.degraded ? QStringLiteral(", degraded") : QString(),
                  t.saturated ? QStringLiteral(", saturated") : QString(),
                  t.limitCycle ? QStringLiteral(", limit cycle") : QString());
    return s;
}

/// `targetAdaptive` of `simulate --arith --json` (sim::simulateTargetAdaptive).
QJsonObject targetAdaptiveJson(const sim::TargetAdaptiveResult& t) {
    const auto num = [](double v, const char* f) {
        return io::finiteJson(v, std::string("targetAdaptive.") + f);
    };
    QJsonArray hz;
    for (double f : t.finalEstimatedHz) {
        hz.append(num(f, "finalEstimatedHz"));
    }
    return QJsonObject{
        {"arithmetic", QString::fromStdString(t.label)},
        {"samples", static_cast<qint64>(t.samples)},
        {"signalFractionLength", t.signalFractionLength},
        {"signalFullScale", num(t.signalFullScale, "signalFullScale")},
        {"sigma3Baseline", num(t.sigma3Baseline, "sigma3Baseline")},
        {"sigma3Modal", num(t.sigma3Modal, "sigma3Modal")},
        {"sigma3Double", num(t.sigma3Double, "sigma3Double")},
        {"sigma3Target", num(t.sigma3Target, "sigma3Target")},
        {"sigma3DoubleLast", num(t.sigma3DoubleLast, "sigma3DoubleLast")},
        {"sigma3TargetLast", num(t.sigma3TargetLast, "sigma3TargetLast")},
        {"residualRms", num(t.residualRms, "residualRms")},
        {"residualMax", num(t.residualMax, "residualMax")},
        {"degradationDb", num(t.degradationDb, "degradationDb")},
        {"degradationLastDb", num(t.degradationLastDb, "degradationLastDb")},
        {"maxFrequencyErrorDouble", num(t.maxFrequencyErrorDouble, "maxFrequencyErrorDouble")},
        {"maxFrequencyErrorTarget", num(t.maxFrequencyErrorTarget, "maxFrequencyErrorTarget")},
        {"finalEstimatedHz", hz},
        {"wordSaturations", static_cast<qint64>(t.wordSaturations)},
        {"accumulatorSaturations", static_cast<qint64>(t.accumulatorSaturations)},
        {"qLoads", static_cast<qint64>(t.qLoads)},
        {"qLoadFailures", static_cast<qint64>(t.qLoadFailures)},
        {"diverged", t.diverged},
        {"saturated", t.saturated},
        {"degraded", t.degraded},
        {"failed", t.failed}};
}

QString targetAdaptiveText(const sim::TargetAdaptiveResult& t) {
    const auto g = [](double v) { return QString::number(v, 'g', 4); };
    QString s = QStringLiteral(
                    "\nAdaptive DOB on the target (%1 filters, PAA and plant in double, %2 "
                    "samples, %3 Q loads):\n")
                    .arg(QString::fromStdString(t.label))
                    .arg(t.samples)
                    .arg(t.qLoads);
    s += QStringLiteral(
             "  3 sigma steady: baseline %1, DOB double (modal) %2, double (sections) %3, %4 %5 "
             "(%6 dB; at the end of the run %7 dB)\n")
             .arg(g(t.sigma3Baseline), g(t.sigma3Modal), g(t.sigma3Double),
                  QString::fromStdString(t.label), g(t.sigma3Target), g(t.degradationDb),
                  g(t.degradationLastDb));
    s += QStringLiteral(
             "  round-off floor: residual RMS %1, max %2; frequency error %3 Hz "
             "(double %4 Hz)\n")
             .arg(g(t.residualRms), g(t.residualMax), g(t.maxFrequencyErrorTarget),
                  g(t.maxFrequencyErrorDouble));
    s += QStringLiteral("  saturations: %1 word, %2 accumulator; verdict: %3%4%5%6\n")
             .arg(t.wordSaturations)
             .arg(t.accumulatorSaturations)
             .arg(t.failed ? QStringLiteral("FAILED") : QStringLiteral("ok"),
                  t.diverged ? QStringLiteral(", diverged") : QString(),
                  t.degraded ? QStringLiteral(", degraded") : QString(),
                  t.saturated ? QStringLiteral(", saturated") : QString());
    return s;
}

Tone parseTone(const QString& text, std::size_t index) {
    const std::string field = "--tone[" + std::to_string(index) + "]";
    const QStringList parts = text.split(QLatin1Char(':'));
    if (parts.size() < 2 || parts.size() > 3) {
        throw InputError(field, field + " = \"" + text.toStdString() +
                                    "\": expected HZ:AMP or HZ:AMP:PHASE (phase in degrees)");
    }
    Tone t;
    t.hz = parseFiniteDouble(parts[0], field + ".hz");
    t.amplitude = parseFiniteDouble(parts[1], field + ".amplitude");
    if (parts.size() == 3) {
        t.phaseRad = parseFiniteDouble(parts[2], field + ".phase") * 3.14159265358979323846 / 180.0;
    }
    return t;
}

QJsonArray jsonArray(const std::vector<double>& v, const std::string& field) {
    QJsonArray a;
    for (std::size_t i = 0; i < v.size(); ++i) {
        a.append(io::finiteJson(v[i], field + "[" + std::to_string(i) + "]"));
    }
    return a;
}

QJsonObject resultJson(const SimResult& r, const std::vector<std::string>& warnings) {
    QJsonObject o;
    o["sigma3"] = QJsonObject{
        {"before", io::finiteJson(r.sigma3Before, "sigma3.before")},
        {"beforeSteady", io::finiteJson(r.sigma3BeforeSteady, "sigma3.beforeSteady")},
        {"afterOverall", io::finiteJson(r.sigma3AfterOverall, "sigma3.afterOverall")},
        {"afterSteady", io::finiteJson(r.sigma3AfterSteady, "sigma3.afterSteady")},
        {"lastSeconds", io::finiteJson(r.sigma3AfterLast, "sigma3.lastSeconds")},
        {"beforeLastSeconds", io::finiteJson(r.sigma3BeforeLast, "sigma3.beforeLastSeconds")}};
    o["lastWindowSeconds"] = io::finiteJson(r.lastSeconds, "lastWindowSeconds");
    o["reduction"] =
        QJsonObject{{"overall", io::finiteJson(r.reductionOverall, "reduction.overall")},
                    {"steady", io::finiteJson(r.reductionSteady, "reduction.steady")},
                    {"last", io::finiteJson(r.reductionLast, "reduction.last")}};
    o["frequencies"] = QJsonObject{
        {"true", jsonArray(r.finalTrueHz, "frequencies.true")},
        {"estimated", jsonArray(r.finalEstimatedHz, "frequencies.estimated")},
        {"maxErrorAfterSettle",
         io::finiteJson(r.maxFrequencyErrorAfterSettle, "frequencies.maxErrorAfterSettle")}};
    o["globalAttenuationDb"] = io::finiteJson(r.globalAttenuationDb, "globalAttenuationDb");
    o["transientSeconds"] = io::finiteJson(r.transientSeconds, "transientSeconds");
    o["diverged"] = r.diverged;
    o["loopDiverged"] = r.loopDiverged;
    o["paaResets"] = r.paaDivergences;
    o["projections"] = r.projections;
    o["projectionsAfterSettle"] = r.projectionsAfterSettle;
    o["covarianceResets"] = r.gainResets;
    o["switchSeconds"] = r.switchSample < 0
                             ? QJsonValue(QJsonValue::Null)
                             : QJsonValue(static_cast<double>(r.switchSample) / r.fs);
    o["samples"] = static_cast<double>(r.samples);
    o["fs"] = io::finiteJson(r.fs, "fs");
    QJsonArray w;
    for (const std::string& s : warnings) {
        w.append(QString::fromStdString(s));
    }
    o["warnings"] = w;
    return o;
}

/// `--csv OUT` ("-": standard output): the one CSV layout of io/sim_csv.h, streamed while the
/// run is computed (issue 11 item 4: nothing per-sample is held, so the run's length is bounded
/// by the sample limit only, not by memory). A file is written through the atomic writer and
/// committed only after the run finished: on any error the old file is kept.
class CsvOutput {
public:
    CsvOutput(const QString& path, double alphaPaa)
        : m_toStdout(path == QLatin1String("-")),
          m_stream(alphaPaa, [this](const QByteArray& chunk) { write(chunk); }) {
        if (!m_toStdout) {
            withOption("--csv", [&] { m_file.emplace(path); });  // refuses a bad path up front
        }
    }
    sim::TraceSink* sink() { return &m_stream; }
    void commit() {
        if (m_file) {
            withOption("--csv", [&] { m_file->commit(); });
        }
    }

private:
    void write(const QByteArray& chunk) {
        if (m_toStdout) {
            writeOutput(QString(), chunk, "--csv");
        } else {
            withOption("--csv", [&] { m_file->write(chunk); });
        }
    }
    bool m_toStdout;
    std::optional<io::AtomicFile> m_file;
    io::SimulationCsvStream m_stream;
};

QString resultText(const SimResult& r, const std::vector<std::string>& warnings) {
    QString t;
    t += QStringLiteral(
             "3 sigma before %1 m; after: overall %2 m (%3 % reduction), steady state %4 m (%5 % "
             "reduction)\n")
             .arg(fmt(r.sigma3Before), fmt(r.sigma3AfterOverall), fmt(100.0 * r.reductionOverall),
                  fmt(r.sigma3AfterSteady), fmt(100.0 * r.reductionSteady));
    t += QStringLiteral("global attenuation %1 dB, transient %2 s\n")
             .arg(fmt(r.globalAttenuationDb), fmt(r.transientSeconds));
    t += QStringLiteral("last %1 s: 3 sigma before %2 m, after %3 m (%4 % reduction)\n")
             .arg(fmt(r.lastSeconds), fmt(r.sigma3BeforeLast), fmt(r.sigma3AfterLast),
                  fmt(100.0 * r.reductionLast));
    t += QStringLiteral("after settling: max frequency error %1 Hz, %2 projections\n")
             .arg(fmt(r.maxFrequencyErrorAfterSettle), QString::number(r.projectionsAfterSettle));
    QStringList tr, es;
    for (double f : r.finalTrueHz) {
        tr << fmt(f);
    }
    for (double f : r.finalEstimatedHz) {
        es << fmt(f);
    }
    t += QStringLiteral("frequencies: true %1 Hz, estimated %2 Hz\n")
             .arg(tr.join(QStringLiteral(", ")), es.join(QStringLiteral(", ")));
    if (r.diverged) {
        t += QStringLiteral("DIVERGED (see warnings)\n");
    }
    for (const std::string& w : warnings) {
        t += QStringLiteral("warning: %1\n").arg(QString::fromStdString(w));
    }
    return t;
}

/// The options of `waterbed simulate` beyond the source, design and --json ones.
void addSimulateOptions(CommandLine& cl) {
    cl.addOption({QStringLiteral("csv"), QStringLiteral("Write the time series to OUT (CSV)."),
                  QStringLiteral("OUT")});
    cl.addOption(
        {QStringLiteral("tone"),
         QStringLiteral("Disturbance component HZ:AMP[:PHASE_DEG] at the plant input (repeatable; "
                        "none: the window's starting scenario, O Table I)."),
         QStringLiteral("HZ:AMP[:PHASE]")});
    cl.addOption(
        {QStringLiteral("baseline-3sigma"),
         QStringLiteral("Scale all tones so the noise-free baseline output has this 3 sigma (m)."),
         QStringLiteral("M")});
    cl.addOption(
        {QStringLiteral("guess"),
         QStringLiteral("Initial frequency guess (repeatable; default: the design bands)."),
         QStringLiteral("HZ")});
    cl.addOption({QStringLiteral("noise"), QStringLiteral("Sensor noise standard deviation (m)."),
                  QStringLiteral("STD")});
    cl.addOption({QStringLiteral("input-noise"),
                  QStringLiteral("Broadband noise at the plant input (std)."),
                  QStringLiteral("STD")});
    cl.addOption({QStringLiteral("seconds"), QStringLiteral("Length of the run (default 10)."),
                  QStringLiteral("S")});
    cl.addOption({QStringLiteral("preroll"),
                  QStringLiteral("Seconds the loop runs before the DOB switches on (default 0.5; "
                                 "counted against the sample limit)."),
                  QStringLiteral("S")});
    cl.addOption({QStringLiteral("settle"),
                  QStringLiteral("Start of the steady-state window (default 2)."),
                  QStringLiteral("S")});
    cl.addOption({QStringLiteral("paa"), QStringLiteral("Adaptation: rls, oe (default) or rls-oe."),
                  QStringLiteral("ALG")});
    cl.addOption({QStringLiteral("lambda"),
                  QStringLiteral("Constant forgetting factor (default: 0.99 -> 0.999)."),
                  QStringLiteral("L")});
    cl.addOption({QStringLiteral("paa-alpha"),
                  QStringLiteral("alpha of the adaptation's A(alpha z^-1) (default 0.9)."),
                  QStringLiteral("A")});
    cl.addOption({QStringLiteral("q-interval"),
                  QStringLiteral("Rebuild Q every N samples (default 1)."), QStringLiteral("N")});
    cl.addOption(
        {QStringLiteral("seed"), QStringLiteral("Random seed (default 1)."), QStringLiteral("N")});
    cl.addOption({QStringLiteral("arith-fixed-only"),
                  QStringLiteral("With --arith: run only the fixed DOB on the target, not the "
                                 "adaptive one (which re-designs Q at every Q update).")});
    cl.addOption({QStringLiteral("injection"),
                  QStringLiteral("Where the tones enter: input (default), output or primary "
                                 "(through the primary path, --primary-path or the project's "
                                 "simulation.primaryPath, added at the plant output)."),
                  QStringLiteral("WHERE")});
    cl.addOption({QStringLiteral("primary-path"),
                  QStringLiteral("The primary path of --injection primary as a MATLAB/Octave "
                                 "line: filt(num, den, Ts), tf(num, den, Ts), zpk(z, p, k, Ts)."),
                  QStringLiteral("TF")});
}

/// --injection and --primary-path on top of the scenario.
void applyInjectionOptions(const CommandLine& cl, Scenario& s) {
    if (cl.isSet(QStringLiteral("injection"))) {
        const QString a = cl.value(QStringLiteral("injection"));
        const std::optional<sim::Injection> inj =
            io::fromName(io::kInjectionNames, a.toStdString());
        if (!inj) {
            throw InputError("--injection", "--injection = \"" + a.toStdString() + "\": allowed " +
                                                io::nameList(io::kInjectionNames, ", ", ", "));
        }
        s.injection = *inj;
    }
    if (cl.isSet(QStringLiteral("primary-path"))) {
        const ParsedTf t =
            parseMatlabTf(cl.value(QStringLiteral("primary-path")).toStdString(), "--primary-path");
        if (t.spec.form == TfSpec::Form::S) {
            throw InputError("--primary-path",
                             "--primary-path: a continuous model needs discretizing first; "
                             "allowed: filt(num, den, Ts), tf(num, den, Ts), zpk(z, p, k, Ts)");
        }
        s.primaryPath = t.spec;
    }
}

/// The scenario the options describe, on top of the project file's or the default one.
Scenario scenarioFromOptions(const CommandLine& cl, const DesignRun& run,
                             const sim::LoopDescription& desc) {
    // The project file's "simulation" section is the starting scenario; options override it.
    // Without one, --tone tones start from the engine's defaults (10 s, no noise), and
    // without --tone the run is the window's starting scenario (sim::defaultScenario).
    const QStringList tones = cl.parser().values(QStringLiteral("tone"));
    Scenario s;
    s.seconds = 10.0;
    if (run.scenario) {
        s = *run.scenario;
    } else if (tones.isEmpty()) {
        s = sim::defaultScenario(*run.project);
    }
    if (!tones.isEmpty()) {
        s.tones.clear();
    }
    for (int i = 0; i < tones.size(); ++i) {
        s.tones.push_back(parseTone(tones[i], static_cast<std::size_t>(i)));
    }
    if (s.tones.empty()) {
        throw InputError("--tone",
                         "simulate needs a disturbance: give at least one --tone HZ:AMP[:PHASE] "
                         "(HZ in (0, fs/2), AMP > 0)");
    }
    applyInjectionOptions(cl, s);
    if (cl.isSet(QStringLiteral("baseline-3sigma"))) {
        sim::scaleTonesToBaseline3Sigma(desc, s,
                                        optionDouble(cl, QStringLiteral("baseline-3sigma")));
    }
    const QStringList guesses = cl.parser().values(QStringLiteral("guess"));
    if (!guesses.isEmpty()) {
        s.paa.guessHz.clear();
    }
    for (int i = 0; i < guesses.size(); ++i) {
        s.paa.guessHz.push_back(
            parseFiniteDouble(guesses[i], "--guess[" + std::to_string(i) + "]"));
    }
    if (cl.isSet(QStringLiteral("noise"))) {
        s.sensorNoiseStd = optionDouble(cl, QStringLiteral("noise"));
    }
    if (cl.isSet(QStringLiteral("input-noise"))) {
        s.inputNoiseStd = optionDouble(cl, QStringLiteral("input-noise"));
    }
    if (cl.isSet(QStringLiteral("seconds"))) {
        s.seconds = optionDouble(cl, QStringLiteral("seconds"));
    }
    if (cl.isSet(QStringLiteral("preroll"))) {
        s.prerollSeconds = optionDouble(cl, QStringLiteral("preroll"));
    }
    if (cl.isSet(QStringLiteral("settle"))) {
        s.settleSeconds = optionDouble(cl, QStringLiteral("settle"));
    }
    if (cl.isSet(QStringLiteral("paa"))) {
        const QString a = cl.value(QStringLiteral("paa"));
        const std::optional<PaaAlgorithm> alg =
            io::fromName(io::kPaaAlgorithmNames, a.toStdString());
        if (!alg) {
            throw InputError("--paa", "--paa = \"" + a.toStdString() + "\": allowed " +
                                          io::nameList(io::kPaaAlgorithmNames, ", ", ", "));
        }
        s.paa.algorithm = *alg;
    }
    if (cl.isSet(QStringLiteral("lambda"))) {
        s.paa.lambda = optionDouble(cl, QStringLiteral("lambda"));
        s.paa.lambdaStart = s.paa.lambda;
    }
    if (cl.isSet(QStringLiteral("paa-alpha"))) {
        s.paa.alpha = optionDouble(cl, QStringLiteral("paa-alpha"));
    }
    if (cl.isSet(QStringLiteral("q-interval"))) {
        s.paa.qUpdateInterval = optionInt(cl, QStringLiteral("q-interval"));
    }
    if (cl.isSet(QStringLiteral("seed"))) {
        bool ok = false;
        const qulonglong seed = cl.value(QStringLiteral("seed")).toULongLong(&ok);
        if (!ok) {
            throw InputError("--seed", "--seed = \"" +
                                           cl.value(QStringLiteral("seed")).toStdString() +
                                           "\": allowed an integer in [0, 2^64)");
        }
        s.seed = seed;
    }
    return s;
}

int runSimulate(const QStringList& args) {
    CommandLine cl(
        QStringLiteral("simulate"),
        QStringLiteral("Simulates the adaptive narrow-band DOB (O Fig. 7) against the "
                       "project's plant and reports the 3-sigma figures of O Tables I/II."));
    cl.addSourceOptions();
    cl.addDesignOptions();
    cl.addJsonOption();
    cl.addArithOption();
    addSimulateOptions(cl);
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("simulate"), [&] {
        const DesignRun run = runDesign(cl, true);
        const sim::LoopDescription desc = sim::LoopDescription::fromProject(*run.project);
        const Scenario s = scenarioFromOptions(cl, run, desc);
        // Only the metrics' running state is kept (issue 11 item 4); --csv streams every sample.
        sim::SimOptions opt;
        opt.recordSeries = false;
        opt.recordOutputs = false;
        std::optional<CsvOutput> csv;
        if (cl.isSet(QStringLiteral("csv"))) {
            csv.emplace(cl.value(QStringLiteral("csv")), s.paa.alpha);
            opt.sink = csv->sink();
        }
        const SimResult r = sim::simulate(desc, s, opt);
        std::vector<std::string> warnings = run.warnings;
        for (const std::string& w : r.warnings) {
            if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) {
                warnings.push_back(w);
            }
        }
        // --arith: the fixed DOB of the design with its filters in the target arithmetic
        // (core/sim/target_sim.h), then the adaptive DOB with its filters there; the adaptive
        // run above (the figures outside `target*`) stays in double.
        std::optional<sim::TargetSimResult> target;
        std::optional<sim::TargetAdaptiveResult> targetAdaptive;
        if (cl.isSet(QStringLiteral("arith")) && run.built) {
            const ImplementationSpec spec = *implementationOf(cl, run);
            for (const std::string& w : implementationReport(run, spec).warnings) {
                warnings.push_back(w);
            }
            target = sim::simulateTargetDob(desc, run.design.qSos(),
                                            Sos::fromTransferFunction(run.built->loop.zmPhatInv), s,
                                            spec);
            warnings.insert(warnings.end(), target->warnings.begin(), target->warnings.end());
            // ... and the adaptive DOB with its filters there (the PAA stays in double).
            if (!cl.isSet(QStringLiteral("arith-fixed-only"))) {
                targetAdaptive = sim::simulateTargetAdaptive(desc, s, spec, &r);
                warnings.insert(warnings.end(), targetAdaptive->warnings.begin(),
                                targetAdaptive->warnings.end());
            }
        }
        QJsonObject json = resultJson(r, warnings);  // names any non-finite figure
        if (target) {
            json["target"] = targetJson(*target);
        }
        if (targetAdaptive) {
            json["targetAdaptive"] = targetAdaptiveJson(*targetAdaptive);
        }
        if (csv) {
            csv->commit();
        }
        writeOutput(QString(),
                    cl.isSet(QStringLiteral("json"))
                        ? jsonBytes(json)
                        : (resultText(r, warnings) + (target ? targetText(*target) : QString()) +
                           (targetAdaptive ? targetAdaptiveText(*targetAdaptive) : QString()))
                              .toUtf8());
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("simulate"),
     QStringLiteral(
         "Time-domain simulation of the adaptive DOB: 3 sigma before/after, frequencies."),
     &runSimulate}};

}  // namespace

}  // namespace waterbed::app
