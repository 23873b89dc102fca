// plot_helper: per-pixel-column decimation keeps every column's extent; the curve simplifier
// keeps every dropped point within its pixel tolerance; clamping keeps NaN and infinities out of
// the charts; grid colours are opaque.

#include <QTest>
#include <cmath>
#include <limits>
#include <random>

#include "ui/plot_helper.h"

using waterbed::ui::clampedPoints;
using waterbed::ui::decimateColumns;
using waterbed::ui::PixelMap;
using waterbed::ui::simplifyCurve;

class TestPlotHelper : public QObject {
    Q_OBJECT
private slots:
    void decimationKeepsColumnExtents_data();
    void decimationKeepsColumnExtents();
    void shortInputIsUntouched();
    void clampingRemovesNonFinite();
    void simplifiedCurveStaysWithinTolerance_data();
    void simplifiedCurveStaysWithinTolerance();
    void simplifierKeepsStraightLineEnds();
    void simplifierKeepsVerticalSteps();
    void mixedColoursAreOpaque();
};

namespace {

/// The largest vertical pixel distance from a point of `pts` to the polyline `kept` (a
/// subsequence of `pts`), or infinity if `kept` is not a subsequence with the same ends.
double maxDeviationPx(const QList<QPointF>& pts, const QList<QPointF>& kept, const PixelMap& map) {
    if (kept.isEmpty() || kept.constFirst() != pts.constFirst() ||
        kept.constLast() != pts.constLast()) {
        return std::numeric_limits<double>::infinity();
    }
    double worst = 0;
    qsizetype k = 0;  // kept[k] is the last kept point at or before pts[i]
    for (qsizetype i = 0; i < pts.size(); ++i) {
        if (k + 1 < kept.size() && pts[i] == kept[k + 1]) {
            ++k;
            continue;
        }
        if (pts[i] == kept[k]) {
            continue;
        }
        if (k + 1 >= kept.size()) {
            return std::numeric_limits<double>::infinity();
        }
        const QPointF a = map(kept[k]), b = map(kept[k + 1]), p = map(pts[i]);
        if (!(b.x() > a.x())) {
            return std::numeric_limits<double>::infinity();
        }
        const double t = (p.x() - a.x()) / (b.x() - a.x());
        worst = std::max(worst, std::abs(a.y() + t * (b.y() - a.y()) - p.y()));
    }
    return worst;
}

}  // namespace

void TestPlotHelper::decimationKeepsColumnExtents_data() {
    QTest::addColumn<bool>("logKey");
    QTest::newRow("log") << true;
    QTest::newRow("linear") << false;
}

void TestPlotHelper::decimationKeepsColumnExtents() {
    QFETCH(bool, logKey);
    // A noisy curve with a deep, narrow notch, denser than the pixels.
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    QList<QPointF> pts;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double x = logKey ? 0.1 * std::pow(10.0, 4.0 * i / (n - 1)) : 1250.0 * i / (n - 1);
        const double notch = std::abs(x - 100.0) < 0.05 ? -300.0 : 0.0;
        pts.append(QPointF(x, noise(rng) + notch));
    }
    const double lo = logKey ? 0.5 : 10.0;  // the first points lie left of the range
    const double hi = logKey ? 900.0 : 1200.0;
    const int columns = 300;
    const QList<QPointF> out = decimateColumns(pts, lo, hi, columns, logKey);
    QVERIFY(out.size() < pts.size() / 4);

    // Every output point is an input point, in the original order.
    qsizetype j = 0;
    for (const QPointF& p : out) {
        while (j < pts.size() && pts[j] != p) {
            ++j;
        }
        QVERIFY2(j < pts.size(), "output point not found in order");
    }
    // For each column, min and max of the input appear in the output.
    const auto key = [&](double x) { return logKey ? std::log(x) : x; };
    const auto column = [&](double x) {
        return static_cast<int>(std::floor((key(x) - key(lo)) / (key(hi) - key(lo)) * columns));
    };
    std::vector<double> inMin(columns, 1e300), inMax(columns, -1e300);
    std::vector<double> outMin(columns, 1e300), outMax(columns, -1e300);
    int outside = 0, outsideKept = 0;
    for (const QPointF& p : pts) {
        const int c = column(p.x());
        if (c < 0 || c >= columns) {
            ++outside;
            continue;
        }
        inMin[c] = std::min(inMin[c], p.y());
        inMax[c] = std::max(inMax[c], p.y());
    }
    for (const QPointF& p : out) {
        const int c = column(p.x());
        if (c < 0 || c >= columns) {
            ++outsideKept;
            continue;
        }
        outMin[c] = std::min(outMin[c], p.y());
        outMax[c] = std::max(outMax[c], p.y());
    }
    QCOMPARE(outsideKept, outside);
    QVERIFY(out.size() <= 2 * columns + outside + 2);
    for (int c = 0; c < columns; ++c) {
        QCOMPARE(outMin[c], inMin[c]);
        QCOMPARE(outMax[c], inMax[c]);
    }
    // The notch bottom survives.
    double deepest = 0;
    for (const QPointF& p : out) {
        deepest = std::min(deepest, p.y());
    }
    QVERIFY(deepest < -290.0);
    // Endpoints survive, so the curve spans the same x range.
    QCOMPARE(out.constFirst(), pts.constFirst());
    QCOMPARE(out.constLast(), pts.constLast());
}

