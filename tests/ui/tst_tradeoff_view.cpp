// Issue 16 sec. 3 in the window: the trade-off tab (the curves of every family, the star at the
// current design, the specification's region; a click applies a design as one undo step, one
// undo restores) and the robust-margin mask on the Robust stability plot.

#include <QAreaSeries>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTabWidget>
#include <QUndoStack>

#include "core/design.h"
#include "core/requirements.h"
#include "core/tradeoff.h"
#include "ui/requirement_masks.h"
#include "ui/tradeoff_view.h"
#include "window_fixture.h"

using namespace window_test;
using waterbed::Method;
using waterbed::Requirements;
using waterbed::TradeoffAxis;
using waterbed::ui::RobustMask;
using waterbed::ui::TradeoffView;

class TestTradeoffView : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_tradeoff_view"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void curvesOfEveryFamily();
    void specificationIsTheRegionThatMeetsIt();
    void starIsTheCurrentDesign();
    void clickAppliesTheDesignAndOneUndoRestores();
    void bandEditsSweepOnceAndKeepTheLastCurves();
    void robustMarginMaskTurnsRed();

private:
    TradeoffView* view() const { return m_dut->plots()->tradeoff(); }
    /// Shows the Trade-off tab and waits for its curves.
    void showTradeoff() {
        m_dut->plots()->showTradeoff(true);
        QVERIFY(view()->isVisible());
        settle();
        view()->waitForSweep();
    }
    void requireThirtyOverTen() {
        Requirements r;
        r.bands = {{100.0, 30.0, 10.0, waterbed::RequirementResponse::OneMinusZmQ}};
        r.maxAmplificationDb = 3.0;
        QVERIFY(m_doc->setRequirements(r, QStringLiteral("test")));
        settle();
    }
    /// The viewport pixel of data point (x, y) of the trade-off plot.
    QPoint pixelOf(double x, double y) const {
        const PlotView* p = view()->plot();
        return viewportPoint(p, p->chart()->mapToPosition(QPointF(x, y), view()->curveSeries(0)));
    }
};

void TestTradeoffView::curvesOfEveryFamily() {
    showTradeoff();
    const waterbed::Tradeoff& t = view()->tradeoff();
    // The wafer stage: direct, g = 1, eta off: direct, multi-Q, eta 0.5 and g 0.9 (defaults).
    QCOMPARE(t.curves.size(), std::size_t{4});
    QCOMPARE(t.axis, TradeoffAxis::WidthHz);
    QCOMPARE(t.currentCurve, 0);
    const QStringList names{QStringLiteral("direct"), QStringLiteral("multi-Q"),
                            QStringLiteral("with eta = 0.5 (default)"),
                            QStringLiteral("with g = 0.9 (default)")};
    for (int i = 0; i < 4; ++i) {
        QLineSeries* s = view()->curveSeries(i);
        QVERIFY(s->isVisible());
        QCOMPARE(s->name(), names[i]);
        QCOMPARE(s->count(), waterbed::kTradeoffPoints);
        QCOMPARE(s->at(3), QPointF(t.curves[static_cast<std::size_t>(i)].points[3].x,
                                   t.curves[static_cast<std::size_t>(i)].points[3].peakDb));
    }
    QVERIFY(!view()->curveSeries(4)->isVisible());
    QCOMPARE(view()->plot()->frequencyAxis()->titleText(),
             QStringLiteral("-3 dB attenuation width (Hz, narrowest band)"));
    QVERIFY(view()->caption().contains(QStringLiteral("eta = 0.5 is a default")));
    QVERIFY(view()->caption().contains(QStringLiteral("g = 0.9 is a default")));
    // No requirements: nothing to draw for them.
    QVERIFY(!view()->specificationRegion()->isVisible());
}

