// BlockDiagram: the O Fig. 1 / Fig. 7 teaching view. Layout inside the widget without overlaps
// at the minimum and at large sizes, hover/click signals with the documented curve ids, texts
// with the document's current coefficients, palette colours.
//
// With WATERBED_DIAGRAM_SHOTS=DIR set, the screenshots DIR/diagram_fig1.png and
// DIR/diagram_fig7.png (plus a dark-palette and a minimum-size variant) are written.

#include <QApplication>
#include <QFontMetricsF>
#include <QSignalSpy>
#include <QTest>
#include <QToolButton>

#include "core/presets.h"
#include "core/sim/paa.h"
#include "core/sim/simulator.h"
#include "ui/block_diagram.h"
#include "ui/design_document.h"

using waterbed::ui::BlockDiagram;
using waterbed::ui::DesignDocument;
using Figure = waterbed::ui::BlockDiagram::Figure;

Q_DECLARE_METATYPE(Figure)

namespace {

QString num(double v) {
    return QString::number(v, 'g', 6);
}

const QStringList kJunctions = {"SumR", "SumU", "SumD", "SumDr"};

bool isJunction(const QString& id) {
    return kJunctions.contains(id);
}

QPalette darkPalette() {
    QPalette p;
    p.setColor(QPalette::Window, QColor(40, 42, 46));
    p.setColor(QPalette::WindowText, QColor(230, 230, 230));
    p.setColor(QPalette::Base, QColor(28, 30, 33));
    p.setColor(QPalette::Text, QColor(235, 235, 235));
    p.setColor(QPalette::Button, QColor(55, 57, 61));
    p.setColor(QPalette::ButtonText, QColor(230, 230, 230));
    p.setColor(QPalette::Highlight, QColor(64, 140, 230));
    return p;
}

}  // namespace

class TestBlockDiagram : public QObject {
    Q_OBJECT
private slots:
    void layoutInsideWithoutOverlap_data();
    void layoutInsideWithoutOverlap();
    void hoverEmitsCurveId_data();
    void hoverEmitsCurveId();
    void qTextShowsCurrentSos();
    void qTextFollowsAlpha();
    void clickEmitsActivated();
    void fig7HasAdaptationBlocks();
    void paaTextFollowsScenario();
    void toggleButtonsSwitchFigure();
    void labelsFitTheirBlocks_data();
    void labelsFitTheirBlocks();
    void paletteColours();
    void screenshots();
};

void TestBlockDiagram::layoutInsideWithoutOverlap_data() {
    QTest::addColumn<Figure>("figure");
    QTest::addColumn<QSize>("size");
    QTest::addColumn<double>("fontScale");
    for (const Figure f : {Figure::Fig1, Figure::Fig7}) {
        const char* name = f == Figure::Fig1 ? "fig1" : "fig7";
        QTest::addRow("%s-min", name) << f << QSize(600, 300) << 1.0;
        QTest::addRow("%s-large", name) << f << QSize(1600, 900) << 1.0;
        QTest::addRow("%s-wide", name) << f << QSize(1600, 300) << 1.0;
        QTest::addRow("%s-tall", name) << f << QSize(600, 900) << 1.0;
        QTest::addRow("%s-min-presentation", name) << f << QSize(600, 300) << 2.0;
        QTest::addRow("%s-large-presentation", name) << f << QSize(1600, 900) << 2.0;
    }
}

void TestBlockDiagram::layoutInsideWithoutOverlap() {
    QFETCH(Figure, figure);
    QFETCH(QSize, size);
    QFETCH(double, fontScale);
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    QFont f = dut.font();
    f.setPointSizeF(f.pointSizeF() * fontScale);
    dut.setFont(f);
    dut.setFigure(figure);
    dut.resize(size);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    const QStringList ids = dut.blockIds();
    QCOMPARE(ids.size(), figure == Figure::Fig1 ? 9 : 11);
    const QRectF area = dut.rect();
    for (const QString& id : ids) {
        const QRectF r = dut.blockRect(id);
        QVERIFY2(r.isValid() && area.contains(r), qPrintable(id));
        QVERIFY2(r.width() >= 8 && r.height() >= 8, qPrintable(id));
    }
    for (qsizetype i = 0; i < ids.size(); ++i) {
        for (qsizetype j = i + 1; j < ids.size(); ++j) {
            QVERIFY2(!dut.blockRect(ids[i]).intersects(dut.blockRect(ids[j])),
                     qPrintable(ids[i] + " / " + ids[j]));
        }
    }
    // Blocks stay out of the figure buttons and the info panel.
    for (QWidget* child : dut.findChildren<QWidget*>(Qt::FindDirectChildrenOnly)) {
        for (const QString& id : ids) {
            QVERIFY2(!dut.blockRect(id).intersects(QRectF(child->geometry())), qPrintable(id));
        }
    }
    // The layout scales with the widget.
    if (size.width() >= 1600) {
        QVERIFY(dut.blockRect("SumDr").center().x() > 0.4 * size.width());
        QVERIFY(dut.blockRect("P").right() > 0.6 * size.width());
    }
}

