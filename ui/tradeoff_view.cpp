#include "ui/tradeoff_view.h"

#include <QAreaSeries>
#include <QChart>
#include <QCoreApplication>
#include <QLabel>
#include <QLegend>
#include <QLineSeries>
#include <QMetaObject>
#include <QScatterSeries>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "ui/curve_points.h"
#include "ui/design_document.h"
#include "ui/number_format.h"
#include "ui/palette.h"
#include "ui/plot_helper.h"

namespace waterbed::ui {

namespace {

/// Debounce of a sweep: a drag of a band or of beta sweeps once it pauses.
constexpr int kDebounceMs = 200;
/// Points of tradeoffFamilies at most: direct, multi-Q, eta, detuned, current.
constexpr int kMaxFamilies = 5;
constexpr double kPickPx = 12.0;

QString num(double v, int significant = 4) {
    return readableNumber(v, significant);
}

}  // namespace

TradeoffView::TradeoffView(DesignDocument* doc, QWidget* parent)
    : QWidget(parent), m_doc(doc), m_debounce(new QTimer(this)) {
    m_pool.setMaxThreadCount(1);
    m_plot =
        new PlotView(tr("Waterbed trade-off (alpha swept)"),
                     tr("Peak amplification |1 - z^-m Q| (dB)"), PlotView::FrequencyScale::Linear);
    m_plot->setObjectName(QStringLiteral("tradeoffPlot"));
    // The region that meets the specification, under the curves.
    m_specRegion = m_plot->addArea(tr("meets the specification"), kGreen);
    const QColor colours[kMaxFamilies] = {kBlue, kOrange, kGreen, kPurple, kBrown};
    for (const QColor& c : colours) {
        QLineSeries* s = m_plot->addSeries(QString(), c);
        s->setPointsVisible(true);  // the designs of the sweep: what a click picks
        s->setVisible(false);
        m_curves.append(s);
    }
    const auto scatter = [this](const QString& name, QScatterSeries::MarkerShape shape,
                                const QColor& c, double size) {
        auto* s = new QScatterSeries();
        s->setName(name);
        s->setMarkerShape(shape);
        s->setMarkerSize(size);
        s->setColor(c);
        s->setBorderColor(c.darker(150));
        m_plot->chart()->addSeries(s);
        m_plot->watchName(s);
        s->attachAxis(m_plot->frequencyAxis());
        s->attachAxis(m_plot->valueAxis());
        return s;
    };
    m_specPoint =
        scatter(tr("specification"), QScatterSeries::MarkerShapeRectangle, kGrey.darker(130), 9);
    m_current = scatter(tr("current design"), QScatterSeries::MarkerShapeStar, kRed, 16);
    m_plot->setHoverFormatter([this](QPointF at) { return hover(at); });
    m_plot->setToolTip(
        tr("Click a point of a curve to apply that design (one undo step) · "
           "wheel: zoom · drag: pan · double-click: fit"));
    connect(m_plot, &PlotView::clicked, this, [this](QPointF at) {
        if (const auto p = pointAt(at)) {
            applyPoint(p->first, p->second);
        }
    });

    m_caption = new QLabel();
    m_caption->setObjectName(QStringLiteral("tradeoffCaption"));
    m_caption->setWordWrap(true);
    m_caption->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_plot, 1);
    layout->addWidget(m_caption);

    m_debounce->setSingleShot(true);
    m_debounce->setInterval(kDebounceMs);
    connect(m_debounce, &QTimer::timeout, this, &TradeoffView::startSweep);
    connect(m_doc, &DesignDocument::changed, this, &TradeoffView::documentChanged);
    updateCaption();
}

TradeoffView::~TradeoffView() {
    m_pool.waitForDone();
}

TradeoffView::Inputs TradeoffView::currentInputs() const {
    Inputs in{m_doc->project().design, m_doc->project().requirements};
    in.spec.alpha = 0;
    return in;
}

bool TradeoffView::pending() const {
    return m_debounce->isActive() || m_sweepDone != m_sweepRun || m_markerDone != m_markerRun;
}

void TradeoffView::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (m_stale) {
        documentChanged();
    }
}

