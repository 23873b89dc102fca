// `waterbed render`: a PNG of the requested size with real content; bad sizes are refused.

#include <QImage>
#include <QProcess>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

#include "run_waterbed.h"

class TestRender : public QObject {
    Q_OBJECT
private slots:
    void writesNonBlankPngOfRequestedSize();
    void badSizeIsRefused();
};

void TestRender::writesNonBlankPngOfRequestedSize() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString out = dir.filePath(QStringLiteral("design.png"));
    QByteArray err;
    QCOMPARE(
        runWaterbed({"render", "--preset", "wafer-stage", "--out", out, "--size", "900x640"}, &err),
        0);
    QImage image(out);
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), QSize(900, 640));
    // Plots, text and controls: many distinct colours, and no colour covers almost everything.
    QHash<QRgb, int> histogram;
    for (int y = 0; y < image.height(); y += 2) {
        for (int x = 0; x < image.width(); x += 2) {
            ++histogram[image.pixel(x, y)];
        }
    }
    QVERIFY2(histogram.size() > 50, qPrintable(QString::number(histogram.size())));
    int most = 0;
    for (const int n : std::as_const(histogram)) {
        most = std::max(most, n);
    }
    QVERIFY(most < (image.width() / 2) * (image.height() / 2) * 9 / 10);
}

void TestRender::badSizeIsRefused() {
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("x.png"));
    QByteArray err;
    QCOMPARE(runWaterbed(
                 {"render", "--preset", "wafer-stage", "--out", out, "--size", "12x9999999"}, &err),
             2);
    QVERIFY2(err.contains("--size"), err.constData());
    QVERIFY(!QFile::exists(out));
    QCOMPARE(runWaterbed({"render", "--preset", "no-such-preset", "--out", out}, &err), 2);
    QVERIFY(!QFile::exists(out));
}

QTEST_GUILESS_MAIN(TestRender)
#include "tst_render.moc"
