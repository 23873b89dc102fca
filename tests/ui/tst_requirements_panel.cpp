// Issue 16 in the window: the requirements table (each edit one undo step, a refusal names the
// field), the live readouts and masks (a violated requirement turns red when alpha moves), the
// status bar's summary, and "Tune to requirements" (one undo step, undo restores, Cancel).

#include <QSignalSpy>
#include <complex>
#include <numbers>

#include "core/design.h"
#include "core/project.h"
#include "core/requirements.h"
#include "ui/eliding_label.h"
#include "ui/requirement_masks.h"
#include "ui/requirements_panel.h"
#include "window_fixture.h"

using namespace window_test;
using waterbed::BandRequirement;
using waterbed::Requirements;
using waterbed::ui::ElidingLabel;
using waterbed::ui::RequirementMasks;
using waterbed::ui::RequirementsPanel;

class TestRequirementsPanel : public QObject, private WindowFixture {
    Q_OBJECT

private slots:
    void initTestCase() { setUpCase("tst_requirements_panel"); }
    void init() { setUp(); }
    void cleanup() { tearDown(); }

    void violatedRequirementTurnsRedWhenAlphaMoves();
    void statusBarCountsTheRequirementsMet();
    void addRemoveAndEditAreOneUndoStepEach();
    void refusedEditNamesTheField();
    void globalRequirementReadout();
    void tuneAppliesOneUndoStepAndUndoRestores();
    void cancelledTuneChangesNothing();
    void infeasibleTuneShowsTheCertificate();
    void readmeTourStep();
    void loopRequirementsFromTheWorker();

private:
    RequirementsPanel* panel() const { return m_dut->findChild<RequirementsPanel*>(); }
    QTableWidget* table() const {
        return m_dut->findChild<QTableWidget*>(QStringLiteral("requirementsTable"));
    }
    /// Waits until the document's requirements (also the worker's part) describe the design.
    void settleRequirements() {
        settle();
        QTRY_VERIFY(!m_doc->requirementsPending());
        QCoreApplication::processEvents();
    }
    void require(double hz, double db, double widthHz) {
        Requirements r = m_doc->project().requirements;
        r.bands.push_back({hz, db, widthHz, waterbed::RequirementResponse::OneMinusZmQ});
        QVERIFY(m_doc->setRequirements(r, QStringLiteral("test")));
        settleRequirements();
    }
    RequirementMasks* masksOn(const char* plotName) const {
        for (RequirementMasks* m : m_dut->plots()->findChildren<RequirementMasks*>()) {
            if (m->plot() == plot(plotName)) {
                return m;
            }
        }
        return nullptr;
    }
    bool rowViolated(int row) const {
        return table()->item(row, RequirementsPanel::kReadout)->data(Qt::UserRole).toBool();
    }
};

namespace {

/// The worst |1 - z^-m Q| in dB over [lo, hi] Hz on a dense uniform grid, from the design's own
/// evaluation (an oracle independent of the evaluator's grid and golden-section search).
double worstDbOver(const DesignDocument& doc, double lo, double hi) {
    const waterbed::QDesign q = waterbed::QDesign::design(doc.project().design);
    const double fs = doc.project().design.fs;
    double worst = -1e9;
    for (int k = 0; k <= 4000; ++k) {
        const double hz = lo + (hi - lo) * k / 4000;
        const double w = 2 * std::numbers::pi * hz / fs;
        worst = std::max(worst, 20 * std::log10(std::abs(q.oneMinusZmQ(w))));
    }
    return worst;
}

}  // namespace

