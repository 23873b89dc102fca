#include "ui/requirements_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <string>

#include "core/requirements.h"
#include "ui/design_document.h"
#include "ui/edit_result.h"
#include "ui/number_box.h"
#include "ui/number_format.h"
#include "ui/requirements_eval.h"
#include "ui/tune_runner.h"

namespace waterbed::ui {

namespace {

const QColor kMet(0x2c, 0xa0, 0x2c);
const QColor kViolated(0xd6, 0x27, 0x28);

/// The table's short verdict: "met +3.2 dB" / "violated 4.1 dB" (the rest in its tool tip).
QString shortReadout(const RequirementResult& r) {
    return r.met ? RequirementsPanel::tr("met +%1 dB").arg(readableNumber(r.marginDb, 3))
                 : RequirementsPanel::tr("violated %1 dB").arg(readableNumber(-r.marginDb, 3));
}

/// "met, margin 3.2 dB" / "violated by 4.1 dB at 101 Hz".
QString readoutText(const RequirementResult& r, double fs) {
    const QString at = r.name == "closedLoopStable"
                           ? QString()
                           : RequirementsPanel::tr(" at %1 Hz").arg(readableHz(r.atHz, fs, 4));
    return r.met ? RequirementsPanel::tr("met, margin %1 dB").arg(readableNumber(r.marginDb, 3))
                 : RequirementsPanel::tr("violated by %1 dB%2")
                       .arg(readableNumber(-r.marginDb, 3), at);
}

void showReadout(QLabel* label, const RequirementResult* r, double fs) {
    if (!r) {
        label->setText(QStringLiteral("–"));
        label->setStyleSheet(QString());
        label->setProperty("violated", false);
        return;
    }
    label->setText(readoutText(*r, fs));
    label->setProperty("violated", !r->met);
    label->setStyleSheet(QStringLiteral("color: %1").arg((r->met ? kMet : kViolated).name()));
}

}  // namespace

RequirementsPanel::RequirementsPanel(DesignDocument* doc, QWidget* parent)
    : QWidget(parent), m_doc(doc), m_runner(new TuneRunner(this)) {
    auto* box = new QGroupBox(tr("Requirements (tune to a specification)"));
    auto* layout = new QVBoxLayout(box);
    layout->addWidget(buildTable());
    layout->addWidget(buildGlobals());
    m_message = messageLabel(QStringLiteral("requirementsMessage"));
    layout->addWidget(m_message);
    layout->addWidget(buildTune());
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(box);
    connectGlobals();
    connect(m_doc, &DesignDocument::changed, this, [this] {
        m_message->hide();
        sync();
    });
    connect(m_doc, &DesignDocument::requirementsChanged, this, &RequirementsPanel::syncReadouts);
    connect(m_runner, &TuneRunner::runningChanged, this, [this](bool running) {
        m_cancel->setEnabled(running);
        m_tune->setEnabled(!running && !m_doc->project().requirements.empty());
    });
    sync();
}

QWidget* RequirementsPanel::buildTable() {
    auto* w = new QWidget();
    auto* l = new QVBoxLayout(w);
    l->setContentsMargins(0, 0, 0, 0);
    m_table = new QTableWidget(0, kColumns);
    m_table->setObjectName(QStringLiteral("requirementsTable"));
    // Short headers (the panel is narrow); each says in full in its tool tip.
    m_table->setHorizontalHeaderLabels(
        {tr("Response"), tr("Hz"), tr("A (dB)"), tr("W (Hz)"), tr("Margin")});
    const QStringList tips{tr("The response: |1 - z^-m Q| or |S| with the DOB"),
                           tr("Centre of the band, Hz"), tr("Minimum attenuation A, dB"),
                           tr("Width W of the band, Hz"),
                           tr("Met or violated, and by how many dB (hover for the details)")};
    for (int c = 0; c < kColumns; ++c) {
        m_table->horizontalHeaderItem(c)->setToolTip(tips[c]);
    }
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_table->horizontalHeader()->setSectionResizeMode(kReadout, QHeaderView::Stretch);
    m_table->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 10);
    m_table->setItemDelegate(new ExactNumberDelegate(m_table));
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setToolTip(
        tr("Per band: the response (|1 - z^-m Q| or |S| with the DOB) stays at or below -A dB "
           "over [band - W/2, band + W/2]. Double-click to edit."));
    m_table->setMinimumHeight(80);
    m_table->setMaximumHeight(180);
    m_add = new QPushButton(tr("Add"));
    m_add->setObjectName(QStringLiteral("addRequirement"));
    m_remove = new QPushButton(tr("Remove"));
    m_remove->setObjectName(QStringLiteral("removeRequirement"));
    auto* buttons = new QHBoxLayout();
    buttons->addWidget(m_add);
    buttons->addWidget(m_remove);
    buttons->addStretch();
    l->addWidget(m_table);
    l->addLayout(buttons);
    connect(m_table, &QTableWidget::cellChanged, this, &RequirementsPanel::onCellChanged);
    connect(m_add, &QPushButton::clicked, this, &RequirementsPanel::addRequirement);
    connect(m_remove, &QPushButton::clicked, this, &RequirementsPanel::removeRequirement);
    return w;
}

