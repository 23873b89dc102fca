// Min/max decimation (ui/decimate.h): the envelope of every pixel column is preserved exactly.

#include <QElapsedTimer>
#include <QTest>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "ui/decimate.h"

using waterbed::ui::decimateMinMax;
using waterbed::ui::decimationColumn;
using waterbed::ui::SampledSignal;

namespace {

SampledSignal signalOf(const std::vector<double>& v, double dt, std::size_t stride = 1,
                       std::size_t offset = 0) {
    SampledSignal s;
    s.data = v.data() + offset;
    s.count = (v.size() - offset + stride - 1) / stride;
    s.stride = stride;
    s.dt = dt;
    return s;
}

/// Checks that the output of `s` over `columns` holds, for every column, that column's minimum
/// and maximum sample (same time, same value), only input samples, in increasing time.
void checkEnvelope(const SampledSignal& s, int columns) {
    const QList<QPointF> out = decimateMinMax(s, columns);
    QVERIFY(out.size() <= 2 * columns);
    std::vector<double> lo(static_cast<std::size_t>(columns),
                           std::numeric_limits<double>::infinity());
    std::vector<double> hi(static_cast<std::size_t>(columns),
                           -std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < s.count; ++k) {
        const double v = s.data[k * s.stride];
        if (!std::isfinite(v)) {
            continue;
        }
        const std::size_t c = decimationColumn(k, s.count, columns);
        lo[c] = std::min(lo[c], v);
        hi[c] = std::max(hi[c], v);
    }
    std::vector<bool> sawLo(lo.size(), false), sawHi(hi.size(), false);
    double lastT = -1.0;
    for (const QPointF& p : out) {
        QVERIFY(p.x() > lastT);
        lastT = p.x();
        const auto k = static_cast<std::size_t>(std::llround(p.x() / s.dt));
        QVERIFY(k < s.count);
        QCOMPARE(p.x(), static_cast<double>(k) * s.dt);  // at its own sample time
        QCOMPARE(p.y(), s.data[k * s.stride]);           // an input sample, exactly
        const std::size_t c = decimationColumn(k, s.count, columns);
        sawLo[c] = sawLo[c] || p.y() == lo[c];
        sawHi[c] = sawHi[c] || p.y() == hi[c];
    }
    for (std::size_t c = 0; c < lo.size(); ++c) {
        if (std::isfinite(lo[c])) {
            QVERIFY2(sawLo[c] && sawHi[c], qPrintable(QString::number(c)));
        }
    }
}

}  // namespace

class TestDecimate : public QObject {
    Q_OBJECT
private slots:
    void envelopeOfMillionSamplesIsExact();
    void everyColumnCountKeepsTheEnvelope();
    void shortSignalsAreNotDecimated();
    void stridedChannelsAndNonFinite();
};

void TestDecimate::envelopeOfMillionSamplesIsExact() {
    // A slow sine with noise and isolated one-sample spikes: a spike must survive decimation.
    const std::size_t n = 1'000'000;
    std::vector<double> y(n);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.1);
    for (std::size_t k = 0; k < n; ++k) {
        y[k] = std::sin(2e-5 * static_cast<double>(k)) + noise(rng);
    }
    for (std::size_t k = 1234; k < n; k += 99'991) {
        y[k] = (k % 2 ? 50.0 : -50.0);
    }
    const SampledSignal s = signalOf(y, 1.0 / 2500.0);
    QElapsedTimer timer;
    timer.start();
    const QList<QPointF> out = decimateMinMax(s, 1000);
    qInfo("decimating 1e6 samples to 1000 columns: %.2f ms (%lld points)",
          static_cast<double>(timer.nsecsElapsed()) * 1e-6, static_cast<long long>(out.size()));
    checkEnvelope(s, 1000);
    int spikes = 0;
    for (const QPointF& p : out) {
        spikes += std::abs(p.y()) == 50.0 ? 1 : 0;
    }
    QCOMPARE(spikes, 10);  // k = 1234 + 99991 i, i = 0..9: none lost
}

void TestDecimate::everyColumnCountKeepsTheEnvelope() {
    std::vector<double> y(10'007);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (double& v : y) {
        v = u(rng);
    }
    for (const int columns : {1, 2, 3, 7, 640, 4999, 5003}) {
        checkEnvelope(signalOf(y, 0.5), columns);
    }
}

void TestDecimate::shortSignalsAreNotDecimated() {
    const std::vector<double> y = {3.0, -1.0, 2.0, 5.0, 4.0};
    const QList<QPointF> out = decimateMinMax(signalOf(y, 0.1), 3);
    QCOMPARE(out.size(), 5);
    for (int i = 0; i < 5; ++i) {
        QCOMPARE(out[i].y(), y[static_cast<std::size_t>(i)]);
        QCOMPARE(out[i].x(), 0.1 * i);
    }
    QVERIFY(decimateMinMax(SampledSignal{}, 10).isEmpty());
}

void TestDecimate::stridedChannelsAndNonFinite() {
    // Two interleaved channels [k * 2 + i]: channel 1 is 100 + k, channel 0 has NaN and inf.
    std::vector<double> v(2 * 5000);
    for (std::size_t k = 0; k < 5000; ++k) {
        v[2 * k] = k % 10 == 0   ? std::numeric_limits<double>::quiet_NaN()
                   : k % 10 == 5 ? std::numeric_limits<double>::infinity()
                                 : -static_cast<double>(k);
        v[2 * k + 1] = 100.0 + static_cast<double>(k);
    }
    const QList<QPointF> ch1 = decimateMinMax(signalOf(v, 1.0, 2, 1), 50);
    QCOMPARE(ch1.front().y(), 100.0);
    QCOMPARE(ch1.back().y(), 5099.0);
    for (const QPointF& p : ch1) {
        QCOMPARE(p.y(), 100.0 + p.x());
    }
    checkEnvelope(signalOf(v, 1.0, 2, 0), 50);
    for (const QPointF& p : decimateMinMax(signalOf(v, 1.0, 2, 0), 50)) {
        QVERIFY(std::isfinite(p.y()));
    }
}

QTEST_APPLESS_MAIN(TestDecimate)
#include "tst_decimate.moc"