// Issue 16 sec. 1: 20 dB over 100 +- 2 Hz holds for the wide notch of alpha = 0.9, not for the
// preset's alpha = 0.98 (`waterbed tune` needs alpha <= 0.94332 for it): moving alpha turns the
// readout and the mask red.
void TestRequirementsPanel::violatedRequirementTurnsRedWhenAlphaMoves() {
    QVERIFY(m_doc->setAlpha(0.9));
    require(100, 20, 4);
    RequirementMasks* masks = masksOn("sensitivityPlot");
    RequirementMasks* waterbed = masksOn("waterbedPlot");
    QVERIFY(masks && waterbed);
    QCOMPARE(table()->rowCount(), 1);
    QCOMPARE(waterbed->violatedHeightDb(), 0.0);
    QVERIFY(worstDbOver(*m_doc, 98, 102) < -20);  // the oracle: met
    QVERIFY(!rowViolated(0));
    QVERIFY(table()->item(0, RequirementsPanel::kReadout)->text().startsWith("met"));
    QVERIFY(masks->forbidden()->isVisible());
    QCOMPARE(masks->violatedHeightDb(), 0.0);

    auto* slider = m_dut->findChild<QSlider*>(QStringLiteral("alphaSlider"));
    QVERIFY(slider);
    slider->setValue(DesignPanel::alphaToSlider(0.98));  // as a drag's last position
    settleRequirements();
    QVERIFY(std::abs(m_doc->project().design.alpha - 0.98) < 1e-3);
    const double worst = worstDbOver(*m_doc, 98, 102);
    QVERIFY2(worst > -20, qPrintable(QString::number(worst)));  // the oracle: violated
    QVERIFY(rowViolated(0));
    QTableWidgetItem* readout = table()->item(0, RequirementsPanel::kReadout);
    QVERIFY2(readout->text().startsWith("violated "), qPrintable(readout->text()));
    QCOMPARE(readout->foreground().color(), QColor(0xd6, 0x27, 0x28));
    // The evaluator's worst value agrees with the dense grid (it refines beyond it).
    const waterbed::RequirementResult& r = m_doc->requirementsReport().results.at(0);
    QVERIFY2(r.value >= worst - 1e-6 && r.value < worst + 0.01,
             qPrintable(QStringLiteral("%1 vs %2").arg(r.value).arg(worst)));
    // The red area reaches from the limit up to the curve: its height is the violation.
    QVERIFY2(std::abs(masks->violatedHeightDb() - (worst + 20)) < 0.1,
             qPrintable(QString::number(masks->violatedHeightDb())));
    // The waterbed plot in ln: the same violation in nepers, in dB after the switch.
    constexpr double kNeperPerDb = 2.302585092994046 / 20;
    QVERIFY(std::abs(waterbed->violatedHeightDb() - (worst + 20) * kNeperPerDb) <
            0.1 * kNeperPerDb);
    m_dut->plots()->setWaterbedDb(true);
    QVERIFY(std::abs(waterbed->violatedHeightDb() - (worst + 20)) < 0.1);
}

void TestRequirementsPanel::statusBarCountsTheRequirementsMet() {
    auto* status = m_dut->findChild<ElidingLabel*>(QStringLiteral("requirementsStatus"));
    QVERIFY(status);
    QVERIFY(status->fullText().isEmpty());  // the preset has no requirements
    require(100, 20, 4);                    // violated at alpha = 0.98
    require(100, 3, 2);                     // met: 3 dB over 100 +- 1 Hz
    QVERIFY2(status->fullText().startsWith("requirements: 1 of 2 met; worst bands[0] by "),
             qPrintable(status->fullText()));
    QVERIFY(status->fullText().endsWith(" Hz"));
    QVERIFY(m_doc->setAlpha(0.9));
    settleRequirements();
    QCOMPARE(status->fullText(), QStringLiteral("requirements: 2 of 2 met"));
}

void TestRequirementsPanel::addRemoveAndEditAreOneUndoStepEach() {
    QUndoStack* undo = m_doc->undoStack();
    const int steps = undo->count();
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("addRequirement")),
                      Qt::LeftButton);
    settleRequirements();
    QCOMPARE(undo->count(), steps + 1);
    QCOMPARE(table()->rowCount(), 1);
    const BandRequirement added = m_doc->project().requirements.bands.at(0);
    QCOMPARE(added.hz, 100.0);  // the preset's band
    table()->item(0, RequirementsPanel::kAttenuation)->setData(Qt::EditRole, 12.5);
    settleRequirements();
    QCOMPARE(undo->count(), steps + 2);
    QCOMPARE(m_doc->project().requirements.bands.at(0).attenuationDb, 12.5);
    auto* response = qobject_cast<QComboBox*>(table()->cellWidget(0, RequirementsPanel::kResponse));
    QVERIFY(response);
    response->setCurrentIndex(1);
    settleRequirements();
    QCOMPARE(undo->count(), steps + 3);
    QVERIFY(m_doc->project().requirements.bands.at(0).response == waterbed::RequirementResponse::S);
    undo->undo();
    settleRequirements();
    QVERIFY(m_doc->project().requirements.bands.at(0).response ==
            waterbed::RequirementResponse::OneMinusZmQ);
    QCOMPARE(response->currentIndex(), 0);
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("removeRequirement")),
                      Qt::LeftButton);
    settleRequirements();
    QCOMPARE(table()->rowCount(), 0);
    QVERIFY(m_doc->project().requirements.empty());
}

