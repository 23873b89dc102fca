#include "ui/design_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QMenu>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/design.h"
#include "ui/design_document.h"
#include "ui/edit_result.h"
#include "ui/implementation_panel.h"
#include "ui/number_box.h"
#include "ui/requirements_panel.h"

namespace waterbed::ui {

namespace {

constexpr double kLogOneMinusAlphaHi = -0.5228787452803376;  // log10(0.3)
constexpr double kLogOneMinusAlphaLo = -4.0;                 // log10(1e-4)

NumberBox* spinBox(int digits, double step, const QString& suffix, const QString& tip) {
    auto* s = new NumberBox(digits);
    s->setSingleStep(step);
    s->setSuffix(suffix);
    s->setToolTip(tip);
    s->setKeyboardTracking(false);  // one edit per Enter / arrow step, not per keystroke
    s->setAccelerated(true);
    return s;
}

}  // namespace

double DesignPanel::sliderToAlpha(int position) {
    const double t = static_cast<double>(std::clamp(position, 0, kAlphaSteps)) / kAlphaSteps;
    return 1.0 -
           std::pow(10.0, kLogOneMinusAlphaHi + t * (kLogOneMinusAlphaLo - kLogOneMinusAlphaHi));
}

int DesignPanel::alphaToSlider(double alpha) {
    const double l = std::log10(std::max(1.0 - alpha, 1e-300));
    const double t = (l - kLogOneMinusAlphaHi) / (kLogOneMinusAlphaLo - kLogOneMinusAlphaHi);
    return static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * kAlphaSteps));
}

double DesignPanel::sliderToBeta(int position, double alpha) {
    const double t = static_cast<double>(std::clamp(position, 0, kAlphaSteps)) / kAlphaSteps;
    // Never alpha itself: beta must stay above alpha.
    return 1.0 - (1.0 - alpha) * t * (1.0 - 1.0 / kAlphaSteps);
}

int DesignPanel::betaToSlider(double beta, double alpha) {
    const double span = (1.0 - alpha) * (1.0 - 1.0 / kAlphaSteps);
    const double t = span > 0 ? (1.0 - beta) / span : 0.0;
    return static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * kAlphaSteps));
}

double DesignPanel::sliderToUnit(int position) {
    return static_cast<double>(std::clamp(position, 1, kAlphaSteps)) / kAlphaSteps;
}

int DesignPanel::unitToSlider(double v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * kAlphaSteps));
}

namespace {

QSlider* unitSlider(const QString& name, const QString& tip) {
    auto* s = new QSlider(Qt::Horizontal);
    s->setObjectName(name);
    s->setRange(0, DesignPanel::kAlphaSteps);
    s->setPageStep(DesignPanel::kAlphaSteps / 20);
    s->setToolTip(tip);
    return s;
}

QWidget* row(QWidget* slider, QWidget* box, QWidget* lead = nullptr) {
    auto* w = new QWidget();
    auto* l = new QHBoxLayout(w);
    l->setContentsMargins(0, 0, 0, 0);
    if (lead) {
        l->addWidget(lead);
    }
    l->addWidget(slider, 1);
    l->addWidget(box);
    return w;
}

QString kindName(FixedZero::Kind k) {
    switch (k) {
        case FixedZero::Kind::Dc:
            return DesignPanel::tr("DC (z = 1)");
        case FixedZero::Kind::Nyquist:
            return DesignPanel::tr("Nyquist (z = -1)");
        case FixedZero::Kind::Real:
            return DesignPanel::tr("Real");
        case FixedZero::Kind::Pair:
            return DesignPanel::tr("Complex pair");
    }
    return {};
}

}  // namespace

void DesignPanel::connectSlider(QSlider* slider, const std::function<void(int)>& set) {
    connect(slider, &QSlider::sliderPressed, m_doc, &DesignDocument::beginGesture);
    connect(slider, &QSlider::sliderReleased, m_doc, &DesignDocument::endGesture);
    connect(slider, &QSlider::valueChanged, this, set);
}

