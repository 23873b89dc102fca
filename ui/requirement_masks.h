#pragma once
/// @file
/// The requirements of issue 16 drawn on the sensitivity plot the way Control System Designer
/// draws bounds: each band requirement forbids the region above -A dB over [hz - W/2, hz + W/2]
/// (for |1 - z^-m Q| or |S|), the amplification cap the region above X dB over its range, the
/// peak-|S| cap the region above Y dB; shaded grey with a grey outline (a 4 Hz band is a pixel or
/// two wide on the log axis), and a violated requirement is filled red between its limit and
/// the curve, outlined in red (one area per violated requirement, made as needed).
/// RobustMask draws the robust-margin requirement the same way on the Robust stability plot.

#include <QColor>
#include <QList>
#include <QObject>
#include <QPointF>

class QAreaSeries;

namespace waterbed::ui {

class DesignDocument;
class PlotView;

/// One forbidden region: the response must stay at or below `limitDb` over [loHz, hiHz].
struct MaskSegment {
    double loHz = 0, hiHz = 0, limitDb = 0;
    bool onS = false;  ///< |S| with the DOB; else |1 - z^-m Q|
};

class RequirementMasks : public QObject {
    Q_OBJECT
public:
    /// Adds the areas to `plot` (which must outlive this) and follows `doc`. `unit` scales dB to
    /// the plot's values (ln 10 / 20 for the waterbed plot in ln); `withS`: also the
    /// requirements on |S| (the waterbed plot shows only |1 - z^-m Q|).
    RequirementMasks(PlotView* plot, DesignDocument* doc, QObject* parent = nullptr,
                     double unit = 1.0, bool withS = true);
    /// The waterbed plot switched between ln and dB.
    void setUnit(double unit);
    PlotView* plot() const { return m_plot; }

    /// Redraws from the document's requirements and responses.
    void refresh();

    QAreaSeries* forbidden() const { return m_forbidden; }

    /// The segments of the document's requirements (bands clipped to the plotted range).
    static QList<MaskSegment> segments(const DesignDocument& doc, bool withS);
    /// The greatest height of the red areas in the plot's unit: > 0 where a curve enters a
    /// forbidden region.
    double violatedHeightDb() const;

private:
    PlotView* m_plot;
    DesignDocument* m_doc;
    QAreaSeries* m_forbidden;
    double m_unit;
    bool m_withS;
    QList<QAreaSeries*> m_violated;  // the first violatedCount() are in use
};

/// The requirement "robust-stability margin at least r" (core/requirements.h: max |Q| / bound
/// <= 1 - r) on the Robust stability plot: forbidden above the bound lowered by
/// -20 log10(1 - r) dB, shaded grey, and every stretch where |Q| enters it filled red between
/// the limit and |Q| (one area per contiguous stretch, so a met stretch draws no red outline).
class RobustMask : public QObject {
    Q_OBJECT
public:
    RobustMask(PlotView* plot, DesignDocument* doc, QObject* parent = nullptr);
    void refresh();
    QAreaSeries* forbidden() const { return m_forbidden; }
    /// The greatest height (dB) of the red areas: > 0 where |Q| enters the forbidden region.
    double violatedHeightDb() const;
    /// The red areas in use.
    int violatedCount() const { return m_used; }

private:
    PlotView* m_plot;
    DesignDocument* m_doc;
    QAreaSeries* m_forbidden;
    QList<QAreaSeries*> m_violated;
    int m_used = 0;
};

}  // namespace waterbed::ui