void TestBlockDiagram::hoverEmitsCurveId_data() {
    QTest::addColumn<Figure>("figure");
    QTest::addColumn<QString>("block");
    QTest::addColumn<QString>("curve");
    QTest::newRow("Q") << Figure::Fig1 << "Q"
                       << "Q";
    QTest::newRow("C") << Figure::Fig1 << "C"
                       << "S0";
    QTest::newRow("P") << Figure::Fig1 << "P"
                       << "S0";
    QTest::newRow("PnInv") << Figure::Fig1 << "PnInv"
                           << "Bound";
    QTest::newRow("Delay") << Figure::Fig1 << "Delay"
                           << "OneMinusZmQ";
    QTest::newRow("SumDr") << Figure::Fig1 << "SumDr"
                           << "OneMinusZmQ";
    QTest::newRow("SumU") << Figure::Fig1 << "SumU"
                          << "OneMinusZmQ";
    QTest::newRow("SumD") << Figure::Fig1 << "SumD"
                          << "S";
    QTest::newRow("SumR") << Figure::Fig1 << "SumR"
                          << "S0";
    QTest::newRow("PAA") << Figure::Fig7 << "PAA"
                         << "Q";
    QTest::newRow("NoiseReduction") << Figure::Fig7 << "NoiseReduction"
                                    << "S0";
    QTest::newRow("Q-fig7") << Figure::Fig7 << "Q"
                            << "Q";
}

void TestBlockDiagram::hoverEmitsCurveId() {
    QFETCH(Figure, figure);
    QFETCH(QString, block);
    QFETCH(QString, curve);
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.setFigure(figure);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QSignalSpy hovered(&dut, &BlockDiagram::blockHovered);
    QTest::mouseMove(&dut, QPoint(2, dut.height() / 2));  // empty margin
    QCOMPARE(dut.hoveredBlock(), QString());
    hovered.clear();
    QTest::mouseMove(&dut, dut.blockRect(block).center().toPoint());
    QCOMPARE(dut.hoveredBlock(), block);
    QCOMPARE(hovered.count(), 1);
    QCOMPARE(hovered.at(0).at(0).toString(), curve);
    QCOMPARE(BlockDiagram::curveIdFor(block), curve);
    // The info panel shows the block's text.
    const QString firstLine = dut.blockText(block).section('\n', 0, 0);
    QVERIFY(!firstLine.isEmpty());
    QVERIFY2(dut.infoText().contains(curve), qPrintable(dut.infoText()));
    // Leaving the block: empty id.
    QTest::mouseMove(&dut, QPoint(2, dut.height() / 2));
    QCOMPARE(hovered.count(), 2);
    QCOMPARE(hovered.at(1).at(0).toString(), QString());
    QCOMPARE(dut.hoveredBlock(), QString());
}

