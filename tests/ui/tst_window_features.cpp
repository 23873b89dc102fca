// The design window's features (issue 4) driven through the real MainWindow on the offscreen
// platform: slider sweeps as one undo step (beta, g, m, eta), the fixed-zero table, A/B snapshot,
// waterbed in dB, zoom/pan/fit and hover on the plots, image export, the worst-margin marker,
// redraw of visible plots only, presentation mode, files through the window, the loop diagram's
// highlight and the export dialog.

#include <QAction>
#include <QApplication>
#include <QAreaSeries>
#include <QChart>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLegend>
#include <QLineEdit>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QMenu>
#include <QMouseEvent>
#include <QPushButton>
#include <QScatterSeries>
#include <QSet>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSvgRenderer>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <QValueAxis>
#include <QWheelEvent>
#include <cmath>
#include <memory>

#include "core/presets.h"
#include "ui/block_diagram.h"
#include "ui/design_document.h"
#include "ui/design_panel.h"
#include "ui/export_dialog.h"
#include "ui/file_controller.h"
#include "ui/main_window.h"
#include "ui/plot_helper.h"
#include "ui/plots_widget.h"

using waterbed::ui::BlockDiagram;
using waterbed::ui::DesignDocument;
using waterbed::ui::DesignPanel;
using waterbed::ui::ExportDialog;
using waterbed::ui::MainWindow;
using waterbed::ui::PlotView;

namespace {

QLineSeries* seriesOf(const PlotView* view, const QString& name) {
    if (!view) {
        return nullptr;
    }
    for (QAbstractSeries* s : view->chart()->series()) {
        if (s->name() == name) {
            return qobject_cast<QLineSeries*>(s);
        }
    }
    return nullptr;
}

QList<QPointF> pointsOf(const PlotView* view, const QString& name) {
    const QLineSeries* s = seriesOf(view, name);
    return s ? s->points() : QList<QPointF>{};
}

/// Frequency axis range of a log or linear PlotView.
std::pair<double, double> xRange(const PlotView* view) {
    if (const auto* log = qobject_cast<const QLogValueAxis*>(view->frequencyAxis())) {
        return {log->min(), log->max()};
    }
    const auto* lin = qobject_cast<const QValueAxis*>(view->frequencyAxis());
    return {lin->min(), lin->max()};
}

/// The viewport pixel of chart scene point `p` (the plot area's coordinates).
QPoint viewportPoint(const PlotView* view, QPointF chartPoint) {
    return view->mapFromScene(view->chart()->mapToScene(chartPoint));
}

QPoint plotCentre(const PlotView* view) {
    return viewportPoint(view, view->chart()->plotArea().center());
}

/// The viewport pixel at frequency `hz` (log axis), vertically at the plot area's centre.
QPoint pixelAtHz(const PlotView* view, double hz) {
    const QRectF area = view->chart()->plotArea();
    const auto [lo, hi] = xRange(view);
    const double fx = (std::log10(hz) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    return viewportPoint(view, QPointF(area.left() + fx * area.width(), area.center().y()));
}

void sendMouse(QWidget* target, QEvent::Type type, QPoint pos, Qt::MouseButton button,
               Qt::MouseButtons buttons) {
    QMouseEvent e(type, QPointF(pos), QPointF(target->mapToGlobal(pos)), button, buttons,
                  Qt::NoModifier);
    QApplication::sendEvent(target, &e);
}

void sendWheel(QWidget* target, QPoint pos, int angle) {
    QWheelEvent e(QPointF(pos), QPointF(target->mapToGlobal(pos)), QPoint(), QPoint(0, angle),
                  Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(target, &e);
}

/// Linear interpolation of (x, y) at `at` (x ascending).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
    const auto it = std::lower_bound(x.begin(), x.end(), at);
    if (it == x.begin()) {
        return y.front();
    }
    if (it == x.end()) {
        return y.back();
    }
    const std::size_t i = static_cast<std::size_t>(it - x.begin());
    const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
    return y[i - 1] + t * (y[i] - y[i - 1]);
}

}  // namespace

class TestWindowFeatures : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void init();
    void cleanup();

    void betaGainDelaySweepsAreOneUndoStepEach();
    void etaOnOffAndSweep();
    void fixedZeroTable();
    void snapshotOverlaysEveryPlot();
    void waterbedInDb();
    void waterbedDbCheckboxAndActionAgree();
    void zoomPanFit();
    void hoverReadout();
    void saveImage();
    void worstMarginMarkerAndReadout();
    void hiddenPlotsRedrawWhenShown();
    void draftDuringAGestureOnly();
    void curvePensAreInLogicalPixels();
    void presentationMode();
    void presentationScalesPlotFontsOnce();
    void filesThroughTheWindow();
    void loopDiagramHighlightsCurve();
    void exportActionOpensDialog();

private:
    PlotView* plot(const char* name) const {
        return m_dut->findChild<PlotView*>(QLatin1String(name));
    }
    void settle() {
        QTRY_VERIFY(!m_doc->recomputePending());
        QCoreApplication::processEvents();
    }

    QTemporaryDir m_settingsDir;
    std::unique_ptr<QTemporaryDir> m_tmp;
    std::unique_ptr<DesignDocument> m_doc;
    std::unique_ptr<MainWindow> m_dut;
};

void TestWindowFeatures::initTestCase() {
    QVERIFY(m_settingsDir.isValid());
    QStandardPaths::setTestModeEnabled(true);
    // Recent files go to QSettings: keep them away from the user's.
    QCoreApplication::setOrganizationName(QStringLiteral("WaterbedTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_window_features"));
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, m_settingsDir.path());
}

