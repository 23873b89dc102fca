#pragma once
/// @file
/// The scenario form of the simulation tab: the disturbance tones (O eq. 8), noise and length,
/// and the adaptation settings (O sec. 3). Every edit is a validated, undoable
/// DesignDocument::setScenario; a refused or malformed entry is reported through status() with
/// the field named, and the form returns to the document's values.

#include <QWidget>
#include <functional>
#include <memory>
#include <vector>

#include "core/sim/scenario.h"

class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace waterbed::ui {

class DesignDocument;

class ScenarioEditor : public QWidget {
    Q_OBJECT
public:
    /// `doc` must outlive the editor.
    explicit ScenarioEditor(DesignDocument* doc, QWidget* parent = nullptr);
    ~ScenarioEditor() override;

    /// Shows the document's simulation scenario (DesignDocument::simulationScenario()) and the
    /// design settings it runs with.
    void refresh();

signals:
    /// `text` names the field and why it was refused (`error`); empty (not an error) after every
    /// accepted edit, to clear an error shown before.
    void status(const QString& text, bool error);

private:
    struct Field;
    QWidget* buildDisturbance();
    QWidget* buildNoise();
    QWidget* buildAdaptation();
    QLineEdit* addField(QFormLayout* form, const QString& label, const QString& tip,
                        std::function<QString(const sim::Scenario&)> show,
                        std::function<QString(sim::Scenario&, const QString&)> apply);
    void addTone();
    void removeTone();
    void scaleTones();
    void refreshTones(const sim::Scenario& s);
    void onToneEdited(int row, int column);
    void onOrderChanged(int n);
    void onGuessesEdited();
    void commit(const sim::Scenario& s, const QString& label);
    void refuse(const QString& text);

    DesignDocument* m_doc;
    std::vector<std::unique_ptr<Field>> m_fields;
    QTableWidget* m_tones = nullptr;
    QPushButton* m_removeTone = nullptr;
    QLineEdit* m_scaleSigma = nullptr;
    QComboBox* m_injection = nullptr;
    QComboBox* m_algorithm = nullptr;
    QSpinBox* m_order = nullptr;
    QLabel* m_orderHint = nullptr;
    QPushButton* m_setOrder = nullptr;
    QLineEdit* m_guesses = nullptr;
    QString m_guessesShown;
    QLabel* m_qInfo = nullptr;
    bool m_updating = false;  // refreshing the form from the document
};

}  // namespace waterbed::ui