DesignPanel::DesignPanel(DesignDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(buildBands());
    layout->addWidget(buildQFilter());
    layout->addWidget(buildFixedZeros());
    layout->addWidget(new RequirementsPanel(doc));    // issue 16
    layout->addWidget(new ImplementationPanel(doc));  // issue 17
    layout->addStretch();
    connectEdits();
    // Controls always show the document, except a field holding a refused entry: that keeps what
    // was typed, marked, until the next edit or change of the document.
    connect(m_doc, &DesignDocument::changed, this, [this] {
        clearRefusals();
        sync();
    });
    connect(m_doc, &DesignDocument::error, this, &DesignPanel::sync, Qt::QueuedConnection);
    sync();
}

QWidget* DesignPanel::buildBands() {
    auto* bandsBox = new QGroupBox(tr("Bands"));
    m_bands = new QTableWidget(0, 1);
    m_bands->setObjectName(QStringLiteral("bandTable"));
    m_bands->setHorizontalHeaderLabels({tr("Centre frequency (Hz)")});
    m_bands->horizontalHeader()->setStretchLastSection(true);
    m_bands->verticalHeader()->setDefaultSectionSize(m_bands->fontMetrics().height() + 8);
    m_bands->setItemDelegate(new ExactNumberDelegate(m_bands));
    m_bands->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_bands->setSelectionMode(QAbstractItemView::SingleSelection);
    m_bands->setToolTip(
        tr("Narrow-band disturbance frequencies, between 0 and fs/2 (double-click "
           "to edit)."));
    m_bands->setMinimumHeight(90);
    m_bands->setMaximumHeight(200);
    m_addBand = new QPushButton(tr("Add"));
    m_addBand->setObjectName(QStringLiteral("addBand"));
    m_removeBand = new QPushButton(tr("Remove"));
    m_removeBand->setObjectName(QStringLiteral("removeBand"));
    auto* bandButtons = new QHBoxLayout();
    bandButtons->addWidget(m_addBand);
    bandButtons->addWidget(m_removeBand);
    bandButtons->addStretch();
    m_bandsMessage = messageLabel(QStringLiteral("bandsMessage"));
    auto* bandsLayout = new QVBoxLayout(bandsBox);
    bandsLayout->addWidget(m_bands);
    bandsLayout->addWidget(m_bandsMessage);
    bandsLayout->addLayout(bandButtons);
    return bandsBox;
}

void DesignPanel::createQControls() {
    m_method = new QComboBox();
    m_method->setObjectName(QStringLiteral("method"));
    m_method->addItem(tr("Direct (Diophantine)"), static_cast<int>(Method::Direct));
    m_method->addItem(tr("Multi-Q cascade"), static_cast<int>(Method::MultiQ));
    m_method->setToolTip(tr("Direct: O eq. (11), Y eq. (11)/(15). Multi-Q: O eq. (13)-(14)."));
    m_delay = new QSpinBox();
    m_delay->setObjectName(QStringLiteral("delay"));
    m_delay->setRange(0, kMaxDelay);
    m_delay->setKeyboardTracking(false);
    m_delay->setToolTip(tr("Relative degree m of the plant: the delay of the estimate z^-m."));
    m_alphaSlider = new QSlider(Qt::Horizontal);
    m_alphaSlider->setObjectName(QStringLiteral("alphaSlider"));
    m_alphaSlider->setRange(0, kAlphaSteps);
    m_alphaSlider->setToolTip(tr("Pole radius alpha of A_alpha: closer to 1 is a narrower notch."));
    m_alpha = spinBox(10, 0.001, QString(), tr("Pole radius alpha of A_alpha, in (0, 1)."));
    m_alpha->setObjectName(QStringLiteral("alpha"));
    m_width = spinBox(6, 0.5, tr(" Hz"),
                      tr("Equivalent -3 dB notch width at the first band; typing it sets alpha."));
    m_width->setObjectName(QStringLiteral("notchWidth"));
    m_beta = spinBox(10, 0.0005, QString(),
                     tr("Zero radius beta of A_beta, in (alpha, 1]; below 1 the notch is "
                        "shallower."));
    m_beta->setObjectName(QStringLiteral("beta"));
    m_gain = spinBox(6, 0.01, QString(),
                     tr("Detuning g in (0, 1]: Q~ = g Q (Y Prop. 5) trades depth for robustness."));
    m_gain->setObjectName(QStringLiteral("gain"));

    m_delaySlider = new QSlider(Qt::Horizontal);
    m_delaySlider->setObjectName(QStringLiteral("delaySlider"));
    m_delaySlider->setRange(0, kMaxDelay);
    m_delaySlider->setPageStep(1);
    m_delaySlider->setTickPosition(QSlider::TicksBelow);
    m_delaySlider->setToolTip(m_delay->toolTip());
    m_betaSlider = unitSlider(QStringLiteral("betaSlider"),
                              tr("Beta from 1 (left) down to just above alpha (right)."));
    m_gainSlider = unitSlider(QStringLiteral("gainSlider"), m_gain->toolTip());
    m_k0 = spinBox(6, 0.01, QString(), tr("K = k of the m = 0 design (Y eq. 11), in (0, 1]."));
    m_k0->setObjectName(QStringLiteral("k0"));
    m_k0Slider = unitSlider(QStringLiteral("k0Slider"), m_k0->toolTip());
    m_etaOn = new QCheckBox();
    m_etaOn->setObjectName(QStringLiteral("etaOn"));
    m_etaOn->setToolTip(tr("Cascaded IIR enhancement B = 1 - eta A_1/A_alpha (Y eq. 17)."));
    m_eta = spinBox(6, 0.01, QString(),
                    tr("Cascaded IIR enhancement eta in (0, 1] (Y eq. 17): a deeper, wider "
                       "stop band at the price of more amplification elsewhere."));
    m_eta->setObjectName(QStringLiteral("eta"));
    m_etaSlider = unitSlider(QStringLiteral("etaSlider"), m_eta->toolTip());
}