void TestTradeoffView::specificationIsTheRegionThatMeetsIt() {
    showTradeoff();
    requireThirtyOverTen();
    view()->waitForSweep();
    const waterbed::Tradeoff& t = view()->tradeoff();
    QCOMPARE(t.axis, TradeoffAxis::AttenuationDb);
    QCOMPARE(view()->plot()->frequencyAxis()->titleText(),
             QStringLiteral("Attenuation over the required widths (dB, worst band)"));
    QVERIFY(view()->specificationRegion()->isVisible());
    QCOMPARE(view()->specificationMarker()->points(), QList<QPointF>{QPointF(30.0, 3.0)});
    QCOMPARE(view()->specificationMarker()->name(),
             QStringLiteral("specification (30 dB, peak ≤ 3 dB)"));
    // The region: x from the demand, y up to the cap.
    const QList<QPointF> up = view()->specificationRegion()->upperSeries()->points();
    QCOMPARE(up.front(), QPointF(30.0, 3.0));
    QCOMPARE(up.back().y(), 3.0);
    QVERIFY(up.back().x() > 30.0);
}

void TestTradeoffView::starIsTheCurrentDesign() {
    showTradeoff();
    requireThirtyOverTen();
    view()->waitForSweep();
    const auto expected = [this] {
        return waterbed::tradeoffPoint(waterbed::QDesign::design(m_doc->project().design),
                                       m_doc->project().requirements);
    };
    QCOMPARE(view()->currentMarker()->count(), 1);
    waterbed::TradeoffPoint e = expected();
    QCOMPARE(view()->currentMarker()->at(0), QPointF(e.x, e.peakDb));

    // Alpha alone moves the star; the curves are not swept again.
    const QList<QPointF> before = view()->curveSeries(0)->points();
    QVERIFY(m_doc->setAlpha(0.9));
    settle();
    view()->waitForSweep();
    e = expected();
    QCOMPARE(e.alpha, 0.9);
    QCOMPARE(view()->tradeoff().current.alpha, 0.9);
    QCOMPARE(view()->currentMarker()->at(0), QPointF(e.x, e.peakDb));
    QCOMPARE(view()->curveSeries(0)->points(), before);
}

