#include "ui/requirement_masks.h"

#include <QAreaSeries>
#include <QBrush>
#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPen>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/decibel.h"
#include "ui/design_document.h"
#include "ui/plot_helper.h"

namespace waterbed::ui {

namespace {

/// The top of every forbidden region: the core's dB ceiling (the chart clips to its axes).
constexpr double kTop = -waterbed::kDbFloor;

/// Linear interpolation of `db` over `hz` at x (clamped to the ends).
double curveAt(const std::vector<double>& hz, const std::vector<double>& db, double x) {
    const auto it = std::lower_bound(hz.begin(), hz.end(), x);
    if (it == hz.begin()) {
        return db.front();
    }
    if (it == hz.end()) {
        return db.back();
    }
    const auto i = static_cast<std::size_t>(it - hz.begin());
    const double t = (x - hz[i - 1]) / (hz[i] - hz[i - 1]);
    return db[i - 1] + t * (db[i] - db[i - 1]);
}

QAreaSeries* maskArea(PlotView* plot, const QString& name, const QColor& fill,
                      const QColor& outline, double width) {
    auto* area = new QAreaSeries();
    area->setUpperSeries(new QLineSeries(area));
    area->setLowerSeries(new QLineSeries(area));
    area->setName(name);
    area->setPen(QPen(outline, width));
    plot->trackArea(area, fill);  // drafted like the plot's own areas during a drag
    plot->chart()->addSeries(area);
    area->attachAxis(plot->frequencyAxis());
    area->attachAxis(plot->valueAxis());
    // The curves' legend stays as it was: the regions explain themselves (tool tip of the plot).
    for (QLegendMarker* m : plot->chart()->legend()->markers(area)) {
        m->setVisible(false);
    }
    return area;
}

const QColor kRed(214, 39, 40);

}  // namespace

RequirementMasks::RequirementMasks(PlotView* plot, DesignDocument* doc, QObject* parent,
                                   double unit, bool withS)
    : QObject(parent),
      m_plot(plot),
      m_doc(doc),
      m_forbidden(maskArea(plot, tr("requirement (forbidden)"), QColor(127, 127, 127, 60),
                           QColor(127, 127, 127), 1.0)),
      m_unit(unit),
      m_withS(withS) {
    connect(doc, &DesignDocument::requirementsChanged, this, &RequirementMasks::refresh);
    refresh();
}

void RequirementMasks::setUnit(double unit) {
    m_unit = unit;
    refresh();
}

QList<MaskSegment> RequirementMasks::segments(const DesignDocument& doc, bool withS) {
    const Requirements& req = doc.project().requirements;
    const std::vector<double>& hz = doc.responses().hz;
    QList<MaskSegment> out;
    if (hz.empty()) {
        return out;
    }
    const double lo = hz.front(), hi = hz.back();
    for (const BandRequirement& b : req.bands) {
        out.append({std::max(b.hz - b.widthHz / 2, lo), std::min(b.hz + b.widthHz / 2, hi),
                    -b.attenuationDb, b.response == RequirementResponse::S});
    }
    if (req.maxAmplificationDb) {
        out.append({std::max(req.amplificationLoHz.value_or(lo), lo),
                    std::min(req.amplificationHiHz.value_or(hi), hi), *req.maxAmplificationDb,
                    false});
    }
    if (req.maxSensitivityDb && withS) {
        out.append({lo, hi, *req.maxSensitivityDb, true});
    }
    out.erase(std::remove_if(out.begin(), out.end(),
                             [withS](const MaskSegment& s) {
                                 return !(s.hiHz > s.loHz) || (s.onS && !withS);
                             }),
              out.end());
    return out;
}

void RequirementMasks::refresh() {
    const QList<MaskSegment> segs = segments(*m_doc, m_withS);
    const double u = m_unit;
    // Forbidden: above the lowest limit that covers each stretch between breakpoints.
    std::vector<double> cuts;
    for (const MaskSegment& s : segs) {
        cuts.push_back(s.loHz);
        cuts.push_back(s.hiHz);
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    QList<QPointF> top, bottom;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double a = cuts[i], b = cuts[i + 1], mid = (a + b) / 2;
        double limit = kTop;
        for (const MaskSegment& s : segs) {
            if (s.loHz <= mid && mid <= s.hiHz) {
                limit = std::min(limit, s.limitDb);
            }
        }
        top << QPointF(a, kTop * u) << QPointF(b, kTop * u);
        bottom << QPointF(a, limit * u) << QPointF(b, limit * u);
    }
    m_forbidden->upperSeries()->replace(top);
    m_forbidden->lowerSeries()->replace(bottom);

    m_forbidden->setVisible(!segs.isEmpty());

    // Violated: between the limit and the curve over the requirement's interval, one area per
    // violated requirement (a met one draws nothing).
    const Responses& r = m_doc->responses();
    int used = 0;
    for (const MaskSegment& s : segs) {
        const std::vector<double>& db = s.onS ? r.sDb : r.omDb;
        QList<QPointF> up, low;
        bool violated = false;
        const auto add = [&](double x) {
            const double y = curveAt(r.hz, db, x);
            violated = violated || y > s.limitDb;
            up << QPointF(x, std::max(y, s.limitDb) * u);
            low << QPointF(x, s.limitDb * u);
        };
        add(s.loHz);
        for (auto it = std::upper_bound(r.hz.begin(), r.hz.end(), s.loHz);
             it != r.hz.end() && *it < s.hiHz; ++it) {
            add(*it);
        }
        add(s.hiHz);
        if (!violated) {
            continue;
        }
        if (used == m_violated.size()) {
            m_violated.append(maskArea(m_plot, tr("requirement violated"),
                                       QColor(kRed.red(), kRed.green(), kRed.blue(), 150), kRed,
                                       1.5));
        }
        QAreaSeries* area = m_violated[used++];
        area->upperSeries()->replace(up);
        area->lowerSeries()->replace(low);
        area->setVisible(true);
    }
    for (qsizetype i = used; i < m_violated.size(); ++i) {
        m_violated[i]->setVisible(false);
        m_violated[i]->upperSeries()->clear();
        m_violated[i]->lowerSeries()->clear();
    }
}

double RequirementMasks::violatedHeightDb() const {
    double h = 0;
    for (const QAreaSeries* area : m_violated) {
        const QList<QPointF> up = area->upperSeries()->points();
        const QList<QPointF> low = area->lowerSeries()->points();
        for (qsizetype i = 0; i < std::min(up.size(), low.size()); ++i) {
            h = std::max(h, up[i].y() - low[i].y());
        }
    }
    return h;
}

RobustMask::RobustMask(PlotView* plot, DesignDocument* doc, QObject* parent)
    : QObject(parent),
      m_plot(plot),
      m_doc(doc),
      m_forbidden(maskArea(plot, tr("requirement (forbidden)"), QColor(127, 127, 127, 60),
                           QColor(127, 127, 127), 1.0)) {
    connect(doc, &DesignDocument::requirementsChanged, this, &RobustMask::refresh);
    refresh();
}

void RobustMask::refresh() {
    const std::optional<double> r = m_doc->project().requirements.minRobustMargin;
    const Responses& resp = m_doc->responses();
    const std::vector<double>& hz = resp.hz;
    const bool on =
        r && !hz.empty() && resp.boundDb.size() == hz.size() && resp.qDb.size() == hz.size();
    m_used = 0;
    if (on) {
        // |Q| <= (1 - r) bound, in dB: qDb <= boundDb + 20 log10(1 - r); r < 1 (validated).
        const double offset = 20.0 * std::log10(1.0 - *r);
        std::vector<double> limit(hz.size()), excess(hz.size());
        QList<QPointF> top, bottom;
        for (std::size_t i = 0; i < hz.size(); ++i) {
            limit[i] = std::clamp(resp.boundDb[i] + offset, -kTop, kTop);
            excess[i] = std::clamp(resp.qDb[i], -kTop, kTop) - limit[i];
            top << QPointF(hz[i], kTop);
            bottom << QPointF(hz[i], limit[i]);
        }
        m_forbidden->upperSeries()->replace(top);
        m_forbidden->lowerSeries()->replace(bottom);
        // The contiguous stretches with excess > 0, their ends where the excess crosses zero.
        const auto crossing = [&](std::size_t a, std::size_t b) {
            const double t = excess[a] / (excess[a] - excess[b]);
            return std::pair{hz[a] + t * (hz[b] - hz[a]), limit[a] + t * (limit[b] - limit[a])};
        };
        std::size_t i = 0;
        while (i < hz.size()) {
            if (excess[i] <= 0) {
                ++i;
                continue;
            }
            QList<QPointF> up, low;
            if (i > 0) {
                const auto [x, y] = crossing(i - 1, i);
                up << QPointF(x, y);
                low << QPointF(x, y);
            }
            for (; i < hz.size() && excess[i] > 0; ++i) {
                up << QPointF(hz[i], limit[i] + excess[i]);
                low << QPointF(hz[i], limit[i]);
            }
            if (i < hz.size()) {
                const auto [x, y] = crossing(i - 1, i);
                up << QPointF(x, y);
                low << QPointF(x, y);
            }
            if (m_used == m_violated.size()) {
                m_violated.append(maskArea(m_plot, tr("requirement violated"),
                                           QColor(kRed.red(), kRed.green(), kRed.blue(), 150), kRed,
                                           1.5));
            }
            QAreaSeries* area = m_violated[m_used++];
            area->upperSeries()->replace(up);
            area->lowerSeries()->replace(low);
            area->setVisible(true);
        }
    } else {
        m_forbidden->upperSeries()->clear();
        m_forbidden->lowerSeries()->clear();
    }
    m_forbidden->setVisible(on);
    for (qsizetype k = m_used; k < m_violated.size(); ++k) {
        m_violated[k]->setVisible(false);
        m_violated[k]->upperSeries()->clear();
        m_violated[k]->lowerSeries()->clear();
    }
}

double RobustMask::violatedHeightDb() const {
    double h = 0;
    for (int k = 0; k < m_used; ++k) {
        const QList<QPointF> up = m_violated[k]->upperSeries()->points();
        const QList<QPointF> low = m_violated[k]->lowerSeries()->points();
        for (qsizetype i = 0; i < std::min(up.size(), low.size()); ++i) {
            h = std::max(h, up[i].y() - low[i].y());
        }
    }
    return h;
}

}  // namespace waterbed::ui
