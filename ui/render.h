#pragma once
/// @file
/// Headless rendering of the design window (README screenshots, tests): needs a QApplication,
/// normally on the offscreen platform.

#include <QImage>
#include <QSize>
#include <optional>

#include "core/project.h"
#include "core/sim/scenario.h"

namespace waterbed::ui {

/// The design window on `project`, laid out at `size` (logical pixels) and grabbed.
/// @pre a QApplication exists. @throws InputError if the project is invalid.
QImage renderDesignWindow(const Project& project, const QSize& size);

/// The design window on `project` with the Trade-off tab of its plots (ui/tradeoff_view.h) in
/// front, once its curves are swept.
/// @pre a QApplication exists. @throws InputError if the project is invalid.
QImage renderTradeoffTab(const Project& project, const QSize& size);

/// The design window on `project` with its Loop tab (ui/loop_editor.h) in front.
/// @pre a QApplication exists. @throws InputError if the project is invalid.
QImage renderLoopTab(const Project& project, const QSize& size);

/// The simulation tab on `project` and `scenario` (nullopt: the tab's default scenario), laid
/// out at `size`, after its run has completed (synchronously). A run the engine refuses shows
/// its message in the tab's status line. @pre a QApplication exists. @throws InputError if the
/// project or the scenario is invalid.
QImage renderSimulationTab(const Project& project, const std::optional<sim::Scenario>& scenario,
                           const QSize& size);

}  // namespace waterbed::ui