void TestBlockDiagram::qTextShowsCurrentSos() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QTest::mouseMove(&dut, dut.blockRect("Q").center().toPoint());
    const waterbed::Sos& sos = doc.built().loop.q.qSos();
    QVERIFY(!sos.sections().empty());
    const waterbed::Biquad& s0 = sos.sections().front();
    const QString row =
        QStringLiteral("[%1, %2, %3, %4, %5, %6]")
            .arg(num(s0.b0), num(s0.b1), num(s0.b2), num(s0.a0), num(s0.a1), num(s0.a2));
    const QString text = dut.blockText("Q");
    QVERIFY2(text.contains(row), qPrintable(row + "\n" + text));
    QVERIFY(text.contains("gain = " + num(sos.gain())));
    const int order =
        std::max(doc.built().loop.q.qNum().degree(), doc.built().loop.q.qDen().degree());
    QVERIFY(text.contains(QStringLiteral("order %1").arg(order)));
    QVERIFY(dut.infoText().contains(row));
    // The plant and the nominal inverse show their expanded coefficients.
    const waterbed::Polynomial pDen = doc.built().loop.plant.denX();
    QVERIFY(dut.blockText("P").contains(num(pDen[1] < 0 ? -pDen[1] : pDen[1]) + " z^-1"));
    // z^-m Phat^-1 = (1 - 2 z^-1 + z^-2) / (3.47667e-07 + 2.78133e-07 z^-1) for the preset.
    const waterbed::Polynomial invDen = doc.built().loop.zmPhatInv.denX();
    QVERIFY(invDen.size() >= 2);
    const QString invText = dut.blockText("PnInv");
    QVERIFY2(invText.contains("(" + num(invDen[0])), qPrintable(invText));
    QVERIFY2(invText.contains(num(std::abs(invDen[1])) + " z^-1)"), qPrintable(invText));
    QVERIFY(dut.blockText("Delay").contains(QStringLiteral("m = %1").arg(doc.built().inverse.m)));
    const waterbed::Polynomial cNum = doc.built().loop.controller.numX();
    QVERIFY(dut.blockText("C").contains(num(cNum[0])));
}

void TestBlockDiagram::qTextFollowsAlpha() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QTest::mouseMove(&dut, QPoint(2, dut.height() / 2));
    QTest::mouseMove(&dut, dut.blockRect("Q").center().toPoint());
    QCOMPARE(dut.hoveredBlock(), QString("Q"));
    const QString before = dut.blockText("Q");
    const QString infoBefore = dut.infoText();
    QVERIFY(doc.setAlpha(0.95));
    doc.recomputeNow();
    const QString after = dut.blockText("Q");
    QVERIFY(after != before);
    QVERIFY(after.contains("alpha = 0.95"));
    const waterbed::Biquad& s0 = doc.built().loop.q.qSos().sections().front();
    QVERIFY2(after.contains(num(s0.a1)), qPrintable(after));
    // The info panel follows doc->changed() while the block stays hovered.
    QVERIFY(dut.infoText() != infoBefore);
    QVERIFY(dut.infoText().contains(num(s0.a1)));
}

void TestBlockDiagram::clickEmitsActivated() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QSignalSpy activated(&dut, &BlockDiagram::blockActivated);
    QTest::mouseClick(&dut, Qt::LeftButton, {}, dut.blockRect("PnInv").center().toPoint());
    QCOMPARE(activated.count(), 1);
    QCOMPARE(activated.at(0).at(0).toString(), QString("Bound"));
    QCOMPARE(dut.selectedBlock(), QString("PnInv"));
    // The pinned block stays in the panel after the mouse leaves.
    QTest::mouseMove(&dut, QPoint(2, dut.height() / 2));
    QCOMPARE(dut.hoveredBlock(), QString());
    QVERIFY(dut.infoText().contains("Phat^-1") || dut.infoText().contains("P\u0302"));
    QVERIFY(dut.infoText().contains("robust stability"));
    QTest::mouseClick(&dut, Qt::LeftButton, {}, dut.blockRect("P").center().toPoint());
    QCOMPARE(activated.count(), 2);
    QCOMPARE(activated.at(1).at(0).toString(), QString("S0"));
    // Empty space releases the pin.
    QTest::mouseClick(&dut, Qt::LeftButton, {}, QPoint(2, dut.height() / 2));
    QCOMPARE(activated.count(), 3);
    QCOMPARE(activated.at(2).at(0).toString(), QString());
    QCOMPARE(dut.selectedBlock(), QString());
    QVERIFY(dut.infoText().contains("Hover"));
}