QWidget* DesignPanel::buildQFilter() {
    createQControls();
    auto* qBox = new QGroupBox(tr("Q filter"));
    auto* form = new QFormLayout(qBox);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form->addRow(tr("Method"), m_method);
    form->addRow(tr("Delay m"), row(m_delaySlider, m_delay));
    form->addRow(tr("Alpha"), row(m_alphaSlider, m_alpha));
    form->addRow(tr("Notch width"), m_width);
    form->addRow(tr("Beta"), row(m_betaSlider, m_beta));
    form->addRow(tr("Detuning g"), row(m_gainSlider, m_gain));
    m_k0Row = row(m_k0Slider, m_k0);
    form->addRow(tr("k (m = 0)"), m_k0Row);
    form->addRow(tr("Eta (IIR)"), row(m_etaSlider, m_eta, m_etaOn));
    m_qMessage = messageLabel(QStringLiteral("qFilterMessage"));
    form->addRow(m_qMessage);
    return qBox;
}

QWidget* DesignPanel::buildFixedZeros() {
    auto* zerosBox = new QGroupBox(tr("Fixed zeros B0 (Y eq. 15, direct method)"));
    m_zeros = new QTableWidget(0, 3);
    m_zeros->setObjectName(QStringLiteral("fixedZeroTable"));
    m_zeros->setHorizontalHeaderLabels({tr("Kind"), tr("Value / radius"), tr("Angle (Hz)")});
    m_zeros->horizontalHeader()->setStretchLastSection(true);
    m_zeros->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_zeros->verticalHeader()->setDefaultSectionSize(m_zeros->fontMetrics().height() + 8);
    m_zeros->setItemDelegate(new ExactNumberDelegate(m_zeros));
    m_zeros->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_zeros->setSelectionMode(QAbstractItemView::SingleSelection);
    m_zeros->setToolTip(
        tr("Zeros of Q placed by hand: real zeros r in [-1, 1], pairs with radius in (0, 1] "
           "at an angle given in Hz. Also draggable in the z-plane."));
    m_zeros->setMinimumHeight(70);
    m_zeros->setMaximumHeight(150);
    m_addZero = new QPushButton(tr("Add"));
    m_addZero->setObjectName(QStringLiteral("addFixedZero"));
    auto* zeroMenu = new QMenu(m_addZero);
    for (const FixedZero::Kind k : {FixedZero::Kind::Dc, FixedZero::Kind::Nyquist,
                                    FixedZero::Kind::Real, FixedZero::Kind::Pair}) {
        QAction* a = zeroMenu->addAction(kindName(k));
        a->setObjectName(QStringLiteral("addFixedZero%1").arg(static_cast<int>(k)));
        connect(a, &QAction::triggered, this, [this, k] { addFixedZero(static_cast<int>(k)); });
    }
    m_addZero->setMenu(zeroMenu);
    m_removeZero = new QPushButton(tr("Remove"));
    m_removeZero->setObjectName(QStringLiteral("removeFixedZero"));
    auto* zeroButtons = new QHBoxLayout();
    zeroButtons->addWidget(m_addZero);
    zeroButtons->addWidget(m_removeZero);
    zeroButtons->addStretch();
    m_zerosMessage = messageLabel(QStringLiteral("fixedZeroMessage"));
    auto* zerosLayout = new QVBoxLayout(zerosBox);
    zerosLayout->addWidget(m_zeros);
    zerosLayout->addWidget(m_zerosMessage);
    zerosLayout->addLayout(zeroButtons);
    return zerosBox;
}

