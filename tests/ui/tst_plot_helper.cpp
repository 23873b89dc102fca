// plot_helper: per-pixel-column decimation keeps every column's extent; clamping keeps NaN and
// infinities out of the charts.

#include <QTest>
#include <cmath>
#include <limits>
#include <random>

#include "ui/plot_helper.h"

using waterbed::ui::clampedPoints;
using waterbed::ui::decimateColumns;

class TestPlotHelper : public QObject {
    Q_OBJECT
private slots:
    void decimationKeepsColumnExtents_data();
    void decimationKeepsColumnExtents();
    void shortInputIsUntouched();
    void clampingRemovesNonFinite();
};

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

QTEST_MAIN(TestPlotHelper)
#include "tst_plot_helper.moc"
