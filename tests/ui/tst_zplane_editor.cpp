// ZPlaneEditor: dragging band markers and fixed zeros with the real mouse handlers, adding and
// removing by double-click, context menu and keyboard, the hover readout and what is painted
// (#4, z-plane editor).

#include <QApplication>
#include <QContextMenuEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/presets.h"
#include "ui/design_document.h"
#include "ui/zplane_editor.h"

using waterbed::FixedZero;
using waterbed::Method;
using waterbed::Project;
using waterbed::ui::DesignDocument;
using waterbed::ui::ZPlaneEditor;
using cplx = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;

double rad(double hz, double fs) {
    return 2.0 * kPi * hz / fs;
}

/// Pixels per unit of z, read from the widget's own mapping.
double scaleOf(const ZPlaneEditor& w) {
    return w.toWidget(1.0).x() - w.toWidget(0.0).x();
}

/// Tolerance (Hz) of a band frequency set by the mouse at integer pixel positions: 0.71 px of
/// rounding of the position plus at most half a rounding step (<= 1 px) of the editor, at radius
/// `r`.
double hzTol(const ZPlaneEditor& w, double fs, double r = 1.0) {
    return 1.3 * fs / (2.0 * kPi * scaleOf(w) * r);
}

/// Tolerance of a radius / real value set by the mouse.
double zTol(const ZPlaneEditor& w) {
    return 1.3 / scaleOf(w);
}

QPoint px(QPointF p) {
    return p.toPoint();
}

/// A mouse move with the left button held (QTest::mouseMove does not carry buttons reliably).
void moveHeld(QWidget* w, QPoint pos, Qt::MouseButtons buttons = Qt::LeftButton) {
    QMouseEvent ev(QEvent::MouseMove, QPointF(pos), QPointF(w->mapToGlobal(pos)), Qt::NoButton,
                   buttons, Qt::NoModifier);
    QApplication::sendEvent(w, &ev);
}

/// Press at path.front(), move through every point, release at path.back().
void dragAlong(ZPlaneEditor* w, const std::vector<QPoint>& path) {
    QTest::mousePress(w, Qt::LeftButton, Qt::NoModifier, path.front());
    for (std::size_t i = 1; i < path.size(); ++i) {
        moveHeld(w, path[i]);
    }
    QTest::mouseRelease(w, Qt::LeftButton, Qt::NoModifier, path.back());
}

/// Points on the circle of radius r from angle a0 to a1 (radians), `steps` moves.
std::vector<QPoint> arc(const ZPlaneEditor& w, double r, double a0, double a1, int steps = 10) {
    std::vector<QPoint> out;
    for (int i = 0; i <= steps; ++i) {
        out.push_back(px(w.toWidget(std::polar(r, a0 + (a1 - a0) * i / steps))));
    }
    return out;
}

/// Straight line in z from z0 to z1.
std::vector<QPoint> line(const ZPlaneEditor& w, cplx z0, cplx z1, int steps = 10) {
    std::vector<QPoint> out;
    for (int i = 0; i <= steps; ++i) {
        out.push_back(px(w.toWidget(z0 + (z1 - z0) * (static_cast<double>(i) / steps))));
    }
    return out;
}

/// Shows the editor at 400x400 on the offscreen platform.
void showEditor(ZPlaneEditor& w) {
    w.resize(400, 400);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
}

/// Runs `pick` on the context menu that the editor opens at `pos` (QMenu::exec is modal).
void contextMenuAt(ZPlaneEditor& w, QPoint pos, const QString& actionName, bool* found) {
    *found = false;
    QTimer timer;
    timer.setInterval(20);
    QObject::connect(&timer, &QTimer::timeout, [&] {
        auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
        if (!menu) {
            return;
        }
        timer.stop();
        QAction* a = menu->findChild<QAction*>(actionName);
        if (a && a->isEnabled()) {
            *found = true;
            menu->close();
            a->trigger();
        } else {
            menu->close();
        }
    });
    timer.start();
    QContextMenuEvent ev(QContextMenuEvent::Mouse, pos, w.mapToGlobal(pos));
    QApplication::sendEvent(&w, &ev);
}

bool isBandGreen(QColor c) {
    return c.green() > c.red() + 40 && c.green() > c.blue() + 20;
}

}  // namespace

