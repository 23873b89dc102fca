// MainWindow driven through its real widgets on the offscreen platform: the alpha slider, the
// band table and the undo action; checks the document, the Q coefficients and the plotted series.

#include <QAction>
#include <QAreaSeries>
#include <QChart>
#include <QChartView>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>

#include "core/presets.h"
#include "ui/design_document.h"
#include "ui/design_panel.h"
#include "ui/main_window.h"

using waterbed::ui::DesignDocument;
using waterbed::ui::DesignPanel;
using waterbed::ui::MainWindow;

namespace {

QList<QPointF> seriesPoints(const MainWindow& w, const char* plot, const QString& name) {
    const auto* view = w.findChild<QChartView*>(QLatin1String(plot));
    if (!view) {
        return {};
    }
    for (QAbstractSeries* s : view->chart()->series()) {
        if (s->name() == name) {
            return static_cast<QLineSeries*>(s)->points();
        }
    }
    return {};
}

}  // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void init();
    void cleanup();
    void sliderSweepChangesDesignAndPlots();
    void keyboardStepsAreSeparateUndoSteps();
    void refusedEditSnapsBack();
    void addBandButton();
    void typeBandFrequency();
    void waterbedAreasFollowTheCurve();

private:
    std::unique_ptr<DesignDocument> m_doc;
    std::unique_ptr<MainWindow> m_dut;
};

void TestMainWindow::init() {
    m_doc = std::make_unique<DesignDocument>(waterbed::preset("wafer-stage"));
    m_dut = std::make_unique<MainWindow>(m_doc.get());
    m_dut->resize(1200, 800);
    m_dut->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_dut.get()));
    // Let the plots re-decimate to their laid-out widths.
    QTest::qWait(50);
}

void TestMainWindow::cleanup() {
    m_dut.reset();
    m_doc.reset();
}

void TestMainWindow::sliderSweepChangesDesignAndPlots() {
    auto* slider = m_dut->findChild<QSlider*>(QStringLiteral("alphaSlider"));
    QVERIFY(slider);
    const double alpha0 = m_doc->project().design.alpha;
    const waterbed::Polynomial q0 = m_doc->built().loop.q.qNum();
    const QList<QPointF> om0 =
        seriesPoints(*m_dut, "sensitivityPlot", QStringLiteral("|1 - z^-m Q|"));
    const QList<QPointF> w0 =
        seriesPoints(*m_dut, "waterbedPlot", QStringLiteral("ln |1 - z^-m Q|"));
    QVERIFY(!om0.isEmpty());
    QVERIFY(!w0.isEmpty());

    // One sweep: press, several positions (with event-loop turns in between), release.
    const int start = slider->value();
    slider->setSliderDown(true);
    for (int k = 1; k <= 5; ++k) {
        slider->setValue(start - 40 * k);
        QCoreApplication::processEvents();
    }
    slider->setSliderDown(false);
    QTRY_VERIFY(!m_doc->recomputePending());

    const double alpha1 = DesignPanel::sliderToAlpha(start - 200);
    QCOMPARE(m_doc->project().design.alpha, alpha1);
    QVERIFY(alpha1 < alpha0);
    QVERIFY(m_doc->built().loop.q.qNum() != q0);
    QCOMPARE(m_doc->undoStack()->count(), 1);
    const auto* alphaBox = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"));
    QVERIFY(alphaBox);
    // The field holds the value exactly (issue 12 item 6: it used to round to 6 decimals).
    QCOMPARE(alphaBox->value(), alpha1);
    QVERIFY(seriesPoints(*m_dut, "sensitivityPlot", QStringLiteral("|1 - z^-m Q|")) != om0);
    QVERIFY(seriesPoints(*m_dut, "waterbedPlot", QStringLiteral("ln |1 - z^-m Q|")) != w0);

    // Undo through the window's action restores the design and every plotted point exactly.
    auto* undo = m_dut->findChild<QAction*>(QStringLiteral("undo"));
    QVERIFY(undo && undo->isEnabled());
    undo->trigger();
    QTRY_VERIFY(!m_doc->recomputePending());
    QCOMPARE(m_doc->project().design.alpha, alpha0);
    QVERIFY(m_doc->built().loop.q.qNum() == q0);
    QCOMPARE(seriesPoints(*m_dut, "sensitivityPlot", QStringLiteral("|1 - z^-m Q|")), om0);
    QCOMPARE(seriesPoints(*m_dut, "waterbedPlot", QStringLiteral("ln |1 - z^-m Q|")), w0);
    QCOMPARE(slider->value(), DesignPanel::alphaToSlider(alpha0));

    auto* redo = m_dut->findChild<QAction*>(QStringLiteral("redo"));
    QVERIFY(redo && redo->isEnabled());
    redo->trigger();
    QTRY_VERIFY(!m_doc->recomputePending());
    QCOMPARE(m_doc->project().design.alpha, alpha1);
}

void TestMainWindow::keyboardStepsAreSeparateUndoSteps() {
    auto* slider = m_dut->findChild<QSlider*>(QStringLiteral("alphaSlider"));
    QVERIFY(slider);
    slider->setFocus();
    const int start = slider->value();
    QTest::keyClick(slider, Qt::Key_Left);
    QTest::keyClick(slider, Qt::Key_Left);
    QCOMPARE(slider->value(), start - 2);
    QCOMPARE(m_doc->undoStack()->count(), 2);
    QCOMPARE(m_doc->project().design.alpha, DesignPanel::sliderToAlpha(start - 2));
}