void TestBlockDiagram::fig7HasAdaptationBlocks() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QVERIFY(!dut.blockIds().contains("PAA"));
    QSignalSpy changed(&dut, &BlockDiagram::figureChanged);
    dut.setFigure(Figure::Fig7);
    QCOMPARE(changed.count(), 1);
    const QStringList ids = dut.blockIds();
    QVERIFY(ids.contains("PAA"));
    QVERIFY(ids.contains("NoiseReduction"));
    QVERIFY(ids.contains("Q"));
    // The noise-reduction block shows the simulator's P_n / (1 + P_n C).
    const auto loop = waterbed::sim::LoopDescription::fromProject(doc.project());
    const QString nr = dut.blockText("NoiseReduction");
    QVERIFY2(nr.contains(num(loop.noiseBlock.a.back() < 0 ? -loop.noiseBlock.a.back()
                                                          : loop.noiseBlock.a.back())),
             qPrintable(nr));
    // Defaults when there is no scenario.
    const waterbed::sim::PaaSettings defaults;
    const QString paa = dut.blockText("PAA");
    QVERIFY(paa.contains("default"));
    QVERIFY(paa.contains("lambda = " + num(defaults.lambda)));
    QVERIFY(paa.contains("100 Hz"));  // the design's band as the initial guess
    QVERIFY(dut.blockText("Q").contains("Q(theta)"));
    // Back to Fig. 1: the adaptation blocks are gone.
    dut.setFigure(Figure::Fig1);
    QVERIFY(!dut.blockIds().contains("PAA"));
    QCOMPARE(dut.blockText("PAA"), QString());
}

void TestBlockDiagram::paaTextFollowsScenario() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.setFigure(Figure::Fig7);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    waterbed::sim::Scenario sc;
    sc.tones.push_back({18.0, 1e-3, 0.0, 0.0, -1.0, {}});
    sc.paa.algorithm = waterbed::sim::PaaAlgorithm::Rls;
    sc.paa.lambda = 0.995;
    sc.paa.guessHz = {20.0, 300.0};
    QVERIFY(doc.setScenario(sc, "scenario"));
    doc.recomputeNow();
    QTest::mouseMove(&dut, dut.blockRect("PAA").center().toPoint());
    const QString paa = dut.blockText("PAA");
    QVERIFY2(paa.contains("lambda = 0.995"), qPrintable(paa));
    QVERIFY(paa.contains("RLS"));
    QVERIFY(paa.contains("order n = 2"));
    QVERIFY(paa.contains("20, 300 Hz"));
    QVERIFY(dut.infoText().contains("0.995"));
}

void TestBlockDiagram::toggleButtonsSwitchFigure() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(900, 480);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QToolButton* fig7 = nullptr;
    QToolButton* fig1 = nullptr;
    for (QToolButton* b : dut.findChildren<QToolButton*>()) {
        if (b->text().contains("Fig. 7")) {
            fig7 = b;
        } else if (b->text().contains("Fig. 1")) {
            fig1 = b;
        }
    }
    QVERIFY(fig1 && fig7);
    QVERIFY(fig1->isChecked());
    QTest::mouseClick(fig7, Qt::LeftButton);
    QCOMPARE(dut.figure(), Figure::Fig7);
    QVERIFY(fig7->isChecked() && !fig1->isChecked());
    QVERIFY(dut.blockIds().contains("PAA"));
    QTest::mouseClick(fig1, Qt::LeftButton);
    QCOMPARE(dut.figure(), Figure::Fig1);
    QVERIFY(!dut.blockIds().contains("PAA"));
}

void TestBlockDiagram::labelsFitTheirBlocks_data() {
    QTest::addColumn<Figure>("figure");
    QTest::addColumn<QSize>("size");
    QTest::addColumn<double>("fontScale");
    for (const Figure f : {Figure::Fig1, Figure::Fig7}) {
        const char* name = f == Figure::Fig1 ? "fig1" : "fig7";
        QTest::addRow("%s-min", name) << f << QSize(600, 300) << 1.0;
        QTest::addRow("%s-large", name) << f << QSize(1600, 900) << 1.0;
        QTest::addRow("%s-min-presentation", name) << f << QSize(600, 300) << 1.8;
        QTest::addRow("%s-large-presentation", name) << f << QSize(1600, 900) << 2.0;
    }
}

void TestBlockDiagram::labelsFitTheirBlocks() {
    QFETCH(Figure, figure);
    QFETCH(QSize, size);
    QFETCH(double, fontScale);
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    QFont f = dut.font();
    f.setPointSizeF(f.pointSizeF() * fontScale);
    dut.setFont(f);
    dut.setFigure(figure);
    dut.resize(size);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    const QFontMetricsF fm(dut.labelFont());
    for (const QString& id : dut.blockIds()) {
        if (isJunction(id)) {
            continue;
        }
        const QRectF r = dut.blockRect(id);
        const QString label = dut.blockLabel(id);
        QVERIFY2(!label.isEmpty(), qPrintable(id));
        QVERIFY2(r.contains(dut.labelRect(id)), qPrintable(id));
        QVERIFY2(fm.height() < r.height(), qPrintable(id));
        // The label without markup at full size ("z-m P-1(z-1)") is at least as wide as the
        // drawn one (superscripts are smaller), so it bounds what is painted.
        QString bare = label;
        bare.remove('^').remove("hat");
        const double plainW = fm.horizontalAdvance(bare);
        QVERIFY2(
            plainW < r.width(),
            qPrintable(QStringLiteral("%1: %2 px in %3 px").arg(id).arg(plainW).arg(r.width())));
    }
    // Presentation fonts are kept where there is room.
    if (size.width() >= 1600) {
        QCOMPARE(dut.labelFont().pointSizeF(), f.pointSizeF());
    }
}

