#pragma once
/// @file
/// The trade-off view of issue 16 sec. 3: for the current bands, peak |1 - z^-m Q| against the
/// attenuation over the required widths (or the -3 dB width without band requirements) as alpha
/// sweeps, one curve per design family (core/tradeoff.h), the current design a star on them, and
/// the specification (the attenuation demand and the amplification cap) as the region that meets
/// it. Clicking a point of a curve applies that design, alpha and family, as one undo step.
///
/// The sweep (0.06 s at the wafer-stage preset, 0.4 s at 10 bands with requirements, 1 s
/// without: bench/tune_bench) runs on a worker thread, only while the view is shown, 200 ms
/// after the last change of anything but alpha (a band drag sweeps once, when it pauses); the
/// last curves stay until the new ones are in. An alpha change only moves the star.

#include <QPointF>
#include <QThreadPool>
#include <QWidget>
#include <optional>
#include <utility>

#include "core/requirements.h"
#include "core/tradeoff.h"
#include "ui/edit_result.h"

class QAreaSeries;
class QLabel;
class QLineSeries;
class QScatterSeries;
class QTimer;

namespace waterbed::ui {

class DesignDocument;
class PlotView;

class TradeoffView : public QWidget {
    Q_OBJECT
public:
    explicit TradeoffView(DesignDocument* doc, QWidget* parent = nullptr);
    /// Waits for a sweep in progress (it holds copies only).
    ~TradeoffView() override;

    PlotView* plot() const { return m_plot; }
    /// The curves drawn (the last finished sweep) and the current design's point.
    const Tradeoff& tradeoff() const { return m_tradeoff; }
    /// The line of curve `i` (hidden when the sweep has fewer families).
    QLineSeries* curveSeries(int i) const { return m_curves.at(i); }
    QScatterSeries* currentMarker() const { return m_current; }
    QScatterSeries* specificationMarker() const { return m_specPoint; }
    QAreaSeries* specificationRegion() const { return m_specRegion; }
    /// True while a sweep or a star update is outstanding (waiting for the debounce or running).
    bool pending() const;
    /// Blocks until the curves and the star describe the document (tests, render).
    void waitForSweep();
    /// The text under the plot: what the families keep, the defaults, the sweep time.
    QString caption() const;

    /// The curve point nearest to widget pixel `at` of the plot within 12 pixels:
    /// (curve, point), or nullopt.
    std::optional<std::pair<int, int>> pointAt(QPointF at) const;
    /// Applies point `point` of curve `curve`: the current project with that family's method,
    /// eta and g and that alpha, one undo step. Refused while the curves are being updated.
    EditResult applyPoint(int curve, int point);

    /// The legend entry of a family ("with eta = 0.5 (default: eta is off)").
    static QString familyLabel(const TradeoffFamily& f);
    /// The x-axis title of `axis`.
    static QString axisTitle(TradeoffAxis axis);

signals:
    /// New curves or a moved star are drawn.
    void updated();

protected:
    void showEvent(QShowEvent* event) override;

private:
    struct Inputs {
        DesignSpec spec;  // alpha 0: the curves do not depend on it
        Requirements requirements;
        friend bool operator==(const Inputs&, const Inputs&) = default;
    };
    Inputs currentInputs() const;
    void documentChanged();
    void startSweep();
    void startMarker();
    void finishSweep(quint64 run, Tradeoff t, const Inputs& inputs, double ms);
    void finishMarker(quint64 run, const TradeoffPoint& p);
    void draw();
    void drawMarker();
    void updateCaption();
    QString hover(QPointF at) const;

    DesignDocument* m_doc;
    PlotView* m_plot;
    QLabel* m_caption;
    QList<QLineSeries*> m_curves;
    QScatterSeries* m_current;
    QScatterSeries* m_specPoint;
    QAreaSeries* m_specRegion;
    QTimer* m_debounce;
    Tradeoff m_tradeoff;
    std::optional<Inputs> m_drawn;  // the inputs of m_tradeoff
    bool m_stale = true;            // the document changed while hidden
    quint64 m_sweepRun = 0, m_sweepDone = 0;
    quint64 m_markerRun = 0, m_markerDone = 0;
    double m_lastSweepMs = 0;
    QThreadPool m_pool;  // one worker; destroyed (joined) before the members it uses
};

}  // namespace waterbed::ui