void TestRequirementsPanel::refusedEditNamesTheField() {
    require(100, 20, 10);
    const int steps = m_doc->undoStack()->count();
    // 300 Hz around 100 Hz leaves (0, fs/2).
    table()->item(0, RequirementsPanel::kWidth)->setData(Qt::EditRole, 300.0);
    QCoreApplication::processEvents();
    auto* message = m_dut->findChild<QLabel*>(QStringLiteral("requirementsMessage"));
    QVERIFY(message && message->isVisible());
    QVERIFY2(message->text().contains("requirements.bands[0].widthHz"),
             qPrintable(message->text()));
    QVERIFY2(message->text().contains("allowed (0, 200)"), qPrintable(message->text()));
    QCOMPARE(m_doc->undoStack()->count(), steps);
    QCOMPARE(m_doc->project().requirements.bands.at(0).widthHz, 10.0);
    QCOMPARE(table()->item(0, RequirementsPanel::kWidth)->data(Qt::EditRole).toDouble(), 300.0);
}

void TestRequirementsPanel::globalRequirementReadout() {
    // The preset's peak amplification is 0.449 dB (README tour step 3): a 0.3 dB cap is
    // violated by about 0.15 dB, a 1 dB one met.
    auto* on = m_dut->findChild<QCheckBox*>(QStringLiteral("maxAmplificationOn"));
    auto* box = m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("maxAmplification"));
    auto* readout = m_dut->findChild<QLabel*>(QStringLiteral("maxAmplificationReadout"));
    QVERIFY(on && box && readout);
    on->setChecked(true);
    settleRequirements();
    QCOMPARE(*m_doc->project().requirements.maxAmplificationDb, 6.0);
    box->setValue(0.3);
    settleRequirements();
    QVERIFY2(readout->text().startsWith("violated by 0.1"), qPrintable(readout->text()));
    // The cap's peak against designMetrics' (its own 4000-point grid and refinement).
    m_doc->waitForAnalysis();
    const double peakDb = 20 * std::log10(m_doc->metrics().peakAmplification.value);
    const waterbed::RequirementResult& cap = m_doc->requirementsReport().results.at(0);
    QCOMPARE(cap.name, std::string("maxAmplification"));
    QVERIFY2(std::abs(cap.value - peakDb) < 1e-3,
             qPrintable(QStringLiteral("%1 vs %2").arg(cap.value).arg(peakDb)));
    QVERIFY(std::abs(cap.marginDb - (0.3 - peakDb)) < 1e-3);
    QVERIFY(readout->property("violated").toBool());
    QVERIFY(masksOn("sensitivityPlot")->violatedHeightDb() > 0.1);
    box->setValue(1.0);
    settleRequirements();
    QVERIFY2(readout->text().startsWith("met, margin 0.5"), qPrintable(readout->text()));
    // Over 50-1250 Hz only: the peak there (the preset's is at 0 Hz) against a dense grid.
    auto* rangeOn = m_dut->findChild<QCheckBox*>(QStringLiteral("amplificationRangeOn"));
    QVERIFY(rangeOn && rangeOn->isEnabled());
    rangeOn->setChecked(true);
    m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("amplificationLoHz"))->setValue(50);
    settleRequirements();
    QCOMPARE(*m_doc->project().requirements.amplificationLoHz, 50.0);
    QCOMPARE(*m_doc->project().requirements.amplificationHiHz, 1250.0);
    const waterbed::RequirementResult& ranged = m_doc->requirementsReport().results.at(0);
    const waterbed::QDesign q = waterbed::QDesign::design(m_doc->project().design);
    double dense = -1e9;
    for (int k = 0; k <= 20000; ++k) {
        const double hz = 50 + 1200.0 * k / 20000;
        dense = std::max(dense, 20 * std::log10(std::abs(q.oneMinusZmQ(
                                         2 * std::numbers::pi * hz / m_doc->project().design.fs))));
    }
    QVERIFY2(ranged.value >= dense - 1e-9 && ranged.value < dense + 1e-3,
             qPrintable(QStringLiteral("%1 vs %2").arg(ranged.value).arg(dense)));
    QVERIFY(ranged.value < peakDb);
    // Switching the cap off takes its range with it (the core refuses a range without a cap).
    on->setChecked(false);
    settleRequirements();
    QVERIFY(!m_doc->project().requirements.maxAmplificationDb);
    QVERIFY(!m_doc->project().requirements.amplificationLoHz);
    QVERIFY(!rangeOn->isEnabled());
}

