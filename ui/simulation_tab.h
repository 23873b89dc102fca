#pragma once
/// @file
/// The simulation tab of the design window: a scenario editor over the document's scenario
/// (every edit is a validated, undoable DesignDocument::setScenario), runs of the adaptive DOB on
/// a worker thread (SimRunner) with progress and Cancel, re-run on every change when a run is
/// short, plots of the run (decimated min/max per pixel column), the figures of O Tables I and
/// II, "Use identified frequencies" (one undoable setBands), CSV and PNG/SVG export.

#include <QWidget>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/project.h"
#include "core/sim/scenario.h"
#include "ui/sim_runner.h"

class QCheckBox;
class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QLineSeries;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace waterbed::ui {

class DesignDocument;
class PlotView;

class SimulationTab : public QWidget {
    Q_OBJECT
public:
    enum class Plot { PositionError, Frequencies, Spectra, AdaptationError };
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
        ColumnCount
    };
    /// Estimated run time below which a change re-runs at once (when auto-run is on).
    static constexpr double kAutoRunSeconds = 0.3;

    /// `doc` must outlive the tab.
    explicit SimulationTab(DesignDocument* doc, QWidget* parent = nullptr);
    ~SimulationTab() override;

    /// The scenario that runs: the document's, or defaultScenario(project) when it has none.
    sim::Scenario scenario() const;
    /// The starting scenario for a project without one (O Table I): a 40 Hz tone (0.016 fs)
    /// scaled to a baseline 3 sigma of 2e-4 m, sensor noise 1e-7 m, guess 20 % high, 10 s with
    /// the steady state from 2 s, output-error PAA.
    static sim::Scenario defaultScenario(const Project& project);

    /// Starts a run of the current project and scenario (cancels one in progress).
    void run();
    /// run(), then processes events until it ends; true if its result is shown.
    bool runAndWait(int timeoutMs = 600000);
    /// Stops the run in progress; its result is discarded.
    void cancel();
    bool isRunning() const;

    /// The run shown, or nullptr (none finished yet).
    const SimRun* shownRun() const { return m_run.get(); }
    /// True when the shown run was made from the current project and scenario.
    bool resultIsCurrent() const;
    /// Estimated time (s) of a run of the current inputs, from the measured engine speed.
    double estimatedRunSeconds() const;
    QTableWidget* metricsTable() const { return m_metrics; }
    /// The status line: the last refused edit, run time, or a failure.
    QString statusText() const;

    /// Copies the shown run's identified frequencies into the design bands (one undo step).
    bool useIdentifiedFrequencies();
    /// Writes the shown run's time series as CSV (atomically). False (status says why) when no
    /// run is shown or the file cannot be written.
    bool exportCsv(const QString& path);
    /// Writes one plot as PNG or SVG (by the file's suffix), atomically.
    bool exportPlot(Plot plot, const QString& path);
    PlotView* plotView(Plot plot) const;
    /// Wall time of the last update of the four plots (decimation and series replace), in ms.
    double lastReplotMs() const { return m_lastReplotMs; }

signals:
    /// A run finished and its result is shown.
    void finished();
    /// A run failed (message in the status) or was cancelled.
    void stopped();

protected:
    void resizeEvent(QResizeEvent* event) override;
    void showEvent(QShowEvent* event) override;

private:
    struct Field;
    QWidget* buildEditor();
    QWidget* buildResults();
    QLineEdit* addField(QFormLayout* form, const QString& label, const QString& tip,
                        std::function<QString(const sim::Scenario&)> show,
                        std::function<QString(sim::Scenario&, const QString&)> apply);
    void refreshEditor();
    void refreshTones(const sim::Scenario& s);
    void onToneEdited(int row, int column);
    void onOrderChanged(int n);
    void onGuessesEdited();
    void commit(const sim::Scenario& s, const QString& label);
    void showStatus(const QString& text, bool error);
    void inputsChanged();
    void onFinished(std::shared_ptr<const SimRun> run);
    void onFailed(const QString& message);
    void showRun();
    void replot();
    void replotSeries();
    void fillMetrics();
    void fitMetrics();
    void updateState();
    void chooseCsv();
    void choosePlot(Plot plot);

    DesignDocument* m_doc;
    SimRunner* m_runner;
    std::shared_ptr<const SimRun> m_run;

    // Default scenario cache (it depends on the project).
    mutable std::optional<Project> m_defaultFor;
    mutable sim::Scenario m_default;

    std::vector<std::unique_ptr<Field>> m_fields;
    QTableWidget* m_tones = nullptr;
    QPushButton* m_removeTone = nullptr;
    QLineEdit* m_scaleSigma = nullptr;
    QComboBox* m_injection = nullptr;
    QComboBox* m_algorithm = nullptr;
    QSpinBox* m_order = nullptr;
    QLineEdit* m_guesses = nullptr;
    QString m_guessesShown;
    QCheckBox* m_auto = nullptr;
    QPushButton* m_runButton = nullptr;
    QPushButton* m_cancelButton = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_status = nullptr;
    QLabel* m_stale = nullptr;
    QLabel* m_warnings = nullptr;
    QLabel* m_qInfo = nullptr;
    QTableWidget* m_metrics = nullptr;
    QPushButton* m_useFrequencies = nullptr;
    QPushButton* m_exportCsv = nullptr;
    QPushButton* m_exportPlot = nullptr;
    QTimer* m_autoTimer = nullptr;
    QTimer* m_replotTimer = nullptr;

    PlotView* m_errorPlot = nullptr;
    PlotView* m_freqPlot = nullptr;
    PlotView* m_spectrumPlot = nullptr;
    PlotView* m_adaptPlot = nullptr;
    QLineSeries* m_yBase = nullptr;
    QLineSeries* m_y = nullptr;
    std::vector<QLineSeries*> m_estimated, m_true;
    QLineSeries* m_psdBefore = nullptr;
    QLineSeries* m_psdAfter = nullptr;
    QLineSeries* m_adapt = nullptr;

    bool m_updating = false;                  // refreshing the editor from the document
    bool m_designChangedWhileHidden = false;  // refreshEditor() due in showEvent
    bool m_committing = false;  // our own setScenario call: catch the document's error()
    QString m_lastError;
    bool m_statusIsError = false;
    /// Measured engine speed in samples x order per second (updated after every run).
    double m_rate = 2.0e6;
    double m_lastReplotMs = 0.0;
};

}  // namespace waterbed::ui
