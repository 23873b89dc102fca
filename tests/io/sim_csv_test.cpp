// io/sim_csv.h: the one CSV layout of a simulation result (issue 10), finite values only.

#include "io/sim_csv.h"

#include <gtest/gtest.h>

#include <QTemporaryDir>
#include <cmath>
#include <limits>

#include "core/presets.h"
#include "core/sim/adaptation_error.h"
#include "io/errors.h"
#include "test_util.h"

namespace waterbed::io {
namespace {

using test::readFile;

sim::SimResult shortRun(bool recordSeries) {
    sim::Scenario s;
    sim::Tone t;
    t.hz = 40.0;
    t.amplitude = 1e-3;
    s.tones = {t, t};
    s.tones[1].hz = 90.0;
    s.seconds = 0.2;
    s.settleSeconds = 0.1;
    s.prerollSeconds = 0.0;
    sim::SimOptions o;
    o.recordSeries = recordSeries;
    return sim::simulate(sim::LoopDescription::fromProject(preset("wafer-stage")), s, o);
}

TEST(SimCsv, ColumnsInTheCliOrderThenE) {
    const sim::SimResult r = shortRun(true);
    ASSERT_EQ(r.order, 1);
    const std::vector<QByteArray> cols = simulationCsvColumns(r, true);
    const std::vector<QByteArray> expected = {"t",       "y_baseline", "y",        "u",
                                              "d",       "d_hat",      "w",        "theta_1",
                                              "f_est_1", "f_true_1",   "f_true_2", "e"};
    EXPECT_EQ(cols, expected);
    EXPECT_EQ(simulationCsvColumns(r, false).size(), expected.size() - 1);
}

TEST(SimCsv, RowsHoldTheResult) {
    const sim::SimResult r = shortRun(true);
    const std::vector<double> e = sim::adaptationError(r, 0.9);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("run.csv"));
    EXPECT_EQ(writeSimulationCsv(r, e, path), r.y.size());
    const QList<QByteArray> lines = readFile(path).split('\n');
    ASSERT_EQ(static_cast<std::size_t>(lines.size()), r.y.size() + 2);
    EXPECT_EQ(lines[0],
              QByteArray("t,y_baseline,y,u,d,d_hat,w,theta_1,f_est_1,f_true_1,f_true_2,e"));
    const std::size_t k = r.y.size() / 2;
    const QList<QByteArray> cells = lines[static_cast<qsizetype>(k + 1)].split(',');
    ASSERT_EQ(cells.size(), 12);
    EXPECT_EQ(cells[0].toDouble(),
              QByteArray::number(static_cast<double>(k) / r.fs, 'g', 15).toDouble());
    EXPECT_EQ(cells[2], QByteArray::number(r.y[k], 'g', 15));
    EXPECT_EQ(cells[7], QByteArray::number(r.theta[k], 'g', 15));
    EXPECT_EQ(cells[11], QByteArray::number(e[k], 'g', 15));
}

TEST(SimCsv, OnlyYRecordedGivesThreeColumns) {
    const sim::SimResult r = shortRun(false);
    QByteArray out;
    renderSimulationCsv(r, {}, [&out](const QByteArray& chunk) { out += chunk; });
    EXPECT_TRUE(out.startsWith("t,y_baseline,y\n"));
    EXPECT_EQ(out.split('\n')[1].count(','), 2);
}

TEST(SimCsv, NonFiniteValueIsRefusedAndNothingWritten) {
    sim::SimResult r = shortRun(true);
    r.dHat[7] = std::numeric_limits<double>::quiet_NaN();
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("run.csv"));
    test::writeFile(path, "old");
    try {
        writeSimulationCsv(r, {}, path);
        FAIL() << "NaN written";
    } catch (const NumericError& e) {
        EXPECT_NE(std::string(e.what()).find("d_hat at t = "), std::string::npos) << e.what();
    }
    EXPECT_EQ(readFile(path), QByteArray("old"));
    int calls = 0;
    EXPECT_THROW(renderSimulationCsv(r, {}, [&calls](const QByteArray&) { ++calls; }),
                 NumericError);
    EXPECT_EQ(calls, 0);  // standard output gets nothing either
}

// Issue 11 item 4: `waterbed simulate --csv` streams the run (SimulationCsvStream as the
// simulator's sink) instead of recording it; the file must be the recorded run's CSV byte for
// byte, e (O eq. 25) included.
TEST(SimCsv, StreamedCsvIsTheRecordedCsv) {
    const sim::SimResult recorded = shortRun(true);
    QByteArray expected;
    renderSimulationCsv(recorded, sim::adaptationError(recorded, 0.9),
                        [&expected](const QByteArray& chunk) { expected += chunk; });

    QByteArray streamed;
    int chunks = 0;
    SimulationCsvStream stream(0.9, [&](const QByteArray& chunk) {
        streamed += chunk;
        ++chunks;
    });
    sim::Scenario s;
    sim::Tone t;
    t.hz = 40.0;
    t.amplitude = 1e-3;
    s.tones = {t, t};
    s.tones[1].hz = 90.0;
    s.seconds = 0.2;
    s.settleSeconds = 0.1;
    s.prerollSeconds = 0.0;
    sim::SimOptions o;
    o.recordSeries = false;
    o.recordOutputs = false;
    o.sink = &stream;
    const sim::SimResult r =
        sim::simulate(sim::LoopDescription::fromProject(preset("wafer-stage")), s, o);
    EXPECT_TRUE(r.y.empty());
    EXPECT_EQ(stream.rows(), recorded.y.size());
    EXPECT_GE(chunks, 1);
    EXPECT_EQ(streamed, expected);
}

TEST(SimCsv, StreamRefusesANonFiniteValueNamingItsColumn) {
    int calls = 0;
    SimulationCsvStream stream(0.9, [&calls](const QByteArray&) { ++calls; });
    stream.begin(sim::traceChannelNames(1, 1));
    std::vector<double> row(9, 0.5);
    stream.sample(0.0, row.data());
    row[4] = std::numeric_limits<double>::infinity();
    try {
        stream.sample(0.001, row.data());
        FAIL() << "infinity written";
    } catch (const NumericError& e) {
        EXPECT_NE(std::string(e.what()).find("d_hat at t = 0.001"), std::string::npos) << e.what();
    }
    EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace waterbed::io