void TestWindowFeatures::init() {
    m_tmp = std::make_unique<QTemporaryDir>();
    QVERIFY(m_tmp->isValid());
    m_doc = std::make_unique<DesignDocument>(waterbed::preset("wafer-stage"));
    m_dut = std::make_unique<MainWindow>(m_doc.get());
    m_dut->files()->setInteractive(false);
    m_dut->files()->setAutosaveInterval(0);
    m_dut->files()->setRecoveryDir(m_tmp->filePath(QStringLiteral("recovery")));
    m_dut->resize(1400, 900);
    m_dut->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_dut.get()));
    // Let the plots re-decimate to their laid-out widths.
    QTest::qWait(50);
    m_doc->waitForAnalysis();
    QCoreApplication::processEvents();
}

void TestWindowFeatures::cleanup() {
    m_dut.reset();
    m_doc.reset();
    m_tmp.reset();
}

// Issue 4: "a whole mouse drag or slider sweep is one undo step" for every slider.
void TestWindowFeatures::betaGainDelaySweepsAreOneUndoStepEach() {
    struct Case {
        const char* slider;
        QList<int> positions;
    };
    const double alpha = m_doc->project().design.alpha;
    const QList<Case> cases = {
        {"betaSlider", {100, 200, 300}},
        {"gainSlider", {900, 800, 700}},
        {"delaySlider", {3, 4, 5}},
    };
    for (const Case& c : cases) {
        auto* slider = m_dut->findChild<QSlider*>(QLatin1String(c.slider));
        QVERIFY2(slider, c.slider);
        const waterbed::Project before = m_doc->project();
        const waterbed::Polynomial q0 = m_doc->built().loop.q.qNum();
        const waterbed::Polynomial d0 = m_doc->built().loop.q.qDen();
        const int count = m_doc->undoStack()->count();
        slider->setSliderDown(true);
        for (const int p : c.positions) {
            slider->setValue(p);
            QCoreApplication::processEvents();
        }
        slider->setSliderDown(false);
        settle();
        QCOMPARE(m_doc->undoStack()->count(), count + 1);
        const int last = c.positions.constLast();
        const waterbed::DesignSpec& d = m_doc->project().design;
        if (QByteArray(c.slider) == "betaSlider") {
            QCOMPARE(d.beta, DesignPanel::sliderToBeta(last, alpha));
            QVERIFY(d.beta < 1.0);
            QCOMPARE(m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("beta"))->value(),
                     std::round(d.beta * 1e6) / 1e6);
        } else if (QByteArray(c.slider) == "gainSlider") {
            QCOMPARE(d.g, DesignPanel::sliderToUnit(last));
            QCOMPARE(m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("gain"))->value(), d.g);
        } else {
            QCOMPARE(d.m, last);
            QCOMPARE(m_dut->findChild<QSpinBox*>(QStringLiteral("delay"))->value(), last);
        }
        QVERIFY2(m_doc->built().loop.q.qNum() != q0 || m_doc->built().loop.q.qDen() != d0,
                 c.slider);

        m_dut->findChild<QAction*>(QStringLiteral("undo"))->trigger();
        settle();
        QVERIFY2(m_doc->project() == before, c.slider);
        QVERIFY(m_doc->built().loop.q.qNum() == q0);
        QVERIFY(m_doc->built().loop.q.qDen() == d0);
        QCOMPARE(m_doc->undoStack()->index(), count);
        // Redo so the next slider starts from a different stack (and is still one step).
        m_dut->findChild<QAction*>(QStringLiteral("redo"))->trigger();
        settle();
        QCOMPARE(m_doc->undoStack()->count(), count + 1);
    }
}

void TestWindowFeatures::etaOnOffAndSweep() {
    auto* on = m_dut->findChild<QCheckBox*>(QStringLiteral("etaOn"));
    auto* slider = m_dut->findChild<QSlider*>(QStringLiteral("etaSlider"));
    auto* box = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("eta"));
    QVERIFY(on && slider && box);
    QVERIFY(!m_doc->project().design.eta);
    QVERIFY(!slider->isEnabled());
    const waterbed::Polynomial den0 = m_doc->built().loop.q.qDen();
    const waterbed::Polynomial num0 = m_doc->built().loop.q.qNum();

    QTest::mouseClick(on, Qt::LeftButton);
    QVERIFY(on->isChecked());
    settle();
    QVERIFY(m_doc->project().design.eta.has_value());
    QCOMPARE(*m_doc->project().design.eta, box->value());
    // Y eq. 17: the cascade B = 1 - eta A_1 / A_alpha raises the order of Q.
    QVERIFY2(m_doc->built().loop.q.qDen().degree() > den0.degree(),
             qPrintable(QStringLiteral("%1 -> %2")
                            .arg(den0.degree())
                            .arg(m_doc->built().loop.q.qDen().degree())));
    QVERIFY(slider->isEnabled() && box->isEnabled());
    QCOMPARE(m_doc->undoStack()->count(), 1);

    const waterbed::Polynomial numOn = m_doc->built().loop.q.qNum();
    slider->setSliderDown(true);
    for (const int p : {300, 500, 700}) {
        slider->setValue(p);
        QCoreApplication::processEvents();
    }
    slider->setSliderDown(false);
    settle();
    QCOMPARE(m_doc->undoStack()->count(), 2);
    QCOMPARE(*m_doc->project().design.eta, DesignPanel::sliderToUnit(700));
    QCOMPARE(box->value(), 0.7);
    QVERIFY(m_doc->built().loop.q.qNum() != numOn);

    QTest::mouseClick(on, Qt::LeftButton);
    QVERIFY(!on->isChecked());
    settle();
    QVERIFY(!m_doc->project().design.eta);
    QVERIFY(m_doc->built().loop.q.qDen() == den0);
    QVERIFY(m_doc->built().loop.q.qNum() == num0);
    QVERIFY(!slider->isEnabled());
    QCOMPARE(m_doc->undoStack()->count(), 3);
}

