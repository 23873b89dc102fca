#pragma once
/// @file
/// How the window evaluates a design's requirements (issue 16) without slowing a drag: the
/// requirements that need only Q (band requirements on 1 - z^-m Q and the amplification cap,
/// 0.4 ms at 10 bands) with the responses, the ones that need the loop (bands on S, peak |S|,
/// robust margin, stability: 2.6 ms at 10 bands) on the analysis worker.

#include <QString>

#include "core/loop_model.h"
#include "core/requirements.h"

namespace waterbed::ui {

/// Re-evaluates the requirements of `req` that need only Q on `loop` and writes them into
/// `report` (by name, as evaluateRequirements orders and names them), keeping the other
/// entries, and recomputes allMet and worstMarginDb. Returns false, leaving `report` alone, if
/// `report` is not a report of `req` (another set of requirements): then only a full
/// evaluateRequirements can say.
bool refreshQuickRequirements(const LoopModel& loop, const Requirements& req,
                              RequirementsReport& report);

/// "requirements: N of M met" or the worst violation ("requirements: 2 of 3 met; worst bands[1]
/// by 4.2 dB at 101 Hz"); empty without requirements.
QString requirementsSummary(const RequirementsReport& report, double fs);

}  // namespace waterbed::ui
