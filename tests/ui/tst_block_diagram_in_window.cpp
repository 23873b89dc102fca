// The loop diagram dock of the real window: hovering a block highlights its curves in the plots.
// (Moved from tst_window_features.cpp, issue 10; fixture in window_fixture.h.)

#include "window_fixture.h"

#include <QRegularExpression>

using namespace window_test;

class TestBlockDiagramInWindow : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_block_diagram_in_window"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void loopDiagramHighlightsCurve();
    void infoFollowsTheDocumentOnEveryChange();
};

namespace {

/// The numbers in the line of `text` that contains `marker` (first such line).
QList<double> numbersOnLine(const QString& text, const QString& marker) {
    QString line;
    for (const QString& l : QString(text).replace(QChar(0x2028), QLatin1Char('\n')).split('\n')) {
        if (l.contains(marker)) {
            line = l;
            break;
        }
    }
    QList<double> out;
    static const QRegularExpression re(QStringLiteral("-?\\d+(?:\\.\\d+)?(?:e[-+]?\\d+)?"));
    auto it = re.globalMatch(line);
    while (it.hasNext()) {
        out << it.next().captured(0).toDouble();
    }
    return out;
}

bool hasNear(const QList<double>& values, double v) {
    for (const double x : values) {
        if (std::abs(x - v) <= 1e-4 * std::abs(v) + 1e-12) {
            return true;
        }
    }
    return false;
}

}  // namespace

// Issue 12 item 4: the nominal-inverse block read "0.0204664 at 1250 Hz" while the status bar
// said 0.0197 at 100.7 Hz: the info was written when the responses changed, before the loop
// analysis (on a worker thread) had caught up, and never again.
void TestBlockDiagramInWindow::infoFollowsTheDocumentOnEveryChange() {
    auto* action = m_dut->findChild<QAction*>(QStringLiteral("viewDiagram"));
    auto* diagram = m_dut->findChild<BlockDiagram*>(QStringLiteral("blockDiagram"));
    QVERIFY(action && diagram);
    action->trigger();
    QTRY_VERIFY(diagram->isVisible());
    const QRectF rect = diagram->blockRect(QStringLiteral("PnInv"));
    QVERIFY(!rect.isEmpty());
    QTest::mouseClick(diagram, Qt::LeftButton, Qt::NoModifier, rect.center().toPoint());
    QCOMPARE(diagram->selectedBlock(), QStringLiteral("PnInv"));
    QEvent leave(QEvent::Leave);
    QApplication::sendEvent(diagram, &leave);

    const auto check = [&](const char* step) {
        settle();
        m_doc->waitForAnalysis();
        QCoreApplication::processEvents();
        const waterbed::Peak& rm = m_doc->analysis().robustMargin;
        const QList<double> shown = numbersOnLine(diagram->infoText(), QStringLiteral("robust"));
        QVERIFY2(hasNear(shown, rm.value) && hasNear(shown, rm.hz),
                 qPrintable(QStringLiteral("%1: shows \"%2\", the analysis says %3 at %4 Hz")
                                .arg(QLatin1String(step), diagram->infoText())
                                .arg(rm.value)
                                .arg(rm.hz)));
    };
    check("start");
    auto* alpha = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"));
    QVERIFY(alpha);
    alpha->setValue(0.95);
    check("alpha");
    m_doc->setBandFrequency(0, 300);
    check("band");
    m_doc->undoStack()->undo();
    check("undo");
    m_doc->addBand(500);
    check("add band");
}

void TestBlockDiagramInWindow::loopDiagramHighlightsCurve() {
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

QTEST_MAIN(TestBlockDiagramInWindow)
#include "tst_block_diagram_in_window.moc"