RequirementsPanel::Global RequirementsPanel::addGlobal(const QString& name, const QString& label,
                                                       const QString& tip, int digits) {
    Global g{};
    g.on = new QCheckBox(label);
    g.on->setObjectName(name + QStringLiteral("On"));
    g.on->setToolTip(tip);
    g.value = new NumberBox(digits);
    g.value->setObjectName(name);
    g.value->setToolTip(tip);
    g.value->setKeyboardTracking(false);
    g.value->setSingleStep(0.5);
    g.readout = new QLabel();
    g.readout->setObjectName(name + QStringLiteral("Readout"));
    g.readout->setWordWrap(true);  // a long verdict never widens the panel
    return g;
}

QWidget* RequirementsPanel::buildGlobals() {
    m_amp = addGlobal(QStringLiteral("maxAmplification"), tr("Peak |1 - z^-m Q| ≤ (dB)"),
                      tr("Peak amplification of |1 - z^-m Q| over [0, fs/2] at most X dB."), 6);
    m_sens = addGlobal(QStringLiteral("maxSensitivity"), tr("Peak |S| ≤ (dB)"),
                       tr("Peak |S| with the DOB at most Y dB (modulus margin)."), 6);
    m_robust = addGlobal(QStringLiteral("minRobustMargin"), tr("Robust margin ≥"),
                         tr("|Q| at or below (1 - r) times the bound of the Robust stability "
                            "plot, r in [0, 1)."),
                         4);
    m_robust.value->setSingleStep(0.05);
    m_stable = new QCheckBox(tr("Closed loop stable"));
    m_stable->setObjectName(QStringLiteral("closedLoopStableOn"));
    m_stableReadout = new QLabel();
    m_stableReadout->setObjectName(QStringLiteral("closedLoopStableReadout"));
    m_stableReadout->setWordWrap(true);
    auto* w = new QWidget();
    auto* grid = new QGridLayout(w);
    grid->setContentsMargins(0, 0, 0, 0);
    // Each verdict under its field: the panel stays as narrow as the Q filter's rows.
    int row = 0;
    for (const Global& g : {m_amp, m_sens, m_robust}) {
        grid->addWidget(g.on, row, 0);
        grid->addWidget(g.value, row++, 1);
        if (g.value == m_amp.value) {
            grid->addWidget(buildRange(), row++, 0, 1, 2);
        }
        grid->addWidget(g.readout, row++, 0, 1, 2);
    }
    grid->addWidget(m_stable, row++, 0, 1, 2);
    grid->addWidget(m_stableReadout, row, 0, 1, 2);
    grid->setColumnStretch(0, 1);
    return w;
}

QWidget* RequirementsPanel::buildRange() {
    // The cap's optional range [lo, hi] Hz (absent: all of [0, fs/2]).
    m_rangeOn = new QCheckBox(tr("only over"));
    m_rangeOn->setObjectName(QStringLiteral("amplificationRangeOn"));
    m_rangeOn->setToolTip(tr("Cap the amplification over [lo, hi] Hz only (needs the cap)."));
    m_rangeLo = new NumberBox(6);
    m_rangeLo->setObjectName(QStringLiteral("amplificationLoHz"));
    m_rangeHi = new NumberBox(6);
    m_rangeHi->setObjectName(QStringLiteral("amplificationHiHz"));
    auto* w = new QWidget();
    auto* l = new QHBoxLayout(w);
    l->setContentsMargins(16, 0, 0, 0);
    l->addWidget(m_rangeOn);
    l->addWidget(m_rangeLo, 1);
    l->addWidget(new QLabel(tr("to")));
    l->addWidget(m_rangeHi, 1);
    l->addWidget(new QLabel(tr("Hz")));
    const auto apply = [this] {
        Requirements r = m_doc->project().requirements;
        if (m_rangeOn->isChecked()) {
            r.amplificationLoHz = m_rangeLo->value();
            r.amplificationHiHz = m_rangeHi->value();
        } else {
            r.amplificationLoHz.reset();
            r.amplificationHiHz.reset();
        }
        send(r, tr("Set the amplification cap's range"));
    };
    connect(m_rangeOn, &QCheckBox::toggled, this, [this, apply](bool on) {
        if (on && m_rangeHi->value() <= m_rangeLo->value()) {
            const QSignalBlocker b1(m_rangeLo);
            const QSignalBlocker b2(m_rangeHi);
            m_rangeLo->setValue(0);
            m_rangeHi->setValue(m_doc->project().design.fs / 2);
        }
        apply();
    });
    for (NumberBox* box : {m_rangeLo, m_rangeHi}) {
        box->setKeyboardTracking(false);
        connect(box, &QDoubleSpinBox::valueChanged, this, [this, apply] {
            if (m_rangeOn->isChecked()) {
                apply();
            }
        });
    }
    return w;
}

