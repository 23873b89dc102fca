// Numbers as people read them (issue 12 item 9): "17.999658047061516" in the band table after
// Use identified frequencies; the B legend said "ln" in dB mode. The band table shows 6
// significant digits and keeps the exact value (tool tip, editor). badNumber() is the rule a
// screen-wide check will use (not yet applied to every text of the window).

#include <QRegularExpression>
#include <QStyledItemDelegate>
#include <numbers>

#include "ui/simulation_tab.h"
#include "ui/zplane_editor.h"
#include "window_fixture.h"

using namespace window_test;

namespace {

/// Why `text` shows a number badly, or empty. `fs` for frequencies ("... Hz").
QString badNumber(const QString& text, double fs) {
    static const QRegularExpression re(
        QStringLiteral("(?<![\\w.^])(-?(\\d+)(?:\\.(\\d+))?(?:e([-+]?\\d+))?)(\\s*Hz)?(?![\\w.])"));
    auto it = re.globalMatch(text);
    while (it.hasNext()) {
        const QRegularExpressionMatch m = it.next();
        const QString number = m.captured(1);
        QString digits = m.captured(2) + m.captured(3);
        digits.remove(QRegularExpression(QStringLiteral("^0+")));
        const double v = number.toDouble();
        if (digits.size() > 7) {
            return QStringLiteral("\"%1\": %2 significant digits").arg(number).arg(digits.size());
        }
        if (!m.captured(4).isEmpty() && std::abs(v) >= 1e-3 && std::abs(v) < 1e5) {
            return QStringLiteral("\"%1\": an exponent for a plain number").arg(number);
        }
        if (!m.captured(5).isEmpty() && v != 0.0 && std::abs(v) < 1e-6 * fs) {
            return QStringLiteral("\"%1 Hz\": below the frequency resolution").arg(number);
        }
    }
    return {};
}

}  // namespace

class TestNumbersOnScreen : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_numbers_on_screen"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void checkerCatchesTheIssuesExamples();
    void bandTableShowsRoundedAndKeepsExact();
    void snapshotLegendFollowsTheDbSwitch();
};

void TestNumbersOnScreen::checkerCatchesTheIssuesExamples() {
    QVERIFY(!badNumber(QStringLiteral("17.999658047061516"), 2500).isEmpty());
    QVERIFY(!badNumber(QStringLiteral("422.40000000000003"), 2500).isEmpty());
    QVERIFY(!badNumber(QStringLiteral("0.186 dB at 4e-05 Hz"), 2500).isEmpty());
    QVERIFY(!badNumber(QStringLiteral("1.32e+04 Hz"), 2500).isEmpty());
    QVERIFY(badNumber(QStringLiteral("0.449 dB at 0 Hz; 3σ 2.00e-04 m; 100.7 Hz"), 2500).isEmpty());
    QVERIFY(badNumber(QStringLiteral("z^-12 + 1.5e-07"), 2500).isEmpty());
}

// "17.999658047061516" after Use identified frequencies: shown rounded, kept exact.
void TestNumbersOnScreen::bandTableShowsRoundedAndKeepsExact() {
    const double exact = 17.999658047061516;
    QVERIFY(m_doc->setBands({exact}, QStringLiteral("identified")));
    settle();
    auto* table = m_dut->findChild<QTableWidget*>(QStringLiteral("bandTable"));
    // What the cell paints is the delegate's text (the item holds the exact value).
    auto* delegate = qobject_cast<QStyledItemDelegate*>(table->itemDelegate());
    QVERIFY(delegate);
    QCOMPARE(delegate->displayText(table->item(0, 0)->data(Qt::DisplayRole), QLocale()),
             QStringLiteral("17.9997"));
    QVERIFY2(table->item(0, 0)->toolTip().contains(QStringLiteral("17.999658047061516")),
             qPrintable(table->item(0, 0)->toolTip()));
    // Opening the editor and leaving it unchanged keeps the exact value.
    QVERIFY(QTest::qWaitForWindowActive(m_dut.get()));
    table->setFocus();
    table->editItem(table->item(0, 0));
    QTRY_VERIFY(qobject_cast<QLineEdit*>(QApplication::focusWidget()));
    QTest::keyClick(QApplication::focusWidget(), Qt::Key_Return);
    settle();
    QCOMPARE(m_doc->project().design.bandsHz.front(), exact);
}

// "the B legend still says ln in dB mode".
void TestNumbersOnScreen::snapshotLegendFollowsTheDbSwitch() {
    m_dut->plots()->takeSnapshot();
    m_dut->plots()->setWaterbedDb(true);
    QStringList names;
    for (QAbstractSeries* s : plot("waterbedPlot")->chart()->series()) {
        names << s->name();
    }
    for (const QString& n : names) {
        QVERIFY2(!n.contains(QLatin1String("ln")), qPrintable(names.join(QStringLiteral(", "))));
    }
    QVERIFY(names.contains(QStringLiteral("B: |1 - z^-m Q| (dB)")));
    m_dut->plots()->setWaterbedDb(false);
    names.clear();
    for (QAbstractSeries* s : plot("waterbedPlot")->chart()->series()) {
        names << s->name();
    }
    QVERIFY(names.contains(QStringLiteral("B: ln |1 - z^-m Q|")));
}

QTEST_MAIN(TestNumbersOnScreen)
#include "tst_numbers_on_screen.moc"