void TestTradeoffView::clickAppliesTheDesignAndOneUndoRestores() {
    showTradeoff();
    requireThirtyOverTen();
    view()->waitForSweep();
    const waterbed::DesignSpec before = m_doc->project().design;
    const int steps = m_doc->undoStack()->count();
    // A point of the multi-Q curve.
    const waterbed::TradeoffCurve& c = view()->tradeoff().curves[1];
    QCOMPARE(c.family.kind, waterbed::TradeoffFamily::Kind::MultiQ);
    const waterbed::TradeoffPoint p = c.points[30];
    const QPoint at = pixelOf(p.x, p.peakDb);
    const auto picked = view()->pointAt(at);
    QVERIFY(picked);
    QCOMPARE(picked->first, 1);
    QCOMPARE(picked->second, 30);
    QVERIFY(view()->plot()->hoverText(at).contains(QStringLiteral("multi-Q, alpha = ")));

    QWidget* vp = view()->plot()->viewport();
    sendMouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    sendMouse(vp, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
    settle();
    QCOMPARE(m_doc->undoStack()->count(), steps + 1);
    QCOMPARE(m_doc->project().design.alpha, p.alpha);
    QCOMPARE(m_doc->project().design.method, Method::MultiQ);
    QCOMPARE(m_doc->project().design.bandsHz, before.bandsHz);
    QVERIFY(m_doc->undoStack()->undoText().startsWith(QStringLiteral("Trade-off: multi-Q")));
    // The star follows to the design applied (a new family: the curves are swept again).
    view()->waitForSweep();
    QCOMPARE(view()->tradeoff().currentCurve, 1);
    QCOMPARE(view()->currentMarker()->at(0), QPointF(p.x, p.peakDb));

    m_doc->undoStack()->undo();
    settle();
    QCOMPARE(m_doc->project().design, before);
    QCOMPARE(m_doc->undoStack()->index(), steps);

    // A click away from every curve changes nothing; a drag pans, it does not apply.
    const QPoint off = viewportPoint(view()->plot(),
                                     view()->plot()->chart()->plotArea().topLeft() + QPointF(3, 3));
    QVERIFY(!view()->pointAt(off));
    sendMouse(vp, QEvent::MouseButtonPress, off, Qt::LeftButton, Qt::LeftButton);
    sendMouse(vp, QEvent::MouseButtonRelease, off, Qt::LeftButton, Qt::NoButton);
    sendMouse(vp, QEvent::MouseButtonPress, at + QPoint(-40, 0), Qt::LeftButton, Qt::LeftButton);
    sendMouse(vp, QEvent::MouseMove, at, Qt::NoButton, Qt::LeftButton);
    sendMouse(vp, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
    settle();
    QCOMPARE(m_doc->undoStack()->index(), steps);
    QCOMPARE(m_doc->project().design, before);
}

void TestTradeoffView::bandEditsSweepOnceAndKeepTheLastCurves() {
    showTradeoff();
    const QList<QPointF> before = view()->curveSeries(0)->points();
    QSignalSpy updated(view(), &TradeoffView::updated);
    m_doc->beginGesture();
    for (double hz : {101.0, 102.0, 103.0}) {
        QVERIFY(m_doc->setBandFrequency(0, hz));
        settle();
        // Debounced: the last curves stay while the band moves.
        QVERIFY(view()->pending());
        QCOMPARE(view()->curveSeries(0)->points(), before);
        QCOMPARE(updated.count(), 0);
    }
    m_doc->endGesture();
    QTRY_VERIFY(!view()->pending());
    QVERIFY(updated.count() >= 1);
    QCOMPARE(view()->tradeoff().curves[0].family.spec.bandsHz, std::vector<double>{103.0});
    QVERIFY(view()->curveSeries(0)->points() != before);
}

void TestTradeoffView::robustMarginMaskTurnsRed() {
    RobustMask* mask = m_dut->plots()->findChild<RobustMask*>();
    QVERIFY(mask);
    QVERIFY(!mask->forbidden()->isVisible());
    m_doc->waitForAnalysis();
    // The margin r of the design: 1 - max |Q| / bound.
    const double r = 1.0 - m_doc->analysis().robustMargin.value;
    QVERIFY2(r > 0.1 && r < 0.999, qPrintable(QString::number(r)));
    Requirements req;
    req.minRobustMargin = r - 0.05;  // met
    QVERIFY(m_doc->setRequirements(req, QStringLiteral("test")));
    settle();
    QVERIFY(mask->forbidden()->isVisible());
    QCOMPARE(mask->violatedCount(), 0);
    QCOMPARE(mask->violatedHeightDb(), 0.0);
    // The forbidden region starts (1 - r) below the bound.
    const waterbed::Responses& resp = m_doc->responses();
    const QList<QPointF> low = mask->forbidden()->lowerSeries()->points();
    QCOMPARE(low.size(), static_cast<qsizetype>(resp.hz.size()));
    QVERIFY(std::abs(low[100].y() - (resp.boundDb[100] + 20 * std::log10(1 - (r - 0.05)))) < 1e-9);

    req.minRobustMargin = r + (1 - r) / 2;  // violated: red where |Q| enters
    QVERIFY(m_doc->setRequirements(req, QStringLiteral("test")));
    settle();
    QVERIFY(mask->violatedCount() >= 1);
    QVERIFY(mask->violatedHeightDb() > 0);
    // A wider notch moves |Q| up to the bound: the red grows as alpha falls.
    const double h0 = mask->violatedHeightDb();
    QVERIFY(m_doc->setAlpha(m_doc->project().design.alpha - 0.1));
    settle();
    QVERIFY2(mask->violatedHeightDb() > h0,
             qPrintable(QStringLiteral("%1 vs %2").arg(mask->violatedHeightDb()).arg(h0)));
}

QTEST_MAIN(TestTradeoffView)
#include "tst_tradeoff_view.moc"
