#pragma once
/// @file
/// Internal to ui/plot_helper.cpp (PlotView::saveImage): the hand clipping of every series to the
/// plot area while an SVG is written, since Qt 6.4's QSvgGenerator ignores the painter's clip
/// (issue 12 item 3). A file of its own so that plot_helper.cpp stays a size a reader can hold.

#include <QAbstractAxis>
#include <QAreaSeries>
#include <QChart>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPointF>
#include <QRectF>
#include <QScatterSeries>
#include <QValueAxis>
#include <QXYSeries>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

namespace waterbed::ui::svg_clip {

/// The part [t0, t1] of the segment a..b inside `r` (Liang-Barsky); false if none.
inline bool clipSegment(const QPointF& a, const QPointF& b, const QRectF& r, double* t0,
                        double* t1) {
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    double lo = 0.0;
    double hi = 1.0;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {a.x() - r.left(), r.right() - a.x(), a.y() - r.top(), r.bottom() - a.y()};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0) {
                return false;
            }
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0.0) {
            lo = std::max(lo, t);
        } else {
            hi = std::min(hi, t);
        }
        if (lo > hi) {
            return false;
        }
    }
    *t0 = lo;
    *t1 = hi;
    return true;
}

/// Qt 6.4's QSvgGenerator ignores the painter's clip (issue 12 item 3: curves ran through the
/// axis labels and the legend), so for the time of an SVG export every series is clipped to the
/// plot area by hand: a line becomes its visible pieces (the first replaces its points, the
/// others are extra series without legend markers), an area is clamped to the plot area with
/// the crossing points inserted, scatter points outside are left out. All of it is undone when
/// this object goes.
class ClipSeriesToPlotArea {
public:
    explicit ClipSeriesToPlotArea(QChart* chart) : m_chart(chart) {
        const QRectF area = chart->plotArea();
        saveAxes();
        const QList<QAbstractSeries*> all = chart->series();
        for (QAbstractSeries* s : all) {
            if (!s->isVisible() || s->attachedAxes().isEmpty()) {
                continue;
            }
            if (auto* area_ = qobject_cast<QAreaSeries*>(s)) {
                clampLine(area_->upperSeries(), area_, area);
                if (area_->lowerSeries()) {
                    clampLine(area_->lowerSeries(), area_, area);
                }
            } else if (auto* scatter = qobject_cast<QScatterSeries*>(s)) {
                QList<QPointF> inside;
                const QList<QPointF> pts = scatter->points();
                for (const QPointF& v : pts) {
                    if (area.contains(chart->mapToPosition(v, scatter))) {
                        inside << v;
                    }
                }
                if (inside.size() != pts.size()) {
                    m_saved.push_back({scatter, pts});
                    scatter->replace(inside);
                }
            } else if (auto* line = qobject_cast<QLineSeries*>(s)) {
                splitLine(line, area);
            }
        }
        restoreAxes();
    }
    ~ClipSeriesToPlotArea() {
        for (QAbstractSeries* s : m_added) {
            m_chart->removeSeries(s);
            delete s;
        }
        for (auto& [series, points] : m_saved) {
            series->replace(points);
        }
        restoreAxes();
    }
    ClipSeriesToPlotArea(const ClipSeriesToPlotArea&) = delete;
    ClipSeriesToPlotArea& operator=(const ClipSeriesToPlotArea&) = delete;

private:
    void saveAxes() {
        for (QAbstractAxis* a : m_chart->axes()) {
            if (auto* v = qobject_cast<QValueAxis*>(a)) {
                m_ranges.push_back({a, v->min(), v->max()});
            } else if (auto* l = qobject_cast<QLogValueAxis*>(a)) {
                m_ranges.push_back({a, l->min(), l->max()});
            }
        }
    }
    void restoreAxes() {
        for (const auto& [axis, lo, hi] : m_ranges) {
            axis->setRange(lo, hi);
        }
    }

