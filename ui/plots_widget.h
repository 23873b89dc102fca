#pragma once
/// @file
/// The live plots of the design window: Q (magnitude and phase), sensitivity, waterbed (with the
/// Bode-integral readouts) and robust stability. Reads a DesignDocument; the series set is created
/// once and only its points are replaced on every change.

#include <QWidget>

class QAreaSeries;
class QLabel;
class QLineSeries;

namespace waterbed::ui {

class DesignDocument;
class PlotView;

class PlotsWidget : public QWidget {
    Q_OBJECT
public:
    explicit PlotsWidget(DesignDocument* doc, QWidget* parent = nullptr);

    /// Redraws every plot from the document's current responses.
    void refresh();
    /// Rewrites the waterbed readouts from the document's metrics.
    void refreshReadout();

private:
    void scheduleRefresh();

    DesignDocument* m_doc;
    bool m_refreshPending = false;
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
};

}  // namespace waterbed::ui
