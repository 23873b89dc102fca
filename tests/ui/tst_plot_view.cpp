// One PlotView of the real window: zoom, pan and fit, the hover readout, image export, draft
// rendering during a gesture, pen widths in logical pixels. (Moved from tst_window_features.cpp,
// issue 10; fixture in window_fixture.h.)

#include "window_fixture.h"

using namespace window_test;

class TestPlotView : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_plot_view"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void zoomPanFit();
    void hoverReadout();
    void saveImage();
    void svgLooksLikeThePng_data();
    void svgLooksLikeThePng();
    void draftDuringAGestureOnly();
    void curvePensAreInLogicalPixels();
};

void TestPlotView::zoomPanFit() {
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

void TestPlotView::hoverReadout() {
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

void TestPlotView::saveImage() {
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

namespace {

/// Fraction of pixels whose colours differ by more than `tolerance` in any channel, after both
/// images are blurred by one pixel (antialiasing and text hinting differ between the raster
/// engine and the SVG renderer).
double differingFraction(const QImage& a, const QImage& b, int tolerance) {
    const auto blur = [](const QImage& img) {
        const QImage s = img.convertToFormat(QImage::Format_RGB32);
        QImage out(s.size(), QImage::Format_RGB32);
        for (int y = 0; y < s.height(); ++y) {
            for (int x = 0; x < s.width(); ++x) {
                int r = 0, g = 0, bl = 0, n = 0;
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int xx = std::clamp(x + dx, 0, s.width() - 1);
                        const int yy = std::clamp(y + dy, 0, s.height() - 1);
                        const QRgb p = s.pixel(xx, yy);
                        r += qRed(p);
                        g += qGreen(p);
                        bl += qBlue(p);
                        ++n;
                    }
                }
                out.setPixel(x, y, qRgb(r / n, g / n, bl / n));
            }
        }
        return out;
    };
    const QImage ba = blur(a), bb = blur(b);
    int diff = 0;
    for (int y = 0; y < ba.height(); ++y) {
        for (int x = 0; x < ba.width(); ++x) {
            const QRgb p = ba.pixel(x, y), q = bb.pixel(x, y);
            if (std::abs(qRed(p) - qRed(q)) > tolerance ||
                std::abs(qGreen(p) - qGreen(q)) > tolerance ||
                std::abs(qBlue(p) - qBlue(q)) > tolerance) {
                ++diff;
            }
        }
    }
    return static_cast<double>(diff) / (ba.width() * ba.height());
}

}  // namespace

void TestPlotView::svgLooksLikeThePng_data() {
    QTest::addColumn<QString>("plotName");
    QTest::addColumn<bool>("zoomed");
    QTest::newRow("sensitivity") << QStringLiteral("sensitivityPlot") << false;
    QTest::newRow("sensitivity zoomed in") << QStringLiteral("sensitivityPlot") << true;
    QTest::newRow("q zoomed in") << QStringLiteral("qPlot") << true;
    QTest::newRow("waterbed zoomed in") << QStringLiteral("waterbedPlot") << true;
    QTest::newRow("robust zoomed in") << QStringLiteral("robustPlot") << true;
}

// Issue 12 item 3: the SVG export had no clipping (curves ran to y = 1074 in a 376-px viewBox,
// through the axis labels and the legend). The SVG, rendered by QSvgRenderer, must look like the
// PNG export of the same plot.
void TestPlotView::svgLooksLikeThePng() {
    QFETCH(QString, plotName);
    QFETCH(bool, zoomed);
    PlotView* v = plot(plotName.toLatin1().constData());
    QVERIFY(v);
    if (zoomed) {
        // Zoomed in on the values (and the frequencies): most of every curve is outside.
        v->zoom(0.25, v->chart()->plotArea().center(), Qt::Horizontal | Qt::Vertical);
        settle();
    }
    const QString png = m_tmp->filePath(QStringLiteral("p.png"));
    const QString svg = m_tmp->filePath(QStringLiteral("p.svg"));
    QString error;
    QVERIFY2(v->saveImage(png, &error), qPrintable(error));
    QVERIFY2(v->saveImage(svg, &error), qPrintable(error));
    const QImage pngImage = QImage(png).convertToFormat(QImage::Format_RGB32);
    QVERIFY(!pngImage.isNull());
    QSvgRenderer renderer(svg);
    QVERIFY(renderer.isValid());
    QImage svgImage(pngImage.size(), QImage::Format_RGB32);
    svgImage.fill(Qt::white);
    {
        QPainter p(&svgImage);
        renderer.render(&p, QRectF(QPointF(0, 0), QSizeF(pngImage.size())));
    }
    // Text is rendered differently by the raster engine and the SVG renderer (measured: about
    // 1.5 % of the pixels differ after the blur, curves identical), so the images are compared
    // loosely, and the clipping itself exactly: outside the plot area and the legend, the SVG
    // has no more pixels of a curve's colour than the PNG (an unclipped curve through the
    // labels adds them: 25 against 0 in the zoomed Q plot without the clipping).
    const double differing = differingFraction(pngImage, svgImage, 60);
    qInfo("%s: %.3f %% of the pixels differ", QTest::currentDataTag(), 100.0 * differing);
    if (differing > 0.03) {
        pngImage.save(QStringLiteral("/tmp/wtest_svg_png_%1.png").arg(QTest::currentDataTag()));
        svgImage.save(QStringLiteral("/tmp/wtest_svg_svg_%1.png").arg(QTest::currentDataTag()));
    }
    QVERIFY2(
        differing <= 0.03,
        qPrintable(QStringLiteral("%1 % of the pixels differ").arg(100.0 * differing, 0, 'f', 2)));
    const QRectF inside = v->chart()->plotArea().adjusted(-4, -4, 4, 4);
    const QRectF legend = v->chart()->legend()->geometry().adjusted(-2, -2, 2, 2);
    QList<QColor> colours;
    for (QAbstractSeries* a : v->chart()->series()) {
        if (auto* line = qobject_cast<QLineSeries*>(a); line && line->isVisible()) {
            colours << line->pen().color();
        }
    }
    const auto curvePixels = [&](const QImage& img) {
        int n = 0;
        for (int y = 0; y < img.height(); ++y) {
            for (int x = 0; x < img.width(); ++x) {
                if (inside.contains(x, y) || legend.contains(x, y)) {
                    continue;
                }
                const QColor c = img.pixelColor(x, y);
                for (const QColor& k : colours) {
                    if (std::abs(c.red() - k.red()) + std::abs(c.green() - k.green()) +
                            std::abs(c.blue() - k.blue()) <
                        30) {
                        ++n;
                        break;
                    }
                }
            }
        }
        return n;
    };
    const int inPng = curvePixels(pngImage);
    const int inSvg = curvePixels(svgImage);
    qInfo("curve-coloured pixels outside the plot area: PNG %d, SVG %d", inPng, inSvg);
    QVERIFY2(inSvg <= inPng + 5, qPrintable(QStringLiteral("%1 vs %2").arg(inSvg).arg(inPng)));
}

// While a slider is held, every plot drafts (no antialiasing, opaque areas); the frame after
// the release is full quality again.
void TestPlotView::draftDuringAGestureOnly() {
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
    // attenuation, amplification and the requirement masks (issue 16; hidden without requirements)
    QVERIFY(areaAlphas().size() >= 2);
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
void TestPlotView::curvePensAreInLogicalPixels() {
    for (PlotView* v : m_dut->plots()->plots()) {
        for (QAbstractSeries* a : v->chart()->series()) {
            if (auto* s = qobject_cast<QLineSeries*>(a); s && !s->name().isEmpty()) {
                QVERIFY2(!s->pen().isCosmetic(), qPrintable(s->name()));
                QCOMPARE(s->pen().widthF(), 1.0);
            }
        }
    }
}

QTEST_MAIN(TestPlotView)
#include "tst_plot_view.moc"