void TestRequirementsPanel::tuneAppliesOneUndoStepAndUndoRestores() {
    require(100, 20, 10);
    const Requirements req = m_doc->project().requirements;
    const waterbed::DesignSpec before = m_doc->project().design;
    const int steps = m_doc->undoStack()->count();
    QSignalSpy done(panel(), &RequirementsPanel::tuneFinished);
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("tuneButton")), Qt::LeftButton);
    QVERIFY(done.wait(20000));
    settleRequirements();
    QCOMPARE(m_doc->undoStack()->count(), steps + 1);
    QCOMPARE(m_doc->undoStack()->undoText(), QStringLiteral("Tune to requirements"));
    const waterbed::DesignSpec tuned = m_doc->project().design;
    QVERIFY(!(tuned == before));
    QVERIFY(tuned.alpha < 0.98);  // only alpha was free: a wider notch
    QCOMPARE(tuned.beta, before.beta);
    // Independently: the tuned design meets the requirement on a dense grid.
    QVERIFY(worstDbOver(*m_doc, 95, 105) <= -20 + 1e-9);
    QVERIFY(m_doc->requirementsReport().allMet);
    auto* text = m_dut->findChild<QLabel*>(QStringLiteral("tuneResult"));
    QVERIFY2(text->text().startsWith("Feasible"), qPrintable(text->text()));
    QCOMPARE(m_doc->project().requirements, req);
    m_doc->undoStack()->undo();
    settleRequirements();
    QCOMPARE(m_doc->project().design, before);
    QVERIFY(!m_doc->requirementsReport().allMet);
}

void TestRequirementsPanel::cancelledTuneChangesNothing() {
    require(100, 20, 10);
    const waterbed::DesignSpec before = m_doc->project().design;
    const int steps = m_doc->undoStack()->count();
    QSignalSpy done(panel(), &RequirementsPanel::tuneFinished);
    for (const char* name : {"free_beta", "free_g", "free_eta", "free_method"}) {
        m_dut->findChild<QCheckBox*>(QLatin1String(name))->setChecked(true);
    }
    panel()->tune();
    QVERIFY(panel()->tuning());
    auto* cancel = m_dut->findChild<QPushButton*>(QStringLiteral("tuneCancel"));
    QVERIFY(cancel->isEnabled());
    QTest::mouseClick(cancel, Qt::LeftButton);
    QVERIFY(!panel()->tuning());
    QVERIFY(!cancel->isEnabled());
    // The worker finishes in the background; its result is dropped.
    QTest::qWait(3000);
    QCOMPARE(done.count(), 0);
    QCOMPARE(m_doc->project().design, before);
    QCOMPARE(m_doc->undoStack()->count(), steps);
    QCOMPARE(m_dut->findChild<QLabel*>(QStringLiteral("tuneResult"))->text(),
             QStringLiteral("Tuning cancelled."));
}

// The Bode-integral certificate in the panel: 40 dB over 100 +- 100 Hz with nothing above 0.1 dB
// elsewhere cannot be had (the menu action runs the same tuner as the button).
void TestRequirementsPanel::infeasibleTuneShowsTheCertificate() {
    Requirements r;
    r.bands.push_back({100, 40, 199, waterbed::RequirementResponse::OneMinusZmQ});
    r.maxAmplificationDb = 0.1;
    QVERIFY(m_doc->setRequirements(r, QStringLiteral("test")));
    settleRequirements();
    const int steps = m_doc->undoStack()->count();
    QSignalSpy done(panel(), &RequirementsPanel::tuneFinished);
    auto* action = m_dut->findChild<QAction*>(QStringLiteral("editTune"));
    QVERIFY(action);
    action->trigger();
    QVERIFY(done.wait(20000));
    settleRequirements();
    QCOMPARE(m_doc->undoStack()->count(), steps + 1);  // the closest design, undoable
    auto* text = m_dut->findChild<QLabel*>(QStringLiteral("tuneResult"));
    QVERIFY2(text->text().startsWith("Infeasible"), qPrintable(text->text()));
    QVERIFY2(text->text().contains("proven infeasible"), qPrintable(text->text()));
    QVERIFY(!text->property("feasible").toBool());
}