void DesignPanel::connectEdits() {
    connectSlider(m_delaySlider, [this](int m) { m_doc->setDelay(m); });
    connectSlider(m_betaSlider, [this](int v) {
        m_doc->setBeta(sliderToBeta(v, m_doc->project().design.alpha));
    });
    connectSlider(m_gainSlider, [this](int v) { m_doc->setGain(sliderToUnit(v)); });
    connectSlider(m_k0Slider, [this](int v) { m_doc->setK0(sliderToUnit(v)); });
    connectSlider(m_etaSlider, [this](int v) { m_doc->setEta(sliderToUnit(v)); });
    connect(m_k0, &QDoubleSpinBox::valueChanged, this,
            [this](double k) { showResult(m_k0, m_doc->setK0(k)); });
    connect(m_eta, &QDoubleSpinBox::valueChanged, this,
            [this](double e) { showResult(m_eta, m_doc->setEta(e)); });
    connect(m_etaOn, &QCheckBox::toggled, this, [this](bool on) {
        // The first time on: a middle value, not the spin box's minimum (no visible effect).
        if (on && m_eta->value() <= 0) {
            const QSignalBlocker b(m_eta);
            m_eta->setValue(0.5);
        }
        m_doc->setEta(on ? std::optional<double>(m_eta->value()) : std::nullopt);
    });
    connect(m_zeros, &QTableWidget::cellChanged, this, &DesignPanel::onFixedZeroEdited);
    connect(m_removeZero, &QPushButton::clicked, this, &DesignPanel::removeFixedZero);

    connect(m_bands, &QTableWidget::itemChanged, this,
            [this](QTableWidgetItem* item) { onBandEdited(item->row()); });
    connect(m_addBand, &QPushButton::clicked, this, &DesignPanel::addBand);
    connect(m_removeBand, &QPushButton::clicked, this, &DesignPanel::removeBand);
    connect(m_method, &QComboBox::currentIndexChanged, this, [this](int i) {
        m_doc->setMethod(static_cast<Method>(m_method->itemData(i).toInt()));
    });
    connect(m_delay, &QSpinBox::valueChanged, this, [this](int m) { m_doc->setDelay(m); });
    connectSlider(m_alphaSlider, [this](int v) { m_doc->setAlpha(sliderToAlpha(v)); });
    connect(m_alpha, &QDoubleSpinBox::valueChanged, this,
            [this](double a) { showResult(m_alpha, m_doc->setAlpha(a)); });
    connect(m_width, &QDoubleSpinBox::valueChanged, this,
            [this](double w) { showResult(m_width, m_doc->setNotchWidthHz(w)); });
    connect(m_beta, &QDoubleSpinBox::valueChanged, this,
            [this](double b) { showResult(m_beta, m_doc->setBeta(b)); });
    connect(m_gain, &QDoubleSpinBox::valueChanged, this,
            [this](double g) { showResult(m_gain, m_doc->setGain(g)); });
}

void DesignPanel::showResult(NumberBox* field, const EditResult& result) {
    if (result.accepted()) {
        if (field->refused()) {
            field->setRefusal(QString());
            // The document may not have changed (the entry was its value): show it again.
            field->showValue(field->value());
        }
        bool any = false;
        for (NumberBox* b : {m_alpha, m_width, m_beta, m_gain, m_k0, m_eta}) {
            any = any || b->refused();
        }
        if (!any) {
            m_qMessage->hide();
        }
        return;
    }
    field->setRefusal(result.refusal());
    m_qMessage->setText(result.refusal());
    m_qMessage->show();
}

void DesignPanel::clearRefusals() {
    for (NumberBox* b : {m_alpha, m_width, m_beta, m_gain, m_k0, m_eta}) {
        b->setRefusal(QString());
    }
    m_qMessage->hide();
    m_bandsMessage->hide();
    m_zerosMessage->hide();
}

