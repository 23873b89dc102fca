#pragma once
/// @file
/// The simulation tab of the design window, composed of three parts: the scenario editor
/// (ui/scenario_editor.h: every edit a validated, undoable DesignDocument::setScenario), the run
/// control (ui/run_control.h: runs of the adaptive DOB on a worker thread with progress and
/// Cancel, re-run on every change when a run is short) and the plots of the run
/// (ui/simulation_plots.h). The tab itself shows the figures of O Tables I and II, "Use
/// identified frequencies" (one undoable setBands) and exports the run as CSV (io/sim_csv.h) and
/// its plots as PNG/SVG (PlotView::saveImage).

#include <QWidget>
#include <memory>

#include "core/sim/scenario.h"
#include "ui/run_control.h"
#include "ui/simulation_plots.h"

class QLabel;
class QPushButton;
class QSplitter;
class QTableWidget;
class QTimer;

namespace waterbed::ui {

class DesignDocument;
class PlotView;
class ScenarioEditor;

class SimulationTab : public QWidget {
    Q_OBJECT
public:
    using Plot = SimulationPlots::Plot;
    /// Columns of the metrics table (O Tables I and II, then the run's other figures).
    enum Column {
        ColDisturbance,
        ColBefore,
        ColAfterOverall,
        ColReductionOverall,
        ColAfterSteady,
        ColReductionSteady,
        ColTransient,
        ColAttenuation,
        ColIdentified,
        // The engine's streaming metrics (issue 14): they show that a reduction holds to the end.
        ColAfterLast,
        ColReductionLast,
        ColFrequencyError,
        ColProjections,
        ColGainResets,
        ColumnCount
    };
    /// Estimated run time below which a change re-runs at once (when auto-run is on).
    static constexpr double kAutoRunSeconds = RunControl::kAutoRunSeconds;

    /// `doc` must outlive the tab.
    explicit SimulationTab(DesignDocument* doc, QWidget* parent = nullptr);
    ~SimulationTab() override;

    /// The scenario that runs: the document's, or sim::defaultScenario(project) when it has none
    /// (DesignDocument::simulationScenario()).
    sim::Scenario scenario() const;

    /// Starts a run of the current project and scenario (cancels one in progress).
    void run();
    /// run(), then processes events until it ends; true if its result is shown.
    bool runAndWait(int timeoutMs = 600000);
    /// Stops the run in progress; its result is discarded.
    void cancel();
    bool isRunning() const;

    /// The run shown, or nullptr (none finished yet).
    const SimRun* shownRun() const { return m_runControl->shownRun(); }
    /// True when the shown run was made from the current project and scenario.
    bool resultIsCurrent() const;
    /// Estimated time (s) of a run of the current inputs, from the measured engine speed.
    double estimatedRunSeconds() const;
    QTableWidget* metricsTable() const { return m_metrics; }
    /// The header of the last-window 3 sigma column for a window of `seconds`.
    static QString lastHeader(double seconds);
    /// The status line: the last refused edit, run time, or a failure.
    QString statusText() const;

    /// Copies the shown run's identified frequencies into the design bands (one undo step).
    bool useIdentifiedFrequencies();
    /// Writes the shown run's time series as CSV (io/sim_csv.h, atomically). False (status says
    /// why) when no run is shown, a value is not finite or the file cannot be written.
    bool exportCsv(const QString& path);
    /// Writes one plot as PNG or SVG (by the file's suffix; PlotView::saveImage), atomically.
    bool exportPlot(Plot plot, const QString& path);
    PlotView* plotView(Plot plot) const { return m_plots->plotView(plot); }
    /// Wall time of the last update of the four plots (decimation and series replace), in ms.
    double lastReplotMs() const { return m_plots->lastReplotMs(); }

signals:
    /// A run finished and its result is shown.
    void finished();
    /// A run failed (message in the status) or was cancelled.
    void stopped();

protected:
    void resizeEvent(QResizeEvent* event) override;
    void showEvent(QShowEvent* event) override;

private:
    QWidget* buildLeft();
    QWidget* buildResults();
    QTableWidget* buildMetricsTable();
    void inputsChanged();
    void showRun();
    void fillMetrics();
    void fillWarnings();
    void fitMetrics();
    void updateState();
    void chooseCsv();
    void choosePlot(Plot plot);

    DesignDocument* m_doc;
    ScenarioEditor* m_editor = nullptr;
    RunControl* m_runControl = nullptr;
    SimulationPlots* m_plots = nullptr;
    QLabel* m_stale = nullptr;
    QLabel* m_warnings = nullptr;
    QTableWidget* m_metrics = nullptr;
    QPushButton* m_useFrequencies = nullptr;
    QPushButton* m_exportCsv = nullptr;
    QPushButton* m_exportPlot = nullptr;
    QTimer* m_fitTimer = nullptr;
    bool m_designChangedWhileHidden = false;  // the editor's refresh() is due in showEvent
};

}  // namespace waterbed::ui
