#include "ui/main_window.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QKeyEvent>
#include <QKeySequence>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QStyle>
#include <QTabWidget>
#include <QUndoStack>
#include <algorithm>

#include "core/presets.h"
#include "ui/block_diagram.h"
#include "ui/chart_min_size.h"
#include "ui/design_document.h"
#include "ui/design_panel.h"
#include "ui/eliding_label.h"
#include "ui/export_dialog.h"
#include "ui/file_controller.h"
#include "ui/loop_editor.h"
#include "ui/new_project_dialog.h"
#include "ui/number_format.h"
#include "ui/plot_helper.h"
#include "ui/plots_widget.h"
#include "ui/requirements_eval.h"
#include "ui/requirements_panel.h"
#include "ui/simulation_tab.h"
#include "ui/zplane_editor.h"

namespace waterbed::ui {

MainWindow::MainWindow(DesignDocument* doc, QWidget* parent) : QMainWindow(parent), m_doc(doc) {
    m_normalFont = font();
    // The window keeps edits within a frame: metrics and loop analysis run on a worker thread.
    doc->setAsyncAnalysis(true);
    m_files = new FileController(doc, this, this);

    m_panel = new DesignPanel(doc);
    m_panel->setObjectName(QStringLiteral("designPanel"));
    auto* scroll = new QScrollArea();
    scroll->setWidget(m_panel);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setObjectName(QStringLiteral("panelScroll"));
    m_panelScroll = scroll;
    fitPanelWidth();
    m_zplane = new ZPlaneEditor(doc);
    m_zplane->setObjectName(QStringLiteral("zPlane"));
    auto* left = new QSplitter(Qt::Vertical);
    left->addWidget(scroll);
    left->addWidget(m_zplane);
    left->setStretchFactor(0, 3);
    left->setStretchFactor(1, 2);
    left->setChildrenCollapsible(false);
    left->setObjectName(QStringLiteral("panelSplitter"));
    m_plots = new PlotsWidget(doc);
    m_plots->setObjectName(QStringLiteral("plots"));
    auto* design = new QSplitter(Qt::Horizontal);
    design->setObjectName(QStringLiteral("designSplitter"));
    design->addWidget(left);
    design->addWidget(scrollingPlots(m_plots, QStringLiteral("plotsScroll")));
    design->setStretchFactor(0, 0);
    design->setStretchFactor(1, 1);
    design->setChildrenCollapsible(false);

    m_tabs = new QTabWidget();
    m_tabs->setObjectName(QStringLiteral("tabs"));
    m_tabs->setDocumentMode(true);
    m_tabs->addTab(design, tr("&Design"));
    m_simulation = new SimulationTab(doc);
    m_simulation->setObjectName(QStringLiteral("simulationTab"));
    m_tabs->addTab(m_simulation, tr("&Simulation"));
    m_loop = new LoopEditor(doc);
    m_loop->setObjectName(QStringLiteral("loopEditor"));
    m_tabs->addTab(m_loop, tr("&Loop"));
    connect(m_loop, &LoopEditor::message, this, &MainWindow::showError);
    // File > New: a preset or an empty loop at a typed fs (issue 13 section 1); scripted use
    // (no dialogs) keeps the wafer-stage preset.
    m_files->setNewProjectChooser([this]() -> std::optional<Project> {
        if (!m_files->isInteractive()) {
            return preset("wafer-stage");
        }
        NewProjectDialog dialog(this);
        if (dialog.exec() != QDialog::Accepted) {
            return std::nullopt;
        }
        if (dialog.emptyLoop()) {
            m_tabs->setCurrentWidget(m_loop);  // where the plant is typed
        }
        return dialog.project();
    });
    setCentralWidget(m_tabs);

    // Teaching: the loop diagram docks below the plots (View > Loop diagram, F6), so the curve
    // of the block under the mouse is emphasized where it can be seen.
    m_diagram = new BlockDiagram(doc);
    m_diagram->setObjectName(QStringLiteral("blockDiagram"));
    m_diagramDock = new QDockWidget(tr("Loop diagram"), this);
    m_diagramDock->setObjectName(QStringLiteral("diagramDock"));
    // In a scroll area: the diagram's minimum size (600 x 300) must not push the window past a
    // small screen with the dock shown (issue 12 item 5).
    m_diagramDock->setWidget(scrollingPlots(m_diagram, QStringLiteral("diagramScroll")));
    addDockWidget(Qt::BottomDockWidgetArea, m_diagramDock);
    m_diagramDock->hide();
    // Shown, the diagram takes at most 40 % of the window's height: the plots above it stay in
    // view also in presentation mode on a small window (its own area scrolls).
    connect(m_diagramDock, &QDockWidget::visibilityChanged, this, [this](bool visible) {
        if (visible && !m_diagramDock->isFloating()) {
            const int cap = height() * 2 / 5;
            if (m_diagramDock->height() > cap) {
                resizeDocks({m_diagramDock}, {cap}, Qt::Vertical);
            }
        }
    });
    connect(m_diagram, &BlockDiagram::blockHovered, m_plots, &PlotsWidget::highlight);
    connect(m_diagram, &BlockDiagram::blockActivated, m_plots, &PlotsWidget::highlight);

    buildMenus();
    // Menu shortcuts work from every widget of the window (issue 12 item 2): the text fields
    // claim some of them (Ctrl+E is "end of line", Ctrl+Z the field's own undo) through
    // ShortcutOverride; eventFilter() gives them to the window's actions instead.
    qApp->installEventFilter(this);

    // All three elide (full text in the tool tip) rather than widen the window past a small
    // screen (QT_SCALE_FACTOR=2, presentation mode); at a normal size they show whole.
    m_stability = new ElidingLabel();
    m_stability->setObjectName(QStringLiteral("stabilityStatus"));
    m_robust = new ElidingLabel();
    m_robust->setObjectName(QStringLiteral("robustStatus"));
    m_warnings = new ElidingLabel();
    m_warnings->setObjectName(QStringLiteral("warningsStatus"));
    statusBar()->addPermanentWidget(m_warnings, 1);
    statusBar()->addPermanentWidget(m_robust);
    statusBar()->addPermanentWidget(m_stability);
    m_requirementsStatus = new ElidingLabel();
    m_requirementsStatus->setObjectName(QStringLiteral("requirementsStatus"));
    statusBar()->addPermanentWidget(m_requirementsStatus);
    connect(doc, &DesignDocument::requirementsChanged, this, &MainWindow::updateRequirementsStatus);
    updateRequirementsStatus();

    connect(doc, &DesignDocument::analysisChanged, this, &MainWindow::updateStatus);
    connect(doc, &DesignDocument::error, this, &MainWindow::showError);
    connect(m_files, &FileController::message, this, &MainWindow::showError);
    connect(m_files, &FileController::titleChanged, this, &QWidget::setWindowTitle);
    connect(m_files, &FileController::modifiedChanged, this, &QWidget::setWindowModified);
    setWindowTitle(m_files->windowTitle());
    setWindowModified(m_files->isModified());
    updateStatus();
    restoreLayout();
}

MainWindow::~MainWindow() {
    saveLayout();
}

void MainWindow::restoreLayout() {
    // Window geometry and splitter positions are remembered (issue 12 item 10); the first
    // window takes 80 % of the screen's available area (issue 12 item 5), never more than it.
    const QSettings settings;
    const QByteArray geometry = settings.value(QStringLiteral("window/geometry")).toByteArray();
    if (geometry.isEmpty() || !restoreGeometry(geometry)) {
        if (const QScreen* s = screen()) {
            const QRect avail = s->availableGeometry();
            // At least 640 x 480 where the screen has room for that and a frame (not at
            // QT_SCALE_FACTOR=2 on a 1600 x 1000 screen: 800 x 500 logical pixels).
            const QSize share = avail.size() * 4 / 5;
            const QSize floor = QSize(640, 480).boundedTo(share.expandedTo(avail.size() * 17 / 20));
            // The layout's minimum (the simulation tab's) may be wider than the share: centre
            // what the window will really be, and keep it on the screen.
            const QSize size = share.expandedTo(floor).expandedTo(minimumSizeHint());
            resize(size);
            const QPoint centred = avail.center() - QRect(QPoint(), size).center();
            move(std::max(avail.left(), centred.x()), std::max(avail.top(), centred.y()));
        }
    }
    for (QSplitter* splitter : findChildren<QSplitter*>()) {
        if (splitter->objectName().isEmpty()) {
            continue;
        }
        const QByteArray state =
            settings.value(QStringLiteral("window/") + splitter->objectName()).toByteArray();
        if (!state.isEmpty()) {
            splitter->restoreState(state);
        } else if (splitter->objectName() == QLatin1String("panelSplitter")) {
            // First start: the panel as tall as its fields, the z-plane below takes the rest.
            splitter->setSizes({m_panel->sizeHint().height(), m_panel->sizeHint().height() / 2});
        }
    }
}

void MainWindow::saveLayout() const {
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    for (const QSplitter* splitter : findChildren<QSplitter*>()) {
        if (!splitter->objectName().isEmpty()) {
            settings.setValue(QStringLiteral("window/") + splitter->objectName(),
                              splitter->saveState());
        }
    }
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    m_files->addToMenu(file);
    file->addSeparator();
    QAction* exportAction =
        file->addAction(tr("&Export coefficients…"), this, &MainWindow::showExportDialog);
    exportAction->setObjectName(QStringLiteral("fileExport"));
    exportAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);
    if (quit->shortcut().isEmpty()) {  // not bound under Qt's generic key bindings
        quit->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Q));
    }

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = m_doc->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setObjectName(QStringLiteral("undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = m_doc->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setObjectName(QStringLiteral("redo"));
    // The platform's Redo keys and Ctrl+Y, as KDE and LibreOffice bind it on Linux (issue 12
    // item 2); the README's keyboard table promises both.
    QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
    for (const QKeySequence& k :
         {QKeySequence(Qt::CTRL | Qt::Key_Y), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)}) {
        if (!redoKeys.contains(k)) {
            redoKeys << k;
        }
    }
    redo->setShortcuts(redoKeys);
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    QAction* tune = edit->addAction(tr("&Tune to requirements"), this, [this] {
        m_tabs->setCurrentIndex(0);  // the Design tab, where the result is shown
        m_panel->findChild<RequirementsPanel*>()->tune();
    });
    tune->setObjectName(QStringLiteral("editTune"));
    tune->setStatusTip(tr("Search the free design parameters for one that meets the requirements"));

    QMenu* view = menuBar()->addMenu(tr("&View"));
    QAction* fit = view->addAction(tr("&Fit all plots"), m_plots, &PlotsWidget::fitAll);
    fit->setObjectName(QStringLiteral("viewFit"));
    fit->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
    QAction* db = view->addAction(tr("Waterbed in &dB"));
    db->setObjectName(QStringLiteral("viewWaterbedDb"));
    db->setCheckable(true);
    connect(db, &QAction::toggled, m_plots, &PlotsWidget::setWaterbedDb);
    connect(m_plots, &PlotsWidget::waterbedDbChanged, db, &QAction::setChecked);
    view->addSeparator();
    QAction* snap =
        view->addAction(tr("&Snapshot as B (A/B compare)"), m_plots, &PlotsWidget::takeSnapshot);
    snap->setObjectName(QStringLiteral("viewSnapshot"));
    snap->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_B));
    snap->setStatusTip(tr("Keep the current design's curves, drawn dashed, to compare with"));
    QAction* clear = view->addAction(tr("&Clear snapshot"), m_plots, &PlotsWidget::clearSnapshot);
    clear->setObjectName(QStringLiteral("viewClearSnapshot"));
    view->addSeparator();
    QAction* diagram = m_diagramDock->toggleViewAction();
    diagram->setObjectName(QStringLiteral("viewDiagram"));
    diagram->setText(tr("&Loop diagram (O Fig. 1 / 7)"));
    diagram->setShortcut(QKeySequence(Qt::Key_F6));
    view->addAction(diagram);
    m_presentationAction = view->addAction(tr("&Presentation mode"));
    m_presentationAction->setObjectName(QStringLiteral("viewPresentation"));
    m_presentationAction->setCheckable(true);
    m_presentationAction->setShortcut(QKeySequence(Qt::Key_F5));
    m_presentationAction->setStatusTip(tr("Larger fonts and lines for a projector"));
    connect(m_presentationAction, &QAction::toggled, this, &MainWindow::setPresentation);

    QMenu* presets = menuBar()->addMenu(tr("&Presets"));
    for (const PresetInfo& info : presetList()) {
        const QString name = QString::fromStdString(info.name);
        QAction* a = presets->addAction(name);
        a->setToolTip(QString::fromStdString(info.summary));
        a->setStatusTip(QString::fromStdString(info.summary));
        // A preset is a new untitled document (issue 12 item 1): after the unsaved-changes
        // question like New / Open, and never with the open file's path, so Save cannot write
        // the preset over the user's project.
        connect(a, &QAction::triggered, this,
                [this, info] { m_files->newFromProject(preset(info.name)); });
    }
    presets->setToolTipsVisible(true);

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About Waterbed"), this, [this] {
        QMessageBox::about(
            this, tr("About Waterbed"),
            tr("<b>Waterbed %1</b><p>Local loop shaping with narrow-band disturbance observers: "
               "Q-filter design (direct and multi-Q Diophantine designs, alpha/beta, detuning, "
               "fixed zeros, cascaded IIR), the waterbed effect, robust stability and the "
               "adaptive DOB.</p>")
                .arg(QCoreApplication::applicationVersion()));
    });
}