void DesignPanel::sync() {
    const DesignSpec& d = m_doc->project().design;
    syncBands();
    m_removeBand->setEnabled(!d.bandsHz.empty());
    {
        const QSignalBlocker b(m_method);
        m_method->setCurrentIndex(m_method->findData(static_cast<int>(d.method)));
    }
    {
        const QSignalBlocker b(m_delay);
        m_delay->setValue(d.m);
    }
    if (!m_alphaSlider->isSliderDown()) {
        const QSignalBlocker b(m_alphaSlider);
        m_alphaSlider->setValue(alphaToSlider(d.alpha));
    }
    m_alpha->showValue(d.alpha);
    {
        const std::optional<double> w = m_doc->notchWidthHz();
        m_width->setEnabled(w.has_value());
        m_width->showValue(w.value_or(0.0));
    }
    m_beta->showValue(d.beta);
    m_gain->showValue(d.g);
    const auto syncSlider = [](QSlider* s, int v) {
        if (!s->isSliderDown()) {
            const QSignalBlocker b(s);
            s->setValue(v);
        }
    };
    syncSlider(m_delaySlider, d.m);
    syncSlider(m_betaSlider, betaToSlider(d.beta, d.alpha));
    syncSlider(m_gainSlider, unitToSlider(d.g));
    syncSlider(m_k0Slider, unitToSlider(d.k0));
    m_k0->showValue(d.k0);
    m_k0Row->setEnabled(d.m == 0);
    {
        const QSignalBlocker b1(m_etaOn);
        const QSignalBlocker b2(m_eta);
        m_etaOn->setChecked(d.eta.has_value());
        if (d.eta && !m_eta->refused()) {
            m_eta->setValue(*d.eta);
        }
    }
    if (d.eta) {
        syncSlider(m_etaSlider, unitToSlider(*d.eta));
    }
    m_eta->setEnabled(d.eta.has_value());
    m_etaSlider->setEnabled(d.eta.has_value());
    syncFixedZeros();
    m_removeZero->setEnabled(!d.fixedZeros.empty());
    const bool direct = d.method == Method::Direct;
    m_zeros->setEnabled(direct);
    m_addZero->setEnabled(direct);
}

void DesignPanel::syncBands() {
    const DesignSpec& d = m_doc->project().design;
    const QSignalBlocker b(m_bands);
    if (m_bandsMessage->isHidden()) {
        for (int i = 0; i < m_bands->rowCount(); ++i) {
            if (QTableWidgetItem* item = m_bands->item(i, 0)) {
                item->setData(kRefusedCellRole, false);
            }
        }
    }
    const int n = static_cast<int>(d.bandsHz.size());
    m_bands->setRowCount(n);
    for (int i = 0; i < n; ++i) {
        QTableWidgetItem* item = m_bands->item(i, 0);
        if (!item) {
            item = new QTableWidgetItem();
            m_bands->setItem(i, 0, item);
        }
        if (item->data(kRefusedCellRole).toBool()) {
            continue;  // keeps the refused entry until the document changes
        }
        const double hz = d.bandsHz[static_cast<std::size_t>(i)];
        item->setData(Qt::EditRole, hz);
        // The cell shows 6 significant digits; the exact value is one hover away.
        item->setToolTip(tr("%1 Hz").arg(QString::number(hz, 'g', QLocale::FloatingPointShortest)));
        item->setBackground(QBrush());
    }
}

void DesignPanel::syncFixedZeros() {
    const DesignSpec& d = m_doc->project().design;
    const QSignalBlocker b(m_zeros);
    const int n = static_cast<int>(d.fixedZeros.size());
    m_zeros->setRowCount(n);
    for (int i = 0; i < n; ++i) {
        const FixedZero& z = d.fixedZeros[static_cast<std::size_t>(i)];
        const bool hasValue = z.kind == FixedZero::Kind::Real || z.kind == FixedZero::Kind::Pair;
        const bool hasHz = z.kind == FixedZero::Kind::Pair;
        auto* kind = new QTableWidgetItem(kindName(z.kind));
        kind->setFlags(kind->flags() & ~Qt::ItemIsEditable);
        m_zeros->setItem(i, 0, kind);
        auto* value = new QTableWidgetItem();
        if (hasValue) {
            value->setData(Qt::EditRole, z.value);
        } else {
            value->setFlags(value->flags() & ~Qt::ItemIsEditable);
        }
        m_zeros->setItem(i, 1, value);
        auto* hz = new QTableWidgetItem();
        if (hasHz) {
            hz->setData(Qt::EditRole, z.hz);
        } else {
            hz->setFlags(hz->flags() & ~Qt::ItemIsEditable);
        }
        m_zeros->setItem(i, 2, hz);
    }
}

