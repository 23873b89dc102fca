// The design panel in the real window: slider sweeps of beta, g, m and eta as one undo step each
// (issue 4), eta on/off, the fixed-zero table. (Moved from tst_window_features.cpp, issue 10;
// fixture in window_fixture.h.)

#include "window_fixture.h"

using namespace window_test;

class TestDesignPanel : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_design_panel"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void betaGainDelaySweepsAreOneUndoStepEach();
    void etaOnOffAndSweep();
    void fixedZeroTable();
    void refusedAlphaSaysWhyAndKeepsTheEntry();
    void refusedBandSaysWhyAndKeepsTheEntry();
    void refusedEntriesOfEveryNumericField_data();
    void refusedEntriesOfEveryNumericField();
};

namespace {

/// Types `text` into the spin box as a user does: click, select all, type, Enter.
void typeInto(QAbstractSpinBox* box, const QString& text) {
    box->setFocus();
    QTest::mouseClick(box->findChild<QLineEdit*>(), Qt::LeftButton);
    QTest::keyClick(box, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(box, text);
    QTest::keyClick(box, Qt::Key_Return);
    QCoreApplication::processEvents();
}

QLabel* visibleMessage(QWidget* root, const QString& name) {
    auto* l = root->findChild<QLabel*>(name);
    return l && l->isVisible() ? l : nullptr;
}

}  // namespace

// Issue 12 item 6: typing 1.5 into Alpha silently became 0.5 (the spin box dropped the "1"
// keystroke as above its maximum), notch width 247 Hz. The entry must be refused where it was
// typed, with the allowed range, and never turned into a different value.
void TestDesignPanel::refusedAlphaSaysWhyAndKeepsTheEntry() {
    auto* alpha = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("alpha"));
    QVERIFY(alpha);
    QVERIFY(QTest::qWaitForWindowActive(m_dut.get()));
    const int steps = m_doc->undoStack()->count();
    typeInto(alpha, QStringLiteral("1.5"));
    settle();
    QCOMPARE(m_doc->project().design.alpha, 0.98);
    QCOMPARE(m_doc->undoStack()->count(), steps);
    QCOMPARE(alpha->findChild<QLineEdit*>()->text(), QStringLiteral("1.5"));
    QVERIFY(alpha->property("refused").toBool());
    QLabel* message = visibleMessage(m_dut.get(), QStringLiteral("qFilterMessage"));
    QVERIFY(message);
    QVERIFY2(message->text().contains(QStringLiteral("design.alpha")) &&
                 message->text().contains(QStringLiteral("(0, 1)")),
             qPrintable(message->text()));

    // A valid entry clears the mark and the message.
    typeInto(alpha, QStringLiteral("0.97"));
    settle();
    QCOMPARE(m_doc->project().design.alpha, 0.97);
    QVERIFY(!alpha->property("refused").toBool());
    QVERIFY(!visibleMessage(m_dut.get(), QStringLiteral("qFilterMessage")));

    // More digits than the box used to keep are not rounded away either.
    typeInto(alpha, QStringLiteral("0.9923757984"));
    settle();
    QCOMPARE(m_doc->project().design.alpha, 0.9923757984);
}

