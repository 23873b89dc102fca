#include "ui/design_document.h"

#include <QCoreApplication>
#include <QEvent>
#include <QMetaObject>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <exception>
#include <numbers>

#include "core/decibel.h"
#include "core/design.h"
#include "core/errors.h"
#include "core/sim/default_scenario.h"
#include "ui/edit_command.h"
#include "ui/requirements_eval.h"

namespace waterbed::ui {

DesignDocument::DesignDocument(Project project, QObject* parent)
    : DesignDocument(std::move(project), std::nullopt, parent) {}

DesignDocument::DesignDocument(Project project, std::optional<sim::Scenario> scenario,
                               QObject* parent)
    : QObject(parent) {
    m_state.project = std::move(project);
    std::sort(m_state.project.design.bandsHz.begin(), m_state.project.design.bandsHz.end());
    if (scenario) {
        sim::validateScenario(*scenario, m_state.project.design.fs);
    }
    m_state.scenario = std::move(scenario);
    m_pool.setMaxThreadCount(1);
    // The quick requirements are evaluated with the responses (updateRequirements).
    connect(this, &DesignDocument::changed, this, &DesignDocument::requirementsChanged);
    m_validated.emplace(m_state.project, buildProject(m_state.project));
    recompute();
}

DesignDocument::~DesignDocument() {
    // A running analysis holds no pointer into the document, but it posts its result to it.
    m_pool.waitForDone();
}

void DesignDocument::waitForAnalysis() {
    recomputeNow();
    while (analysisPending()) {
        m_pool.waitForDone();
        // Deliver the worker's queued result (and start the next one if the design moved on).
        QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
        if (analysisPending() && !m_analysisRunning) {
            startAnalysis();
        }
    }
}

std::optional<double> DesignDocument::notchWidthHz() const {
    const DesignSpec& d = m_state.project.design;
    if (d.bandsHz.empty()) {
        return std::nullopt;
    }
    return alphaToWidthHz(d.alpha, d.bandsHz.front(), d.fs);
}

sim::Scenario DesignDocument::simulationScenario() const {
    if (m_state.scenario) {
        return *m_state.scenario;
    }
    if (!m_defaultScenario || !(m_defaultScenario->first == m_state.project)) {
        m_defaultScenario.emplace(m_state.project, sim::defaultScenario(m_state.project));
    }
    return m_defaultScenario->second;
}

void DesignDocument::recomputeNow() {
    if (m_pending) {
        recompute();
    }
}

EditResult DesignDocument::setAlpha(double alpha) {
    return edit(tr("Set alpha"), kAlpha, [&](Project& p) { p.design.alpha = alpha; });
}

EditResult DesignDocument::setNotchWidthHz(double widthHz) {
    const DesignSpec& d = m_state.project.design;
    if (d.bandsHz.empty()) {
        return refuse(tr("The notch width needs at least one band."));
    }
    double alpha = 0;
    try {
        alpha = widthHzToAlpha(widthHz, d.bandsHz.front(), d.fs);
    } catch (const std::exception& e) {
        return refuse(QString::fromStdString(e.what()));
    }
    return setAlpha(alpha);
}

EditResult DesignDocument::setBeta(double beta) {
    return edit(tr("Set beta"), kBeta, [&](Project& p) { p.design.beta = beta; });
}

EditResult DesignDocument::setGain(double g) {
    return edit(tr("Set detuning g"), kGain, [&](Project& p) { p.design.g = g; });
}

EditResult DesignDocument::setDelay(int m) {
    return edit(tr("Set m"), kDelay, [&](Project& p) { p.design.m = m; });
}

EditResult DesignDocument::setMethod(Method method) {
    return edit(tr("Set method"), kNoMerge, [&](Project& p) { p.design.method = method; });
}

EditResult DesignDocument::setK0(double k0) {
    return edit(tr("Set k"), kK0, [&](Project& p) { p.design.k0 = k0; });
}

EditResult DesignDocument::setEta(std::optional<double> eta) {
    return edit(eta ? tr("Set eta") : tr("Switch eta off"), kEta,
                [&](Project& p) { p.design.eta = eta; });
}

EditResult DesignDocument::setImplementation(std::optional<ImplementationSpec> spec) {
    if (spec) {
        try {
            validate(*spec);
            const LoopModel& loop = m_built->loop;
            (void)analyzeImplementation(loop.q, loop.zmPhatInv, *spec);
        } catch (const InputError& e) {
            return refuse(QString::fromStdString(e.what()));
        } catch (const NumericError& e) {
            return refuse(QString::fromStdString(e.what()));
        }
    }
    return edit(spec ? tr("Set the target arithmetic") : tr("Switch the implementation off"),
                kImplementation, [&](Project& p) { p.implementation = spec; });
}

EditResult DesignDocument::setBandFrequency(int index, double hz) {
    if (index < 0 || index >= static_cast<int>(project().design.bandsHz.size())) {
        return refuse(tr("There is no band %1.").arg(index + 1));
    }
    return edit(tr("Set band frequency"), kBandFrequency, [&](Project& p) {
        p.design.bandsHz[static_cast<std::size_t>(index)] = hz;
        std::sort(p.design.bandsHz.begin(), p.design.bandsHz.end());
    });
}

EditResult DesignDocument::addBand(double hz) {
    return edit(tr("Add band"), kNoMerge, [&](Project& p) {
        std::vector<double>& b = p.design.bandsHz;
        b.insert(std::upper_bound(b.begin(), b.end(), hz), hz);
    });
}

EditResult DesignDocument::removeBand(int index) {
    if (index < 0 || index >= static_cast<int>(project().design.bandsHz.size())) {
        return refuse(tr("There is no band %1.").arg(index + 1));
    }
    return edit(tr("Remove band %1").arg(index + 1), kNoMerge,
                [&](Project& p) { p.design.bandsHz.erase(p.design.bandsHz.begin() + index); });
}

EditResult DesignDocument::setBands(std::vector<double> hz, const QString& label) {
    std::sort(hz.begin(), hz.end());
    return edit(label, kNoMerge, [&](Project& p) { p.design.bandsHz = hz; });
}

int DesignDocument::indexOfBand(double hz) const {
    const std::vector<double>& b = project().design.bandsHz;
    const auto it = std::find(b.begin(), b.end(), hz);
    return it == b.end() ? -1 : static_cast<int>(it - b.begin());
}

EditResult DesignDocument::setFixedZero(int index, const FixedZero& zero) {
    if (index < 0 || index >= static_cast<int>(project().design.fixedZeros.size())) {
        return refuse(tr("There is no fixed zero %1.").arg(index + 1));
    }
    return edit(tr("Move fixed zero %1").arg(index + 1), kFixedZero + index,
                [&](Project& p) { p.design.fixedZeros[static_cast<std::size_t>(index)] = zero; });
}

EditResult DesignDocument::addFixedZero(const FixedZero& zero) {
    return edit(tr("Add fixed zero"), kNoMerge,
                [&](Project& p) { p.design.fixedZeros.push_back(zero); });
}

EditResult DesignDocument::removeFixedZero(int index) {
    if (index < 0 || index >= static_cast<int>(project().design.fixedZeros.size())) {
        return refuse(tr("There is no fixed zero %1.").arg(index + 1));
    }
    return edit(tr("Remove fixed zero %1").arg(index + 1), kNoMerge, [&](Project& p) {
        p.design.fixedZeros.erase(p.design.fixedZeros.begin() + index);
    });
}

EditResult DesignDocument::loadProject(const Project& project, const QString& label) {
    return edit(label, kNoMerge, [&](Project& p) {
        p = project;
        std::sort(p.design.bandsHz.begin(), p.design.bandsHz.end());
    });
}

EditResult DesignDocument::setScenario(std::optional<sim::Scenario> scenario,
                                       const QString& label) {
    if (scenario) {
        try {
            sim::validateScenario(*scenario, project().design.fs);
        } catch (const std::exception& e) {
            return refuse(QString::fromStdString(e.what()));
        }
    }
    return editState(label, kScenario,
                     [&](io::ProjectDocument& s) { s.scenario = std::move(scenario); });
}

EditResult DesignDocument::setRequirements(const Requirements& requirements, const QString& label) {
    return edit(label, kNoMerge, [&](Project& p) { p.requirements = requirements; });
}

void DesignDocument::reset(io::ProjectDocument state, std::optional<BuiltProject> built) {
    std::vector<double>& bands = state.project.design.bandsHz;
    if (!std::is_sorted(bands.begin(), bands.end())) {
        std::sort(bands.begin(), bands.end());
        built.reset();  // it was built with the file's band order
    }
    if (!built) {
        built = buildProject(state.project);  // throws before anything changes
    }
    if (state.scenario) {
        sim::validateScenario(*state.scenario, state.project.design.fs);
    }
    m_undo.clear();
    m_validated.emplace(state.project, std::move(*built));
    const bool scenarioDiffers = !(state.scenario == m_state.scenario);
    m_state = std::move(state);
    m_undo.setClean();
    scheduleRecompute();
    recomputeNow();
    if (scenarioDiffers) {
        emit scenarioChanged();
    }
    emit wasReset();
}

void DesignDocument::beginGesture() {
    const bool was = m_gesture != 0;
    m_gesture = ++m_gestureCount;
    if (!was) {
        emit gestureChanged(true);
    }
}

void DesignDocument::endGesture() {
    if (m_gesture != 0) {
        m_gesture = 0;
        emit gestureChanged(false);
    }
}

void DesignDocument::applyState(const io::ProjectDocument& state) {
    const bool projectDiffers = !(state.project == m_state.project);
    const bool scenarioDiffers = !(state.scenario == m_state.scenario);
    m_state = state;
    if (projectDiffers) {
        scheduleRecompute();
    }
    if (scenarioDiffers) {
        emit scenarioChanged();
    }
}

EditResult DesignDocument::refuse(const QString& message) {
    emit error(message);
    return EditResult::refused(message);
}

EditResult DesignDocument::edit(const QString& text, int mergeId,
                                const std::function<void(Project&)>& change) {
    return editState(text, mergeId, [&](io::ProjectDocument& s) { change(s.project); });
}

EditResult DesignDocument::editState(const QString& text, int mergeId,
                                     const std::function<void(io::ProjectDocument&)>& change) {
    io::ProjectDocument next = m_state;
    change(next);
    if (next == m_state) {
        return {};
    }
    if (!(next.project == m_state.project)) {
        try {
            // Validate by building: the core is the only judge of what is valid.
            BuiltProject built = buildProject(next.project);
            if (next.scenario) {
                sim::validateScenario(*next.scenario, next.project.design.fs);
            }
            m_validated.emplace(next.project, std::move(built));
        } catch (const std::exception& e) {
            return refuse(QString::fromStdString(e.what()));
        }
    }
    m_undo.push(new EditCommand(this, text, m_state, std::move(next), mergeId, m_gesture));
    return {};
}

void DesignDocument::scheduleRecompute() {
    if (m_pending) {
        return;
    }
    m_pending = true;
    QTimer::singleShot(0, this, [this] { recomputeNow(); });
}

void DesignDocument::recompute() {
    const auto t0 = std::chrono::steady_clock::now();
    m_pending = false;
    if (m_validated && m_validated->first == m_state.project) {
        m_built = std::move(m_validated->second);
        m_validated.reset();
    } else {
        // Undo/redo: every state on the stack was validated when it was pushed.
        m_built = buildProject(m_state.project);
    }
    const LoopModel& loop = m_built->loop;
    computeResponses(loop, frequencyGrid(loop), m_responses);
    m_warnings = m_built->warnings;  // buildProject already includes the Q design's warnings
    recomputeImplementation();
    ++m_generation;
    updateRequirements();
    if (!m_async) {
        m_metrics = designMetrics(loop.q);
        m_analysis = analyzeLoop(loop);
        m_analysisGeneration = m_generation;
    }
    m_lastRecomputeMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    emit changed();
    if (!m_async) {
        emit analysisChanged();
    } else if (!m_analysisRunning) {
        startAnalysis();
    }  // else: finishAnalysis() starts the next run for the then current design
}

void DesignDocument::recomputeImplementation() {
    m_impl.reset();
    m_implQDb.clear();
    m_implOmDb.clear();
    m_implSDb.clear();
    const std::optional<ImplementationSpec>& spec = m_state.project.implementation;
    if (!spec) {
        return;
    }
    const LoopModel& loop = m_built->loop;
    try {
        m_impl = analyzeImplementation(loop.q, loop.zmPhatInv, *spec);
    } catch (const std::exception& e) {
        // A band or gain edit can make a set fraction length too short: said, not hidden.
        m_warnings.push_back(std::string("implementation: ") + e.what());
        return;
    }
    m_warnings.insert(m_warnings.end(), m_impl->warnings.begin(), m_impl->warnings.end());
    if (spec->arithmetic == Arithmetic::Double) {
        return;
    }
    const auto q = std::find_if(m_impl->filters.begin(), m_impl->filters.end(),
                                [](const QuantizedFilter& f) { return f.id == "q"; });
    if (q == m_impl->filters.end()) {
        return;
    }
    const std::vector<double>& hz = m_responses.hz;
    const int m = loop.q.spec().m;
    // The DOB realises z^-m Phat^-1 too: quantized when the report has it (it does whenever the
    // loop has a nominal inverse), else the exact one.
    const auto inv =
        std::find_if(m_impl->filters.begin(), m_impl->filters.end(),
                     [](const QuantizedFilter& f) { return f.id == "nominalInverse"; });
    m_implQDb.resize(hz.size());
    m_implOmDb.resize(hz.size());
    m_implSDb.resize(hz.size());
    for (std::size_t i = 0; i < hz.size(); ++i) {
        const double w = 2.0 * std::numbers::pi * hz[i] / loop.fs;
        const cplx x = std::polar(1.0, -w);
        const cplx qv = q->evalX(x);
        const cplx zmq = std::polar(1.0, -w * m) * qv;
        const cplx p = loop.plant.evalX(x);
        const cplx pn = inv != m_impl->filters.end() ? inv->evalX(x) : loop.zmPhatInv.evalX(x);
        m_implQDb[i] = toDb(std::abs(qv));
        m_implOmDb[i] = toDb(std::abs(1.0 - zmq));
        // Y eq. (9), as core/responses: S = (1 - z^-m Q) / (1 + P C + Q (z^-m Phat^-1) P - z^-m Q).
        m_implSDb[i] =
            toDb(std::abs((1.0 - zmq) / (1.0 + p * loop.controller.evalX(x) + qv * pn * p - zmq)));
    }
}

void DesignDocument::startAnalysis() {
    m_analysisRunning = true;
    const quint64 generation = m_generation;
    // The worker gets its own copy of the loop: nothing is shared with the GUI thread.
    m_pool.start([this, generation, loop = m_built->loop] {
        WaterbedMetrics metrics = designMetrics(loop.q);
        LoopAnalysis analysis = analyzeLoop(loop);
        QMetaObject::invokeMethod(
            this,
            [this, generation, metrics = std::move(metrics), analysis] {
                finishAnalysis(generation, metrics, analysis);
            },
            Qt::QueuedConnection);
    });
}

void DesignDocument::finishAnalysis(quint64 generation, const WaterbedMetrics& metrics,
                                    const LoopAnalysis& analysis) {
    m_analysisRunning = false;
    if (generation != m_generation) {
        // The design moved on while this ran: analyse the current one, drop this result.
        if (!m_pending) {
            startAnalysis();
        }
        return;
    }
    m_metrics = metrics;
    m_analysis = analysis;
    m_analysisGeneration = generation;
    emit analysisChanged();
}

void DesignDocument::updateRequirements() {
    const Requirements& req = m_state.project.requirements;
    const LoopModel& loop = m_built->loop;
    if (!m_async || !req.needsLoop()) {
        m_requirementsReport = evaluateRequirements(loop, req);
        m_requirementsGeneration = m_generation;
    } else {
        // The quick ones now, live during a drag; the report stays whole (the loop ones of the
        // previous design) until the worker's are in, unless the requirements changed.
        refreshQuickRequirements(loop, req, m_requirementsReport);
        if (!m_requirementsRunning) {
            startRequirements();
        }
    }
}

void DesignDocument::startRequirements() {
    m_requirementsRunning = true;
    const quint64 generation = m_generation;
    m_pool.start([this, generation, loop = m_built->loop, req = m_state.project.requirements] {
        RequirementsReport report = evaluateRequirements(loop, req);
        QMetaObject::invokeMethod(
            this,
            [this, generation, report = std::move(report)] {
                finishRequirements(generation, report);
            },
            Qt::QueuedConnection);
    });
}

void DesignDocument::finishRequirements(quint64 generation, const RequirementsReport& report) {
    m_requirementsRunning = false;
    if (generation != m_generation) {
        if (!m_pending && m_async && m_state.project.requirements.needsLoop()) {
            startRequirements();
        }
        return;
    }
    m_requirementsReport = report;
    m_requirementsGeneration = generation;
    emit requirementsChanged();
}

}  // namespace waterbed::ui