void TestWindowFeatures::fixedZeroTable() {
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("fixedZeroTable"));
    auto* add = m_dut->findChild<QPushButton*>(QStringLiteral("addFixedZero"));
    auto* remove = m_dut->findChild<QPushButton*>(QStringLiteral("removeFixedZero"));
    auto* pair = m_dut->findChild<QAction*>(QStringLiteral("addFixedZero3"));
    auto* method = m_dut->findChild<QComboBox*>(QStringLiteral("method"));
    QVERIFY(table && add && remove && pair && method);
    QVERIFY(add->menu() && add->menu()->actions().contains(pair));
    QCOMPARE(table->rowCount(), 0);
    QVERIFY(!remove->isEnabled());
    const waterbed::Polynomial num0 = m_doc->built().loop.q.qNum();
    const double fs = m_doc->project().design.fs;

    pair->trigger();
    settle();
    QCOMPARE(m_doc->project().design.fixedZeros.size(), std::size_t{1});
    const waterbed::FixedZero z = m_doc->project().design.fixedZeros[0];
    QVERIFY(z.kind == waterbed::FixedZero::Kind::Pair);
    QVERIFY(z.value > 0 && z.value <= 1);
    QVERIFY(z.hz > 0 && z.hz < fs / 2);
    QCOMPARE(table->rowCount(), 1);
    QCOMPARE(table->item(0, 1)->data(Qt::EditRole).toDouble(), z.value);
    QCOMPARE(table->item(0, 2)->data(Qt::EditRole).toDouble(), z.hz);
    QVERIFY(remove->isEnabled());
    const waterbed::Polynomial numPair = m_doc->built().loop.q.qNum();
    QVERIFY(numPair != num0);
    QCOMPARE(m_doc->undoStack()->count(), 1);

    // Radius through the table.
    table->item(0, 1)->setData(Qt::EditRole, 0.7);
    settle();
    QCOMPARE(m_doc->project().design.fixedZeros[0].value, 0.7);
    QCOMPARE(m_doc->project().design.fixedZeros[0].hz, z.hz);
    QVERIFY(m_doc->built().loop.q.qNum() != numPair);
    QCOMPARE(table->item(0, 1)->data(Qt::EditRole).toDouble(), 0.7);
    // Angle (Hz) by typing into the cell editor.
    table->editItem(table->item(0, 2));
    auto* editor = table->viewport()->findChild<QLineEdit*>();
    QVERIFY(editor);
    editor->selectAll();
    QTest::keyClicks(editor, QStringLiteral("300.5"));
    QTest::keyClick(editor, Qt::Key_Return);
    settle();
    QTRY_COMPARE(m_doc->project().design.fixedZeros[0].hz, 300.5);
    // A radius out of range is refused and the cell snaps back.
    table->item(0, 1)->setData(Qt::EditRole, 1.5);
    settle();
    QCOMPARE(m_doc->project().design.fixedZeros[0].value, 0.7);
    QTRY_COMPARE(table->item(0, 1)->data(Qt::EditRole).toDouble(), 0.7);

    // While a fixed zero exists the multi-Q method is refused (Y eq. 15 is direct only): the
    // combo snaps back and the status bar names the field.
    const int undoCount = m_doc->undoStack()->count();
    method->setCurrentIndex(method->findData(static_cast<int>(waterbed::Method::MultiQ)));
    settle();
    QVERIFY(m_doc->project().design.method == waterbed::Method::Direct);
    QCOMPARE(m_doc->undoStack()->count(), undoCount);
    QTRY_COMPARE(method->currentData().toInt(), static_cast<int>(waterbed::Method::Direct));
    QVERIFY2(m_dut->statusBar()->currentMessage().contains(QStringLiteral("design.fixedZeros")),
             qPrintable(m_dut->statusBar()->currentMessage()));

    QTest::mouseClick(remove, Qt::LeftButton);
    settle();
    QVERIFY(m_doc->project().design.fixedZeros.empty());
    QCOMPARE(table->rowCount(), 0);
    QVERIFY(m_doc->built().loop.q.qNum() == num0);

    // Fixed zeros are a direct-method feature: the multi-Q method disables the editor.
    QVERIFY(table->isEnabled() && add->isEnabled());
    method->setCurrentIndex(method->findData(static_cast<int>(waterbed::Method::MultiQ)));
    settle();
    QVERIFY(m_doc->project().design.method == waterbed::Method::MultiQ);
    QVERIFY(!table->isEnabled());
    QVERIFY(!add->isEnabled());
}