void TradeoffView::documentChanged() {
    // Draw only what is visible: a hidden view sweeps when it is shown.
    if (!isVisible()) {
        m_stale = true;
        return;
    }
    m_stale = false;
    if (m_drawn && *m_drawn == currentInputs()) {
        startMarker();  // alpha alone: the curves stay
        return;
    }
    // The star is drawn again with the curves; a pending star update is superseded.
    m_markerDone = m_markerRun;
    if (!m_drawn) {
        startSweep();  // the first curves at once
    } else {
        m_debounce->start();
    }
    updateCaption();
}

void TradeoffView::startSweep() {
    m_debounce->stop();
    const quint64 run = ++m_sweepRun;
    const Inputs inputs = currentInputs();
    const DesignSpec spec = m_doc->project().design;
    m_pool.start([this, run, inputs, spec] {
        const auto t0 = std::chrono::steady_clock::now();
        // The document validated both (buildProject, validateRequirements).
        Tradeoff t = computeTradeoff(spec, inputs.requirements);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        QMetaObject::invokeMethod(
            this, [this, run, t = std::move(t), inputs, ms] { finishSweep(run, t, inputs, ms); },
            Qt::QueuedConnection);
    });
    updateCaption();
}

void TradeoffView::startMarker() {
    const quint64 run = ++m_markerRun;
    const QDesign q = m_doc->built().loop.q;
    const Requirements req = m_doc->project().requirements;
    m_pool.start([this, run, q, req] {
        const TradeoffPoint p = tradeoffPoint(q, req);
        QMetaObject::invokeMethod(
            this, [this, run, p] { finishMarker(run, p); }, Qt::QueuedConnection);
    });
}

void TradeoffView::finishSweep(quint64 run, Tradeoff t, const Inputs& inputs, double ms) {
    if (run != m_sweepRun) {
        return;  // superseded
    }
    m_sweepDone = run;
    m_lastSweepMs = ms;
    m_tradeoff = std::move(t);
    m_drawn = inputs;
    draw();
    // The star of the design swept; alpha may have moved since.
    if (m_doc->project().design.alpha != m_tradeoff.current.alpha) {
        startMarker();
    }
    updateCaption();
    emit updated();
}

void TradeoffView::finishMarker(quint64 run, const TradeoffPoint& p) {
    if (run != m_markerRun) {
        return;
    }
    m_markerDone = run;
    m_tradeoff.current = p;
    drawMarker();
    emit updated();
}

void TradeoffView::waitForSweep() {
    m_stale = false;
    if (!m_drawn || *m_drawn != currentInputs()) {
        startSweep();
    } else if (m_doc->project().design.alpha != m_tradeoff.current.alpha) {
        startMarker();
    }
    while (pending()) {
        if (m_debounce->isActive()) {
            startSweep();
        }
        m_pool.waitForDone();
        QCoreApplication::processEvents();
    }
}

QString TradeoffView::axisTitle(TradeoffAxis axis) {
    switch (axis) {
        case TradeoffAxis::AttenuationDb:
            return tr("Attenuation over the required widths (dB, worst band)");
        case TradeoffAxis::MarginDb:
            return tr("Attenuation margin over the required widths (dB, worst band)");
        case TradeoffAxis::WidthHz:
            return tr("-3 dB attenuation width (Hz, narrowest band)");
    }
    return {};
}

QString TradeoffView::familyLabel(const TradeoffFamily& f) {
    using Kind = TradeoffFamily::Kind;
    switch (f.kind) {
        case Kind::Direct:
            return tr("direct");
        case Kind::MultiQ:
            return tr("multi-Q");
        case Kind::Eta:
            return f.defaulted ? tr("with eta = %1 (default)").arg(num(*f.spec.eta))
                               : tr("with eta = %1").arg(num(*f.spec.eta));
        case Kind::Detuned:
            return f.defaulted ? tr("with g = %1 (default)").arg(num(f.spec.g))
                               : tr("with g = %1").arg(num(f.spec.g));
        case Kind::Current:
            return tr("as designed (eta = %1, g = %2)")
                .arg(num(f.spec.eta.value_or(0)), num(f.spec.g));
    }
    return {};
}

