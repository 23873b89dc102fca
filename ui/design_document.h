#pragma once
/// @file
/// The model behind the design window: one waterbed::Project, its undo stack, and everything
/// computed from it (the built loop, frequency responses, design metrics, loop analysis).
/// Widgets read it and send edits; every edit is an undo command (edit_command.h).

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <QUndoStack>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/loop_analysis.h"
#include "core/project.h"
#include "core/quantize.h"
#include "core/requirements.h"
#include "core/responses.h"
#include "core/sim/scenario.h"
#include "core/waterbed_metrics.h"
#include "io/project_io.h"
#include "ui/edit_result.h"

namespace waterbed::ui {

class DesignDocument : public QObject {
    Q_OBJECT
public:
    /// Builds `project` at once, so every getter is valid after construction.
    /// @throws InputError if the project is invalid.
    explicit DesignDocument(Project project, QObject* parent = nullptr);
    ~DesignDocument() override;
    /// @throws InputError if the project or the scenario is invalid.
    DesignDocument(Project project, std::optional<sim::Scenario> scenario,
                   QObject* parent = nullptr);

    const Project& project() const { return m_state.project; }
    /// The simulation tab's scenario; nullopt: sim::defaultScenario(project()).
    const std::optional<sim::Scenario>& scenario() const { return m_state.scenario; }
    /// The scenario a simulation runs: scenario(), or sim::defaultScenario(project()) when the
    /// document has none (computed once per project).
    sim::Scenario simulationScenario() const;
    /// Everything a project file holds and an undo step restores (the io layer's document).
    const io::ProjectDocument& state() const { return m_state; }
    /// The results below describe project() once changed() was emitted (or after
    /// recomputeNow()); between an edit and the next event-loop turn they are the previous ones.
    const BuiltProject& built() const { return *m_built; }
    const Responses& responses() const { return m_responses; }
    /// Design metrics (Y Cor. 4 Bode integral, peak, stop bands) and loop analysis (Y eq. 6
    /// stability, margins, robust margin). With asynchronous analysis (setAsyncAnalysis) they are
    /// computed on a worker thread after changed() and may describe an earlier design until
    /// analysisChanged(); analysisPending() tells, waitForAnalysis() blocks until they are current.
    const WaterbedMetrics& metrics() const { return m_metrics; }
    const LoopAnalysis& analysis() const { return m_analysis; }
    /// Off (the default): recompute() computes everything before changed(). On (the window):
    /// changed() follows as soon as the responses are computed, so the plots redraw within a
    /// frame, and the slower metrics/analysis follow on a worker thread (latest design wins).
    void setAsyncAnalysis(bool on) { m_async = on; }
    bool analysisPending() const { return m_analysisGeneration != m_generation; }
    void waitForAnalysis();
    /// Warnings of the nominal inverse and of the Q design, in words.
    const std::vector<std::string>& warnings() const { return m_warnings; }
    /// The target-arithmetic analysis of the current design (issue 17; core/quantize.h): nullopt
    /// when the project chooses no implementation. Its warnings are part of warnings().
    const std::optional<ImplementationReport>& implementation() const { return m_impl; }
    /// |Q| and |1 - z^-m Q| in dB of the quantized Q on responses().hz (the overlay curves);
    /// empty without an implementation or in double.
    const std::vector<double>& implementationQDb() const { return m_implQDb; }
    const std::vector<double>& implementationOmDb() const { return m_implOmDb; }
    /// |S| with the DOB (Y eq. 9) with the quantized Q and z^-m Phat^-1, dB, on responses().hz.
    const std::vector<double>& implementationSDb() const { return m_implSDb; }
    /// -3 dB width (Hz) of the prototype notch at the first band for the current alpha
    /// (alphaToWidthHz); nullopt without bands.
    std::optional<double> notchWidthHz() const;

    QUndoStack* undoStack() { return &m_undo; }
    /// Wall time of the last recompute (design build excluded: that runs when the edit is
    /// validated), in milliseconds.
    double lastRecomputeMs() const { return m_lastRecomputeMs; }
    /// True while an edit is waiting for the coalesced recompute.
    bool recomputePending() const { return m_pending; }
    /// Runs the pending recompute now (emits changed()); no-op when nothing is pending.
    void recomputeNow();