void TestBlockDiagram::paletteColours() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(900, 480);
    for (const QPalette& pal : {QApplication::palette(), darkPalette()}) {
        dut.setPalette(pal);
        const QImage img = dut.grab().toImage();
        // Block interiors are Base, the background is Window (away from labels and edges).
        const QRectF p = dut.blockRect("P");
        const QPoint inside(static_cast<int>(p.left() + 4), static_cast<int>(p.top() + 4));
        QCOMPARE(QColor(img.pixel(inside)).rgb(), pal.color(QPalette::Base).rgb());
        QCOMPARE(QColor(img.pixel(3, dut.blockRect("P").center().toPoint().y())).rgb(),
                 pal.color(QPalette::Window).rgb());
        // Wires are drawn in WindowText: some pixels near it exist along the C -> SumU wire.
        const QRectF c = dut.blockRect("C");
        const QRectF su = dut.blockRect("SumU");
        const int y = static_cast<int>(c.center().y());
        const int x = static_cast<int>((c.right() + su.left()) / 2);
        const QColor wire(img.pixel(x, y));
        const QColor fg = pal.color(QPalette::WindowText);
        QVERIFY2(std::abs(wire.lightness() - fg.lightness()) < 60,
                 qPrintable(QStringLiteral("%1 vs %2").arg(wire.name(), fg.name())));
    }
}

void TestBlockDiagram::screenshots() {
    const QString dir = qEnvironmentVariable("WATERBED_DIAGRAM_SHOTS");
    if (dir.isEmpty()) {
        QSKIP("set WATERBED_DIAGRAM_SHOTS=DIR to write the screenshots");
    }
    DesignDocument doc(waterbed::preset("wafer-stage"));
    BlockDiagram dut(&doc);
    dut.resize(1000, 520);
    dut.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dut));
    QTest::mouseMove(&dut, dut.blockRect("Q").center().toPoint());
    QVERIFY(dut.grab().save(dir + "/diagram_fig1.png"));
    dut.setFigure(Figure::Fig7);
    QTest::mouseMove(&dut, dut.blockRect("PAA").center().toPoint());
    QVERIFY(dut.grab().save(dir + "/diagram_fig7.png"));
    dut.resize(600, 300);
    QTest::mouseMove(&dut, dut.blockRect("NoiseReduction").center().toPoint());
    QVERIFY(dut.grab().save(dir + "/diagram_fig7_min.png"));
    dut.setFigure(Figure::Fig1);
    QTest::mouseMove(&dut, dut.blockRect("PnInv").center().toPoint());
    QVERIFY(dut.grab().save(dir + "/diagram_fig1_min.png"));
    dut.setPalette(darkPalette());
    dut.resize(1000, 520);
    dut.setFigure(Figure::Fig7);
    QTest::mouseMove(&dut, dut.blockRect("Q").center().toPoint());
    QVERIFY(dut.grab().save(dir + "/diagram_fig7_dark.png"));
    const QRect qZoom = dut.blockRect("Q").adjusted(-40, -30, 40, 30).toRect();
    QVERIFY(dut.grab(qZoom).scaled(qZoom.size() * 4).save(dir + "/diagram_zoom_q.png"));
    QFont f = dut.font();
    f.setPointSizeF(f.pointSizeF() * 2);
    dut.setFont(f);
    QVERIFY(dut.grab().save(dir + "/diagram_fig7_presentation.png"));
    dut.resize(600, 300);
    QVERIFY(dut.grab().save(dir + "/diagram_fig7_min_presentation.png"));
    dut.resize(1600, 900);
    QVERIFY(dut.grab().save(dir + "/diagram_fig7_large_presentation.png"));
}

QTEST_MAIN(TestBlockDiagram)
#include "tst_block_diagram.moc"