QWidget* RequirementsPanel::buildTune() {
    auto* w = new QWidget();
    auto* l = new QVBoxLayout(w);
    l->setContentsMargins(0, 0, 0, 0);
    auto* free = new QHBoxLayout();
    auto* freeLabel = new QLabel(tr("Free:"));
    freeLabel->setToolTip(tr("Alpha is always free; m and the bands stay."));
    free->addWidget(freeLabel);
    m_freeBeta = new QCheckBox(tr("beta"));
    m_freeG = new QCheckBox(tr("g"));
    m_freeEta = new QCheckBox(tr("eta"));
    m_freeMethod = new QCheckBox(tr("method"));
    for (QCheckBox* c : {m_freeBeta, m_freeG, m_freeEta, m_freeMethod}) {
        c->setObjectName(QStringLiteral("free_") + c->text());
        free->addWidget(c);
    }
    free->addStretch();
    m_tune = new QPushButton(tr("Tune to requirements"));
    m_tune->setObjectName(QStringLiteral("tuneButton"));
    m_tune->setToolTip(
        tr("Search the free parameters for a design that meets every requirement with the "
           "smallest peak amplification (m and the bands stay); one undo step."));
    m_cancel = new QPushButton(tr("Cancel"));
    m_cancel->setObjectName(QStringLiteral("tuneCancel"));
    m_cancel->setEnabled(false);
    auto* buttons = new QHBoxLayout();
    buttons->addWidget(m_tune);
    buttons->addWidget(m_cancel);
    buttons->addStretch();
    m_tuneResult = new QLabel();
    m_tuneResult->setObjectName(QStringLiteral("tuneResult"));
    m_tuneResult->setWordWrap(true);
    m_tuneResult->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_tuneResult->hide();
    l->addLayout(free);
    l->addLayout(buttons);
    l->addWidget(m_tuneResult);
    connect(m_tune, &QPushButton::clicked, this, &RequirementsPanel::tune);
    connect(m_cancel, &QPushButton::clicked, this, &RequirementsPanel::cancelTune);
    return w;
}

void RequirementsPanel::connectGlobals() {
    // A global requirement: on / off with its box's value.
    const auto wire = [this](const Global& g, std::optional<double> Requirements::*field,
                             double initial, const QString& label) {
        const auto apply = [this, g, field, label] {
            Requirements r = m_doc->project().requirements;
            r.*field = g.on->isChecked() ? std::optional<double>(g.value->value()) : std::nullopt;
            if (!r.maxAmplificationDb) {  // the range belongs to the cap
                r.amplificationLoHz.reset();
                r.amplificationHiHz.reset();
            }
            send(r, label);
        };
        connect(g.on, &QCheckBox::toggled, this, [g, initial, apply](bool on) {
            if (on && g.value->value() == 0 && initial != 0) {
                const QSignalBlocker b(g.value);
                g.value->setValue(initial);
            }
            apply();
        });
        connect(g.value, &QDoubleSpinBox::valueChanged, this, [g, apply] {
            if (g.on->isChecked()) {
                apply();
            }
        });
    };
    wire(m_amp, &Requirements::maxAmplificationDb, 6.0, tr("Set the amplification cap"));
    wire(m_sens, &Requirements::maxSensitivityDb, 6.0, tr("Set the peak |S| cap"));
    wire(m_robust, &Requirements::minRobustMargin, 0.1, tr("Set the robust-margin requirement"));
    connect(m_stable, &QCheckBox::toggled, this, [this](bool on) {
        Requirements r = m_doc->project().requirements;
        r.closedLoopStable = on;
        send(r, tr("Require a stable closed loop"));
    });
}

