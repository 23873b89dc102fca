// The Implementation group of the design panel (issue 17, section 1) in the real window: the
// target arithmetic is one undo step, the quantized curves appear on the Q, sensitivity and
// waterbed plots with the arithmetic in their legend, a design that fails in 16 bits is warned
// about in the panel and the status bar, and a fraction length that cannot hold the coefficients
// is refused with the field named and the document unchanged.

#include <QComboBox>
#include <QSpinBox>
#include <QUndoStack>
#include <cmath>

#include "core/presets.h"
#include "ui/eliding_label.h"
#include "window_fixture.h"

using namespace window_test;
using waterbed::Arithmetic;

class TestImplementationPanel : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_implementation_panel"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void float32IsOneUndoStepAndDrawsTheQuantizedCurves();
    void sixteenBitsOfTheClusterAreWarnedAbout();
    void aFractionLengthThatCannotHoldIsRefused();

private:
    QComboBox* arith() const {
        return m_dut->findChild<QComboBox*>(QStringLiteral("implArithmetic"));
    }
    void choose(int key) {
        QComboBox* a = arith();
        QVERIFY(a);
        const int i = a->findData(key);
        QVERIFY(i >= 0);
        a->setCurrentIndex(i);
        settle();
    }
};

void TestImplementationPanel::float32IsOneUndoStepAndDrawsTheQuantizedCurves() {
    QVERIFY(!m_doc->project().implementation);
    QLineSeries* q = seriesOf(plot("qPlot"), QStringLiteral("|Q| quantized"));
    QVERIFY(q);
    QVERIFY(!q->isVisible());
    const int steps = m_doc->undoStack()->count();
    choose(1);  // float32
    QVERIFY(m_doc->project().implementation);
    QCOMPARE(m_doc->project().implementation->arithmetic, Arithmetic::Float32);
    QCOMPARE(m_doc->undoStack()->count(), steps + 1);
    // The legend names the arithmetic, on all three plots.
    for (const auto& [name, title] :
         {std::pair{"qPlot", "float32: |Q|"}, std::pair{"sensitivityPlot", "float32: |1 - z^-m Q|"},
          std::pair{"sensitivityPlot", "float32: |S|"},
          std::pair{"waterbedPlot", "float32: ln |1 - z^-m Q|"}}) {
        QLineSeries* s = seriesOf(plot(name), QLatin1String(title));
        QVERIFY2(s, title);
        QVERIFY(s->isVisible());
        QVERIFY(s->points().size() > 10);
        for (const QPointF& p : s->points()) {
            QVERIFY(std::isfinite(p.y()));
        }
    }
    // float32 keeps |Q| of this design to a hair where |Q| is not deep in a notch: the overlay is
    // the quantized Q, not some other curve.
    const waterbed::Responses& r = m_doc->responses();
    const std::vector<double>& qq = m_doc->implementationQDb();
    QCOMPARE(qq.size(), r.qDb.size());
    int compared = 0;
    for (std::size_t i = 0; i < qq.size(); ++i) {
        if (r.qDb[i] > -40.0) {
            QVERIFY2(std::abs(qq[i] - r.qDb[i]) < 0.01,
                     qPrintable(
                         QStringLiteral("%1 Hz: %2 vs %3").arg(r.hz[i]).arg(qq[i]).arg(r.qDb[i])));
            ++compared;
        }
    }
    QVERIFY(compared > 100);
    // |S| with the DOB (Y eq. 9) from the float32 Q and inverse: the double design's |S| to a hair
    // away from the notches, and not the |1 - z^-m Q| curve drawn beside it.
    const std::vector<double>& sq = m_doc->implementationSDb();
    QCOMPARE(sq.size(), r.sDb.size());
    int sCompared = 0, differsFromOm = 0;
    for (std::size_t i = 0; i < sq.size(); ++i) {
        QVERIFY(std::isfinite(sq[i]));
        if (r.omDb[i] > -20.0) {
            QVERIFY2(std::abs(sq[i] - r.sDb[i]) < 0.01,
                     qPrintable(
                         QStringLiteral("%1 Hz: %2 vs %3").arg(r.hz[i]).arg(sq[i]).arg(r.sDb[i])));
            ++sCompared;
        }
        differsFromOm += std::abs(sq[i] - r.omDb[i]) > 1.0 ? 1 : 0;
    }
    QVERIFY(sCompared > 100);
    QVERIFY(differsFromOm > 100);
    auto* report = m_dut->findChild<QLabel*>(QStringLiteral("implReport"));
    QVERIFY(report->isVisible());
    QVERIFY2(report->text().contains(QStringLiteral("notch moved")), qPrintable(report->text()));
    QVERIFY(report->text().contains(QStringLiteral("every section stable")));

    m_dut->findChild<QAction*>(QStringLiteral("undo"))->trigger();
    settle();
    QVERIFY(!m_doc->project().implementation);
    QCOMPARE(arith()->currentData().toInt(), -1);
    QVERIFY(!seriesOf(plot("qPlot"), QStringLiteral("float32: |Q|"))->isVisible());
}

