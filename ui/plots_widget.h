#pragma once
/// @file
/// The live plots of the design window: Q (magnitude and phase), sensitivity, waterbed (with the
/// Bode-integral readouts) and robust stability on the "Responses" tab, and the waterbed
/// trade-off of issue 16 sec. 3 (ui/tradeoff_view.h) on the "Trade-off" tab. Reads a
/// DesignDocument; the series set is created once and only its points are replaced on every
/// change.

#include <QWidget>
#include <optional>

#include "core/responses.h"
#include "ui/curve_id.h"

class QAreaSeries;
class QCheckBox;
class QLabel;
class QLineSeries;
class QScatterSeries;
class QTabWidget;

namespace waterbed::ui {

class DesignDocument;
class PlotView;
class TradeoffView;

class PlotsWidget : public QWidget {
    Q_OBJECT
public:
    explicit PlotsWidget(DesignDocument* doc, QWidget* parent = nullptr);

    /// Redraws every plot from the document's current responses. While the widget is hidden
    /// (another tab is shown) it only notes that the plots are stale; showing it redraws.
    void refresh();
    /// The quantized curves (issue 17); `unit` is the waterbed plot's (ln or dB) factor.
    void refreshImplementation(double unit);
    /// Rewrites the waterbed readouts and the worst-margin marker from the document's metrics
    /// and loop analysis.
    void refreshReadout();

    /// A/B compare: the current responses become "B", drawn dashed on every plot until cleared.
    void takeSnapshot();
    void clearSnapshot();
    bool hasSnapshot() const { return m_snapshot.has_value(); }

    /// The waterbed plot in ln (the Bode integral's unit, default) or dB.
    void setWaterbedDb(bool db);
    bool waterbedDb() const { return m_waterbedDb; }

    /// Emphasizes the curves of `curve` (ui/curve_id.h; BlockDiagram emits them);
    /// CurveId::None returns every curve to normal.
    void highlight(CurveId curve);

    /// The four response plots (not the trade-off's).
    QList<PlotView*> plots() const;
    TradeoffView* tradeoff() const { return m_tradeoff; }
    /// Shows the Responses (false) or the Trade-off tab (true).
    void showTradeoff(bool on);
    void fitAll();
    void setPresentation(bool on);

signals:
    void waterbedDbChanged(bool db);

protected:
    void showEvent(QShowEvent* event) override;
    void changeEvent(QEvent* event) override;

private:
    void createPlots();
    /// The waterbed plot with its readout and the dB switch under it.
    QWidget* buildWaterbed();
    void scheduleRefresh();
    void updateReadoutHeight();
    QList<QLineSeries*> curvesOf(CurveId curve) const;

    DesignDocument* m_doc;
    bool m_refreshPending = false;
    bool m_stale = false;
    bool m_waterbedDb = false;
    bool m_presentation = false;
    CurveId m_highlight = CurveId::None;
    std::optional<Responses> m_snapshot;
    QLineSeries* m_bQMag;
    QLineSeries* m_bS;
    QLineSeries* m_bOm;
    QLineSeries* m_bLnOm;
    QLineSeries* m_bRQ;
    // The quantized design's curves (issue 17), shown when the project has an implementation.
    QLineSeries* m_implQ;
    QLineSeries* m_implOm;
    QLineSeries* m_implS;
    QLineSeries* m_implLnOm;
    QScatterSeries* m_worst;
    QCheckBox* m_dbBox;
    PlotView* m_qPlot;
    PlotView* m_sPlot;
    PlotView* m_wPlot;
    PlotView* m_rPlot;
    QLineSeries* m_qMag;
    QLineSeries* m_qPhase;
    QLineSeries* m_s0;
    QLineSeries* m_s;
    QLineSeries* m_om;
    QLineSeries* m_lnOm;
    QLineSeries* m_zero;
    QAreaSeries* m_attenuation;
    QAreaSeries* m_amplification;
    QLineSeries* m_rQ;
    QLineSeries* m_rBound;
    QLabel* m_readout;
    QTabWidget* m_tabs;
    QWidget* m_responses;
    TradeoffView* m_tradeoff;
};

}  // namespace waterbed::ui