EditResult RequirementsPanel::send(const Requirements& next, const QString& label) {
    EditResult result = m_doc->setRequirements(next, label);
    if (result) {
        m_message->hide();
    } else {
        m_message->setText(result.refusal());
        m_message->show();
    }
    return result;
}

void RequirementsPanel::onCellChanged(int row, int column) {
    Requirements r = m_doc->project().requirements;
    if (row < 0 || row >= static_cast<int>(r.bands.size())) {
        return;
    }
    QTableWidgetItem* item = m_table->item(row, column);
    bool ok = false;
    const double v = item ? item->data(Qt::EditRole).toDouble(&ok) : 0.0;
    if (!ok) {
        sync();
        return;
    }
    BandRequirement& b = r.bands[static_cast<std::size_t>(row)];
    (column == kHz ? b.hz : column == kAttenuation ? b.attenuationDb : b.widthHz) = v;
    const EditResult result = send(r, tr("Edit requirement %1").arg(row + 1));
    if (!result) {
        // Keeps the entry, marked, until the document changes (issue 12 item 6).
        const QSignalBlocker block(m_table);
        item->setBackground(QColor(255, 214, 214));
        item->setToolTip(result.refusal());
    }
}

void RequirementsPanel::onResponseChanged(int row, int index) {
    Requirements r = m_doc->project().requirements;
    if (row < 0 || row >= static_cast<int>(r.bands.size())) {
        return;
    }
    r.bands[static_cast<std::size_t>(row)].response =
        index == 1 ? RequirementResponse::S : RequirementResponse::OneMinusZmQ;
    send(r, tr("Edit requirement %1").arg(row + 1));
}

void RequirementsPanel::addRequirement() {
    // The next design band without a requirement (the first band again when all have one).
    const DesignSpec& d = m_doc->project().design;
    Requirements r = m_doc->project().requirements;
    double hz = d.fs / 10;
    for (double b : d.bandsHz) {
        const bool covered = std::any_of(r.bands.begin(), r.bands.end(),
                                         [b](const BandRequirement& q) { return q.hz == b; });
        if (!covered) {
            hz = b;
            break;
        }
    }
    BandRequirement b;
    b.hz = hz;
    b.attenuationDb = 20;
    b.widthHz = std::min(2.0, std::min(hz, d.fs / 2 - hz));  // stays inside (0, fs/2)
    r.bands.push_back(b);
    send(r, tr("Add requirement"));
}

void RequirementsPanel::removeRequirement() {
    Requirements r = m_doc->project().requirements;
    if (r.bands.empty()) {
        return;
    }
    int row = m_table->currentRow();
    if (row < 0 || row >= static_cast<int>(r.bands.size())) {
        row = static_cast<int>(r.bands.size()) - 1;
    }
    r.bands.erase(r.bands.begin() + row);
    send(r, tr("Remove requirement %1").arg(row + 1));
}

void RequirementsPanel::sync() {
    const Requirements& req = m_doc->project().requirements;
    {
        const QSignalBlocker block(m_table);
        const int n = static_cast<int>(req.bands.size());
        m_table->setRowCount(n);
        for (int i = 0; i < n; ++i) {
            const BandRequirement& b = req.bands[static_cast<std::size_t>(i)];
            auto* combo = qobject_cast<QComboBox*>(m_table->cellWidget(i, kResponse));
            if (!combo) {
                combo = new QComboBox();
                combo->setObjectName(QStringLiteral("requirementResponse%1").arg(i));
                combo->addItems({tr("|1-z^-mQ|"), tr("|S|")});
                combo->setFrame(false);
                connect(combo, &QComboBox::currentIndexChanged, this,
                        [this, i](int index) { onResponseChanged(i, index); });
                m_table->setCellWidget(i, kResponse, combo);
            }
            {
                const QSignalBlocker cb(combo);
                combo->setCurrentIndex(b.response == RequirementResponse::S ? 1 : 0);
            }
            const double values[] = {b.hz, b.attenuationDb, b.widthHz};
            for (int c = kHz; c <= kWidth; ++c) {
                auto* item = new QTableWidgetItem();
                item->setData(Qt::EditRole, values[c - kHz]);
                m_table->setItem(i, c, item);
            }
            auto* readout = new QTableWidgetItem();
            readout->setFlags(readout->flags() & ~Qt::ItemIsEditable);
            m_table->setItem(i, kReadout, readout);
        }
    }
    m_remove->setEnabled(!req.bands.empty());
    const auto showGlobal = [](const Global& g, const std::optional<double>& v) {
        const QSignalBlocker b1(g.on);
        const QSignalBlocker b2(g.value);
        g.on->setChecked(v.has_value());
        if (v) {
            g.value->setValue(*v);
        }
        g.value->setEnabled(v.has_value());
    };
    showGlobal(m_amp, req.maxAmplificationDb);
    {
        const QSignalBlocker b1(m_rangeOn);
        const QSignalBlocker b2(m_rangeLo);
        const QSignalBlocker b3(m_rangeHi);
        m_rangeOn->setChecked(req.amplificationLoHz.has_value());
        m_rangeOn->setEnabled(req.maxAmplificationDb.has_value());
        if (req.amplificationLoHz) {
            m_rangeLo->setValue(*req.amplificationLoHz);
            m_rangeHi->setValue(*req.amplificationHiHz);
        }
        m_rangeLo->setEnabled(req.amplificationLoHz.has_value());
        m_rangeHi->setEnabled(req.amplificationLoHz.has_value());
    }
    showGlobal(m_sens, req.maxSensitivityDb);
    showGlobal(m_robust, req.minRobustMargin);
    {
        const QSignalBlocker b(m_stable);
        m_stable->setChecked(req.closedLoopStable);
    }
    m_tune->setEnabled(!req.empty() && !m_runner->running());
    syncReadouts();
}