void TestImplementationPanel::sixteenBitsOfTheClusterAreWarnedAbout() {
    // Issue 17's example: six bands at 1.0 .. 1.5 kHz, fs = 26.4 kHz, alpha = 0.9995.
    waterbed::Project p = waterbed::preset("o-sec2.3-direct");
    p.design.bandsHz = {1000, 1100, 1200, 1300, 1400, 1500};
    p.design.alpha = 0.9995;
    p.design.m = 2;
    QVERIFY(m_doc->loadProject(p, QStringLiteral("cluster")));
    settle();
    choose(1);  // float32 first: every section stays stable (its notches do fill in a little)
    auto* status = m_dut->findChild<waterbed::ui::ElidingLabel*>(QStringLiteral("warningsStatus"));
    QVERIFY(status);
    QVERIFY(m_doc->implementation() && m_doc->implementation()->stable);
    QVERIFY(!status->fullText().contains(QStringLiteral("Q16")));
    choose(16);
    m_doc->waitForAnalysis();
    QCoreApplication::processEvents();
    QVERIFY(m_doc->implementation());
    QVERIFY(!m_doc->implementation()->warnings.empty());
    QVERIFY2(status->fullText().contains(QStringLiteral("implementation Q16 auto")),
             qPrintable(status->fullText()));
    auto* report = m_dut->findChild<QLabel*>(QStringLiteral("implReport"));
    QVERIFY(report->text().contains(QStringLiteral("#c0392b")));  // the warning, in red
    QVERIFY(seriesOf(plot("qPlot"), QStringLiteral("Q16 auto: |Q|"))->isVisible());
    QVERIFY(seriesOf(plot("sensitivityPlot"), QStringLiteral("Q16 auto: |S|"))->isVisible());
}

void TestImplementationPanel::aFractionLengthThatCannotHoldIsRefused() {
    choose(16);
    const auto before = m_doc->project().implementation;
    QVERIFY(before);
    auto* fraction = m_dut->findChild<QSpinBox*>(QStringLiteral("implFraction"));
    QVERIFY(fraction->isEnabled());
    // Q0.15 holds [-1, 1): a section's a1 near -2 does not fit.
    fraction->setValue(15);
    settle();
    QVERIFY(m_doc->project().implementation == before);
    auto* message = m_dut->findChild<QLabel*>(QStringLiteral("implMessage"));
    QVERIFY(message->isVisible());
    QVERIFY2(message->text().contains(QStringLiteral("implementation.fractionLength")),
             qPrintable(message->text()));
    QCOMPARE(fraction->value(), -1);  // the field shows the document again: auto
}

QTEST_MAIN(TestImplementationPanel)
#include "tst_implementation_panel.moc"