void TestWindowFeatures::snapshotOverlaysEveryPlot() {
    struct Pair {
        const char* plot;
        QString main, b;
    };
    const QList<Pair> pairs = {
        {"qPlot", QStringLiteral("|Q|"), QStringLiteral("B: |Q|")},
        {"sensitivityPlot", QStringLiteral("|S| with DOB"), QStringLiteral("B: |S|")},
        {"sensitivityPlot", QStringLiteral("|1 - z^-m Q|"), QStringLiteral("B: |1 - z^-m Q|")},
        {"waterbedPlot", QStringLiteral("ln |1 - z^-m Q|"), QStringLiteral("B: ln |1 - z^-m Q|")},
        {"robustPlot", QStringLiteral("|Q|"), QStringLiteral("B: |Q|")},
    };
    for (const Pair& p : pairs) {
        QLineSeries* b = seriesOf(plot(p.plot), p.b);
        QVERIFY2(b, qPrintable(p.b));
        QVERIFY(!b->isVisible());
        QVERIFY(pointsOf(plot(p.plot), p.main).size() > 10);
    }
    const waterbed::Responses snapped = m_doc->responses();
    m_dut->findChild<QAction*>(QStringLiteral("viewSnapshot"))->trigger();
    QCoreApplication::processEvents();
    QVERIFY(m_dut->plots()->hasSnapshot());
    // B's legend entries re-lay the plots out, and the curves are simplified for the new plot
    // areas: compare B with its curve once both are drawn for the same layout.
    QList<QList<QPointF>> before;
    for (int i = 0; i < pairs.size(); ++i) {
        QLineSeries* b = seriesOf(plot(pairs[i].plot), pairs[i].b);
        QVERIFY(b->isVisible());
        before << pointsOf(plot(pairs[i].plot), pairs[i].main);
        QCOMPARE(b->points(), before[i]);
        QVERIFY(b->pen().style() != Qt::SolidLine);
    }

    auto* alpha = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"));
    alpha->setValue(0.995);
    settle();
    QCOMPARE(m_doc->project().design.alpha, 0.995);
    // The curves moved; B still draws the snapshot, point for point at grid frequencies (the
    // points kept may differ: a new axis range simplifies the curve differently).
    const double toLn = std::log(10.0) / 20.0;
    const std::vector<double> snappedLn = [&] {
        std::vector<double> v;
        for (const double db : snapped.omDb) {
            v.push_back(db * toLn);
        }
        return v;
    }();
    const QList<const std::vector<double>*> snappedValues = {
        &snapped.qDb, &snapped.sDb, &snapped.omDb, &snappedLn, &snapped.qDb};
    for (int i = 0; i < pairs.size(); ++i) {
        QVERIFY2(pointsOf(plot(pairs[i].plot), pairs[i].main) != before[i],
                 qPrintable(pairs[i].main));
        const QList<QPointF> b = seriesOf(plot(pairs[i].plot), pairs[i].b)->points();
        QVERIFY(b.size() > 10);
        for (const QPointF& p : b) {
            const auto it = std::lower_bound(snapped.hz.begin(), snapped.hz.end(), p.x());
            QVERIFY(it != snapped.hz.end() && *it == p.x());
            QCOMPARE(p.y(), (*snappedValues[i])[static_cast<std::size_t>(it - snapped.hz.begin())]);
        }
    }
    // B also follows the waterbed unit: each of its points is the snapshot's |1 - z^-m Q| in dB
    // at a grid frequency.
    m_dut->plots()->setWaterbedDb(true);
    QCoreApplication::processEvents();
    const QList<QPointF> bDb = seriesOf(plot("waterbedPlot"), pairs[3].b)->points();
    QVERIFY(bDb.size() > 10);
    for (const QPointF& p : bDb) {
        const auto it = std::lower_bound(snapped.hz.begin(), snapped.hz.end(), p.x());
        QVERIFY(it != snapped.hz.end() && *it == p.x());
        QCOMPARE(p.y(), snapped.omDb[static_cast<std::size_t>(it - snapped.hz.begin())]);
    }
    m_dut->plots()->setWaterbedDb(false);

    m_dut->findChild<QAction*>(QStringLiteral("viewClearSnapshot"))->trigger();
    QCoreApplication::processEvents();
    QVERIFY(!m_dut->plots()->hasSnapshot());
    for (const Pair& p : pairs) {
        QVERIFY(!seriesOf(plot(p.plot), p.b)->isVisible());
    }
    // A later edit does not bring B back.
    alpha->setValue(0.99);
    settle();
    for (const Pair& p : pairs) {
        QVERIFY(!seriesOf(plot(p.plot), p.b)->isVisible());
    }
}

void TestWindowFeatures::waterbedInDb() {
    PlotView* w = plot("waterbedPlot");
    QVERIFY(w);
    const QString lnName = QStringLiteral("ln |1 - z^-m Q|");
    const QString dbName = QStringLiteral("|1 - z^-m Q| (dB)");
    QLineSeries* curve = seriesOf(w, lnName);
    QVERIFY(curve);
    const QList<QPointF> ln = curve->points();
    const QString lnTitle = w->valueAxis()->titleText();
    QVERIFY(ln.size() > 10);
    double lnMin = 0;
    for (const QPointF& p : ln) {
        lnMin = std::min(lnMin, p.y());
    }

    auto* action = m_dut->findChild<QAction*>(QStringLiteral("viewWaterbedDb"));
    QVERIFY(action && action->isCheckable() && !action->isChecked());
    action->trigger();
    QCoreApplication::processEvents();
    QVERIFY(m_dut->plots()->waterbedDb());
    QCOMPARE(curve->name(), dbName);
    QVERIFY(w->valueAxis()->titleText() != lnTitle);
    QVERIFY(w->valueAxis()->titleText().contains(QStringLiteral("dB")));
    // Every plotted dB point is |1 - z^-m Q| in dB at a grid frequency (the points kept differ
    // from the ln curve's: the dB axis has its own range, and the curve is simplified in pixels).
    QVERIFY(curve->points().size() > 10);
    const waterbed::Responses& r = m_doc->responses();
    for (const QPointF& p : curve->points()) {
        const auto it = std::lower_bound(r.hz.begin(), r.hz.end(), p.x());
        QVERIFY(it != r.hz.end() && *it == p.x());
        QCOMPARE(p.y(), r.omDb[static_cast<std::size_t>(it - r.hz.begin())]);
    }
    // The axis follows the deeper dB values.
    QVERIFY(w->valueAxis()->min() < -4.0);

    action->trigger();
    QCoreApplication::processEvents();
    QVERIFY(!m_dut->plots()->waterbedDb());
    QCOMPARE(curve->name(), lnName);
    QCOMPARE(w->valueAxis()->titleText(), lnTitle);
    QCOMPARE(curve->points(), ln);
}

// The waterbed plot's own "dB" check box and View > Waterbed in dB are the same setting.
void TestWindowFeatures::waterbedDbCheckboxAndActionAgree() {
    auto* box = m_dut->findChild<QCheckBox*>(QStringLiteral("waterbedDb"));
    auto* action = m_dut->findChild<QAction*>(QStringLiteral("viewWaterbedDb"));
    QVERIFY(box && action);
    action->trigger();
    QVERIFY(box->isChecked());
    action->trigger();
    QVERIFY(!box->isChecked());

    QTest::mouseClick(box, Qt::LeftButton);
    QVERIFY(m_dut->plots()->waterbedDb());
    QVERIFY(action->isChecked());  // the check box and the View action agree
    action->trigger();
    QVERIFY(!m_dut->plots()->waterbedDb());
    QVERIFY(!box->isChecked());
}