void MainWindow::setPresentation(bool on) {
    if (on == m_presentation) {
        return;
    }
    m_presentation = on;
    if (m_presentationAction && m_presentationAction->isChecked() != on) {
        m_presentationAction->setChecked(on);
    }
    QFont f = m_normalFont;
    if (on) {
        f.setPointSizeF(f.pointSizeF() * 1.5);
    }
    setFont(f);  // propagates to every child widget without an own font
    fitPanelWidth();
    m_plots->setPresentation(on);
    for (PlotView* v : findChildren<PlotView*>()) {
        v->setPresentation(on);
    }
}

void MainWindow::fitPanelWidth() {
    // The design panel is never narrower than its fields (alpha read "0.9" in presentation
    // mode): it scrolls only vertically.
    m_panelScroll->setMinimumWidth(m_panel->minimumSizeHint().width() +
                                   m_panelScroll->verticalScrollBar()->sizeHint().width() + 4);
}

void MainWindow::showExportDialog() {
    ExportDialog dialog(m_doc, this);
    // Save… starts in the project's folder, with its name (issue 12 item 10).
    dialog.setProjectPath(m_files->currentPath());
    dialog.exec();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() != QEvent::ShortcutOverride || !watched->isWidgetType()) {
        return QMainWindow::eventFilter(watched, event);
    }
    auto* widget = static_cast<QWidget*>(watched);
    if (widget->window() != this) {
        return false;
    }
    const auto* key = static_cast<QKeyEvent*>(event);
    // Only the keys a text field has no business with unless it says so: Ctrl/Alt chords and
    // function keys (Delete, arrows and plain letters stay the field's).
    const bool chord = (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier)) != 0 ||
                       (key->key() >= Qt::Key_F1 && key->key() <= Qt::Key_F35);
    if (!chord) {
        return false;
    }
    const QKeySequence pressed(key->keyCombination());
    for (QAction* action : findChildren<QAction*>()) {
        if (!action->isEnabled() || !action->shortcuts().contains(pressed)) {
            continue;
        }
        // A field with its own typing to undo keeps Ctrl+Z / redo for that; otherwise the
        // document's undo.
        auto* line = qobject_cast<QLineEdit*>(widget);
        if (!line) {
            if (auto* box = qobject_cast<QAbstractSpinBox*>(widget)) {
                line = box->findChild<QLineEdit*>();
            }
        }
        if (line && ((action->objectName() == QLatin1String("undo") && line->isUndoAvailable()) ||
                     (action->objectName() == QLatin1String("redo") && line->isRedoAvailable()))) {
            return false;
        }
        event->ignore();  // not the widget's: the shortcut map triggers the action
        return true;
    }
    return false;
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (m_files->maybeSave()) {
        saveLayout();
        event->accept();
    } else {
        event->ignore();
    }
}