// Issue 12 item 6: typing 2000 Hz (above fs/2) into the band table silently reverted to 100.
void TestDesignPanel::refusedBandSaysWhyAndKeepsTheEntry() {
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("bandTable"));
    QVERIFY(table);
    QVERIFY(QTest::qWaitForWindowActive(m_dut.get()));
    const int steps = m_doc->undoStack()->count();
    const QRect cell = table->visualItemRect(table->item(0, 0));
    QTest::mouseClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
    QTest::mouseDClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
    QTRY_VERIFY(qobject_cast<QLineEdit*>(QApplication::focusWidget()));
    QWidget* editor = QApplication::focusWidget();
    QTest::keyClick(editor, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(editor, QStringLiteral("2000"));
    QTest::keyClick(editor, Qt::Key_Return);
    settle();
    QCOMPARE(m_doc->project().design.bandsHz, std::vector<double>{100.0});
    QCOMPARE(m_doc->undoStack()->count(), steps);
    QCOMPARE(table->item(0, 0)->text(), QStringLiteral("2000"));
    QVERIFY(table->item(0, 0)->data(Qt::UserRole + 1).toBool());  // marked refused
    QVERIFY2(table->item(0, 0)->toolTip().contains(QStringLiteral("1250")),
             qPrintable(table->item(0, 0)->toolTip()));
    QLabel* message = visibleMessage(m_dut.get(), QStringLiteral("bandsMessage"));
    QVERIFY(message);
    QVERIFY2(message->text().contains(QStringLiteral("design.bands[0]")) &&
                 message->text().contains(QStringLiteral("(0, 1250)")),
             qPrintable(message->text()));

    // Editing the cell again to a valid value: accepted, mark and message gone.
    QTest::mouseDClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
    QTRY_VERIFY(qobject_cast<QLineEdit*>(QApplication::focusWidget()));
    editor = QApplication::focusWidget();
    QTest::keyClick(editor, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(editor, QStringLiteral("120"));
    QTest::keyClick(editor, Qt::Key_Return);
    settle();
    QCOMPARE(m_doc->project().design.bandsHz, std::vector<double>{120.0});
    QVERIFY(!table->item(0, 0)->data(Qt::UserRole + 1).toBool());
    QVERIFY(!visibleMessage(m_dut.get(), QStringLiteral("bandsMessage")));
}

void TestDesignPanel::refusedEntriesOfEveryNumericField_data() {
    QTest::addColumn<QString>("field");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("range");
    QTest::newRow("alpha 0") << QStringLiteral("alpha") << QStringLiteral("0")
                             << QStringLiteral("(0, 1)");
    QTest::newRow("alpha -0.5") << QStringLiteral("alpha") << QStringLiteral("-0.5")
                                << QStringLiteral("(0, 1)");
    QTest::newRow("beta 1.2") << QStringLiteral("beta") << QStringLiteral("1.2")
                              << QStringLiteral("1]");
    QTest::newRow("beta below alpha")
        << QStringLiteral("beta") << QStringLiteral("0.5") << QStringLiteral("(alpha, 1]");
    QTest::newRow("g 1.5") << QStringLiteral("gain") << QStringLiteral("1.5")
                           << QStringLiteral("(0, 1]");
    QTest::newRow("g 0") << QStringLiteral("gain") << QStringLiteral("0")
                         << QStringLiteral("(0, 1]");
    QTest::newRow("notch width 5000")
        << QStringLiteral("notchWidth") << QStringLiteral("5000") << QStringLiteral("(0, 1250)");
}

void TestDesignPanel::refusedEntriesOfEveryNumericField() {
    QFETCH(QString, field);
    QFETCH(QString, text);
    QFETCH(QString, range);
    auto* box = m_dut->findChild<QDoubleSpinBox*>(field);
    QVERIFY(box);
    QVERIFY(QTest::qWaitForWindowActive(m_dut.get()));
    const waterbed::Project before = m_doc->project();
    typeInto(box, text);
    settle();
    QVERIFY(m_doc->project() == before);
    QCOMPARE(box->cleanText(), text);  // without the " Hz" suffix
    QVERIFY(box->property("refused").toBool());
    QLabel* message = visibleMessage(m_dut.get(), QStringLiteral("qFilterMessage"));
    QVERIFY(message);
    QVERIFY2(message->text().contains(range), qPrintable(message->text()));
}

// Issue 4: "a whole mouse drag or slider sweep is one undo step" for every slider.
void TestDesignPanel::betaGainDelaySweepsAreOneUndoStepEach() {
    struct Case {
        const char* slider;
        QList<int> positions;
    };
    const double alpha = m_doc->project().design.alpha;
    const QList<Case> cases = {
        {"betaSlider", {100, 200, 300}},
        {"gainSlider", {900, 800, 700}},
        {"delaySlider", {3, 4, 5}},
    };
    for (const Case& c : cases) {
        auto* slider = m_dut->findChild<QSlider*>(QLatin1String(c.slider));
        QVERIFY2(slider, c.slider);
        const waterbed::Project before = m_doc->project();
        const waterbed::Polynomial q0 = m_doc->built().loop.q.qNum();
        const waterbed::Polynomial d0 = m_doc->built().loop.q.qDen();
        const int count = m_doc->undoStack()->count();
        slider->setSliderDown(true);
        for (const int p : c.positions) {
            slider->setValue(p);
            QCoreApplication::processEvents();
        }
        slider->setSliderDown(false);
        settle();
        QCOMPARE(m_doc->undoStack()->count(), count + 1);
        const int last = c.positions.constLast();
        const waterbed::DesignSpec& d = m_doc->project().design;
        if (QByteArray(c.slider) == "betaSlider") {
            QCOMPARE(d.beta, DesignPanel::sliderToBeta(last, alpha));
            QVERIFY(d.beta < 1.0);
            QCOMPARE(m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("beta"))->value(),
                     std::round(d.beta * 1e6) / 1e6);
        } else if (QByteArray(c.slider) == "gainSlider") {
            QCOMPARE(d.g, DesignPanel::sliderToUnit(last));
            QCOMPARE(m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("gain"))->value(), d.g);
        } else {
            QCOMPARE(d.m, last);
            QCOMPARE(m_dut->findChild<QSpinBox*>(QStringLiteral("delay"))->value(), last);
        }
        QVERIFY2(m_doc->built().loop.q.qNum() != q0 || m_doc->built().loop.q.qDen() != d0,
                 c.slider);

        m_dut->findChild<QAction*>(QStringLiteral("undo"))->trigger();
        settle();
        QVERIFY2(m_doc->project() == before, c.slider);
        QVERIFY(m_doc->built().loop.q.qNum() == q0);
        QVERIFY(m_doc->built().loop.q.qDen() == d0);
        QCOMPARE(m_doc->undoStack()->index(), count);
        // Redo so the next slider starts from a different stack (and is still one step).
        m_dut->findChild<QAction*>(QStringLiteral("redo"))->trigger();
        settle();
        QCOMPARE(m_doc->undoStack()->count(), count + 1);
    }
}