void TestWindowFeatures::zoomPanFit() {
    PlotView* v = plot("sensitivityPlot");
    QVERIFY(v);
    const auto [lo0, hi0] = xRange(v);
    const double span0 = std::log10(hi0 / lo0);
    QVERIFY(!v->isZoomed());

    sendWheel(v->viewport(), plotCentre(v), 120);
    QVERIFY(v->isZoomed());
    const auto [lo1, hi1] = xRange(v);
    const double span1 = std::log10(hi1 / lo1);
    QVERIFY2(span1 < span0 * 0.9, qPrintable(QStringLiteral("%1 -> %2").arg(span0).arg(span1)));
    QVERIFY(lo1 > lo0 && hi1 < hi0);
    // Around the cursor: the centre frequency stays where it was.
    QVERIFY(std::abs(std::log10(lo1 * hi1) / 2 - std::log10(lo0 * hi0) / 2) < 0.01 * span0);

    // A document edit redraws but keeps the user's range.
    const QList<QPointF> s1 = pointsOf(v, QStringLiteral("|S| with DOB"));
    m_doc->setAlpha(0.99);
    settle();
    QVERIFY(pointsOf(v, QStringLiteral("|S| with DOB")) != s1);
    QCOMPARE(xRange(v).first, lo1);
    QCOMPARE(xRange(v).second, hi1);
    QVERIFY(v->isZoomed());

    // Drag right by 100 px and down by 30 px: the view moves to lower frequencies (same span)
    // and to higher values.
    const double yLo1 = v->valueAxis()->min(), yHi1 = v->valueAxis()->max();
    const QPoint c = plotCentre(v);
    sendMouse(v->viewport(), QEvent::MouseButtonPress, c, Qt::LeftButton, Qt::LeftButton);
    sendMouse(v->viewport(), QEvent::MouseMove, c + QPoint(50, 10), Qt::NoButton, Qt::LeftButton);
    sendMouse(v->viewport(), QEvent::MouseMove, c + QPoint(100, 30), Qt::NoButton, Qt::LeftButton);
    sendMouse(v->viewport(), QEvent::MouseButtonRelease, c + QPoint(100, 30), Qt::LeftButton,
              Qt::NoButton);
    const double dv = 30.0 / v->chart()->plotArea().height() * (yHi1 - yLo1);
    QVERIFY(std::abs(v->valueAxis()->min() - (yLo1 + dv)) < 1e-9 * (yHi1 - yLo1));
    QVERIFY(std::abs(v->valueAxis()->max() - (yHi1 + dv)) < 1e-9 * (yHi1 - yLo1));
    const auto [lo2, hi2] = xRange(v);
    QVERIFY(lo2 < lo1 && hi2 < hi1);
    QVERIFY(std::abs(std::log10(hi2 / lo2) - span1) < 1e-9);
    const double expected = 100.0 / v->chart()->plotArea().width() * span1;
    QVERIFY2(std::abs(std::log10(lo1 / lo2) - expected) < 1e-6,
             qPrintable(QStringLiteral("%1 vs %2").arg(std::log10(lo1 / lo2)).arg(expected)));

    // Double-click fits back to the automatic range.
    sendMouse(v->viewport(), QEvent::MouseButtonDblClick, c, Qt::LeftButton, Qt::LeftButton);
    sendMouse(v->viewport(), QEvent::MouseButtonRelease, c, Qt::LeftButton, Qt::NoButton);
    QVERIFY(!v->isZoomed());
    QCOMPARE(xRange(v).first, lo0);
    QCOMPARE(xRange(v).second, hi0);
    // ... and the value axis to the automatic range of the edited design (PlotsWidget: the
    // three sensitivity curves, -80..40 dB, 10 dB steps).
    const waterbed::Responses& r = m_doc->responses();
    std::vector<double> all = r.s0Db;
    all.insert(all.end(), r.sDb.begin(), r.sDb.end());
    all.insert(all.end(), r.omDb.begin(), r.omDb.end());
    const auto [yLoFit, yHiFit] = waterbed::ui::niceRange(all, -80.0, 40.0, 10.0);
    QCOMPARE(v->valueAxis()->min(), yLoFit);
    QCOMPARE(v->valueAxis()->max(), yHiFit);

    // View > Fit all plots: every plot back to automatic.
    for (PlotView* p : m_dut->plots()->plots()) {
        sendWheel(p->viewport(), plotCentre(p), 240);
        QVERIFY(p->isZoomed());
    }
    const auto [wLo0, wHi0] = xRange(plot("waterbedPlot"));
    Q_UNUSED(wLo0);
    m_dut->findChild<QAction*>(QStringLiteral("viewFit"))->trigger();
    QCoreApplication::processEvents();
    for (PlotView* p : m_dut->plots()->plots()) {
        QVERIFY2(!p->isZoomed(), qPrintable(p->objectName()));
    }
    QCOMPARE(xRange(v).first, lo0);
    QCOMPARE(xRange(v).second, hi0);
    QVERIFY(xRange(plot("waterbedPlot")).second > wHi0);
}

