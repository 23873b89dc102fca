#pragma once
/// @file
/// The requirements of issue 16 in the design panel: a table of band requirements (response,
/// band Hz, min attenuation dB, width Hz; add / remove) and the global ones (amplification cap,
/// peak |S|, robust margin, closed-loop stability), each with a live readout (met / violated and
/// its margin in dB), and "Tune to requirements" over the parameters the user frees, run on a
/// worker with Cancel (ui/tune_runner.h). Every edit, and a tune's result, is one undo step.

#include <QWidget>

class QCheckBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace waterbed {
struct Requirements;
struct RequirementResult;
}  // namespace waterbed

namespace waterbed::ui {

class DesignDocument;
class EditResult;
class NumberBox;
class TuneRunner;

class RequirementsPanel : public QWidget {
    Q_OBJECT
public:
    explicit RequirementsPanel(DesignDocument* doc, QWidget* parent = nullptr);

    /// Starts the tuner on the current design (no-op without requirements or while running).
    void tune();
    void cancelTune();
    bool tuning() const;

    /// Table columns.
    enum Column { kResponse, kHz, kAttenuation, kWidth, kReadout, kColumns };

signals:
    /// A tune run ended with its result applied (or was dropped because the design moved on).
    void tuneFinished();

private:
    struct Global {
        QCheckBox* on;
        NumberBox* value;
        QLabel* readout;
    };
    QWidget* buildTable();
    QWidget* buildGlobals();
    QWidget* buildRange();
    QWidget* buildTune();
    Global addGlobal(const QString& name, const QString& label, const QString& tip, int digits);
    void connectGlobals();
    void onCellChanged(int row, int column);
    void onResponseChanged(int row, int index);
    void addRequirement();
    void removeRequirement();
    /// Sends `next` to the document; shows a refusal (naming the field) under the table.
    EditResult send(const Requirements& next, const QString& label);
    void sync();
    void syncReadouts();
    const RequirementResult* resultNamed(const std::string& name) const;

    DesignDocument* m_doc;
    TuneRunner* m_runner;
    QTableWidget* m_table;
    QPushButton* m_add;
    QPushButton* m_remove;
    Global m_amp{}, m_sens{}, m_robust{};
    QCheckBox* m_rangeOn;
    NumberBox* m_rangeLo;
    NumberBox* m_rangeHi;
    QCheckBox* m_stable;
    QLabel* m_stableReadout;
    QLabel* m_message;
    QCheckBox* m_freeBeta;
    QCheckBox* m_freeG;
    QCheckBox* m_freeEta;
    QCheckBox* m_freeMethod;
    QPushButton* m_tune;
    QPushButton* m_cancel;
    QLabel* m_tuneResult;
};

}  // namespace waterbed::ui