class TestZPlaneEditor : public QObject {
    Q_OBJECT
private slots:
    void mappingIsSquareAndCentred();
    void dragBandMarker();
    void hidingEndsTheDragGesture();
    void dragConjugateMarker();
    void dragBandPastNeighbour();
    void dragOntoNeighbourKeepsLastPosition();
    void fixedZeroAddDragSnapDelete();
    void fixedZeroRefusedForMultiQ();
    void doubleClickOnCircleAddsBand();
    void hoverReadoutAndCursor();
    void arrowKeysNudgeSelectedBand();
    void arrowKeysMoveSelectedFixedZero();
    void contextMenuAddsAndRemoves();
    void paintsMarkersAndScreenshot();
};

void TestZPlaneEditor::mappingIsSquareAndCentred() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    w.resize(600, 300);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QPointF o = w.toWidget(0.0);
    QCOMPARE(o.x(), 300.0);
    // One unit is the same number of pixels along both axes, and the unit circle fits.
    const double sx = w.toWidget(1.0).x() - o.x();
    const double sy = o.y() - w.toWidget(cplx(0.0, 1.0)).y();
    QCOMPARE(sx, sy);
    QVERIFY(o.y() - sy > 0.0 && o.y() + sy < 300.0);
    const cplx z(0.3, -0.7);
    QVERIFY(std::abs(w.toZ(w.toWidget(z)) - z) < 1e-12);
    w.resize(250, 500);
    QCoreApplication::processEvents();
    QCOMPARE(w.toWidget(0.0).x(), 125.0);
    QVERIFY(w.toWidget(-1.0).x() > 0.0 && w.toWidget(1.0).x() < 250.0);
}

void TestZPlaneEditor::dragBandMarker() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    const Project before = doc.project();
    const waterbed::Polynomial qBefore = doc.built().loop.q.qNum();
    const int steps = doc.undoStack()->count();
    QCOMPARE(before.design.bandsHz, std::vector<double>{100.0});

    dragAlong(&w, arc(w, 1.0, rad(100.0, fs), rad(400.0, fs)));

    const std::vector<double>& b = doc.project().design.bandsHz;
    QCOMPARE(b.size(), std::size_t{1});
    QVERIFY2(std::abs(b[0] - 400.0) <= hzTol(w, fs),
             qPrintable(QString("band at %1 Hz, tolerance %2").arg(b[0]).arg(hzTol(w, fs))));
    QCOMPARE(w.selectedBand(), 0);
    doc.recomputeNow();
    QVERIFY(doc.built().loop.q.qNum() != qBefore);
    QCOMPARE(doc.built().loop.q.spec().bandsHz, b);
    QCOMPARE(doc.undoStack()->count(), steps + 1);
    const Project after = doc.project();
    doc.undoStack()->undo();
    QVERIFY(doc.project() == before);
    doc.undoStack()->redo();
    QVERIFY(doc.project() == after);
}

void TestZPlaneEditor::hidingEndsTheDragGesture() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    const int steps = doc.undoStack()->count();
    const std::vector<QPoint> path = arc(w, 1.0, rad(100.0, fs), rad(200.0, fs));
    QTest::mousePress(&w, Qt::LeftButton, Qt::NoModifier, path.front());
    for (std::size_t i = 1; i < path.size(); ++i) {
        moveHeld(&w, path[i]);
    }
    w.hide();  // no release comes
    QCOMPARE(doc.undoStack()->count(), steps + 1);
    // A later edit of the same quantity is a step of its own, not merged into the drag.
    QVERIFY(doc.setBandFrequency(0, 250.0));
    QCOMPARE(doc.undoStack()->count(), steps + 2);
}

void TestZPlaneEditor::dragConjugateMarker() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    const Project before = doc.project();
    const int steps = doc.undoStack()->count();

    // Lower half: from -100 Hz to -300 Hz; the band follows the mirror image.
    dragAlong(&w, arc(w, 1.0, -rad(100.0, fs), -rad(300.0, fs)));

    const std::vector<double>& b = doc.project().design.bandsHz;
    QCOMPARE(b.size(), std::size_t{1});
    QVERIFY2(std::abs(b[0] - 300.0) <= hzTol(w, fs), qPrintable(QString::number(b[0])));
    QCOMPARE(doc.undoStack()->count(), steps + 1);
    doc.undoStack()->undo();
    QVERIFY(doc.project() == before);
}

