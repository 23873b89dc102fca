#pragma once
/// @file
/// The Implementation group of the design panel (issue 17, section 1): the target arithmetic
/// (none, double, float32, fixed point 16 / 24 / 32 bits), the fraction length (automatic per
/// section or set), rounding and the section structure, each change one undo step; and what
/// survives of the design in that arithmetic: per band the notch shift and the attenuation
/// reached against double, per filter the largest pole radius after quantization and whether
/// every section is stable, the warnings in red. The quantized curves are drawn by PlotsWidget.

#include <QGroupBox>

class QComboBox;
class QLabel;
class QSpinBox;

namespace waterbed::ui {

class DesignDocument;

class ImplementationPanel : public QGroupBox {
    Q_OBJECT
public:
    explicit ImplementationPanel(DesignDocument* doc, QWidget* parent = nullptr);
    /// Shows the document's implementation (signals blocked).
    void sync();

private:
    /// Sends the spec the controls show (nullopt for "none").
    void send();
    QString reportText() const;

    DesignDocument* m_doc;
    QComboBox* m_arith;
    QSpinBox* m_fraction;
    QComboBox* m_rounding;
    QComboBox* m_structure;
    QLabel* m_report;
    QLabel* m_message;
};

}  // namespace waterbed::ui