const RequirementResult* RequirementsPanel::resultNamed(const std::string& name) const {
    const std::vector<RequirementResult>& rs = m_doc->requirementsReport().results;
    const auto it = std::find_if(rs.begin(), rs.end(),
                                 [&name](const RequirementResult& r) { return r.name == name; });
    return it == rs.end() ? nullptr : &*it;
}

void RequirementsPanel::syncReadouts() {
    const double fs = m_doc->project().design.fs;
    const QSignalBlocker block(m_table);
    for (int i = 0; i < m_table->rowCount(); ++i) {
        QTableWidgetItem* item = m_table->item(i, kReadout);
        const RequirementResult* r = resultNamed("bands[" + std::to_string(i) + "]");
        if (!item) {
            continue;
        }
        item->setText(r ? shortReadout(*r) : QStringLiteral("–"));
        item->setForeground(r ? (r->met ? kMet : kViolated) : QColor(Qt::gray));
        item->setData(Qt::UserRole, r && !r->met);  // violated (read by the tests)
        item->setToolTip(r ? tr("%1: worst %2 dB at %3 Hz, limit %4 dB")
                                 .arg(readoutText(*r, fs), readableNumber(r->value, 4),
                                      readableHz(r->atHz, fs, 5), readableNumber(r->limit, 4))
                           : QString());
    }
    showReadout(m_amp.readout, resultNamed("maxAmplification"), fs);
    showReadout(m_sens.readout, resultNamed("maxSensitivity"), fs);
    showReadout(m_robust.readout, resultNamed("minRobustMargin"), fs);
    showReadout(m_stableReadout, resultNamed("closedLoopStable"), fs);
}

bool RequirementsPanel::tuning() const {
    return m_runner->running();
}

void RequirementsPanel::tune() {
    m_doc->recomputeNow();  // built() describes project()
    const Project start = m_doc->project();
    if (m_runner->running()) {
        return;
    }
    if (start.requirements.empty()) {
        m_tuneResult->setText(tr("Nothing to tune to: add a requirement above."));
        m_tuneResult->show();
        return;
    }
    TuneFree free;
    free.beta = m_freeBeta->isChecked();
    free.g = m_freeG->isChecked();
    free.eta = m_freeEta->isChecked();
    free.method = m_freeMethod->isChecked();
    m_tuneResult->setText(tr("Tuning…"));
    m_tuneResult->setStyleSheet(QString());
    m_tuneResult->show();
    m_runner->start(
        m_doc->built().loop, start.requirements, free, [this, start](const TuneResult& t) {
            if (!(m_doc->project() == start)) {
                m_tuneResult->setText(tr("The design changed while tuning: result dropped."));
                emit tuneFinished();
                return;
            }
            Project tuned = start;
            tuned.design = t.spec;
            m_doc->loadProject(tuned, tr("Tune to requirements"));
            m_tuneResult->setText(tuneResultText(t, start.design.fs));
            m_tuneResult->setStyleSheet(
                QStringLiteral("color: %1")
                    .arg((t.feasible ? kMet : kViolated).darker(130).name()));
            m_tuneResult->setProperty("feasible", t.feasible);
            emit tuneFinished();
        });
}

void RequirementsPanel::cancelTune() {
    if (m_runner->running()) {
        m_runner->cancel();
        m_tuneResult->setText(tr("Tuning cancelled."));
    }
}

}  // namespace waterbed::ui
