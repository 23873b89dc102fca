#include "ui/tune_runner.h"

#include <QCoreApplication>
#include <QMetaObject>
#include <chrono>
#include <exception>
#include <utility>

#include "ui/number_format.h"

namespace waterbed::ui {

TuneRunner::TuneRunner(QObject* parent) : QObject(parent) {
    m_pool.setMaxThreadCount(1);
}

TuneRunner::~TuneRunner() {
    m_pool.waitForDone();
}

void TuneRunner::start(const LoopModel& loop, const Requirements& req, const TuneFree& free,
                       std::function<void(const TuneResult&)> done) {
    const quint64 run = ++m_run;
    m_done = std::move(done);
    if (!m_running) {
        m_running = true;
        emit runningChanged(true);
    }
    // The worker owns its copies: nothing is shared with the GUI thread.
    m_pool.start([this, run, loop, req, free] {
        const auto t0 = std::chrono::steady_clock::now();
        const TuneResult result = tune(loop, req, free);  // req was validated by the document
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        QMetaObject::invokeMethod(
            this, [this, run, result, ms] { finish(run, result, ms); }, Qt::QueuedConnection);
    });
}

void TuneRunner::cancel() {
    ++m_run;  // the result of the run in progress no longer matches
    m_done = nullptr;
    if (m_running) {
        m_running = false;
        emit runningChanged(false);
    }
}

void TuneRunner::finish(quint64 run, const TuneResult& result, double ms) {
    if (run != m_run) {
        return;  // cancelled or superseded
    }
    m_lastRunMs = ms;
    m_running = false;
    emit runningChanged(false);
    if (auto done = std::exchange(m_done, nullptr)) {
        done(result);
    }
}

namespace {

QString tr(const char* text) {
    return QCoreApplication::translate("TuneRunner", text);
}

}  // namespace

QString tuneResultText(const TuneResult& t, const double fs) {
    const DesignSpec& s = t.spec;
    QString out = t.feasible ? tr("Feasible: every requirement is met.")
                             : tr("Infeasible: no design found meets every requirement; the "
                                  "closest one (worst margin %1 dB):")
                                   .arg(readableNumber(t.report.worstMarginDb, 3));
    out += QLatin1Char('\n');
    out += tr("%1, alpha = %2, beta = %3, g = %4, eta = %5; peak |1 - z^-m Q| %6 dB at %7 Hz")
               .arg(s.method == Method::Direct ? tr("direct") : tr("multi-Q"),
                    readableNumber(s.alpha, 6), readableNumber(s.beta, 6), readableNumber(s.g, 4),
                    s.eta ? readableNumber(*s.eta, 4) : tr("off"),
                    readableNumber(t.peakAmplificationDb, 3),
                    readableHz(t.peakAmplificationHz, fs, 4));
    const TuneCertificate& c = t.certificate;
    if (c.applies) {
        out += QLatin1Char('\n');
        out += tr("Bode integral (Y Corollary 4): the bands need %1 Np rad of attenuation; the "
                  "remaining %2 Hz must then peak at >= %3 dB")
                   .arg(readableNumber(c.attenuationArea, 4), readableNumber(c.remainingHz, 5),
                        readableNumber(c.minPeakDb, 3));
        if (c.zeroDelayCredit > 0) {
            out += tr(" (m = 0 with k < 1 waives %1 Np rad)")
                       .arg(readableNumber(c.zeroDelayCredit, 4));
        }
        if (c.proven) {
            out += tr(" (the cap allows at most %1 Np rad: proven infeasible)")
                       .arg(readableNumber(c.capArea, 4));
        }
    }
    return out;
}

}  // namespace waterbed::ui