void TradeoffView::draw() {
    const Tradeoff& t = m_tradeoff;
    std::vector<double> xs, ys;
    for (int i = 0; i < m_curves.size(); ++i) {
        QLineSeries* s = m_curves[i];
        if (i >= static_cast<int>(t.curves.size())) {
            s->setVisible(false);
            s->clear();
            continue;
        }
        const TradeoffCurve& c = t.curves[static_cast<std::size_t>(i)];
        QList<QPointF> pts;
        for (const TradeoffPoint& p : c.points) {
            if (std::isfinite(p.x) && std::isfinite(p.peakDb)) {
                pts << QPointF(p.x, p.peakDb);
                xs.push_back(p.x);
                ys.push_back(p.peakDb);
            }
        }
        s->setName(familyLabel(c.family));
        s->replace(pts);
        s->setVisible(true);
        QPen pen = s->pen();
        pen.setWidthF(i == t.currentCurve ? 2.5 : 1.5);
        s->setPen(pen);
    }
    if (t.demandX) {
        xs.push_back(*t.demandX);
    }
    if (t.capDb) {
        ys.push_back(*t.capDb);
    }
    if (std::isfinite(t.current.x) && std::isfinite(t.current.peakDb)) {
        xs.push_back(t.current.x);
        ys.push_back(t.current.peakDb);
    }
    if (xs.empty()) {
        xs = {0.0, 1.0};
        ys = {0.0, 1.0};
    }
    const auto [x0, x1] = std::minmax_element(xs.begin(), xs.end());
    const double xStep = niceStep(std::max(*x1 - *x0, 1e-6), 8);
    const auto [xLo, xHi] = niceRange(xs, -1e6, 1e6, xStep);
    const auto [yLo, yHi] = niceRange(ys, -1e6, 1e6,
                                      niceStep(std::max(*std::max_element(ys.begin(), ys.end()) -
                                                            *std::min_element(ys.begin(), ys.end()),
                                                        1e-6),
                                               6));
    m_plot->frequencyAxis()->setTitleText(axisTitle(t.axis));
    m_plot->setFrequencyRange(xLo, xHi);
    m_plot->setValueRange(yLo, yHi);

    // The specification: x >= demand and peak <= cap (a missing one leaves its side open).
    const bool spec = t.demandX || t.capDb;
    const double sx = t.demandX.value_or(xLo), sy = t.capDb.value_or(yHi);
    m_specRegion->setVisible(spec);
    m_specPoint->setVisible(spec);
    if (spec) {
        m_specRegion->upperSeries()->replace({QPointF(sx, sy), QPointF(xHi, sy)});
        m_specRegion->lowerSeries()->replace({QPointF(sx, yLo), QPointF(xHi, yLo)});
        m_specPoint->replace({QPointF(sx, sy)});
        QStringList parts;
        if (t.demandX) {
            parts << (t.axis == TradeoffAxis::MarginDb ? tr("every band met")
                                                       : tr("%1 dB").arg(num(*t.demandX)));
        }
        if (t.capDb) {
            parts << tr("peak ≤ %1 dB").arg(num(*t.capDb));
        }
        m_specPoint->setName(tr("specification (%1)").arg(parts.join(QStringLiteral(", "))));
    } else {
        m_specRegion->upperSeries()->clear();
        m_specRegion->lowerSeries()->clear();
        m_specPoint->clear();
    }
    drawMarker();
}

void TradeoffView::drawMarker() {
    const TradeoffPoint& p = m_tradeoff.current;
    if (std::isfinite(p.x) && std::isfinite(p.peakDb) && m_drawn) {
        m_current->replace({QPointF(p.x, p.peakDb)});
    } else {
        m_current->clear();
    }
}