void TestZPlaneEditor::dragBandPastNeighbour() {
    Project p = waterbed::preset("wafer-stage");
    p.design.bandsHz = {100.0, 300.0};
    DesignDocument doc(p);
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    const Project before = doc.project();
    const int steps = doc.undoStack()->count();

    // 100 Hz -> 500 Hz passes 300 Hz.
    QSignalSpy errors(&doc, &DesignDocument::error);
    dragAlong(&w, arc(w, 1.0, rad(100.0, fs), rad(500.0, fs), 8));
    QCOMPARE(errors.count(), 0);

    const std::vector<double>& b = doc.project().design.bandsHz;
    QCOMPARE(b.size(), std::size_t{2});
    QVERIFY(b[0] < b[1]);
    QCOMPARE(b[0], 300.0);  // the neighbour did not move
    QVERIFY2(std::abs(b[1] - 500.0) <= hzTol(w, fs), qPrintable(QString::number(b[1])));
    QCOMPARE(w.selectedBand(), 1);  // the dragged band, now second
    QCOMPARE(doc.undoStack()->count(), steps + 1);
    doc.undoStack()->undo();
    QVERIFY(doc.project() == before);
}

void TestZPlaneEditor::dragOntoNeighbourKeepsLastPosition() {
    Project p = waterbed::preset("wafer-stage");
    p.design.bandsHz = {100.0, 300.0};
    DesignDocument doc(p);
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    // The frequency the editor gives a pixel: its angle in Hz, rounded to a power-of-ten step
    // no larger than one pixel of arc.
    const double step = std::pow(10.0, std::floor(std::log10(fs / (2 * kPi * scaleOf(w)))));
    QVERIFY(step <= 1.0);  // the 400 px widget: exact decimal rounding below
    const double inv = std::round(1.0 / step);
    auto hzAt = [&](QPoint q) {
        return std::round(std::abs(std::arg(w.toZ(QPointF(q)))) * fs / (2 * kPi) * inv) / inv;
    };
    const QPoint last = px(w.toWidget(std::polar(1.0, rad(260.0, fs))));
    const QPoint onNeighbour = px(w.toWidget(std::polar(1.0, rad(300.0, fs))));
    QVERIFY(doc.setBandFrequency(1, hzAt(onNeighbour)));  // the neighbour exactly at a pixel
    const int steps = doc.undoStack()->count();
    QSignalSpy errors(&doc, &DesignDocument::error);

    std::vector<QPoint> path = arc(w, 1.0, rad(100.0, fs), rad(260.0, fs), 6);
    path.back() = last;
    path.push_back(onNeighbour);  // would duplicate band 2: the core refuses it
    dragAlong(&w, path);

    const std::vector<double>& b = doc.project().design.bandsHz;
    QCOMPARE(b.size(), std::size_t{2});
    QCOMPARE(b[0], hzAt(last));  // the last accepted position
    QCOMPARE(b[1], hzAt(onNeighbour));
    QCOMPARE(w.selectedBand(), 0);
    QCOMPARE(errors.count(), 0);  // skipped quietly, not an error message per mouse move
    QCOMPARE(doc.undoStack()->count(), steps + 1);
}

