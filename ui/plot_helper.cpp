#include "ui/plot_helper.h"

#include <QAreaSeries>
#include <QChart>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPen>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

namespace waterbed::ui {

QList<QPointF> clampedPoints(const std::vector<double>& x, const std::vector<double>& y, double lo,
                             double hi) {
    const std::size_t n = std::min(x.size(), y.size());
    QList<QPointF> pts;
    pts.reserve(static_cast<qsizetype>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const double v = std::isnan(y[i]) ? lo : std::clamp(y[i], lo, hi);
        pts.append(QPointF(x[i], v));
    }
    return pts;
}

QList<QPointF> decimateColumns(const QList<QPointF>& points, double keyLo, double keyHi,
                               int columns, bool logKey) {
    const auto key = [logKey](double x) { return logKey ? std::log(std::max(x, 1e-300)) : x; };
    const double k0 = key(keyLo);
    const double span = key(keyHi) - k0;
    if (columns < 1 || !(span > 0) || points.size() <= 4 * static_cast<qsizetype>(columns)) {
        return points;
    }
    const double scale = columns / span;
    QList<QPointF> out;
    out.reserve(4 * static_cast<qsizetype>(columns) + 8);
    qsizetype i = 0;
    const qsizetype n = points.size();
    while (i < n) {
        const double c = std::floor((key(points[i].x()) - k0) * scale);
        // Out-of-range points (c < 0 or c >= columns) are kept one by one.
        qsizetype j = i + 1;
        if (c >= 0 && c < columns) {
            while (j < n && std::floor((key(points[j].x()) - k0) * scale) == c) {
                ++j;
            }
        }
        qsizetype lo = i, hi = i;
        for (qsizetype k = i + 1; k < j; ++k) {
            if (points[k].y() < points[lo].y()) {
                lo = k;
            }
            if (points[k].y() > points[hi].y()) {
                hi = k;
            }
        }
        // First, min and max in index order, last; each index once.
        qsizetype picks[4] = {i, std::min(lo, hi), std::max(lo, hi), j - 1};
        qsizetype previous = -1;
        for (const qsizetype k : picks) {
            if (k != previous) {
                out.append(points[k]);
                previous = k;
            }
        }
        i = j;
    }
    return out;
}

double niceStep(double span, int intervals) {
    const double raw = span / std::max(intervals, 1);
    if (!(raw > 0) || !std::isfinite(raw)) {
        return 1.0;
    }
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    const double r = raw / p;
    return p * (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10);
}

std::pair<double, double> niceRange(const std::vector<double>& y, double floor, double ceiling,
                                    double step) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const double v : y) {
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    if (!(lo <= hi)) {
        return {floor, floor + step};
    }
    lo = std::clamp(lo, floor, ceiling);
    hi = std::clamp(hi, lo, ceiling);
    const double pad = 0.05 * (hi - lo);
    lo = step * std::floor((lo - pad) / step);
    hi = step * std::ceil((hi + pad) / step);
    if (hi - lo < step) {
        hi = lo + step;
    }
    return {lo, hi};
}

PlotView::PlotView(const QString& title, const QString& valueTitle, FrequencyScale scale,
                   QWidget* parent)
    : QChartView(parent), m_scale(scale) {
    auto* chart = new QChart();
    chart->setTitle(title);
    QFont titleFont = chart->titleFont();
    titleFont.setBold(true);
    chart->setTitleFont(titleFont);
    chart->setAnimationOptions(QChart::NoAnimation);
    chart->legend()->setAlignment(Qt::AlignBottom);
    chart->setMargins(QMargins(4, 4, 4, 4));
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    chart->setBackgroundRoundness(0);
    if (scale == FrequencyScale::Log) {
        auto* x = new QLogValueAxis();
        x->setBase(10.0);
        x->setLabelFormat(QStringLiteral("%g"));
        x->setMinorTickCount(8);
        m_x = x;
    } else {
        auto* x = new QValueAxis();
        x->setLabelFormat(QStringLiteral("%g"));
        x->setTickType(QValueAxis::TicksDynamic);
        m_x = x;
    }
    m_x->setTitleText(tr("Frequency (Hz)"));
    chart->addAxis(m_x, Qt::AlignBottom);
    m_y = new QValueAxis();
    m_y->setTitleText(valueTitle);
    m_y->setLabelFormat(QStringLiteral("%g"));
    m_y->setTickType(QValueAxis::TicksDynamic);
    chart->addAxis(m_y, Qt::AlignLeft);
    setChart(chart);  // the view owns the chart
    connect(chart, &QChart::plotAreaChanged, this, [this](const QRectF& area) {
        const int c = static_cast<int>(std::ceil(area.width()));
        if (c != m_columns) {
            m_columns = c;
            emit columnsChanged();
        }
    });
    setRenderHint(QPainter::Antialiasing);
    setMinimumSize(280, 200);
}