void TestWindowFeatures::hoverReadout() {
    PlotView* v = plot("sensitivityPlot");
    QVERIFY(v);
    const double target = 500.0;  // well above the 40 Hz crossover and the 100 Hz notch
    const QPoint at = pixelAtHz(v, target);
    sendMouse(v->viewport(), QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
    QCoreApplication::processEvents();
    const QString text = v->hoverText(QPointF(at));
    QVERIFY2(text.startsWith(QStringLiteral("f = ")), qPrintable(text));
    const QStringList lines = text.split(QLatin1Char('\n'));
    QVERIFY(lines.size() >= 4);
    const double hz = lines[0].section(QLatin1Char(' '), 2, 2).toDouble();
    QVERIFY2(std::abs(hz / target - 1) < 0.01, qPrintable(lines[0]));
    double sDb = std::nan("");
    for (const QString& name : {QStringLiteral("|S_o| baseline"), QStringLiteral("|S| with DOB"),
                                QStringLiteral("|1 - z^-m Q|")}) {
        bool found = false;
        for (const QString& l : lines) {
            if (l.startsWith(name + QStringLiteral(": "))) {
                found = true;
                bool ok = false;
                const double y = l.mid(name.size() + 2).toDouble(&ok);
                QVERIFY2(ok, qPrintable(l));
                if (name == QStringLiteral("|S| with DOB")) {
                    sDb = y;
                }
            }
        }
        QVERIFY2(found, qPrintable(name + QStringLiteral(" missing in ") + text));
    }
    // Hidden B series are not listed.
    for (const QString& l : lines) {
        QVERIFY2(!l.startsWith(QStringLiteral("B: ")), qPrintable(l));
    }
    const waterbed::Responses& r = m_doc->responses();
    const double expected = interpolate(r.hz, r.sDb, hz);
    // The readout interpolates the full response, not the simplified curve drawn: equal to
    // the printed five digits.
    QVERIFY2(std::abs(sDb - expected) <= 1e-4 * std::max(1.0, std::abs(expected)),
             qPrintable(QStringLiteral("%1 vs %2 dB").arg(sDb).arg(expected)));
    // Outside the plot area: nothing.
    QVERIFY(v->hoverText(QPointF(1, 1)).isEmpty());
    v->grab().save(QStringLiteral("/tmp/wtest_hover.png"));
}

void TestWindowFeatures::saveImage() {
    PlotView* v = plot("qPlot");
    QVERIFY(v);
    const QString png = m_tmp->filePath(QStringLiteral("q.png"));
    QString error;
    QVERIFY2(v->saveImage(png, &error), qPrintable(error));
    QImage image(png);
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), v->size() * v->devicePixelRatio());
    QSet<QRgb> colours;
    for (int y = 0; y < image.height(); y += 2) {
        for (int x = 0; x < image.width(); x += 2) {
            colours.insert(image.pixel(x, y));
        }
    }
    QVERIFY2(colours.size() > 3, qPrintable(QString::number(colours.size())));

    const QString svg = m_tmp->filePath(QStringLiteral("q.svg"));
    QVERIFY2(v->saveImage(svg, &error), qPrintable(error));
    QSvgRenderer renderer(svg);
    QVERIFY(renderer.isValid());
    QVERIFY(!renderer.defaultSize().isEmpty());

    const QString bmp = m_tmp->filePath(QStringLiteral("q.bmp"));
    error.clear();
    QVERIFY(!v->saveImage(bmp, &error));
    QVERIFY2(error.contains(QStringLiteral("bmp")) && error.contains(QStringLiteral(".png")),
             qPrintable(error));
    QVERIFY(!QFile::exists(bmp));
}

void TestWindowFeatures::worstMarginMarkerAndReadout() {
    PlotView* r = plot("robustPlot");
    QVERIFY(r);
    const auto marker = [r]() -> QScatterSeries* {
        for (QAbstractSeries* s : r->chart()->series()) {
            if (auto* sc = qobject_cast<QScatterSeries*>(s)) {
                return sc;
            }
        }
        return nullptr;
    };
    QVERIFY(marker());
    auto* readout = m_dut->findChild<QLabel*>(QStringLiteral("waterbedReadout"));
    auto* robust = m_dut->findChild<QLabel*>(QStringLiteral("robustStatus"));
    QVERIFY(readout && robust);

    for (const double alpha : {0.98, 0.9}) {
        QVERIFY(m_doc->setAlpha(alpha));
        settle();
        m_doc->waitForAnalysis();
        QTRY_VERIFY(!m_doc->analysisPending());
        QCoreApplication::processEvents();
        const waterbed::Peak worst = m_doc->analysis().robustMargin;
        QTRY_COMPARE(marker()->count(), 1);
        QTRY_COMPARE(marker()->at(0).x(), worst.hz);
        QVERIFY(marker()->name().startsWith(QStringLiteral("worst margin ")));
        QVERIFY2(marker()->name().contains(QString::number(worst.value, 'g', 3)),
                 qPrintable(marker()->name()));
        // On the |Q| curve (within a dB: the curve is decimated, the marker interpolated).
        const waterbed::Responses& resp = m_doc->responses();
        QVERIFY(std::abs(marker()->at(0).y() - interpolate(resp.hz, resp.qDb, worst.hz)) < 1.0);
        QVERIFY2(readout->text().contains(QString::number(m_doc->metrics().bodeNumeric, 'g', 5)),
                 qPrintable(readout->text()));
        QVERIFY2(robust->text().contains(QString::number(worst.hz, 'g', 4)),
                 qPrintable(robust->text()));
    }
}

// Issue 4: "redraw only visible plots".
void TestWindowFeatures::hiddenPlotsRedrawWhenShown() {
    PlotView* s = plot("sensitivityPlot");
    PlotView* q = plot("qPlot");
    const QString sName = QStringLiteral("|S| with DOB");
    const QList<QPointF> s0 = pointsOf(s, sName);
    const QList<QPointF> q0 = pointsOf(q, QStringLiteral("|Q|"));
    m_dut->tabs()->setCurrentIndex(1);
    QCoreApplication::processEvents();
    QVERIFY(!s->isVisible());

    QVERIFY(m_doc->setAlpha(0.995));
    settle();
    QTest::qWait(30);
    QVERIFY(!m_doc->recomputePending());
    QCOMPARE(pointsOf(s, sName), s0);  // stale while hidden
    QCOMPARE(pointsOf(q, QStringLiteral("|Q|")), q0);

    m_dut->tabs()->setCurrentIndex(0);
    QTRY_VERIFY(pointsOf(s, sName) != s0);
    QTest::qWait(20);
    const QList<QPointF> shown = pointsOf(s, sName);
    const QList<QPointF> qShown = pointsOf(q, QStringLiteral("|Q|"));
    QVERIFY(qShown != q0);
    // What showing drew is what a fresh redraw of the new design draws.
    m_dut->plots()->refresh();
    QCOMPARE(pointsOf(s, sName), shown);
    QCOMPARE(pointsOf(q, QStringLiteral("|Q|")), qShown);
}