    void splitLine(QLineSeries* line, const QRectF& r) {
        const QList<QPointF> values = line->points();
        QList<QPointF> px;
        px.reserve(values.size());
        bool allInside = true;
        for (const QPointF& v : values) {
            px << m_chart->mapToPosition(v, line);
            allInside = allInside && r.contains(px.back());
        }
        if (allInside) {
            return;
        }
        QList<QList<QPointF>> pieces;
        QList<QPointF> cur;
        const auto close = [&] {
            if (cur.size() >= 2) {
                pieces << cur;
            }
            cur.clear();
        };
        for (qsizetype i = 0; i + 1 < px.size(); ++i) {
            double t0 = 0;
            double t1 = 0;
            if (!std::isfinite(px[i].x()) || !std::isfinite(px[i].y()) ||
                !std::isfinite(px[i + 1].x()) || !std::isfinite(px[i + 1].y()) ||
                !clipSegment(px[i], px[i + 1], r, &t0, &t1)) {
                close();
                continue;
            }
            const QPointF d = px[i + 1] - px[i];
            if (t0 > 0.0 || cur.isEmpty()) {
                close();
                cur << (t0 > 0.0 ? m_chart->mapToValue(px[i] + t0 * d, line) : values[i]);
            }
            if (t1 < 1.0) {
                cur << m_chart->mapToValue(px[i] + t1 * d, line);
                close();
            } else {
                cur << values[i + 1];
            }
        }
        close();
        m_saved.push_back({line, values});
        line->replace(pieces.isEmpty() ? QList<QPointF>() : pieces.front());
        for (qsizetype k = 1; k < pieces.size(); ++k) {
            auto* extra = new QLineSeries();
            extra->setPen(line->pen());
            extra->replace(pieces[k]);
            m_chart->addSeries(extra);
            for (QAbstractAxis* a : line->attachedAxes()) {
                extra->attachAxis(a);
            }
            for (QLegendMarker* m : m_chart->legend()->markers(extra)) {
                m->setVisible(false);
            }
            m_added << extra;
        }
    }

    /// The points of `line` (a boundary of `owner`) clamped into `r`, with the points where it
    /// crosses the edges of `r` inserted, so that the clamped curve is exact.
    void clampLine(QLineSeries* line, QAbstractSeries* owner, const QRectF& r) {
        const QList<QPointF> values = line->points();
        QList<QPointF> px;
        bool allInside = true;
        for (const QPointF& v : values) {
            px << m_chart->mapToPosition(v, owner);
            allInside = allInside && r.contains(px.back());
        }
        if (allInside) {
            return;
        }
        const auto clamp = [&r](QPointF p) {
            return QPointF(std::clamp(p.x(), r.left(), r.right()),
                           std::clamp(p.y(), r.top(), r.bottom()));
        };
        QList<QPointF> out;
        for (qsizetype i = 0; i < px.size(); ++i) {
            out << m_chart->mapToValue(clamp(px[i]), owner);
            if (i + 1 == px.size()) {
                break;
            }
            const QPointF a = px[i];
            const QPointF d = px[i + 1] - a;
            std::vector<double> ts;
            const double edges[4][2] = {
                {a.x(), r.left()}, {a.x(), r.right()}, {a.y(), r.top()}, {a.y(), r.bottom()}};
            const double deltas[4] = {d.x(), d.x(), d.y(), d.y()};
            for (int e = 0; e < 4; ++e) {
                if (deltas[e] != 0.0) {
                    const double t = (edges[e][1] - edges[e][0]) / deltas[e];
                    if (t > 0.0 && t < 1.0) {
                        ts.push_back(t);
                    }
                }
            }
            std::sort(ts.begin(), ts.end());
            for (const double t : ts) {
                out << m_chart->mapToValue(clamp(a + t * d), owner);
            }
        }
        m_saved.push_back({line, values});
        line->replace(out);
    }

    QChart* m_chart;
    std::vector<std::pair<QXYSeries*, QList<QPointF>>> m_saved;
    QList<QAbstractSeries*> m_added;
    std::vector<std::tuple<QAbstractAxis*, double, double>> m_ranges;
};

}  // namespace waterbed::ui::svg_clip