void TestZPlaneEditor::fixedZeroAddDragSnapDelete() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    QCOMPARE(doc.project().design.method, Method::Direct);
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    int steps = doc.undoStack()->count();
    QSignalSpy errors(&doc, &DesignDocument::error);

    // Double-click inside the disk at 0.5 e^{j 60deg}: a pair.
    QTest::mouseDClick(&w, Qt::LeftButton, Qt::NoModifier,
                       px(w.toWidget(std::polar(0.5, kPi / 3))));
    const auto& zs = doc.project().design.fixedZeros;
    QCOMPARE(zs.size(), std::size_t{1});
    QCOMPARE(zs[0].kind, FixedZero::Kind::Pair);
    QVERIFY2(std::abs(zs[0].value - 0.5) <= zTol(w), qPrintable(QString::number(zs[0].value)));
    QVERIFY2(std::abs(zs[0].hz - fs / 6) <= hzTol(w, fs, 0.5),
             qPrintable(QString::number(zs[0].hz)));
    QCOMPARE(w.selectedFixedZero(), 0);
    QCOMPARE(w.selectedBand(), -1);
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // Drag it to 0.7 e^{j 30deg}.
    doc.recomputeNow();
    const waterbed::Polynomial qBefore = doc.built().loop.q.qNum();
    const cplx start = std::polar(zs[0].value, rad(zs[0].hz, fs));
    dragAlong(&w, line(w, start, std::polar(0.7, kPi / 6)));
    QCOMPARE(zs.size(), std::size_t{1});
    QCOMPARE(zs[0].kind, FixedZero::Kind::Pair);
    QVERIFY2(std::abs(zs[0].value - 0.7) <= zTol(w), qPrintable(QString::number(zs[0].value)));
    QVERIFY2(std::abs(zs[0].hz - fs / 12) <= hzTol(w, fs, 0.7),
             qPrintable(QString::number(zs[0].hz)));
    QCOMPARE(doc.undoStack()->count(), ++steps);
    doc.recomputeNow();
    QVERIFY(doc.built().loop.q.qNum() != qBefore);

    // Drag the conjugate down onto the real axis (3 px off it): it snaps to a real zero.
    const cplx conjStart = std::polar(zs[0].value, -rad(zs[0].hz, fs));
    std::vector<QPoint> path = line(w, conjStart, cplx(0.6, -0.05));
    path.push_back(px(w.toWidget(0.6)) + QPoint(0, 3));
    dragAlong(&w, path);
    QCOMPARE(zs.size(), std::size_t{1});
    QCOMPARE(zs[0].kind, FixedZero::Kind::Real);
    QVERIFY2(std::abs(zs[0].value - 0.6) <= zTol(w), qPrintable(QString::number(zs[0].value)));
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // Slide it along the axis, slightly off it (hysteresis keeps it real), to z = 1: DC.
    path = line(w, zs[0].value, 0.95);
    for (QPoint& q : path) {
        q += QPoint(0, -8);
    }
    path.front() = px(w.toWidget(zs[0].value));
    path.push_back(px(w.toWidget(1.0)) + QPoint(-2, -4));
    dragAlong(&w, path);
    QCOMPARE(zs[0].kind, FixedZero::Kind::Dc);
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // Far off the axis it becomes a pair again.
    dragAlong(&w, line(w, 1.0, std::polar(0.8, kPi / 4)));
    QCOMPARE(zs[0].kind, FixedZero::Kind::Pair);
    QVERIFY2(std::abs(zs[0].value - 0.8) <= zTol(w), qPrintable(QString::number(zs[0].value)));
    QVERIFY2(std::abs(zs[0].hz - fs / 8) <= hzTol(w, fs, 0.8),
             qPrintable(QString::number(zs[0].hz)));
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // Delete removes the selected fixed zero; undo brings it back exactly.
    QCOMPARE(w.selectedFixedZero(), 0);
    const Project withZero = doc.project();
    QTest::keyClick(&w, Qt::Key_Delete);
    QVERIFY(doc.project().design.fixedZeros.empty());
    QCOMPARE(w.selectedFixedZero(), -1);
    QCOMPARE(doc.undoStack()->count(), ++steps);
    doc.undoStack()->undo();
    QVERIFY(doc.project() == withZero);
    QCOMPARE(errors.count(), 0);
}

void TestZPlaneEditor::fixedZeroRefusedForMultiQ() {
    Project p = waterbed::preset("wafer-stage");
    p.design.method = Method::MultiQ;
    DesignDocument doc(p);
    ZPlaneEditor w(&doc);
    showEditor(w);
    const int steps = doc.undoStack()->count();
    QSignalSpy errors(&doc, &DesignDocument::error);
    QTest::mouseDClick(&w, Qt::LeftButton, Qt::NoModifier, px(w.toWidget(std::polar(0.5, 1.0))));
    QVERIFY(doc.project().design.fixedZeros.empty());
    QCOMPARE(doc.undoStack()->count(), steps);
    QCOMPARE(errors.count(), 1);
    QVERIFY(errors.at(0).at(0).toString().contains("fixedZeros"));
    QCOMPARE(w.selectedFixedZero(), -1);
}