void TestDesignPanel::etaOnOffAndSweep() {
    auto* on = m_dut->findChild<QCheckBox*>(QStringLiteral("etaOn"));
    auto* slider = m_dut->findChild<QSlider*>(QStringLiteral("etaSlider"));
    auto* box = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("eta"));
    QVERIFY(on && slider && box);
    QVERIFY(!m_doc->project().design.eta);
    QVERIFY(!slider->isEnabled());
    const waterbed::Polynomial den0 = m_doc->built().loop.q.qDen();
    const waterbed::Polynomial num0 = m_doc->built().loop.q.qNum();

    QTest::mouseClick(on, Qt::LeftButton);
    QVERIFY(on->isChecked());
    settle();
    QVERIFY(m_doc->project().design.eta.has_value());
    QCOMPARE(*m_doc->project().design.eta, box->value());
    // Y eq. 17: the cascade B = 1 - eta A_1 / A_alpha raises the order of Q.
    QVERIFY2(m_doc->built().loop.q.qDen().degree() > den0.degree(),
             qPrintable(QStringLiteral("%1 -> %2")
                            .arg(den0.degree())
                            .arg(m_doc->built().loop.q.qDen().degree())));
    QVERIFY(slider->isEnabled() && box->isEnabled());
    QCOMPARE(m_doc->undoStack()->count(), 1);

    const waterbed::Polynomial numOn = m_doc->built().loop.q.qNum();
    slider->setSliderDown(true);
    for (const int p : {300, 500, 700}) {
        slider->setValue(p);
        QCoreApplication::processEvents();
    }
    slider->setSliderDown(false);
    settle();
    QCOMPARE(m_doc->undoStack()->count(), 2);
    QCOMPARE(*m_doc->project().design.eta, DesignPanel::sliderToUnit(700));
    QCOMPARE(box->value(), 0.7);
    QVERIFY(m_doc->built().loop.q.qNum() != numOn);

    QTest::mouseClick(on, Qt::LeftButton);
    QVERIFY(!on->isChecked());
    settle();
    QVERIFY(!m_doc->project().design.eta);
    QVERIFY(m_doc->built().loop.q.qDen() == den0);
    QVERIFY(m_doc->built().loop.q.qNum() == num0);
    QVERIFY(!slider->isEnabled());
    QCOMPARE(m_doc->undoStack()->count(), 3);
}

