// Frequency grids and the peak search over them (core/frequency_grid.h).
#include "core/frequency_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/presets.h"

using namespace waterbed;

TEST(FrequencyGrid, LogSpacedToNyquistWithEveryBandOnIt) {
    Project p = preset("wafer-stage");
    p.design.bandsHz = {18.0, 100.0, 240.0};
    const BuiltProject b = buildProject(p);
    const std::vector<double> hz = frequencyGrid(b.loop);
    ASSERT_FALSE(hz.empty());
    EXPECT_TRUE(std::is_sorted(hz.begin(), hz.end()));
    EXPECT_TRUE(std::adjacent_find(hz.begin(), hz.end()) == hz.end());  // no duplicates
    EXPECT_NEAR(hz.front(), 2500.0 * 1e-4, 1e-12);
    EXPECT_EQ(hz.back(), 1250.0);
    for (double band : p.design.bandsHz) {
        const auto it = std::lower_bound(hz.begin(), hz.end(), band * (1 - 1e-12));
        ASSERT_NE(it, hz.end());
        EXPECT_NEAR(*it, band, 1e-9 * band) << band;
        // 25 points either side, the closest 1e-4 of the notch half-width (1 - alpha) away.
        const double h = toHz(1.0 - p.design.alpha, 2500.0);
        EXPECT_NEAR(*(it + 1) - band, 1e-4 * h, 1e-6 * h);
    }
    GridOptions plain;
    plain.points = 500;
    plain.refineBands = false;
    EXPECT_EQ(frequencyGrid(b.loop, plain).size(), 500u);
}

TEST(FrequencyGrid, PlainGridIsGeometric) {
    const std::vector<double> w = bandRefinedGrid({}, 0.99, 1e-3, 101, false);
    ASSERT_EQ(w.size(), 101u);
    EXPECT_NEAR(w.front(), 1e-3, 1e-18);
    EXPECT_EQ(w.back(), std::numbers::pi);
    const double ratio = std::pow(std::numbers::pi / 1e-3, 1.0 / 100.0);
    for (std::size_t i = 1; i < w.size(); ++i) {
        EXPECT_NEAR(w[i] / w[i - 1], ratio, 1e-12) << i;
    }
}

TEST(PeakOnGrid, RefinesAPeakBetweenGridPoints) {
    // A resonance at w0 = 1.234567 that no grid point hits: 1 / ((w - w0)^2 + 1e-6).
    const double w0 = 1.234567;
    const std::vector<double> grid = bandRefinedGrid({}, 0.99, 1e-3, 300, false);
    const Peak p = peakOnGrid(
        grid, [w0](double w) { return 1.0 / ((w - w0) * (w - w0) + 1e-6); },
        2.0 * std::numbers::pi);
    // fs = 2 pi: Hz equals rad/sample.
    EXPECT_NEAR(p.hz, w0, 1e-7);
    EXPECT_NEAR(p.value, 1e6, 1e-3);
    // A NaN on the grid is skipped, not taken for the maximum.
    const Peak q = peakOnGrid(
        grid, [](double w) { return w > 2.0 && w < 2.1 ? std::nan("") : std::sin(w); },
        2.0 * std::numbers::pi);
    EXPECT_NEAR(q.hz, std::numbers::pi / 2, 1e-6);
    EXPECT_NEAR(q.value, 1.0, 1e-12);
}

TEST(PeakOnGrid, AMaximumAtAnEndOfTheGridIsThatEnd) {
    // Increasing over the grid: the maximum over its range is at its last point, exactly.
    const std::vector<double> grid{0.1, 0.2, 0.4, 0.8};
    const Peak up = peakOnGrid(
        grid, [](double w) { return w * w; }, 2.0 * std::numbers::pi);
    EXPECT_DOUBLE_EQ(up.hz, 0.8);
    EXPECT_DOUBLE_EQ(up.value, 0.64);
    // Decreasing: the first point.
    const Peak down = peakOnGrid(
        grid, [](double w) { return 1.0 / w; }, 2.0 * std::numbers::pi);
    EXPECT_DOUBLE_EQ(down.hz, 0.1);
    EXPECT_EQ(down.value, 10.0);
}

TEST(PeakOnGrid, NoFiniteValueIsNoPeak) {
    const std::vector<double> grid{0.1, 0.2, 0.4};
    const Peak p = peakOnGrid(
        grid, [](double) { return std::numeric_limits<double>::infinity(); }, 1.0);
    EXPECT_TRUE(std::isnan(p.value));
}