void TestZPlaneEditor::doubleClickOnCircleAddsBand() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    int steps = doc.undoStack()->count();

    QTest::mouseDClick(&w, Qt::LeftButton, Qt::NoModifier,
                       px(w.toWidget(std::polar(1.0, rad(600.0, fs)))));
    const std::vector<double>& b = doc.project().design.bandsHz;
    QCOMPARE(b.size(), std::size_t{2});
    QCOMPARE(b[0], 100.0);
    QVERIFY2(std::abs(b[1] - 600.0) <= hzTol(w, fs), qPrintable(QString::number(b[1])));
    QCOMPARE(w.selectedBand(), 1);
    QCOMPARE(doc.undoStack()->count(), ++steps);

    QTest::keyClick(&w, Qt::Key_Delete);
    QCOMPARE(doc.project().design.bandsHz, std::vector<double>{100.0});
    QCOMPARE(w.selectedBand(), -1);
    QCOMPARE(doc.undoStack()->count(), ++steps);
}

void TestZPlaneEditor::hoverReadoutAndCursor() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    QVERIFY(doc.setAlpha(0.8));  // poles at 0.8 e^{+-j w}, well apart from the band marker
    doc.recomputeNow();
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;

    moveHeld(&w, px(w.toWidget(std::polar(1.0, rad(100.0, fs)))), Qt::NoButton);
    QVERIFY2(w.readout().contains("Band 1 of 1: 100 Hz"), qPrintable(w.readout()));
    QCOMPARE(w.cursor().shape(), Qt::OpenHandCursor);

    moveHeld(&w, px(w.toWidget(std::polar(1.0, -rad(100.0, fs)))), Qt::NoButton);
    QVERIFY2(w.readout().contains("conjugate"), qPrintable(w.readout()));

    moveHeld(&w, px(w.toWidget(std::polar(0.8, rad(100.0, fs)))), Qt::NoButton);
    QVERIFY2(w.readout().contains("Pole of Q"), qPrintable(w.readout()));
    QVERIFY2(w.readout().contains("|z| = 0.8,"), qPrintable(w.readout()));
    QVERIFY2(w.readout().contains("= 100 Hz"), qPrintable(w.readout()));
    QVERIFY(w.cursor().shape() != Qt::OpenHandCursor);

    // Empty place: the position of the mouse, |z| and its angle in Hz.
    const QPoint q = px(w.toWidget(std::polar(0.5, kPi / 2)));
    moveHeld(&w, q, Qt::NoButton);
    const cplx z = w.toZ(QPointF(q));
    const QString first = w.readout().split('\n').front();
    QVERIFY2(first.contains(QString("|z| = %1").arg(std::abs(z), 0, 'g', 4)), qPrintable(first));
    QVERIFY2(first.contains(QString("= %1 Hz").arg(std::arg(z) * fs / (2 * kPi), 0, 'g', 5)),
             qPrintable(first));
    QCOMPARE(w.cursor().shape(), Qt::CrossCursor);
}

void TestZPlaneEditor::arrowKeysNudgeSelectedBand() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    int steps = doc.undoStack()->count();
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier,
                      px(w.toWidget(std::polar(1.0, rad(100.0, fs)))));
    QCOMPARE(w.selectedBand(), 0);
    QCOMPARE(doc.undoStack()->count(), steps);  // a click is no edit

    const double hzPerPx = fs / (2 * kPi * scaleOf(w));
    QTest::keyClick(&w, Qt::Key_Right);
    const double up = doc.project().design.bandsHz[0];
    QVERIFY2(up > 100.0 && up <= 100.0 + hzPerPx, qPrintable(QString::number(up)));
    QCOMPARE(doc.undoStack()->count(), ++steps);
    QTest::keyClick(&w, Qt::Key_Left, Qt::ShiftModifier);
    const double down = doc.project().design.bandsHz[0];
    QVERIFY2(std::abs((up - down) - 10.0 * (up - 100.0)) < 1e-9, qPrintable(QString::number(down)));
    QCOMPARE(doc.undoStack()->count(), ++steps);
}