void TestWindowFeatures::presentationMode() {
    auto* action = m_dut->findChild<QAction*>(QStringLiteral("viewPresentation"));
    QVERIFY(action && action->isCheckable());
    const double pt0 = m_dut->font().pointSizeF();
    QVERIFY(pt0 > 0);
    QLineSeries* s = seriesOf(plot("sensitivityPlot"), QStringLiteral("|S| with DOB"));
    QVERIFY(s);
    const double pen0 = s->pen().widthF();
    auto* alphaBox = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"));
    const double boxPt0 = alphaBox->font().pointSizeF();

    action->trigger();
    QCoreApplication::processEvents();
    QVERIFY(m_dut->presentation());
    QCOMPARE(m_dut->font().pointSizeF(), pt0 * 1.5);
    QCOMPARE(alphaBox->font().pointSizeF(), boxPt0 * 1.5);  // inherited by the children
    for (PlotView* p : m_dut->plots()->plots()) {
        QVERIFY(p->presentation());
        for (QAbstractSeries* a : p->chart()->series()) {
            if (auto* l = qobject_cast<QLineSeries*>(a); l && !l->name().isEmpty()) {
                QVERIFY2(l->pen().widthF() > 1.0, qPrintable(l->name()));
            }
        }
    }
    QVERIFY(s->pen().widthF() > pen0);
    m_dut->grab().save(QStringLiteral("/tmp/wtest_presentation.png"));

    action->trigger();
    QCoreApplication::processEvents();
    QVERIFY(!m_dut->presentation());
    QCOMPARE(m_dut->font().pointSizeF(), pt0);
    QCOMPARE(alphaBox->font().pointSizeF(), boxPt0);
    for (PlotView* p : m_dut->plots()->plots()) {
        QVERIFY(!p->presentation());
    }
    QCOMPARE(s->pen().widthF(), pen0);
}

// Presentation mode enlarges the window font by 1.5; the plots' and the readout's text should
// grow by about as much (PlotView's own 1.6), not by both factors multiplied.
void TestWindowFeatures::presentationScalesPlotFontsOnce() {
    PlotView* q = plot("qPlot");
    auto* readout = m_dut->findChild<QLabel*>(QStringLiteral("waterbedReadout"));
    QVERIFY(q && readout);
    const double axis0 = q->frequencyAxis()->labelsFont().pointSizeF();
    const double legend0 = q->chart()->legend()->font().pointSizeF();
    const double readout0 = readout->font().pointSizeF();
    QVERIFY(axis0 > 0 && legend0 > 0 && readout0 > 0);
    m_dut->setPresentation(true);
    QCoreApplication::processEvents();
    const double axisRatio = q->frequencyAxis()->labelsFont().pointSizeF() / axis0;
    const double legendRatio = q->chart()->legend()->font().pointSizeF() / legend0;
    const double readoutRatio = readout->font().pointSizeF() / readout0;
    m_dut->grab().save(QStringLiteral("/tmp/wtest_presentation_fonts.png"));
    const QString ratios = QStringLiteral("axis x%1, legend x%2, readout x%3")
                               .arg(axisRatio)
                               .arg(legendRatio)
                               .arg(readoutRatio);
    QVERIFY2(axisRatio > 1.3 && legendRatio > 1.3 && readoutRatio > 1.3, qPrintable(ratios));
    // Scaled once (x1.5 window, x1.6 charts), not twice.
    QVERIFY2(axisRatio < 1.7 && legendRatio < 1.7 && readoutRatio < 1.7, qPrintable(ratios));
    m_dut->setPresentation(false);
    QCoreApplication::processEvents();
    QCOMPARE(q->frequencyAxis()->labelsFont().pointSizeF(), axis0);
    QCOMPARE(readout->font().pointSizeF(), readout0);
}

