#include "ui/render.h"

#include <QApplication>
#include <QPixmap>

#include "ui/design_document.h"
#include "ui/file_controller.h"
#include "ui/loop_editor.h"
#include "ui/main_window.h"
#include "ui/plots_widget.h"
#include "ui/simulation_tab.h"
#include "ui/tradeoff_view.h"

namespace waterbed::ui {

namespace {

enum class Front { Design, Loop, Tradeoff };

QImage renderWindow(const Project& project, const QSize& size, Front front) {
    DesignDocument doc(project);
    MainWindow window(&doc);
    window.files()->setInteractive(false);  // headless: never a dialog
    window.files()->setAutosaveInterval(0);
    if (front == Front::Loop) {
        window.tabs()->setCurrentWidget(window.loopEditor());
    }
    if (front == Front::Tradeoff) {
        window.plots()->showTradeoff(true);
    }
    window.resize(size);
    window.show();
    // Let the layouts settle and the charts lay out their axes before grabbing.
    QApplication::processEvents();
    doc.waitForAnalysis();
    if (front == Front::Tradeoff) {
        window.plots()->tradeoff()->waitForSweep();
    }
    QApplication::processEvents();
    QImage image = window.grab().toImage();
    window.close();
    return image;
}

}  // namespace

QImage renderDesignWindow(const Project& project, const QSize& size) {
    return renderWindow(project, size, Front::Design);
}

QImage renderTradeoffTab(const Project& project, const QSize& size) {
    return renderWindow(project, size, Front::Tradeoff);
}

QImage renderLoopTab(const Project& project, const QSize& size) {
    return renderWindow(project, size, Front::Loop);
}

QImage renderSimulationTab(const Project& project, const std::optional<sim::Scenario>& scenario,
                           const QSize& size) {
    DesignDocument doc(project, scenario);
    SimulationTab tab(&doc);
    tab.resize(size);
    tab.show();
    QApplication::processEvents();
    tab.runAndWait();
    QApplication::processEvents();  // the plots re-decimate to their laid-out widths
    QImage image = tab.grab().toImage();
    tab.close();
    return image;
}

}  // namespace waterbed::ui