    /// Edits. Each returns the refusal (EditResult, false in a condition; it also emits error())
    /// if the core refuses the result; the document is then unchanged. Setting the current
    /// value is a no-op that is accepted.
    EditResult setAlpha(double alpha);
    /// Converts with widthHzToAlpha at the first band.
    EditResult setNotchWidthHz(double widthHz);
    EditResult setBeta(double beta);
    EditResult setGain(double g);
    EditResult setDelay(int m);
    EditResult setMethod(Method method);
    /// K = k of the m = 0 design (Y eq. 11).
    EditResult setK0(double k0);
    /// Cascaded IIR enhancement eta (Y eq. 17); nullopt switches it off.
    EditResult setEta(std::optional<double> eta);
    /// The target arithmetic (project section `implementation`); nullopt: none. Refused, with the
    /// core's message naming the field, when the spec is out of range or a set fraction length
    /// cannot hold the current design's coefficients.
    EditResult setImplementation(std::optional<ImplementationSpec> spec);
    /// Bands are kept sorted by frequency: after setBandFrequency or addBand the band may have
    /// moved; indexOfBand() finds it again. All band-frequency edits of one gesture (one drag)
    /// merge into one undo step.
    EditResult setBandFrequency(int index, double hz);
    EditResult addBand(double hz);
    EditResult removeBand(int index);
    /// Replaces all bands at once (e.g. "use identified frequencies"); one undo step.
    EditResult setBands(std::vector<double> hz, const QString& label);
    /// Index of the band at exactly `hz`, or -1.
    int indexOfBand(double hz) const;
    /// Fixed zeros B0 (Y eq. 15). Edits of one zero in one gesture merge into one undo step.
    EditResult setFixedZero(int index, const FixedZero& zero);
    EditResult addFixedZero(const FixedZero& zero);
    EditResult removeFixedZero(int index);
    /// Replaces the whole project (presets); one undo step. The scenario is kept.
    EditResult loadProject(const Project& project, const QString& label);
    /// The simulation tab's scenario; validated against the project's sample rate. One undo step
    /// per call (consecutive edits within a gesture merge).
    EditResult setScenario(std::optional<sim::Scenario> scenario, const QString& label);
    /// Replaces the requirements (issue 16); one undo step. Refused, naming the field
    /// ("requirements.bands[0].widthHz") and the range, if the core's validateRequirements is.
    EditResult setRequirements(const Requirements& requirements, const QString& label);
    /// project().requirements evaluated on built() (issue 16; empty without requirements). The
    /// ones that need only Q (bands on 1 - z^-m Q, the amplification cap: 0.4 ms at 10 bands)
    /// are evaluated with the responses, before changed(); with asynchronous analysis the ones
    /// that need the loop (2.6 ms at 10 bands) follow on the worker (requirementsChanged()).
    const RequirementsReport& requirementsReport() const { return m_requirementsReport; }
    bool requirementsPending() const { return m_requirementsGeneration != m_generation; }

    /// Replaces the whole state without an undo step and clears the undo stack (File > Open,
    /// New, crash recovery). `built`, when given, is state.project's build (io::LoadedProject:
    /// the file was validated by building it), so an opened file is built once.
    /// @throws InputError naming the field if the state is invalid; the document is then
    /// unchanged.
    void reset(io::ProjectDocument state, std::optional<BuiltProject> built = std::nullopt);

    /// Between beginGesture() and endGesture() (a slider sweep, a mouse drag) consecutive edits
    /// of the same quantity merge into one undo step.
    void beginGesture();
    void endGesture();
    bool inGesture() const { return m_gesture != 0; }

signals:
    /// built() and responses() now describe project(). Emitted at most once per event-loop turn.
    void changed();
    /// metrics() and analysis() now describe project() (in synchronous mode right after
    /// changed()).
    void analysisChanged();
    /// An edit was refused; `message` is the core's, naming the field and the allowed range.
    void error(const QString& message);
    /// The scenario changed (edit, undo, redo, reset). The design results are unaffected.
    void scenarioChanged();
    /// reset() replaced the whole state (a file was opened, New, recovery).
    void wasReset();
    /// A gesture began (true) or ended (false).
    void gestureChanged(bool active);
    /// requirementsReport() changed (with every recompute, and when the worker's part is in).
    void requirementsChanged();

private:
    friend class EditCommand;
    /// Called by the undo commands.
    void applyState(const io::ProjectDocument& state);
    EditResult refuse(const QString& message);
    EditResult edit(const QString& text, int mergeId, const std::function<void(Project&)>& change);
    EditResult editState(const QString& text, int mergeId,
                         const std::function<void(io::ProjectDocument&)>& change);
    void scheduleRecompute();
    void recompute();
    void startAnalysis();
    /// Quantizes the current design (m_impl, the overlay curves, warnings).
    void recomputeImplementation();
    void finishAnalysis(quint64 generation, const WaterbedMetrics& metrics,
                        const LoopAnalysis& analysis);
    /// The requirements of the current design: all here, or the quick ones here and the rest on
    /// the worker (latest design wins, as the analysis).
    void updateRequirements();
    void startRequirements();
    void finishRequirements(quint64 generation, const RequirementsReport& report);

    io::ProjectDocument m_state;
    mutable std::optional<std::pair<Project, sim::Scenario>> m_defaultScenario;
    QUndoStack m_undo;
    // The last validated project and its build, so that an accepted edit is built only once.
    std::optional<std::pair<Project, BuiltProject>> m_validated;
    std::optional<BuiltProject> m_built;
    Responses m_responses;
    WaterbedMetrics m_metrics;
    LoopAnalysis m_analysis;
    std::vector<std::string> m_warnings;
    std::optional<ImplementationReport> m_impl;
    std::vector<double> m_implQDb, m_implOmDb, m_implSDb;
    bool m_pending = false;
    double m_lastRecomputeMs = 0;
    bool m_async = false;
    quint64 m_generation = 0;          // of the current responses
    quint64 m_analysisGeneration = 0;  // of the current metrics/analysis
    bool m_analysisRunning = false;
    QThreadPool m_pool;  // one worker thread; destroyed (joined) before the members it uses
    quint64 m_gesture = 0;
    quint64 m_gestureCount = 0;
    RequirementsReport m_requirementsReport;
    quint64 m_requirementsGeneration = 0;
    bool m_requirementsRunning = false;
};

}  // namespace waterbed::ui