void TestWindowFeatures::filesThroughTheWindow() {
    const QString path = m_tmp->filePath(QStringLiteral("x.json"));
    QVERIFY(m_dut->files()->saveTo(path));
    QCoreApplication::processEvents();
    QVERIFY2(m_dut->windowTitle().contains(QStringLiteral("x.json")),
             qPrintable(m_dut->windowTitle()));
    QVERIFY(!m_dut->isWindowModified());

    m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"))->setValue(0.97);
    settle();
    QCOMPARE(m_doc->project().design.alpha, 0.97);
    QTRY_VERIFY(m_dut->isWindowModified());

    // A file with design.alpha out of range.
    QFile in(path);
    QVERIFY(in.open(QIODevice::ReadOnly));
    QJsonObject root = QJsonDocument::fromJson(in.readAll()).object();
    in.close();
    QVERIFY2(root.contains(QStringLiteral("design")), qPrintable(root.keys().join(',')));
    QJsonObject design = root.value(QStringLiteral("design")).toObject();
    QVERIFY(design.contains(QStringLiteral("alpha")));
    design[QStringLiteral("alpha")] = 1.5;
    root[QStringLiteral("design")] = design;
    const QString bad = m_tmp->filePath(QStringLiteral("bad.json"));
    QFile out(bad);
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(QJsonDocument(root).toJson());
    out.close();

    const waterbed::ui::DocumentState before = m_doc->state();
    const int count = m_doc->undoStack()->count();
    const int index = m_doc->undoStack()->index();
    QVERIFY(!m_dut->files()->openFile(bad));
    QCoreApplication::processEvents();
    QVERIFY(m_doc->state() == before);
    QCOMPARE(m_doc->undoStack()->count(), count);
    QCOMPARE(m_doc->undoStack()->index(), index);
    QVERIFY(m_dut->isWindowModified());
    QCOMPARE(m_dut->files()->currentPath(), QFileInfo(path).absoluteFilePath());
    QVERIFY2(m_dut->statusBar()->currentMessage().contains(QStringLiteral("design.alpha")),
             qPrintable(m_dut->statusBar()->currentMessage()));
    QVERIFY(m_dut->windowTitle().contains(QStringLiteral("x.json")));

    // Opening the good file replaces the document and clears the modified marker.
    QVERIFY(m_dut->files()->openFile(path));
    settle();
    QCOMPARE(m_doc->project().design.alpha, 0.98);
    QTRY_VERIFY(!m_dut->isWindowModified());
    QCOMPARE(m_doc->undoStack()->count(), 0);
    QCOMPARE(m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"))->value(), 0.98);
}

void TestWindowFeatures::loopDiagramHighlightsCurve() {
    auto* dock = m_dut->findChild<QDockWidget*>(QStringLiteral("diagramDock"));
    auto* diagram = m_dut->findChild<BlockDiagram*>(QStringLiteral("blockDiagram"));
    auto* action = m_dut->findChild<QAction*>(QStringLiteral("viewDiagram"));
    QVERIFY(dock && diagram && action);
    QVERIFY(!dock->isVisible());
    action->trigger();
    QTRY_VERIFY(dock->isVisible());
    QTest::qWait(30);
    QVERIFY(diagram->isVisible());
    QLineSeries* qMag = seriesOf(plot("qPlot"), QStringLiteral("|Q|"));
    QLineSeries* rQ = seriesOf(plot("robustPlot"), QStringLiteral("|Q|"));
    QLineSeries* s = seriesOf(plot("sensitivityPlot"), QStringLiteral("|S| with DOB"));
    QVERIFY(qMag && rQ && s);
    const double normal = qMag->pen().widthF();

    const QRectF rect = diagram->blockRect(QStringLiteral("Q"));
    QVERIFY(!rect.isEmpty());
    sendMouse(diagram, QEvent::MouseMove, rect.center().toPoint(), Qt::NoButton, Qt::NoButton);
    QCOMPARE(diagram->hoveredBlock(), QStringLiteral("Q"));
    QVERIFY2(qMag->pen().widthF() > normal, qPrintable(QString::number(qMag->pen().widthF())));
    QVERIFY(rQ->pen().widthF() > normal);
    QCOMPARE(s->pen().widthF(), normal);

    QEvent leave(QEvent::Leave);
    QApplication::sendEvent(diagram, &leave);
    QVERIFY(diagram->hoveredBlock().isEmpty());
    QCOMPARE(qMag->pen().widthF(), normal);
    QCOMPARE(rQ->pen().widthF(), normal);

    action->trigger();
    QTRY_VERIFY(!dock->isVisible());
}

void TestWindowFeatures::exportActionOpensDialog() {
    auto* action = m_dut->findChild<QAction*>(QStringLiteral("fileExport"));
    QVERIFY(action);
    QString text;
    bool found = false;
    int tries = 0;
    auto* poll = new QTimer(this);
    poll->setInterval(20);
    connect(poll, &QTimer::timeout, this, [&] {
        ++tries;
        if (auto* d = qobject_cast<ExportDialog*>(QApplication::activeModalWidget())) {
            found = true;
            text = d->text();
            d->reject();
            poll->stop();
        } else if (tries > 250) {
            poll->stop();
            if (QWidget* w = QApplication::activeModalWidget()) {
                w->close();  // something else is modal: do not hang the test
            }
        }
    });
    poll->start();
    action->trigger();  // returns when the dialog is closed
    poll->stop();
    delete poll;
    QVERIFY(found);
    QVERIFY(!text.isEmpty());
    QVERIFY(!QApplication::activeModalWidget());
}

// While a slider is held, every plot drafts (no antialiasing, opaque areas); the frame after
// the release is full quality again.
void TestWindowFeatures::draftDuringAGestureOnly() {
    const auto areaAlphas = [this] {
        QList<int> alphas;
        for (QAbstractSeries* s : plot("waterbedPlot")->chart()->series()) {
            if (auto* a = qobject_cast<QAreaSeries*>(s)) {
                alphas << a->brush().color().alpha();
            }
        }
        return alphas;
    };
    const QList<PlotView*> views = m_dut->plots()->plots();
    QVERIFY(views.size() == 4);
    QCOMPARE(areaAlphas().size(), 2);
    const auto check = [&](bool draft) {
        for (PlotView* v : views) {
            QCOMPARE(v->draft(), draft);
            QCOMPARE(v->renderHints().testFlag(QPainter::Antialiasing), !draft);
        }
        for (const int alpha : areaAlphas()) {
            QVERIFY2(draft ? alpha == 255 : alpha < 255, qPrintable(QString::number(alpha)));
        }
    };
    check(false);
    auto* slider = m_dut->findChild<QSlider*>(QStringLiteral("alphaSlider"));
    QVERIFY(slider);
    slider->setSliderDown(true);
    slider->setValue(slider->value() + 3);
    settle();
    check(true);
    slider->setSliderDown(false);
    settle();
    check(false);
}

// A cosmetic pen is one device pixel wide: on a high-DPI screen the curves would be half as wide
// as the grid. Every curve's pen is in logical pixels, one wide (2.5 in presentation mode).
void TestWindowFeatures::curvePensAreInLogicalPixels() {
    for (PlotView* v : m_dut->plots()->plots()) {
        for (QAbstractSeries* a : v->chart()->series()) {
            if (auto* s = qobject_cast<QLineSeries*>(a); s && !s->name().isEmpty()) {
                QVERIFY2(!s->pen().isCosmetic(), qPrintable(s->name()));
                QCOMPARE(s->pen().widthF(), 1.0);
            }
        }
    }
}

QTEST_MAIN(TestWindowFeatures)
#include "tst_window_features.moc"