void TestZPlaneEditor::arrowKeysMoveSelectedFixedZero() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    QVERIFY(doc.addFixedZero({FixedZero::Kind::Pair, 0.5, 300.0}));
    QVERIFY(doc.addFixedZero({FixedZero::Kind::Real, 0.3, 0.0}));
    QVERIFY(doc.addFixedZero({FixedZero::Kind::Dc, 0.0, 0.0}));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const double fs = doc.project().design.fs;
    const double hzPerPx = fs / (2 * kPi * scaleOf(w));
    const double zPerPx = 1.0 / scaleOf(w);
    const auto& zs = doc.project().design.fixedZeros;
    int steps = doc.undoStack()->count();

    // The pair: Left / Right move its angle, Up / Down its radius; each key is one undo step.
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier,
                      px(w.toWidget(std::polar(0.5, rad(300.0, fs)))));
    QCOMPARE(w.selectedFixedZero(), 0);
    doc.recomputeNow();
    const waterbed::Polynomial q0 = doc.built().loop.q.qNum();
    QTest::keyClick(&w, Qt::Key_Right);
    const double hz1 = zs[0].hz;
    QVERIFY2(hz1 > 300.0 && hz1 <= 300.0 + hzPerPx, qPrintable(QString::number(hz1)));
    QCOMPARE(zs[0].value, 0.5);
    QCOMPARE(doc.undoStack()->count(), ++steps);
    doc.recomputeNow();
    QVERIFY(!(doc.built().loop.q.qNum() == q0));  // Q follows the moved zero
    QTest::keyClick(&w, Qt::Key_Up);
    const double r1 = zs[0].value;
    QVERIFY2(r1 > 0.5 && r1 <= 0.5 + zPerPx, qPrintable(QString::number(r1)));
    QCOMPARE(zs[0].hz, hz1);
    QCOMPARE(doc.undoStack()->count(), ++steps);
    QTest::keyClick(&w, Qt::Key_Down, Qt::ShiftModifier);
    QVERIFY2(std::abs((r1 - zs[0].value) - 10.0 * (r1 - 0.5)) < 1e-12,
             qPrintable(QString::number(zs[0].value)));
    QCOMPARE(doc.undoStack()->count(), ++steps);
    QTest::keyClick(&w, Qt::Key_Left, Qt::ShiftModifier);
    QVERIFY2(std::abs((hz1 - zs[0].hz) - 10.0 * (hz1 - 300.0)) < 1e-9,
             qPrintable(QString::number(zs[0].hz)));
    QCOMPARE(doc.undoStack()->count(), ++steps);
    // Undo walks back exactly.
    for (int k = 0; k < 4; ++k) {
        doc.undoStack()->undo();
    }
    QCOMPARE(zs[0], (FixedZero{FixedZero::Kind::Pair, 0.5, 300.0}));

    // The real zero slides along the axis (index: the undone steps are still on the stack).
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier, px(w.toWidget(cplx(0.3, 0.0))));
    QCOMPARE(w.selectedFixedZero(), 1);
    steps = doc.undoStack()->index();
    QTest::keyClick(&w, Qt::Key_Right);
    const double v1 = zs[1].value;
    QVERIFY2(v1 > 0.3 && v1 <= 0.3 + zPerPx, qPrintable(QString::number(v1)));
    QCOMPARE(zs[1].kind, FixedZero::Kind::Real);
    QTest::keyClick(&w, Qt::Key_Left, Qt::ShiftModifier);
    QVERIFY2(std::abs((v1 - zs[1].value) - 10.0 * (v1 - 0.3)) < 1e-12,
             qPrintable(QString::number(zs[1].value)));
    QCOMPARE(doc.undoStack()->index(), steps + 2);

    // DC stays at z = 1: no edit.
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier, px(w.toWidget(cplx(1.0, 0.0))));
    QCOMPARE(w.selectedFixedZero(), 2);
    steps = doc.undoStack()->index();
    QTest::keyClick(&w, Qt::Key_Right);
    QTest::keyClick(&w, Qt::Key_Up);
    QCOMPARE(doc.undoStack()->index(), steps);
    QCOMPARE(zs[2].kind, FixedZero::Kind::Dc);
}