void TestMainWindow::refusedEditSnapsBack() {
    auto* beta = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("beta"));
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("bandTable"));
    QVERIFY(beta && table);
    const waterbed::Project before = m_doc->project();
    QSignalSpy errors(m_doc.get(), &DesignDocument::error);

    beta->setValue(0.5);  // below alpha: refused by the core
    QCOMPARE(errors.count(), 1);
    QVERIFY(m_doc->project() == before);
    // The field keeps the entry, marked (issue 12 item 6: never turned into another value).
    QCOMPARE(beta->value(), 0.5);
    QVERIFY(beta->property("refused").toBool());
    QVERIFY(m_dut->statusBar()->currentMessage().contains(QStringLiteral("design.beta")));

    table->item(0, 0)->setData(Qt::EditRole, 2 * before.design.fs);  // above Nyquist
    QCOMPARE(errors.count(), 2);
    QVERIFY(m_doc->project() == before);
    QCOMPARE(table->item(0, 0)->data(Qt::EditRole).toDouble(), 2 * before.design.fs);
    QVERIFY(table->item(0, 0)->data(Qt::UserRole + 1).toBool());
    QCOMPARE(m_doc->undoStack()->count(), 0);
}

void TestMainWindow::addBandButton() {
    auto* add = m_dut->findChild<QPushButton*>(QStringLiteral("addBand"));
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("bandTable"));
    QVERIFY(add && table);
    const int rows = table->rowCount();
    QTest::mouseClick(add, Qt::LeftButton);
    QTRY_COMPARE(table->rowCount(), rows + 1);
    QCOMPARE(static_cast<int>(m_doc->project().design.bandsHz.size()), rows + 1);
    const double hz = m_doc->project().design.bandsHz.back();
    QCOMPARE(table->item(rows, 0)->data(Qt::EditRole).toDouble(), hz);
}

void TestMainWindow::typeBandFrequency() {
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("bandTable"));
    QVERIFY(table);
    // Opening the editor and leaving it unchanged is not an edit.
    table->editItem(table->item(0, 0));
    auto* editor = table->viewport()->findChild<QLineEdit*>();
    QVERIFY(editor);
    QCOMPARE(editor->text(), QStringLiteral("100"));
    QTest::keyClick(editor, Qt::Key_Return);  // the delegate commits and closes queued
    QTRY_VERIFY(!table->viewport()->findChild<QLineEdit*>());
    QCOMPARE(m_doc->undoStack()->count(), 0);
    // Typing a value with more decimals than a default spin box keeps is taken exactly.
    table->editItem(table->item(0, 0));
    editor = table->viewport()->findChild<QLineEdit*>();
    QVERIFY(editor);
    editor->selectAll();
    QTest::keyClicks(editor, QStringLiteral("101.125"));
    QTest::keyClick(editor, Qt::Key_Return);
    QTRY_VERIFY(!table->viewport()->findChild<QLineEdit*>());
    QCOMPARE(m_doc->project().design.bandsHz[0], 101.125);
    QCOMPARE(m_doc->undoStack()->count(), 1);
    QTRY_VERIFY(!m_doc->recomputePending());
    QCOMPARE(m_doc->built().loop.q.bandsRad()[0],
             waterbed::toRad(101.125, m_doc->project().design.fs));
}

void TestMainWindow::waterbedAreasFollowTheCurve() {
    const auto* view = m_dut->findChild<QChartView*>(QStringLiteral("waterbedPlot"));
    QVERIFY(view);
    QAreaSeries* attenuation = nullptr;
    for (QAbstractSeries* s : view->chart()->series()) {
        if (s->name() == QStringLiteral("attenuation")) {
            attenuation = static_cast<QAreaSeries*>(s);
        }
    }
    QVERIFY(attenuation);
    const QList<QPointF> curve =
        seriesPoints(*m_dut, "waterbedPlot", QStringLiteral("ln |1 - z^-m Q|"));
    // The attenuation area lies between min(curve, 0) and the zero line (two points).
    const QList<QPointF> lower = attenuation->lowerSeries()->points();
    QCOMPARE(lower.size(), curve.size());
    for (qsizetype i = 0; i < curve.size(); ++i) {
        QCOMPARE(lower[i].x(), curve[i].x());
        QCOMPARE(lower[i].y(), std::min(curve[i].y(), 0.0));
    }
    const QList<QPointF> upper = attenuation->upperSeries()->points();
    QCOMPARE(upper.size(), 2);
    QCOMPARE(upper[0].y(), 0.0);
    QCOMPARE(upper[1].x(), curve.constLast().x());
    const int seriesCount = static_cast<int>(view->chart()->series().size());
    QVERIFY(m_doc->addBand(250.0));
    QTRY_VERIFY(!m_doc->recomputePending());
    QCOMPARE(static_cast<int>(view->chart()->series().size()), seriesCount);
    QCOMPARE(attenuation->lowerSeries()->points().size(),
             seriesPoints(*m_dut, "waterbedPlot", QStringLiteral("ln |1 - z^-m Q|")).size());
}

QTEST_MAIN(TestMainWindow)
#include "tst_main_window.moc"