void TradeoffView::updateCaption() {
    QString text;
    if (!m_drawn) {
        text = tr("Computing the trade-off…");
    } else {
        const Tradeoff& t = m_tradeoff;
        const DesignSpec& s = m_doc->project().design;
        text = tr("alpha from 0.9999 (left) to 0.5 (right), %1 designs per curve; every curve "
                  "keeps beta = %2 and the bands, m and fixed zeros of the design")
                   .arg(kTradeoffPoints)
                   .arg(num(s.beta, 6));
        for (const TradeoffCurve& c : t.curves) {
            if (c.family.defaulted) {
                text += c.family.kind == TradeoffFamily::Kind::Eta
                            ? tr("; eta = %1 is a default (eta is off in the design)")
                                  .arg(num(*c.family.spec.eta))
                            : tr("; g = %1 is a default (the design has g = 1)")
                                  .arg(num(c.family.spec.g));
            }
        }
        if (t.axis == TradeoffAxis::WidthHz) {
            text += tr(". Add a band requirement to plot the attenuation over its width.");
        } else if (t.capLoHz) {
            text += tr(". Peak over the cap's range %1 – %2 Hz.")
                        .arg(num(*t.capLoHz, 5), num(*t.capHiHz, 5));
        } else {
            text += QLatin1Char('.');
        }
        text += tr(" Sweep %1 ms.").arg(num(m_lastSweepMs, 3));
        if (pending()) {
            text += tr(" Updating…");
        }
    }
    m_caption->setText(text);
}

QString TradeoffView::caption() const {
    return m_caption->text();
}

std::optional<std::pair<int, int>> TradeoffView::pointAt(QPointF at) const {
    const QPointF scene = m_plot->mapToScene(at.toPoint());
    std::optional<std::pair<int, int>> best;
    double bestD = kPickPx;
    for (int i = 0; i < static_cast<int>(m_tradeoff.curves.size()) && i < m_curves.size(); ++i) {
        const auto& pts = m_tradeoff.curves[static_cast<std::size_t>(i)].points;
        for (int k = 0; k < static_cast<int>(pts.size()); ++k) {
            const auto& p = pts[static_cast<std::size_t>(k)];
            const QPointF px = m_plot->chart()->mapToScene(
                m_plot->chart()->mapToPosition(QPointF(p.x, p.peakDb), m_curves[i]));
            const double d = std::hypot(px.x() - scene.x(), px.y() - scene.y());
            if (d < bestD) {
                bestD = d;
                best = std::make_pair(i, k);
            }
        }
    }
    return best;
}

QString TradeoffView::hover(QPointF at) const {
    const auto p = pointAt(at);
    if (!p) {
        return {};
    }
    const TradeoffCurve& c = m_tradeoff.curves[static_cast<std::size_t>(p->first)];
    const TradeoffPoint& q = c.points[static_cast<std::size_t>(p->second)];
    const QString x = m_tradeoff.axis == TradeoffAxis::WidthHz
                          ? tr("-3 dB width %1 Hz").arg(num(q.x, 4))
                          : tr("attenuation %1 dB").arg(num(q.x, 4));
    return tr("%1, alpha = %2\n%3, peak %4 dB at %5 Hz\nclick: apply")
        .arg(familyLabel(c.family), num(q.alpha, 6), x, num(q.peakDb, 4),
             readableHz(q.peakHz, m_doc->project().design.fs, 4));
}

EditResult TradeoffView::applyPoint(int curve, int point) {
    if (curve < 0 || curve >= static_cast<int>(m_tradeoff.curves.size())) {
        return EditResult::refused(tr("no trade-off curve %1").arg(curve));
    }
    const TradeoffCurve& c = m_tradeoff.curves[static_cast<std::size_t>(curve)];
    if (point < 0 || point >= static_cast<int>(c.points.size())) {
        return EditResult::refused(tr("no point %1 on the curve").arg(point));
    }
    if (!m_drawn || *m_drawn != currentInputs()) {
        return EditResult::refused(tr("the trade-off curves are being updated"));
    }
    Project p = m_doc->project();
    p.design.method = c.family.spec.method;
    p.design.eta = c.family.spec.eta;
    p.design.g = c.family.spec.g;
    p.design.alpha = c.points[static_cast<std::size_t>(point)].alpha;
    return m_doc->loadProject(
        p, tr("Trade-off: %1, alpha = %2").arg(familyLabel(c.family), num(p.design.alpha, 6)));
}

}  // namespace waterbed::ui
