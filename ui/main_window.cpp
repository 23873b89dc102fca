#include "ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QKeySequence>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QScrollArea>
#include <QSplitter>
#include <QStatusBar>
#include <QUndoStack>

#include "core/presets.h"
#include "ui/design_document.h"
#include "ui/design_panel.h"
#include "ui/plots_widget.h"

namespace waterbed::ui {

MainWindow::MainWindow(DesignDocument* doc, QWidget* parent) : QMainWindow(parent), m_doc(doc) {
    m_panel = new DesignPanel(doc);
    m_panel->setObjectName(QStringLiteral("designPanel"));
    auto* scroll = new QScrollArea();
    scroll->setWidget(m_panel);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setMinimumWidth(m_panel->sizeHint().width() + 20);
    m_plots = new PlotsWidget(doc);
    m_plots->setObjectName(QStringLiteral("plots"));
    auto* splitter = new QSplitter(Qt::Horizontal);
    splitter->addWidget(scroll);
    splitter->addWidget(m_plots);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    splitter->setChildrenCollapsible(false);
    setCentralWidget(splitter);

    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = doc->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setObjectName(QStringLiteral("undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = doc->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setObjectName(QStringLiteral("redo"));
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);

    QMenu* presets = menuBar()->addMenu(tr("&Presets"));
    for (const PresetInfo& info : presetList()) {
        const QString name = QString::fromStdString(info.name);
        QAction* a = presets->addAction(name);
        a->setToolTip(QString::fromStdString(info.summary));
        a->setStatusTip(QString::fromStdString(info.summary));
        connect(a, &QAction::triggered, this, [this, info] {
            m_doc->loadProject(preset(info.name),
                               tr("Load preset %1").arg(QString::fromStdString(info.name)));
        });
    }
    presets->setToolTipsVisible(true);

    m_stability = new QLabel();
    m_stability->setObjectName(QStringLiteral("stabilityStatus"));
    m_robust = new QLabel();
    m_robust->setObjectName(QStringLiteral("robustStatus"));
    m_warnings = new QLabel();
    m_warnings->setObjectName(QStringLiteral("warningsStatus"));
    statusBar()->addPermanentWidget(m_warnings, 1);
    statusBar()->addPermanentWidget(m_robust);
    statusBar()->addPermanentWidget(m_stability);

    // The window keeps edits within a frame: metrics and loop analysis run on a worker thread.
    doc->setAsyncAnalysis(true);
    connect(doc, &DesignDocument::analysisChanged, this, &MainWindow::updateStatus);
    connect(doc, &DesignDocument::error, this, &MainWindow::showError);
    updateStatus();
}

void MainWindow::updateStatus() {
    const LoopAnalysis& a = m_doc->analysis();
    const Metrics& mt = m_doc->metrics();
    const bool ok = a.stable && mt.qStable;
    m_stability->setText(ok ? tr("Closed loop stable (max pole radius %1)")
                                  .arg(QString::number(a.maxPoleRadius, 'f', 4))
                            : tr("UNSTABLE (max pole radius %1%2)")
                                  .arg(QString::number(a.maxPoleRadius, 'f', 4),
                                       mt.qStable ? QString() : tr(", Q unstable")));
    m_stability->setStyleSheet(ok ? QString()
                                  : QStringLiteral("color: #d62728; font-weight: bold"));
    const double rm = a.robustMargin.value;
    m_robust->setText(tr("Robust margin %1 at %2 Hz%3")
                          .arg(QString::number(rm, 'g', 3),
                               QString::number(a.robustMargin.hz, 'g', 4),
                               rm < 1 ? QString() : tr(" (not robustly stable)")));
    QStringList w;
    for (const std::string& s : m_doc->warnings()) {
        w << QString::fromStdString(s);
    }
    m_warnings->setText(w.isEmpty() ? QString()
                                    : tr("Warning: %1").arg(w.join(QStringLiteral("; "))));
    m_warnings->setToolTip(w.join(QLatin1Char('\n')));
    const Project& p = m_doc->project();
    setWindowTitle(
        tr("%1 — Waterbed").arg(p.name.empty() ? tr("Untitled") : QString::fromStdString(p.name)));
}

void MainWindow::showError(const QString& message) {
    statusBar()->showMessage(message, 8000);
}

}  // namespace waterbed::ui
