// The built-in projects (core/presets.h) against docs/presets.md and the papers, and the
// properties every design must have.
#include "core/presets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/errors.h"
#include "core/loop_analysis.h"
#include "core/project.h"
#include "core/waterbed_metrics.h"

using namespace waterbed;

TEST(Presets, NamesAreUniqueAndUnknownNamesAreRefused) {
    std::set<std::string> names;
    for (const PresetInfo& i : presetList()) {
        EXPECT_TRUE(names.insert(i.name).second) << i.name;
        EXPECT_FALSE(i.summary.empty());
        EXPECT_EQ(preset(i.name).name, i.name);
    }
    EXPECT_EQ(names.size(), 10u);
    try {
        preset("no-such-preset");
        ADD_FAILURE() << "accepted an unknown preset";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "preset");
        EXPECT_NE(std::string(e.what()).find("wafer-stage"), std::string::npos) << e.what();
    }
}

// Issue 15: the benchmark's secondary path cannot be gain-matched at DC (double zero there);
// the preset's selective inverse is stable by construction, fits over 45-100 Hz with the
// error docs/simulation.md quotes, and the loop with a 70 Hz band amplifies less than 1 dB.
TEST(Presets, ActiveSuspensionSelectiveInverse) {
    Project p = preset("active-suspension");
    const BuiltProject b = buildProject(p);
    EXPECT_EQ(b.loop.zmPhatInv.denX().degree(), 0);  // FIR
    EXPECT_GT(b.inverse.fitErrorRms, 0.0);
    EXPECT_LT(b.inverse.fitErrorRms, 0.4);
    EXPECT_LT(b.inverse.fitErrorMax, 2.0);
    const LoopAnalysis a = analyzeLoop(b.loop);
    EXPECT_TRUE(a.stable);
    EXPECT_LT(a.robustMargin.value, 1.0);
    EXPECT_LT(20.0 * std::log10(a.peakSensitivity.value), 1.0);
    p.inverse = InverseRule{};  // move, matched at DC: refused
    try {
        buildProject(p);
        ADD_FAILURE() << "matched the gain on the double DC zero";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "inverse.matchHz");
    }
}

// docs/presets.md, table "Built-in projects".
TEST(Presets, ParametersAreThoseOfThePapers) {
    const DesignSpec wafer = preset("wafer-stage").design;
    EXPECT_EQ(wafer.fs, 2500.0);  // Y sec. 4.1
    EXPECT_EQ(wafer.m, 2);
    EXPECT_EQ(wafer.bandsHz, std::vector<double>{100.0});
    EXPECT_EQ(wafer.alpha, 0.98);
    for (const char* name : {"o-sec2.3-direct", "o-sec2.3-multi"}) {  // O sec. 2.3
        const DesignSpec s = preset(name).design;
        EXPECT_EQ(s.fs, 26400.0);
        EXPECT_EQ(s.m, 2);
        EXPECT_EQ(s.bandsHz, std::vector<double>{900.0});
    }
    EXPECT_EQ(preset("o-sec2.3-direct").design.alpha, 0.9882);
    EXPECT_EQ(preset("o-sec2.3-multi").design.alpha, 0.9765);
    EXPECT_EQ(preset("o-sec2.3-multi").design.method, Method::MultiQ);
    EXPECT_EQ(preset("o-fig5-five-band").design.bandsHz.size(), 5u);
    const DesignSpec fig2 = preset("y-fig2-dc-zero").design;  // Y Fig. 2: B0 = 1 - z^-1
    EXPECT_EQ(fig2.beta, 1.0);
    EXPECT_EQ(fig2.g, 0.8);
    EXPECT_EQ(fig2.fixedZeros, (std::vector<FixedZero>{{FixedZero::Kind::Dc, 0.0, 0.0}}));
    // Y Fig. 3: B0 = (1 + 0.7 z^-1)(1 - 0.86 z^-1)(0.8 @ 6 kHz)(0.7 @ 10 kHz).
    EXPECT_EQ(preset("y-fig3-zero-modulation").design.fixedZeros,
              (std::vector<FixedZero>{{FixedZero::Kind::Real, -0.7, 0.0},
                                      {FixedZero::Kind::Real, 0.86, 0.0},
                                      {FixedZero::Kind::Pair, 0.8, 6000.0},
                                      {FixedZero::Kind::Pair, 0.7, 10000.0}}));
    EXPECT_EQ(preset("y-sec4.1-eta").design.eta, 0.9);  // Y eq. (17)
    EXPECT_EQ(preset("y-sec4.1-fixed-zeros").design.fixedZeros,
              (std::vector<FixedZero>{{FixedZero::Kind::Pair, 0.85, 200.0},
                                      {FixedZero::Kind::Pair, 0.8, 700.0},
                                      {FixedZero::Kind::Real, -0.7, 0.0}}));
    // The Y sec. 4.1 presets share the wafer stage's plant and controller.
    for (const char* name : {"y-sec4.1-prototype", "y-sec4.1-eta", "y-sec4.1-fixed-zeros"}) {
        const Project p = preset(name);
        EXPECT_EQ(p.plant, preset("wafer-stage").plant) << name;
        EXPECT_EQ(p.controller, preset("wafer-stage").controller) << name;
        EXPECT_EQ(p.design.alpha, 0.93) << name;
    }
}

TEST(Presets, EveryDesignIsStableExactAtItsBandsAndAStableLoop) {
    for (const PresetInfo& info : presetList()) {
        SCOPED_TRACE(info.name);
        const BuiltProject b = buildProject(preset(info.name));
        const QDesign& q = b.loop.q;
        const WaterbedMetrics mt = designMetrics(q);
        EXPECT_TRUE(mt.qStable);
        EXPECT_LT(q.diophantineResidual(), 1e-14);
        // With beta = 1 the notch is exact: |1 - z^-m Q| = 1 - g at every band (Y Prop. 5).
        ASSERT_EQ(q.spec().beta, 1.0);
        for (double w : q.bandsRad()) {
            EXPECT_NEAR(std::abs(q.oneMinusZmQ(w)), 1.0 - q.spec().g, 1e-12);
        }
        // Y Corollary 4, both sides.
        EXPECT_NEAR(mt.bodeNumeric, mt.bodeTheory, 1e-7 * std::max(1.0, std::abs(mt.bodeTheory)));
        const LoopAnalysis a = analyzeLoop(b.loop);
        EXPECT_TRUE(a.stable);
        EXPECT_LT(a.maxPoleRadius, 1.0);
    }
}
