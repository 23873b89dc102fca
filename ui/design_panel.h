#pragma once
/// @file
/// The design panel: bands (add, remove, edit), method, m, alpha (slider, value and the equivalent
/// notch width in Hz), beta, the detuning g, k (m = 0), the cascaded IIR eta and the fixed zeros
/// B0. Every numeric control is a slider and a spin box; a slider sweep is one undo step. It reads
/// a DesignDocument and sends it edits.

#include <QWidget>
#include <functional>

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;
class QTableWidget;

namespace waterbed::ui {

class DesignDocument;
class EditResult;
class NumberBox;

class DesignPanel : public QWidget {
    Q_OBJECT
public:
    explicit DesignPanel(DesignDocument* doc, QWidget* parent = nullptr);

    /// Alpha slider positions: 1 - alpha is log-spaced from 0.3 (position 0) to 1e-4 (kSteps).
    static constexpr int kAlphaSteps = 1000;
    static double sliderToAlpha(int position);
    static int alphaToSlider(double alpha);
    /// Beta slider: position 0 is beta = 1, kSteps is beta just above alpha (linear in
    /// (1 - beta) / (1 - alpha)).
    static double sliderToBeta(int position, double alpha);
    static int betaToSlider(double beta, double alpha);
    /// Slider of a value in (0, 1]: position p is p / kSteps (at least one step).
    static double sliderToUnit(int position);
    static int unitToSlider(double v);

    /// Shows the document's values (signals blocked, so nothing is sent back).
    void sync();

private:
    void onBandEdited(int row);
    void addBand();
    void removeBand();
    void onFixedZeroEdited(int row, int column);
    void addFixedZero(int kind);
    void removeFixedZero();
    /// Connects a slider so that a press..release is one gesture and each move sends `set`.
    void connectSlider(QSlider* slider, const std::function<void(int)>& set);
    QWidget* buildBands();
    void createQControls();
    QWidget* buildQFilter();
    QWidget* buildFixedZeros();
    void connectEdits();
    /// Shows an edit's refusal where it was typed (issue 12 item 6): `field` marked, `label`
    /// (below the group) says why with the allowed range; an accepted edit clears both.
    void showResult(NumberBox* field, const EditResult& result);
    /// Clears every refusal mark (the document changed: the fields show it again).
    void clearRefusals();
    void syncBands();
    void syncFixedZeros();

    DesignDocument* m_doc;
    QTableWidget* m_bands;
    QPushButton* m_addBand;
    QPushButton* m_removeBand;
    QComboBox* m_method;
    QSpinBox* m_delay;
    QSlider* m_alphaSlider;
    NumberBox* m_alpha;
    NumberBox* m_width;
    QSlider* m_delaySlider;
    NumberBox* m_beta;
    QSlider* m_betaSlider;
    NumberBox* m_gain;
    QSlider* m_gainSlider;
    NumberBox* m_k0;
    QSlider* m_k0Slider;
    QWidget* m_k0Row;
    QCheckBox* m_etaOn;
    NumberBox* m_eta;
    QSlider* m_etaSlider;
    QLabel* m_bandsMessage;
    QLabel* m_qMessage;
    QLabel* m_zerosMessage;
    QTableWidget* m_zeros;
    QPushButton* m_addZero;
    QPushButton* m_removeZero;
};

}  // namespace waterbed::ui
