#include "ui/plots_widget.h"

#include <QAreaSeries>
#include <QCheckBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QShowEvent>
#include <QSignalBlocker>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/decibel.h"
#include "core/loop_analysis.h"
#include "core/responses.h"
#include "core/waterbed_metrics.h"
#include "ui/design_document.h"
#include "ui/number_format.h"
#include "ui/palette.h"
#include "ui/plot_helper.h"
#include "ui/requirement_masks.h"
#include "ui/tradeoff_view.h"

namespace waterbed::ui {

namespace {

constexpr double kLn10Over20 = 2.302585092994046 / 20.0;
// The core's dB limits (core/decibel.h): series are clamped to them, axes zoom further in.
constexpr double kDbLo = waterbed::kDbFloor;
constexpr double kDbHi = -waterbed::kDbFloor;
constexpr double kPhaseLimit = 1e6;

// The waterbed readout: word-wrapped, but without height-for-width (which QLabel turns on with
// every setText of a wrapping label). The scroll area around the plots sizes a height-for-width
// grid by heightForWidth, ignoring the plots' minimum sizes (issue 12 item 5); the label's
// height is fixed anyway (updateReadoutHeight).
class ReadoutLabel : public QLabel {
public:
    bool hasHeightForWidth() const override { return false; }
};

QString num(double v, int precision = 4) {
    return readableNumber(v, precision);
}

}  // namespace

PlotsWidget::PlotsWidget(DesignDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    createPlots();
    QWidget* waterbed = buildWaterbed();
    m_responses = new QWidget();
    m_responses->setObjectName(QStringLiteral("responses"));
    auto* grid = new QGridLayout(m_responses);
    grid->setContentsMargins(0, 0, 0, 0);
    grid->addWidget(m_qPlot, 0, 0);
    grid->addWidget(m_sPlot, 0, 1);
    grid->addWidget(waterbed, 1, 0);
    grid->addWidget(m_rPlot, 1, 1);
    // The two rows and columns share the space evenly (the waterbed's readout row below its plot
    // used to give the bottom row all the spare height, and the top plots elided their titles).
    grid->setRowStretch(0, 1);
    grid->setRowStretch(1, 1);
    grid->setColumnStretch(0, 1);
    grid->setColumnStretch(1, 1);
    // Issue 16 sec. 3: the trade-off is a view of its own, one tab away from the responses it
    // trades (a fifth plot in the grid would shrink the four below their readable size).
    m_tradeoff = new TradeoffView(m_doc);
    m_tradeoff->setObjectName(QStringLiteral("tradeoff"));
    m_tabs = new QTabWidget();
    m_tabs->setObjectName(QStringLiteral("plotTabs"));
    m_tabs->setDocumentMode(true);
    m_tabs->addTab(m_responses, tr("&Responses"));
    m_tabs->addTab(m_tradeoff, tr("&Trade-off"));
    m_tabs->setTabToolTip(1, tr("Peak amplification against attenuation as alpha sweeps, per "
                                "design family; click a point to apply it"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_tabs);
    connect(m_tabs, &QTabWidget::currentChanged, this, [this] {
        if (m_stale && m_responses->isVisible()) {
            refresh();
        }
    });

    connect(m_doc, &DesignDocument::changed, this, &PlotsWidget::refresh);
    // A wider plot area needs more points: decimation follows the pixel columns.
    for (PlotView* v : {m_qPlot, m_sPlot, m_wPlot, m_rPlot}) {
        connect(v, &PlotView::columnsChanged, this, &PlotsWidget::scheduleRefresh);
    }
    connect(m_doc, &DesignDocument::analysisChanged, this, &PlotsWidget::refreshReadout);
    // Draft quality while the mouse is dragging or a slider sweeps; full quality after.
    connect(m_doc, &DesignDocument::gestureChanged, this, [this](bool active) {
        for (PlotView* v : plots()) {
            v->setDraft(active);
        }
    });
    refresh();
    refreshReadout();
    new RequirementMasks(m_sPlot, m_doc, this);  // issue 16: the requirements on the plots
    new RobustMask(m_rPlot, m_doc, this);
    auto* masks = new RequirementMasks(m_wPlot, m_doc, this, kLn10Over20, false);
    connect(this, &PlotsWidget::waterbedDbChanged, masks,
            [masks](bool db) { masks->setUnit(db ? 1.0 : kLn10Over20); });
}

void PlotsWidget::createPlots() {
    using Scale = PlotView::FrequencyScale;
    m_qPlot = new PlotView(tr("Q filter"), tr("Magnitude (dB)"), Scale::Log);
    m_qPlot->setObjectName(QStringLiteral("qPlot"));
    m_qPlot->addRightAxis(tr("Phase (deg)"));
    m_qMag = m_qPlot->addSeries(tr("|Q|"), kBlue);
    m_qPhase = m_qPlot->addSeries(tr("phase Q"), kOrange, Qt::DashLine, PlotView::Side::Right);
    m_bQMag = m_qPlot->addSeries(tr("B: |Q|"), kPurple, Qt::DashLine);
    m_implQ = m_qPlot->addSeries(tr("|Q| quantized"), kBrown, Qt::DashDotLine);

    m_sPlot = new PlotView(tr("Sensitivity"), tr("Magnitude (dB)"), Scale::Log);
    m_sPlot->setObjectName(QStringLiteral("sensitivityPlot"));
    m_s0 = m_sPlot->addSeries(tr("|S_o| baseline"), kGrey, Qt::DashLine);
    m_s = m_sPlot->addSeries(tr("|S| with DOB"), kBlue);
    m_om = m_sPlot->addSeries(tr("|1 - z^-m Q|"), kRed);
    m_bS = m_sPlot->addSeries(tr("B: |S|"), kPurple, Qt::DashLine);
    m_bOm = m_sPlot->addSeries(tr("B: |1 - z^-m Q|"), kPurple, Qt::DotLine);
    m_implOm = m_sPlot->addSeries(tr("|1 - z^-m Q| quantized"), kBrown, Qt::DashDotLine);
    m_implS = m_sPlot->addSeries(tr("|S| quantized"), kBrown, Qt::DotLine);

    // Linear frequency: the Bode integral is over w, so equal areas mean equal integrals.
    m_wPlot = new PlotView(tr("Waterbed"), tr("ln |1 - z^-m Q|"), Scale::Linear);
    m_wPlot->setObjectName(QStringLiteral("waterbedPlot"));
    // Y Corollary 4: the two areas balance (up to the unstable-zero terms) whatever the design.
    m_attenuation = m_wPlot->addArea(tr("attenuation"), kBlue);
    m_amplification = m_wPlot->addArea(tr("amplification"), kRed);
    m_zero = m_wPlot->addSeries(QString(), kGrey, Qt::DotLine);
    m_lnOm = m_wPlot->addSeries(tr("ln |1 - z^-m Q|"), kRed);
    m_bLnOm = m_wPlot->addSeries(tr("B: ln |1 - z^-m Q|"), kPurple, Qt::DashLine);
    m_implLnOm = m_wPlot->addSeries(tr("ln |1 - z^-m Q| quantized"), kBrown, Qt::DashDotLine);
    m_wPlot->chart()->legend()->markers(m_zero).constFirst()->setVisible(false);

    // No "<" in the title: with one, the SVG export was not a valid file (tst_plot_view).
    m_rPlot = new PlotView(tr("Robust stability, bound |1+PC|/|PP̂⁻¹−1|"), tr("Magnitude (dB)"),
                           Scale::Log);
    m_rPlot->setObjectName(QStringLiteral("robustPlot"));
    m_rQ = m_rPlot->addSeries(tr("|Q|"), kBlue);
    m_rBound = m_rPlot->addSeries(tr("bound"), kGreen, Qt::DashLine);
    m_bRQ = m_rPlot->addSeries(tr("B: |Q|"), kPurple, Qt::DotLine);
    // Y sec. 3 (after eq. 10): the loop is robustly stable while |Q| stays below the bound; the
    // marker is where it comes closest.
    m_worst = new QScatterSeries();
    m_worst->setName(tr("worst"));
    m_worst->setMarkerShape(QScatterSeries::MarkerShapeCircle);
    m_worst->setMarkerSize(9);
    m_worst->setColor(kRed);
    m_worst->setBorderColor(kRed);
    m_rPlot->chart()->addSeries(m_worst);
    m_rPlot->watchName(m_worst);
    m_worst->attachAxis(m_rPlot->frequencyAxis());
    m_worst->attachAxis(m_rPlot->valueAxis());
    for (QLineSeries* b : {m_bQMag, m_bS, m_bOm, m_bLnOm, m_bRQ, m_implQ, m_implOm, m_implLnOm}) {
        b->setVisible(false);
    }
}

QWidget* PlotsWidget::buildWaterbed() {
    m_readout = new ReadoutLabel();
    m_readout->setObjectName(QStringLiteral("waterbedReadout"));
    m_readout->setWordWrap(true);
    m_readout->setTextInteractionFlags(Qt::TextSelectableByMouse);
    // A fixed height: a readout that grows or shrinks by a line would resize the waterbed plot,
    // and every plot would then be laid out and redrawn a second time for the same edit.
    m_readout->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    updateReadoutHeight();
    m_dbBox = new QCheckBox(tr("dB"));
    m_dbBox->setObjectName(QStringLiteral("waterbedDb"));
    m_dbBox->setToolTip(
        tr("Show the waterbed plot in dB instead of ln (the Bode integral's unit)"));
    connect(m_dbBox, &QCheckBox::toggled, this, &PlotsWidget::setWaterbedDb);
    auto* waterbed = new QWidget();
    auto* wLayout = new QVBoxLayout(waterbed);
    wLayout->setContentsMargins(0, 0, 0, 0);
    wLayout->addWidget(m_wPlot, 1);
    auto* readoutRow = new QHBoxLayout();
    readoutRow->addWidget(m_readout, 1);
    readoutRow->addWidget(m_dbBox, 0, Qt::AlignTop);
    wLayout->addLayout(readoutRow);
    return waterbed;
}

void PlotsWidget::scheduleRefresh() {
    if (!m_refreshPending) {
        m_refreshPending = true;
        QTimer::singleShot(0, this, [this] {
            if (m_refreshPending) {
                refresh();
            }
        });
    }
}

QList<PlotView*> PlotsWidget::plots() const {
    return {m_qPlot, m_sPlot, m_wPlot, m_rPlot};
}

void PlotsWidget::showTradeoff(bool on) {
    m_tabs->setCurrentWidget(on ? static_cast<QWidget*>(m_tradeoff) : m_responses);
}

void PlotsWidget::fitAll() {
    for (PlotView* v : plots()) {
        v->fit();
    }
    m_tradeoff->plot()->fit();
}

void PlotsWidget::setPresentation(bool on) {
    m_presentation = on;
    for (PlotView* v : plots()) {
        v->setPresentation(on);
    }
    m_tradeoff->plot()->setPresentation(on);
    highlight(m_highlight);  // pen widths depend on both
}

void PlotsWidget::updateReadoutHeight() {
    m_readout->setFixedHeight(3 * m_readout->fontMetrics().lineSpacing() + 4);
}

void PlotsWidget::changeEvent(QEvent* event) {
    QWidget::changeEvent(event);
    if (event->type() == QEvent::FontChange) {
        updateReadoutHeight();
    }
}

void PlotsWidget::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (m_stale) {
        refresh();
    }
}

void PlotsWidget::takeSnapshot() {
    m_snapshot = m_doc->responses();
    for (QLineSeries* b : {m_bQMag, m_bS, m_bOm, m_bLnOm, m_bRQ}) {
        b->setVisible(true);
    }
    refresh();
}

void PlotsWidget::clearSnapshot() {
    m_snapshot.reset();
    for (QLineSeries* b : {m_bQMag, m_bS, m_bOm, m_bLnOm, m_bRQ}) {
        b->setVisible(false);
        b->clear();
    }
}

void PlotsWidget::setWaterbedDb(bool db) {
    if (db == m_waterbedDb) {
        return;
    }
    m_waterbedDb = db;
    emit waterbedDbChanged(db);
    {
        const QSignalBlocker block(m_dbBox);
        m_dbBox->setChecked(db);
    }
    m_wPlot->valueAxis()->setTitleText(db ? tr("|1 - z^-m Q| (dB)") : tr("ln |1 - z^-m Q|"));
    m_lnOm->setName(db ? tr("|1 - z^-m Q| (dB)") : tr("ln |1 - z^-m Q|"));
    // The snapshot's legend follows the unit too (issue 12 item 9: it said "ln" in dB mode).
    m_bLnOm->setName(db ? tr("B: |1 - z^-m Q| (dB)") : tr("B: ln |1 - z^-m Q|"));
    m_implLnOm->setName(db ? tr("|1 - z^-m Q| quantized (dB)") : tr("ln |1 - z^-m Q| quantized"));
    m_wPlot->fit();
    refresh();
}

QList<QLineSeries*> PlotsWidget::curvesOf(CurveId id) const {
    switch (id) {
        case CurveId::None:
            return {};
        case CurveId::Q:
            return {m_qMag, m_rQ};
        case CurveId::S:
            return {m_s};
        case CurveId::S0:
            return {m_s0};
        case CurveId::OneMinusZmQ:
            return {m_om, m_lnOm};
        case CurveId::Bound:
            return {m_rBound};
    }
    return {};
}

void PlotsWidget::highlight(CurveId curve) {
    const double normal = m_presentation ? 2.5 : 1.0;
    for (const CurveId id : kCurveIds) {
        for (QLineSeries* s : curvesOf(id)) {
            QPen pen = s->pen();
            pen.setWidthF(id == curve ? normal * 3.0 : normal);
            s->setPen(pen);
        }
    }
    m_highlight = curve;
}

void PlotsWidget::refresh() {
    m_refreshPending = false;
    // Hidden, or behind the Trade-off tab.
    if (!isVisible() || !m_responses->isVisible()) {
        m_stale = true;
        return;
    }
    m_stale = false;
    const Responses& r = m_doc->responses();
    const std::vector<double>& hz = r.hz;
    if (hz.empty()) {
        return;
    }
    const double fLo = hz.front();
    const double fHi = hz.back();

    // Q: a notch in |Q| is not of interest below -60 dB.
    const auto [qLo, qHi] = niceRange(r.qDb, -60.0, 60.0, 10.0);
    m_qPlot->setFrequencyRange(fLo, fHi);
    m_qPlot->setValueRange(qLo, qHi);
    m_qPlot->setData(m_qMag, hz, r.qDb, kDbLo, kDbHi);
    const auto [pLo, pHi] = niceRange(r.qDeg, -kPhaseLimit, kPhaseLimit, 45.0);
    m_qPlot->setValueRange(pLo, pHi, PlotView::Side::Right);
    m_qPlot->setData(m_qPhase, hz, r.qDeg, -kPhaseLimit, kPhaseLimit);
    if (m_snapshot) {
        m_qPlot->setData(m_bQMag, m_snapshot->hz, m_snapshot->qDb, kDbLo, kDbHi);
    }

    std::vector<double> all = r.s0Db;
    all.insert(all.end(), r.sDb.begin(), r.sDb.end());
    all.insert(all.end(), r.omDb.begin(), r.omDb.end());
    const auto [sLo, sHi] = niceRange(all, -80.0, 40.0, 10.0);
    m_sPlot->setFrequencyRange(fLo, fHi);
    m_sPlot->setValueRange(sLo, sHi);
    m_sPlot->setData(m_s0, hz, r.s0Db, kDbLo, kDbHi);
    m_sPlot->setData(m_s, hz, r.sDb, kDbLo, kDbHi);
    m_sPlot->setData(m_om, hz, r.omDb, kDbLo, kDbHi);
    if (m_snapshot) {
        m_sPlot->setData(m_bS, m_snapshot->hz, m_snapshot->sDb, kDbLo, kDbHi);
        m_sPlot->setData(m_bOm, m_snapshot->hz, m_snapshot->omDb, kDbLo, kDbHi);
    }

    // ln or dB: one factor.
    const double unit = m_waterbedDb ? 1.0 : kLn10Over20;
    std::vector<double> ln(r.omDb.size());
    std::transform(r.omDb.begin(), r.omDb.end(), ln.begin(),
                   [unit](double db) { return db * unit; });
    // The notch floor would squash the amplification the waterbed effect is about: stop at
    // -4 (ln) / -35 dB.
    const auto [wLo, wHi] =
        m_waterbedDb ? niceRange(ln, -35.0, 35.0, 5.0) : niceRange(ln, -4.0, 4.0, 0.5);
    m_wPlot->setFrequencyRange(0.0, fHi);
    m_wPlot->setValueRange(wLo, wHi);
    const QList<QPointF> curve = m_wPlot->setData(m_lnOm, hz, ln, kDbLo * unit, kDbHi * unit);
    if (m_snapshot) {
        std::vector<double> b(m_snapshot->omDb.size());
        std::transform(m_snapshot->omDb.begin(), m_snapshot->omDb.end(), b.begin(),
                       [unit](double db) { return db * unit; });
        m_wPlot->setData(m_bLnOm, m_snapshot->hz, b, kDbLo * unit, kDbHi * unit);
    }
    m_wPlot->setData(m_zero, {0.0, fHi}, {0.0, 0.0}, wLo, wHi);
    // The areas are bounded by the drawn curve itself and the zero line.
    PlotView::setAreaToBase(m_amplification, curve, 0.0, true);
    PlotView::setAreaToBase(m_attenuation, curve, 0.0, false);

    std::vector<double> both = r.qDb;
    both.insert(both.end(), r.boundDb.begin(), r.boundDb.end());
    // The bound grows without limit at low frequency; what matters is where it nears |Q|.
    const double qPeak = *std::max_element(r.qDb.begin(), r.qDb.end());
    const auto [rLo, rHi] = niceRange(both, -60.0, std::max(qPeak, 0.0) + 60.0, 10.0);
    m_rPlot->setFrequencyRange(fLo, fHi);
    m_rPlot->setValueRange(rLo, rHi);
    m_rPlot->setData(m_rQ, hz, r.qDb, kDbLo, kDbHi);
    m_rPlot->setData(m_rBound, hz, r.boundDb, kDbLo, kDbHi);
    if (m_snapshot) {
        m_rPlot->setData(m_bRQ, m_snapshot->hz, m_snapshot->qDb, kDbLo, kDbHi);
    }
    refreshImplementation(unit);
}

void PlotsWidget::refreshImplementation(double unit) {
    const std::vector<double>& qDb = m_doc->implementationQDb();
    const std::vector<double>& omDb = m_doc->implementationOmDb();
    const std::vector<double>& sDb = m_doc->implementationSDb();
    const std::vector<double>& hz = m_doc->responses().hz;
    const bool on = !qDb.empty() && qDb.size() == hz.size() && m_doc->implementation();
    for (QLineSeries* s : {m_implQ, m_implOm, m_implS, m_implLnOm}) {
        s->setVisible(on);
    }
    if (!on) {
        return;
    }
    // The legend says which arithmetic: "float32: |Q|", "Q16 auto: |Q|", ...
    const QString label = QString::fromStdString(m_doc->implementation()->label);
    m_implQ->setName(tr("%1: |Q|").arg(label));
    m_implOm->setName(tr("%1: |1 - z^-m Q|").arg(label));
    m_implS->setName(tr("%1: |S|").arg(label));
    m_implLnOm->setName(m_waterbedDb ? tr("%1: |1 - z^-m Q| (dB)").arg(label)
                                     : tr("%1: ln |1 - z^-m Q|").arg(label));
    m_qPlot->setData(m_implQ, hz, qDb, kDbLo, kDbHi);
    m_sPlot->setData(m_implOm, hz, omDb, kDbLo, kDbHi);
    m_sPlot->setData(m_implS, hz, sDb, kDbLo, kDbHi);
    std::vector<double> ln(omDb.size());
    std::transform(omDb.begin(), omDb.end(), ln.begin(), [unit](double db) { return db * unit; });
    m_wPlot->setData(m_implLnOm, hz, ln, kDbLo * unit, kDbHi * unit);
}

void PlotsWidget::refreshReadout() {
    const WaterbedMetrics& mt = m_doc->metrics();
    const LoopAnalysis& a = m_doc->analysis();
    // The worst robust-stability margin on the |Q| curve (the analysis refines the frequency
    // beyond the plot grid; |Q| there is interpolated from the plotted responses).
    const Responses& r = m_doc->responses();
    const double hzWorst = a.robustMargin.hz;
    if (!r.hz.empty() && std::isfinite(hzWorst) && hzWorst > 0) {
        const auto it = std::lower_bound(r.hz.begin(), r.hz.end(), hzWorst);
        const std::size_t i = std::min<std::size_t>(it - r.hz.begin(), r.hz.size() - 1);
        const double qDb = std::clamp(r.qDb[i], kDbLo, kDbHi);
        m_worst->replace(QList<QPointF>{QPointF(hzWorst, qDb)});
        m_worst->setName(tr("worst %1 at %2 Hz")
                             .arg(num(a.robustMargin.value, 3),
                                  readableHz(hzWorst, m_doc->project().design.fs, 4)));
    } else {
        m_worst->clear();
    }
    QStringList bands;
    const std::vector<double>& bandHz = m_doc->project().design.bandsHz;
    for (std::size_t i = 0; i < mt.bandAttenuationDb.size() && i < bandHz.size(); ++i) {
        const double db = mt.bandAttenuationDb[i];
        // The core floors an exact zero at kDbFloor: say so rather than print -400.
        bands << (db <= kDbLo ? tr("%1 Hz: exact zero").arg(num(bandHz[i]))
                              : tr("%1 Hz: %2 dB").arg(num(bandHz[i]), num(db, 3)));
    }
    m_readout->setText(
        tr("Bode integral: %1 (theory %2)  ·  peak amplification %3 dB at %4 Hz\n"
           "Attenuation: %5")
            .arg(num(mt.bodeNumeric, 5), num(mt.bodeTheory, 5),
                 num(20 * std::log10(std::max(mt.peakAmplification.value, 1e-300)), 3),
                 readableHz(mt.peakAmplification.hz, m_doc->project().design.fs),
                 bands.isEmpty() ? tr("no bands") : bands.join(", ")));
}

}  // namespace waterbed::ui