// README tour step 8, in the window, as it is written there.
void TestRequirementsPanel::readmeTourStep() {
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("addRequirement")),
                      Qt::LeftButton);
    settleRequirements();
    table()->item(0, RequirementsPanel::kWidth)->setData(Qt::EditRole, 4.0);
    settleRequirements();
    m_dut->findChild<QCheckBox*>(QStringLiteral("maxAmplificationOn"))->setChecked(true);
    m_dut->findChild<QDoubleSpinBox*>(QStringLiteral("maxAmplification"))->setValue(3);
    settleRequirements();
    QCOMPARE(m_doc->project().requirements.bands.at(0),
             (BandRequirement{100, 20, 4, waterbed::RequirementResponse::OneMinusZmQ}));
    QCOMPARE(table()->item(0, RequirementsPanel::kReadout)->text(),
             QStringLiteral("violated 8.15 dB"));
    // The oracle: the dense grid's worst value over 98-102 Hz is 20 - 8.15 dB short.
    QVERIFY(std::abs(worstDbOver(*m_doc, 98, 102) - (-20 + 8.15)) < 0.005);
    QCOMPARE(m_dut->findChild<ElidingLabel*>(QStringLiteral("requirementsStatus"))->fullText(),
             QStringLiteral("requirements: 1 of 2 met; worst bands[0] by 8.15 dB at 98 Hz"));
    QSignalSpy done(panel(), &RequirementsPanel::tuneFinished);
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("tuneButton")), Qt::LeftButton);
    QVERIFY(done.wait(20000));
    settleRequirements();
    QVERIFY2(std::abs(m_doc->project().design.alpha - 0.94332) < 5e-6,
             qPrintable(QString::number(m_doc->project().design.alpha, 'g', 10)));
    QVERIFY(worstDbOver(*m_doc, 98, 102) <= -20 + 1e-9);
}

// The requirements that need the loop are evaluated on the document's worker in the window;
// their verdicts arrive and agree with the loop analysis (analyzeLoop, its own grid).
void TestRequirementsPanel::loopRequirementsFromTheWorker() {
    m_dut->findChild<QCheckBox*>(QStringLiteral("minRobustMarginOn"))->setChecked(true);
    m_dut->findChild<QCheckBox*>(QStringLiteral("closedLoopStableOn"))->setChecked(true);
    settleRequirements();
    m_doc->waitForAnalysis();
    const waterbed::RequirementsReport& rep = m_doc->requirementsReport();
    QCOMPARE(rep.results.size(), std::size_t{2});
    const waterbed::RequirementResult& robust = rep.results[0];
    QCOMPARE(robust.name, std::string("minRobustMargin"));
    // The analysis' robust margin is max |Q (P Phat^-1 - 1)| / |1 + P C| (0.0197, README).
    const double ratio = m_doc->analysis().robustMargin.value;
    QVERIFY2(std::abs(robust.marginDb - 20 * std::log10(0.9 / ratio)) < 0.01,
             qPrintable(QStringLiteral("%1 vs %2").arg(robust.marginDb).arg(ratio)));
    const waterbed::RequirementResult& stable = rep.results[1];
    QVERIFY(std::abs(stable.value - m_doc->analysis().maxPoleRadius) < 1e-9);
    QVERIFY(stable.met);
    auto* readout = m_dut->findChild<QLabel*>(QStringLiteral("minRobustMarginReadout"));
    QVERIFY2(readout->text().startsWith("met, margin 33."), qPrintable(readout->text()));
    auto* status = m_dut->findChild<ElidingLabel*>(QStringLiteral("requirementsStatus"));
    QCOMPARE(status->fullText(), QStringLiteral("requirements: 2 of 2 met"));
}

QTEST_MAIN(TestRequirementsPanel)
#include "tst_requirements_panel.moc"
