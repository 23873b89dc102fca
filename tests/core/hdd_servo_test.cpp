// A plant that is not the wafer stage through the whole path (issue 13, "Tests and docs"): the
// public hard-disk-drive servo model at 26.4 kHz,
//   P(z) = (1.448 z^2 + 3.685 z + 0.1836) / (z^3 - 1.978 z^2 + 0.9788 z),
// pasted as a MATLAB tf line, with a PI-lead baseline designed here (designPiLead: crossover
// 800 Hz, lead ratio 10, integral zero 80 Hz; SciPy gives a 47 deg phase margin and closed-loop
// poles within radius 0.983 for it), and a DOB band at 4 kHz. Its zero near -2.49 lies outside
// the unit circle: the nominal inverse moves it to -0.8 (inverse.rho) and says so.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/loop_analysis.h"
#include "core/project.h"
#include "core/responses.h"
#include "core/tf_text.h"

using namespace waterbed;

namespace {

Project hddProject() {
    Project p;
    p.name = "hdd-servo";
    const ParsedTf plant =
        parseMatlabTf("tf([1.448 3.685 0.1836], [1 -1.978 0.9788 0], 1/26400)", "plant");
    p.plant = plant.spec;
    p.design.fs = 1.0 / *plant.ts;
    const Zpk c = designPiLead(p.plant.build("plant"), p.design.fs, 800.0, 10.0, 80.0);
    p.controller.form = TfSpec::Form::Zpk;
    p.controller.zeros = c.zeros;
    p.controller.poles = c.poles;
    p.controller.k = c.k;
    p.inverse = InverseRule{InverseRule::Kind::Move, 0.8, 0.0};
    p.design.m = 1;
    p.design.bandsHz = {4000.0};
    p.design.alpha = 0.98;
    return p;
}

}  // namespace

TEST(HddServo, WholePathStableWithTheOutsideZeroMoved) {
    const Project p = hddProject();
    EXPECT_DOUBLE_EQ(p.design.fs, 26400.0);
    const BuiltProject b = buildProject(p);
    EXPECT_EQ(b.inverse.m, 1);
    // The inverse: the zero at -2.494 is moved to -0.8, the one at -0.0508 kept; Phat's zeros are
    // all inside the unit circle and the warning names the move.
    bool warned = false;
    for (const std::string& w : b.warnings) {
        warned = warned || (w.find("outside the unit circle") != std::string::npos &&
                            w.find("-2.49") != std::string::npos);
    }
    EXPECT_TRUE(warned);
    const auto zeros = b.inverse.phat.num.zRoots();
    bool atMinus08 = false;
    for (const cplx& z : zeros) {
        if (std::abs(z) > 1e-12) {  // the delay's roots at the origin aside
            EXPECT_LT(std::abs(z), 1.0) << z;
        }
        atMinus08 = atMinus08 || std::abs(z + 0.8) < 1e-12;
    }
    EXPECT_TRUE(atMinus08);
    // Phat matches P at DC (gain re-matched there).
    EXPECT_NEAR(std::abs(b.inverse.phat.evalW(0.0) / b.loop.plant.evalW(0.0) - 1.0), 0.0, 1e-12);

    const LoopAnalysis a = analyzeLoop(b.loop);
    EXPECT_TRUE(a.baseline.stable);
    EXPECT_TRUE(a.stable);
    EXPECT_LT(a.maxPoleRadius, 1.0);
    ASSERT_TRUE(a.baseline.phaseMargin);
    EXPECT_NEAR(a.baseline.phaseMargin->hz, 800.0, 1.0);
    EXPECT_NEAR(a.baseline.phaseMargin->phaseMarginDeg, 46.9, 0.1);  // SciPy: 46.95
    ASSERT_TRUE(a.withDob.phaseMargin);
    EXPECT_GT(a.withDob.modulusMargin, 0.3);
    // The DOB's notch: S is (nearly) zero at 4 kHz with the exact model (Y eq. 4, 1 - z^-m Q = 0
    // at the band for beta = 1).
    const Responses r = computeResponses(b.loop, {4000.0});
    EXPECT_LT(r.sDb[0], -100.0);
}