void TestPlotHelper::shortInputIsUntouched() {
    const QList<QPointF> pts = {{1, 1}, {2, 3}, {3, 2}};
    QCOMPARE(decimateColumns(pts, 1, 3, 100, true), pts);
}

void TestPlotHelper::clampingRemovesNonFinite() {
    const double inf = std::numeric_limits<double>::infinity();
    const QList<QPointF> pts = clampedPoints({1, 2, 3, 4}, {std::nan(""), inf, -inf, 5.0}, -10, 10);
    QCOMPARE(pts.size(), 4);
    QCOMPARE(pts[0].y(), -10.0);
    QCOMPARE(pts[1].y(), 10.0);
    QCOMPARE(pts[2].y(), -10.0);
    QCOMPARE(pts[3].y(), 5.0);
}

void TestPlotHelper::simplifiedCurveStaysWithinTolerance_data() {
    QTest::addColumn<bool>("logKey");
    QTest::addColumn<double>("tolerance");
    QTest::addColumn<double>("noise");
    QTest::newRow("log, smooth, 0.25 px") << true << 0.25 << 0.0;
    QTest::newRow("log, noisy, 0.25 px") << true << 0.25 << 0.5;
    QTest::newRow("linear, smooth, 0.5 px") << false << 0.5 << 0.0;
    QTest::newRow("linear, noisy, 1 px") << false << 1.0 << 3.0;
}

void TestPlotHelper::simplifiedCurveStaysWithinTolerance() {
    QFETCH(bool, logKey);
    QFETCH(double, tolerance);
    QFETCH(double, noise);
    // A response-like curve: resonances and notches on a log grid from 1 Hz to 5 kHz, in dB.
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss(0.0, 1.0);
    QList<QPointF> pts;
    const int n = 6000;
    for (int i = 0; i < n; ++i) {
        const double f = std::pow(10.0, 3.7 * i / (n - 1));
        double db = -20.0 * std::log10(1.0 + f / 300.0);
        for (const double f0 : {60.0, 420.0, 1800.0}) {
            db -= 40.0 / (1.0 + std::pow((f - f0) / (0.01 * f0), 2));
        }
        pts.append(QPointF(f, db + noise * gauss(rng)));
    }
    PixelMap map;
    map.logKey = logKey;
    map.xLo = logKey ? 0.0 : 1.0;
    map.sx = logKey ? 800.0 / 3.7 : 800.0 / 5000.0;
    map.yLo = -100.0;
    map.sy = 400.0 / 120.0;
    const QList<QPointF> kept = simplifyCurve(pts, map, tolerance);
    QVERIFY(kept.size() < pts.size());
    QVERIFY2(maxDeviationPx(pts, kept, map) <= tolerance * (1 + 1e-9),
             qPrintable(QString::number(maxDeviationPx(pts, kept, map))));
    if (noise == 0.0) {
        // Smooth: far fewer points than pixels.
        QVERIFY2(kept.size() < 400, qPrintable(QString::number(kept.size())));
    }
}

void TestPlotHelper::simplifierKeepsStraightLineEnds() {
    QList<QPointF> line;
    for (int i = 0; i <= 1000; ++i) {
        line.append(QPointF(i, 0.5 * i - 3));
    }
    const QList<QPointF> kept = simplifyCurve(line, PixelMap{}, 0.01);
    QCOMPARE(kept.size(), 2);
    QCOMPARE(kept.constFirst(), line.constFirst());
    QCOMPARE(kept.constLast(), line.constLast());
}

void TestPlotHelper::simplifierKeepsVerticalSteps() {
    // Two points at the same x (a column's minimum and maximum) must both survive.
    const QList<QPointF> step = {{0, 0}, {1, 0}, {2, 0}, {2, 10}, {3, 10}, {4, 10}};
    const QList<QPointF> kept = simplifyCurve(step, PixelMap{}, 0.25);
    QVERIFY(kept.contains(QPointF(2, 0)));
    QVERIFY(kept.contains(QPointF(2, 10)));
    QVERIFY(maxDeviationPx(step, kept, PixelMap{}) <= 0.25);
    QCOMPARE(kept.size(), 4);
}

void TestPlotHelper::mixedColoursAreOpaque() {
    const QColor base(Qt::white), text(0x20, 0x20, 0x20);
    const QColor m = waterbed::ui::mixColors(base, text, 0.15);
    QCOMPARE(m.alpha(), 255);
    QVERIFY(std::abs(m.redF() - (1.0 - 0.15 * (1.0 - text.redF()))) < 1e-3);
    QCOMPARE(waterbed::ui::mixColors(base, text, 0.0).rgb(), base.rgb());
    QCOMPARE(waterbed::ui::mixColors(base, text, 1.0).rgb(), text.rgb());
}

QTEST_MAIN(TestPlotHelper)
#include "tst_plot_helper.moc"