void MainWindow::updateStatus() {
    const LoopAnalysis& a = m_doc->analysis();
    const WaterbedMetrics& mt = m_doc->metrics();
    if (m_doc->analysisPending()) {
        return;  // the worker's result follows within a frame or two
    }
    const bool ok = a.stable && mt.qStable;
    m_stability->setFullText(ok ? tr("Closed loop stable (max pole radius %1)")
                                      .arg(QString::number(a.maxPoleRadius, 'f', 4))
                                : tr("UNSTABLE (max pole radius %1%2)")
                                      .arg(QString::number(a.maxPoleRadius, 'f', 4),
                                           mt.qStable ? QString() : tr(", Q unstable")));
    m_stability->setStyleSheet(ok ? QString()
                                  : QStringLiteral("color: #d62728; font-weight: bold"));
    const double rm = a.robustMargin.value;
    m_robust->setFullText(tr("Robust margin %1 at %2 Hz%3")
                              .arg(readableNumber(rm, 3),
                                   readableHz(a.robustMargin.hz, m_doc->project().design.fs, 4),
                                   rm < 1 ? QString() : tr(" (not robustly stable)")));
    QStringList w;
    for (const std::string& s : m_doc->warnings()) {
        w << QString::fromStdString(s);
    }
    m_warnings->setFullText(w.isEmpty() ? QString()
                                        : tr("Warning: %1").arg(w.join(QStringLiteral("; "))));
}

void MainWindow::showError(const QString& message) {
    statusBar()->showMessage(message, 8000);
}

void MainWindow::updateRequirementsStatus() {
    const RequirementsReport& r = m_doc->requirementsReport();
    m_requirementsStatus->setFullText(requirementsSummary(r, m_doc->project().design.fs));
    m_requirementsStatus->setStyleSheet(
        r.allMet ? QString() : QStringLiteral("color: #d62728; font-weight: bold"));
}

}  // namespace waterbed::ui
