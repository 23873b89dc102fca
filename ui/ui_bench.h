#pragma once
/// @file
/// The latency benchmark of the design window (`waterbed bench-ui`): moves the alpha slider and
/// drags a band marker in a real, shown MainWindow (offscreen platform) and measures, per edit,
/// the wall time from the edit to every visible plot having repainted.

#include <QSize>
#include <vector>

#include "core/project.h"

namespace waterbed::ui {

struct UiBenchOptions {
    int bands = 10;
    int steps = 200;  ///< slider steps; as many band-marker drag steps follow
    QSize size{1400, 900};
};

struct LatencyStats {
    double p50Ms = 0, p95Ms = 0, maxMs = 0;
    int samples = 0;
};

struct UiBenchResult {
    LatencyStats slider;     ///< alpha slider: edit -> all visible plots repainted
    LatencyStats drag;       ///< band-marker drag on the z-plane (empty without z-plane editor)
    LatencyStats all;        ///< both together
    LatencyStats recompute;  ///< DesignDocument recompute alone (design, responses, metrics)
    int visiblePlots = 0;    ///< widgets whose repaint was awaited
    int bands = 0;
};

/// The project used by the bench: the wafer-stage preset with `bands` bands spread
/// logarithmically over 20 Hz .. 0.35 fs.
Project benchProject(int bands);

/// Runs the benchmark; needs a QApplication. @throws InputError for bands outside [1, 24] or
/// steps outside [1, 100000].
UiBenchResult runUiBench(const UiBenchOptions& options);

LatencyStats latencyStats(std::vector<double> ms);

}  // namespace waterbed::ui