void TestZPlaneEditor::contextMenuAddsAndRemoves() {
    DesignDocument doc(waterbed::preset("wafer-stage"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    int steps = doc.undoStack()->count();
    bool found = false;
    contextMenuAt(w, px(w.toWidget(cplx(0.2, 0.4))), "addDcZero", &found);
    QVERIFY(found);
    QCOMPARE(doc.project().design.fixedZeros.size(), std::size_t{1});
    QCOMPARE(doc.project().design.fixedZeros[0].kind, FixedZero::Kind::Dc);
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // A second DC zero is offered no more; Nyquist still is.
    contextMenuAt(w, px(w.toWidget(cplx(0.2, 0.4))), "addDcZero", &found);
    QVERIFY(!found);
    contextMenuAt(w, px(w.toWidget(cplx(0.2, 0.4))), "addNyquistZero", &found);
    QVERIFY(found);
    QCOMPARE(doc.project().design.fixedZeros.size(), std::size_t{2});
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // "Remove" on the DC zero under the mouse.
    contextMenuAt(w, px(w.toWidget(1.0)), "remove", &found);
    QVERIFY(found);
    QCOMPARE(doc.project().design.fixedZeros.size(), std::size_t{1});
    QCOMPARE(doc.project().design.fixedZeros[0].kind, FixedZero::Kind::Nyquist);
    QCOMPARE(doc.undoStack()->count(), ++steps);

    // The only band cannot be removed (the core needs one): the action is disabled.
    const double fs = doc.project().design.fs;
    contextMenuAt(w, px(w.toWidget(std::polar(1.0, rad(100.0, fs)))), "remove", &found);
    QVERIFY(!found);
    QCOMPARE(doc.project().design.bandsHz.size(), std::size_t{1});
}

void TestZPlaneEditor::paintsMarkersAndScreenshot() {
    DesignDocument doc(waterbed::preset("y-sec4.1-fixed-zeros"));
    ZPlaneEditor w(&doc);
    showEditor(w);
    const auto& d = doc.project().design;
    QVERIFY(!d.fixedZeros.empty());
    const double fs = d.fs;

    // Select the band so the picture shows the selection ring and the frequency label.
    const QPoint band = px(w.toWidget(std::polar(1.0, rad(d.bandsHz[0], fs))));
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier, band);
    moveHeld(&w, px(w.toWidget(cplx(-0.3, 0.55))), Qt::NoButton);
    const QImage img = w.grab().toImage();
    QVERIFY(img.save("/tmp/zplane.png"));
    const qreal dpr = img.devicePixelRatio();
    auto at = [&](QPointF p) { return img.pixelColor((p * dpr).toPoint()); };
    QVERIFY2(isBandGreen(at(QPointF(band))), qPrintable(at(QPointF(band)).name()));
    // The conjugate marker too, lighter (blended with the background).
    const QColor conj = at(w.toWidget(std::polar(1.0, -rad(d.bandsHz[0], fs))));
    QVERIFY2(isBandGreen(conj) || conj.green() > conj.red(), qPrintable(conj.name()));
    // Fixed pair 0.85 at 200 Hz: an orange diamond (red > blue).
    const QColor fz = at(w.toWidget(std::polar(0.85, rad(200.0, fs))) + QPointF(0, 3));
    QVERIFY2(fz.red() > fz.blue() + 80, qPrintable(fz.name()));
    // An empty place inside the disk is background.
    const QColor bg = at(w.toWidget(cplx(-0.25, -0.3)));
    QCOMPARE(bg, w.palette().color(QPalette::Base));

    // Dark palette: the background follows it and the markers stay visible.
    QPalette dark;
    dark.setColor(QPalette::Base, QColor(0x1e, 0x1e, 0x1e));
    dark.setColor(QPalette::Window, QColor(0x2b, 0x2b, 0x2b));
    dark.setColor(QPalette::Text, QColor(0xe6, 0xe6, 0xe6));
    dark.setColor(QPalette::WindowText, QColor(0xe6, 0xe6, 0xe6));
    w.setPalette(dark);
    const QImage darkImg = w.grab().toImage();
    QVERIFY(darkImg.save("/tmp/zplane-dark.png"));
    QCOMPARE(darkImg.pixelColor((w.toWidget(cplx(-0.25, -0.3)) * dpr).toPoint()),
             QColor(0x1e, 0x1e, 0x1e));
    QVERIFY(isBandGreen(darkImg.pixelColor((QPointF(band) * dpr).toPoint())));

    // The minimum size still shows the whole circle (and is what the picture shows).
    w.setPalette(QPalette());
    w.resize(w.minimumSizeHint());
    QCoreApplication::processEvents();
    QVERIFY(w.toWidget(-1.0).x() > 0.0 && w.toWidget(1.0).x() < w.width());
    QVERIFY(w.toWidget(cplx(0.0, 1.0)).y() > 0.0 && w.toWidget(cplx(0.0, -1.0)).y() < w.height());
    moveHeld(&w, band, Qt::NoButton);
    moveHeld(&w, px(w.toWidget(std::polar(1.0, rad(d.bandsHz[0], fs)))), Qt::NoButton);
    QVERIFY(w.grab().save("/tmp/zplane-small.png"));
}

QTEST_MAIN(TestZPlaneEditor)
#include "tst_zplane_editor.moc"
