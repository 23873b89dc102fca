#pragma once
/// @file
/// The one place for chart setup: a QChartView with a frequency axis (log or linear), a value
/// axis (and optionally a second one on the right), series created once and updated with
/// QXYSeries::replace, non-finite and out-of-range values clamped before they reach Qt Charts.

#include <QChartView>
#include <QColor>
#include <QHash>
#include <QList>
#include <QPointF>
#include <QSize>
#include <QString>
#include <functional>
#include <optional>
#include <vector>

#include "ui/curve_points.h"

class QAbstractAxis;
class QAbstractSeries;
class QContextMenuEvent;
class QMouseEvent;
class QWheelEvent;
class QResizeEvent;
class QAreaSeries;
class QLineSeries;
class QValueAxis;

namespace waterbed::ui {

/// The opaque colour a fraction t of the way from `from` to `to`.
QColor mixColors(const QColor& from, const QColor& to, double t);

/// A chart view with the interaction every plot of the window shares:
/// - hover: a crosshair and the frequency with each curve's value there (interpolated in the
///   full curve given to setData, not in the points drawn);
/// - wheel: zoom the frequency axis around the cursor (Shift: the value axes, Ctrl: both);
///   left-drag pans; double-click or "Fit" returns to the automatic ranges;
/// - context menu: Fit, Save image as PNG / SVG, Copy image.
/// While the user's zoom is active, setFrequencyRange / setValueRange only record the automatic
/// ranges that Fit returns to.
class PlotView : public QChartView {
    Q_OBJECT
public:
    enum class FrequencyScale { Log, Linear };
    enum class Side { Left, Right };

    PlotView(const QString& title, const QString& valueTitle, FrequencyScale scale,
             QWidget* parent = nullptr);

    /// Adds the right value axis (once, at setup).
    QValueAxis* addRightAxis(const QString& title);
    /// Adds a series at setup; never during interaction (the series set stays fixed).
    QLineSeries* addSeries(const QString& name, const QColor& color,
                           Qt::PenStyle style = Qt::SolidLine, Side side = Side::Left);

    /// Adds a filled area between two curves at setup (drawn below series added later).
    QAreaSeries* addArea(const QString& name, const QColor& fill);
    /// An area series added by hand (a requirement mask) fills with `fill` (its alpha is the
    /// opacity) and, like addArea's, opaque pre-mixed while drafting.
    void trackArea(QAreaSeries* area, const QColor& fill);

    /// Frequency range in Hz; with the log scale lo > 0 is required (clamped to a tiny positive
    /// value otherwise) and exact powers of ten are widened slightly so their tick is drawn.
    void setFrequencyRange(double loHz, double hiHz);
    void setValueRange(double lo, double hi, Side side = Side::Left);
    /// Replaces the series' points with clamp(y, lo, hi) (clampedPoints), decimated to the
    /// view's pixel columns (decimateColumns) over the current frequency range and simplified
    /// to within a quarter pixel (simplifyCurve) on the series' value axis; call
    /// setFrequencyRange and setValueRange first. Pass the limits of the quantity (e.g. the core's
    /// dB limits), not the axis range: the chart clips to its axes. Returns the points given to the
    /// series.
    QList<QPointF> setData(QLineSeries* series, const std::vector<double>& x,
                           const std::vector<double>& y, double lo, double hi);

    /// Fills between `points` and the horizontal line y = base: the area gets the points with
    /// y replaced by max(y, base) (above = true) or min(y, base), and a two-point base line.
    static void setAreaToBase(QAreaSeries* area, const QList<QPointF>& points, double base,
                              bool above);

    QAbstractAxis* frequencyAxis() const { return m_x; }
    QValueAxis* valueAxis(Side side = Side::Left) const;
    /// Pixel columns of the plot area used for decimation (0 before the first layout).
    int columns() const { return m_areaSize.width(); }

    bool isZoomed() const { return m_zoomed; }
    /// Back to the automatic ranges.
    void fit();
    /// Zooms by `factor` (< 1 zooms in) around the widget pixel `at`, along `orientations`
    /// (Horizontal: the frequency axis; Vertical: the value axes).
    void zoom(double factor, QPointF at, Qt::Orientations orientations);
    /// Shifts the view by a widget-pixel distance (as a drag by `delta` does).
    void pan(QPointF delta);
    /// The hover readout at widget pixel `at` (empty outside the plot area).
    QString hoverText(QPointF at) const;
    /// A plot whose x axis is not a frequency (the trade-off view) says what is under the cursor
    /// itself: `text` gets the widget pixel and returns the readout (empty: none). The
    /// crosshair and the box stay the plot's.
    void setHoverFormatter(std::function<QString(QPointF)> text);

    /// Writes the chart as PNG or SVG (by the suffix of `path`), atomically.
    /// Returns false with a message in `error` if the suffix is neither or writing fails.
    bool saveImage(const QString& path, QString* error = nullptr);

    /// Draft rendering while a drag or slider sweep is under way: no antialiasing, and filled
    /// areas opaque (pre-mixed with the background) instead of translucent. Both are expensive
    /// in the raster engine (bench-ui); the frame after the gesture is drawn in full quality.
    void setDraft(bool on);
    bool draft() const { return m_draft; }

    /// Presentation mode: larger fonts and wider lines for a projector.
    void setPresentation(bool on);
    bool presentation() const { return m_presentation; }

    /// The size at which no axis title, tick label or legend entry is elided (chart_min_size.h).
    QSize minimumSizeHint() const override;
    /// Series added by hand (not by addSeries / addArea): their legend entries count for the
    /// minimum size, also when they are renamed or shown.
    void watchName(QAbstractSeries* series);

signals:
    /// The plot area changed size or the user zoomed: data set with setData should be set again
    /// (decimation and simplification follow the visible ranges and the plot area in pixels).
    void columnsChanged();
    /// A left click that did not pan (press and release within 3 pixels), at widget pixel `at`.
    void clicked(QPointF at);

protected:
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void changeEvent(QEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void drawForeground(QPainter* painter, const QRectF& rect) override;

private:
    void applyMinimumSize();
    void applyRanges();
    void applyPalette();
    void applyStyle();
    double toKey(double hz) const;
    /// Data to pixels on the plot area for a series on `axis` (nullopt before the first layout).
    std::optional<PixelMap> pixelMap(const QValueAxis* axis) const;
    double fromKey(double key) const;

    struct Area {
        QAreaSeries* series;
        QColor fill;  ///< opaque
        double opacity = 0.35;
    };
    void applyAreaBrush(const Area& a);
    QList<Area> m_areas;
    QHash<const QLineSeries*, QList<QPointF>> m_fullData;  // setData's curves, for the readout

    struct Range {
        double lo = 0, hi = 1;
    };
    Range m_autoX, m_autoY, m_autoY2;
    bool m_zoomed = false;
    bool m_presentation = false;
    bool m_draft = false;
    bool m_panning = false;
    QPointF m_lastPan;
    QPointF m_pressAt;
    std::function<QString(QPointF)> m_hoverFormatter;
    QPointF m_hover{-1, -1};

private:
    FrequencyScale m_scale;
    QAbstractAxis* m_x = nullptr;
    QValueAxis* m_y = nullptr;
    QValueAxis* m_y2 = nullptr;
    double m_xLo = 0, m_xHi = 0;
    QSize m_areaSize;  // the plot area in whole pixels (empty before the first layout)
};

}  // namespace waterbed::ui
