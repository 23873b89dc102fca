#include "ui/implementation_panel.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>

#include "ui/design_document.h"
#include "ui/number_box.h"
#include "ui/number_format.h"

namespace waterbed::ui {

namespace {

/// The arithmetic combo's entries: -1 none, 0 double, 1 float32, else the fixed-point word length.
constexpr int kNone = -1;
constexpr int kDouble = 0;
constexpr int kFloat = 1;

int arithKey(const std::optional<ImplementationSpec>& spec) {
    if (!spec) {
        return kNone;
    }
    switch (spec->arithmetic) {
        case Arithmetic::Double:
            return kDouble;
        case Arithmetic::Float32:
            return kFloat;
        case Arithmetic::Fixed:
            return spec->wordLength;
    }
    return kNone;
}

}  // namespace

ImplementationPanel::ImplementationPanel(DesignDocument* doc, QWidget* parent)
    : QGroupBox(tr("Implementation (target arithmetic)"), parent), m_doc(doc) {
    setObjectName(QStringLiteral("implementationPanel"));
    m_arith = new QComboBox();
    m_arith->setObjectName(QStringLiteral("implArithmetic"));
    m_arith->addItem(tr("none (analysis off)"), kNone);
    m_arith->addItem(tr("double"), kDouble);
    m_arith->addItem(tr("float32"), kFloat);
    for (const int w : {16, 24, 32}) {
        m_arith->addItem(tr("fixed point, %1 bit").arg(w), w);
    }
    m_arith->setToolTip(
        tr("The arithmetic of the DOB's filters on the target; the quantized "
           "responses are drawn beside the design's"));
    m_fraction = new QSpinBox();
    m_fraction->setObjectName(QStringLiteral("implFraction"));
    m_fraction->setRange(-1, 31);
    m_fraction->setSpecialValueText(tr("auto per section"));
    m_fraction->setToolTip(
        tr("Fraction bits n of Qm.n: auto takes, per section, the largest n "
           "at which all its coefficients fit"));
    m_fraction->setKeyboardTracking(false);
    m_rounding = new QComboBox();
    m_rounding->setObjectName(QStringLiteral("implRounding"));
    m_rounding->addItem(tr("round"), static_cast<int>(Rounding::Round));
    m_rounding->addItem(tr("floor (truncate)"), static_cast<int>(Rounding::Floor));
    m_structure = new QComboBox();
    m_structure->setObjectName(QStringLiteral("implStructure"));
    m_structure->addItem(tr("direct form II transposed"), static_cast<int>(SectionStructure::Df2t));
    m_structure->addItem(tr("direct form I"), static_cast<int>(SectionStructure::Df1));
    m_report = new QLabel();
    m_report->setObjectName(QStringLiteral("implReport"));
    m_report->setWordWrap(true);
    m_report->setTextFormat(Qt::RichText);
    m_report->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_message = messageLabel(QStringLiteral("implMessage"));

    auto* form = new QFormLayout();
    form->addRow(tr("Arithmetic"), m_arith);
    form->addRow(tr("Fraction length"), m_fraction);
    form->addRow(tr("Rounding"), m_rounding);
    form->addRow(tr("Sections"), m_structure);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(m_report);
    layout->addWidget(m_message);

    connect(m_arith, &QComboBox::currentIndexChanged, this, &ImplementationPanel::send);
    connect(m_fraction, &QSpinBox::valueChanged, this, &ImplementationPanel::send);
    connect(m_rounding, &QComboBox::currentIndexChanged, this, &ImplementationPanel::send);
    connect(m_structure, &QComboBox::currentIndexChanged, this, &ImplementationPanel::send);
    connect(m_doc, &DesignDocument::changed, this, &ImplementationPanel::sync);
    sync();
}

void ImplementationPanel::send() {
    const int key = m_arith->currentData().toInt();
    std::optional<ImplementationSpec> spec;
    if (key != kNone) {
        spec = m_doc->project().implementation.value_or(ImplementationSpec{});
        spec->arithmetic = key == kDouble  ? Arithmetic::Double
                           : key == kFloat ? Arithmetic::Float32
                                           : Arithmetic::Fixed;
        if (key > kFloat) {
            spec->wordLength = key;
        }
        const int n = m_fraction->value();
        spec->fractionLength = n < 0 || key <= kFloat ? std::nullopt : std::optional<int>(n);
        if (spec->fractionLength && *spec->fractionLength > spec->wordLength - 1) {
            spec->fractionLength = spec->wordLength - 1;
        }
        spec->rounding = static_cast<Rounding>(m_rounding->currentData().toInt());
        spec->structure = static_cast<SectionStructure>(m_structure->currentData().toInt());
    }
    const EditResult r = m_doc->setImplementation(spec);
    m_message->setText(r.refusal());
    m_message->setVisible(!r);
    if (!r) {
        sync();  // the controls show the document again; the message says why
    }
}

void ImplementationPanel::sync() {
    const std::optional<ImplementationSpec>& spec = m_doc->project().implementation;
    const int key = arithKey(spec);
    const bool fixed = key > kFloat;
    {
        const QSignalBlocker b(m_arith);
        m_arith->setCurrentIndex(std::max(0, m_arith->findData(key)));
    }
    {
        const QSignalBlocker b(m_fraction);
        m_fraction->setMaximum(fixed ? spec->wordLength - 1 : 31);
        m_fraction->setValue(spec && spec->fractionLength ? *spec->fractionLength : -1);
        m_fraction->setEnabled(fixed);
    }
    {
        const QSignalBlocker b(m_rounding);
        m_rounding->setCurrentIndex(spec && spec->rounding == Rounding::Floor ? 1 : 0);
        m_rounding->setEnabled(fixed);
    }
    {
        const QSignalBlocker b(m_structure);
        m_structure->setCurrentIndex(spec && spec->structure == SectionStructure::Df1 ? 1 : 0);
        m_structure->setEnabled(spec.has_value());
    }
    m_report->setText(reportText());
    m_report->setVisible(spec.has_value());
}

QString ImplementationPanel::reportText() const {
    const std::optional<ImplementationReport>& r = m_doc->implementation();
    if (!r) {
        return m_doc->project().implementation
                   ? tr("<span style='color:#c0392b'>Cannot be realised: see the warning "
                        "in the status bar.</span>")
                   : QString();
    }
    const double fs = m_doc->project().design.fs;
    QStringList lines;
    lines << tr("<b>%1</b>: %2")
                 .arg(QString::fromStdString(r->label).toHtmlEscaped(),
                      r->stable ? tr("every section stable")
                                : tr("<span style='color:#c0392b'><b>an unstable "
                                     "section</b></span>"));
    for (const BandImplementation& b : r->bands) {
        lines << tr("%1 Hz: notch moved %2 Hz, attenuation %3 dB (double %4 dB)")
                     .arg(readableHz(b.hz, fs), readableNumber(b.shiftHz, 3),
                          readableNumber(b.attenuationDb, 3),
                          readableNumber(b.referenceAttenuationDb, 3));
    }
    for (const QuantizedFilter& f : r->filters) {
        double radius = 0.0;
        for (const QuantizedSection& s : f.sections) {
            radius = std::max(radius, s.poleRadius);
        }
        lines << tr("%1: %2 sections, largest pole radius %3%4")
                     .arg(QString::fromStdString(f.id))
                     .arg(f.sections.size())
                     .arg(readableNumber(radius, 8),
                          f.stable ? QString() : tr(" <b>(unstable)</b>"));
    }
    for (const std::string& w : r->warnings) {
        lines << tr("<span style='color:#c0392b'>%1</span>")
                     .arg(QString::fromStdString(w).toHtmlEscaped());
    }
    return lines.join(QStringLiteral("<br>"));
}

}  // namespace waterbed::ui
