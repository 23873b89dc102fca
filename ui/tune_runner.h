#pragma once
/// @file
/// "Tune to requirements" off the GUI thread (issue 16 sec. 2): core's tune() takes up to ~1.2 s
/// with every parameter free at 10 bands, so it runs on a worker with its own copy of the loop;
/// the result comes back to the GUI thread. Cancel drops the run's result (core's tune() has no
/// interruption point: the worker finishes it in the background and its result is discarded).

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <functional>

#include "core/tuner.h"

namespace waterbed::ui {

class TuneRunner : public QObject {
    Q_OBJECT
public:
    explicit TuneRunner(QObject* parent = nullptr);
    /// Waits for a run in progress (it holds no pointer into anything but this runner).
    ~TuneRunner() override;

    /// Starts tune(loop, req, free); a run in progress is abandoned. `done` is called on the
    /// GUI thread with the result unless the run is cancelled or superseded first.
    void start(const LoopModel& loop, const Requirements& req, const TuneFree& free,
               std::function<void(const TuneResult&)> done);
    void cancel();
    bool running() const { return m_running; }
    /// Wall time of the last finished run in milliseconds.
    double lastRunMs() const { return m_lastRunMs; }

signals:
    void runningChanged(bool running);

private:
    void finish(quint64 run, const TuneResult& result, double ms);

    QThreadPool m_pool;
    quint64 m_run = 0;
    bool m_running = false;
    double m_lastRunMs = 0;
    std::function<void(const TuneResult&)> m_done;
};

/// The result in words, as `waterbed tune` prints it: feasible or the closest design, the
/// parameters, each requirement's margin and the Bode-integral certificate (Y Corollary 4).
QString tuneResultText(const TuneResult& result, double fs);

}  // namespace waterbed::ui