QValueAxis* PlotView::addRightAxis(const QString& title) {
    if (!m_y2) {
        m_y2 = new QValueAxis();
        m_y2->setTitleText(title);
        m_y2->setLabelFormat(QStringLiteral("%g"));
        m_y2->setGridLineVisible(false);
        m_y2->setTickType(QValueAxis::TicksDynamic);
        chart()->addAxis(m_y2, Qt::AlignRight);
    }
    return m_y2;
}

QValueAxis* PlotView::valueAxis(Side side) const {
    return side == Side::Right ? m_y2 : m_y;
}

QLineSeries* PlotView::addSeries(const QString& name, const QColor& color, Qt::PenStyle style,
                                 Side side) {
    auto* s = new QLineSeries();
    s->setName(name);
    QPen pen(color);
    // Width 1: the raster engine's fast cosmetic stroker. Wider pens go through QStroker and
    // cost about 8 ms per frame for the design window's ~10 curves (bench-ui).
    pen.setWidthF(1.0);
    pen.setStyle(style);
    s->setPen(pen);
    chart()->addSeries(s);  // the chart owns the series
    s->attachAxis(m_x);
    s->attachAxis(side == Side::Right && m_y2 ? m_y2 : m_y);
    return s;
}

QAreaSeries* PlotView::addArea(const QString& name, const QColor& fill) {
    auto* area = new QAreaSeries();
    // The boundary series belong to the area; it does not take ownership itself.
    area->setUpperSeries(new QLineSeries(area));
    area->setLowerSeries(new QLineSeries(area));
    area->setName(name);
    QColor c = fill;
    c.setAlphaF(0.35f);
    area->setBrush(c);
    area->setPen(Qt::NoPen);
    chart()->addSeries(area);
    area->attachAxis(m_x);
    area->attachAxis(m_y);
    return area;
}

void PlotView::setAreaToBase(QAreaSeries* area, const QList<QPointF>& points, double base,
                             bool above) {
    QList<QPointF> edge = points;
    for (QPointF& p : edge) {
        p.setY(above ? std::max(p.y(), base) : std::min(p.y(), base));
    }
    QList<QPointF> line;
    if (!points.isEmpty()) {
        line = {QPointF(points.constFirst().x(), base), QPointF(points.constLast().x(), base)};
    }
    // The area is the polygon of one boundary followed by the other reversed.
    (above ? area->upperSeries() : area->lowerSeries())->replace(edge);
    (above ? area->lowerSeries() : area->upperSeries())->replace(line);
}

void PlotView::setFrequencyRange(double loHz, double hiHz) {
    if (m_scale == FrequencyScale::Log) {
        loHz = std::max(loHz, 1e-12);
        // An exact power of ten as the minimum loses its tick label (Qt Charts 6.4).
        const double e = std::log10(loHz);
        if (std::abs(e - std::round(e)) < 1e-9) {
            loHz *= 0.999;
        }
        hiHz = std::max(hiHz, loHz * 10.0);
    } else {
        hiHz = std::max(hiHz, loHz + 1e-9);
        auto* x = static_cast<QValueAxis*>(m_x);
        x->setTickAnchor(0.0);
        x->setTickInterval(niceStep(hiHz - loHz, 6));
    }
    if (m_xLo != loHz || m_xHi != hiHz) {
        m_xLo = loHz;
        m_xHi = hiHz;
        m_x->setRange(loHz, hiHz);
    }
}

void PlotView::setValueRange(double lo, double hi, Side side) {
    QValueAxis* a = valueAxis(side);
    if (a && (a->min() != lo || a->max() != hi)) {
        a->setTickAnchor(0.0);
        a->setTickInterval(niceStep(hi - lo, 5));
        a->setRange(lo, hi);
    }
}

QList<QPointF> PlotView::setData(QLineSeries* series, const std::vector<double>& x,
                                 const std::vector<double>& y, double lo, double hi) {
    // Before the first layout the plot area is empty: assume a wide plot.
    const int columns = m_columns > 1 ? std::max(m_columns, 100) : 2000;
    QList<QPointF> pts = decimateColumns(clampedPoints(x, y, lo, hi), m_xLo, m_xHi, columns,
                                         m_scale == FrequencyScale::Log);
    series->replace(pts);
    return pts;
}

}  // namespace waterbed::ui