void DesignPanel::onFixedZeroEdited(int row, int column) {
    const DesignSpec& d = m_doc->project().design;
    if (row < 0 || row >= static_cast<int>(d.fixedZeros.size()) || column < 1) {
        return;
    }
    FixedZero z = d.fixedZeros[static_cast<std::size_t>(row)];
    bool ok = false;
    const double v = m_zeros->item(row, column)->data(Qt::EditRole).toDouble(&ok);
    if (!ok) {
        sync();
        return;
    }
    (column == 1 ? z.value : z.hz) = v;
    const EditResult r = m_doc->setFixedZero(row, z);
    if (r) {
        m_zerosMessage->hide();
        syncFixedZeros();
    } else {
        // Keeps the entry, marked, and says why (issue 12 item 6).
        const QSignalBlocker b(m_zeros);
        QTableWidgetItem* item = m_zeros->item(row, column);
        item->setData(kRefusedCellRole, true);
        item->setToolTip(r.refusal());
        item->setBackground(QColor(255, 214, 214));
        m_zerosMessage->setText(r.refusal());
        m_zerosMessage->show();
    }
}

void DesignPanel::addFixedZero(int kind) {
    const DesignSpec& d = m_doc->project().design;
    FixedZero z;
    z.kind = static_cast<FixedZero::Kind>(kind);
    if (z.kind == FixedZero::Kind::Real) {
        z.value = 0.5;
    } else if (z.kind == FixedZero::Kind::Pair) {
        // Between the bands: a quarter of the sample rate unless a band sits there.
        z.value = 0.9;
        z.hz = d.fs / 4;
        if (std::find(d.bandsHz.begin(), d.bandsHz.end(), z.hz) != d.bandsHz.end()) {
            z.hz = d.fs / 3;
        }
    }
    m_doc->addFixedZero(z);
}

void DesignPanel::removeFixedZero() {
    const int n = static_cast<int>(m_doc->project().design.fixedZeros.size());
    int r = m_zeros->currentRow();
    if (r < 0 || r >= n) {
        r = n - 1;
    }
    m_doc->removeFixedZero(r);
}

void DesignPanel::onBandEdited(int row) {
    const QTableWidgetItem* item = m_bands->item(row, 0);
    bool ok = false;
    const double hz = item ? item->data(Qt::EditRole).toDouble(&ok) : 0.0;
    if (!ok) {
        sync();
        return;
    }
    const EditResult r = m_doc->setBandFrequency(row, hz);
    if (r) {
        m_bandsMessage->hide();
        syncBands();  // clears the marks (the document may not have signalled yet)
        return;
    }
    {
        // Keeps the entry, marked, and says why with the allowed range (issue 12 item 6).
        const QSignalBlocker b(m_bands);
        QTableWidgetItem* cell = m_bands->item(row, 0);
        cell->setData(kRefusedCellRole, true);
        cell->setToolTip(r.refusal());
        cell->setBackground(QColor(255, 214, 214));
        m_bandsMessage->setText(r.refusal());
        m_bandsMessage->show();
    }
}

void DesignPanel::addBand() {
    // A free spot: halfway between the highest band and Nyquist, or fs/10 for the first band.
    const DesignSpec& d = m_doc->project().design;
    double hz = d.fs / 10;
    if (!d.bandsHz.empty()) {
        const double top = *std::max_element(d.bandsHz.begin(), d.bandsHz.end());
        hz = std::round((top + d.fs / 2) / 2);
    }
    m_doc->addBand(hz);
}

void DesignPanel::removeBand() {
    const int n = static_cast<int>(m_doc->project().design.bandsHz.size());
    int row = m_bands->currentRow();
    if (row < 0 || row >= n) {
        row = n - 1;
    }
    m_doc->removeBand(row);
}

}  // namespace waterbed::ui