void TestDesignPanel::fixedZeroTable() {
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("fixedZeroTable"));
    auto* add = m_dut->findChild<QPushButton*>(QStringLiteral("addFixedZero"));
    auto* remove = m_dut->findChild<QPushButton*>(QStringLiteral("removeFixedZero"));
    auto* pair = m_dut->findChild<QAction*>(QStringLiteral("addFixedZero3"));
    auto* method = m_dut->findChild<QComboBox*>(QStringLiteral("method"));
    QVERIFY(table && add && remove && pair && method);
    QVERIFY(add->menu() && add->menu()->actions().contains(pair));
    QCOMPARE(table->rowCount(), 0);
    QVERIFY(!remove->isEnabled());
    const waterbed::Polynomial num0 = m_doc->built().loop.q.qNum();
    const double fs = m_doc->project().design.fs;

    pair->trigger();
    settle();
    QCOMPARE(m_doc->project().design.fixedZeros.size(), std::size_t{1});
    const waterbed::FixedZero z = m_doc->project().design.fixedZeros[0];
    QVERIFY(z.kind == waterbed::FixedZero::Kind::Pair);
    QVERIFY(z.value > 0 && z.value <= 1);
    QVERIFY(z.hz > 0 && z.hz < fs / 2);
    QCOMPARE(table->rowCount(), 1);
    QCOMPARE(table->item(0, 1)->data(Qt::EditRole).toDouble(), z.value);
    QCOMPARE(table->item(0, 2)->data(Qt::EditRole).toDouble(), z.hz);
    QVERIFY(remove->isEnabled());
    const waterbed::Polynomial numPair = m_doc->built().loop.q.qNum();
    QVERIFY(numPair != num0);
    QCOMPARE(m_doc->undoStack()->count(), 1);

    // Radius through the table.
    table->item(0, 1)->setData(Qt::EditRole, 0.7);
    settle();
    QCOMPARE(m_doc->project().design.fixedZeros[0].value, 0.7);
    QCOMPARE(m_doc->project().design.fixedZeros[0].hz, z.hz);
    QVERIFY(m_doc->built().loop.q.qNum() != numPair);
    QCOMPARE(table->item(0, 1)->data(Qt::EditRole).toDouble(), 0.7);
    // Angle (Hz) by typing into the cell editor.
    table->editItem(table->item(0, 2));
    auto* editor = table->viewport()->findChild<QLineEdit*>();
    QVERIFY(editor);
    editor->selectAll();
    QTest::keyClicks(editor, QStringLiteral("300.5"));
    QTest::keyClick(editor, Qt::Key_Return);
    settle();
    QTRY_COMPARE(m_doc->project().design.fixedZeros[0].hz, 300.5);
    // A radius out of range is refused and the cell snaps back.
    table->item(0, 1)->setData(Qt::EditRole, 1.5);
    settle();
    QCOMPARE(m_doc->project().design.fixedZeros[0].value, 0.7);
    QTRY_COMPARE(table->item(0, 1)->data(Qt::EditRole).toDouble(), 0.7);

    // While a fixed zero exists the multi-Q method is refused (Y eq. 15 is direct only): the
    // combo snaps back and the status bar names the field.
    const int undoCount = m_doc->undoStack()->count();
    method->setCurrentIndex(method->findData(static_cast<int>(waterbed::Method::MultiQ)));
    settle();
    QVERIFY(m_doc->project().design.method == waterbed::Method::Direct);
    QCOMPARE(m_doc->undoStack()->count(), undoCount);
    QTRY_COMPARE(method->currentData().toInt(), static_cast<int>(waterbed::Method::Direct));
    QVERIFY2(m_dut->statusBar()->currentMessage().contains(QStringLiteral("design.fixedZeros")),
             qPrintable(m_dut->statusBar()->currentMessage()));

    QTest::mouseClick(remove, Qt::LeftButton);
    settle();
    QVERIFY(m_doc->project().design.fixedZeros.empty());
    QCOMPARE(table->rowCount(), 0);
    QVERIFY(m_doc->built().loop.q.qNum() == num0);

    // Fixed zeros are a direct-method feature: the multi-Q method disables the editor.
    QVERIFY(table->isEnabled() && add->isEnabled());
    method->setCurrentIndex(method->findData(static_cast<int>(waterbed::Method::MultiQ)));
    settle();
    QVERIFY(m_doc->project().design.method == waterbed::Method::MultiQ);
    QVERIFY(!table->isEnabled());
    QVERIFY(!add->isEnabled());
}

QTEST_MAIN(TestDesignPanel)
#include "tst_design_panel.moc"
