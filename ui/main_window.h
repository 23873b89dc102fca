#pragma once
/// @file
/// The main window: a "Loop" tab (plant, controller, inverse: ui/loop_editor.h), a "Design" tab
/// (design panel and z-plane editor on the left, the live plots on the right) and a "Simulation"
/// tab; the loop diagram for teaching in a dock below; stability, robust margin and warnings in the
/// status bar; File (New, Open, recent, Save, Save As, Export), Edit (undo/redo), View (fit,
/// waterbed in dB, A/B snapshot, presentation mode) and Presets menus.

#include <QMainWindow>

class QDockWidget;
class QLabel;
class QScrollArea;
class QTabWidget;

namespace waterbed::ui {

class BlockDiagram;
class DesignDocument;
class DesignPanel;
class ElidingLabel;
class FileController;
class LoopEditor;
class PlotsWidget;
class SimulationTab;
class ZPlaneEditor;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    /// `doc` must outlive the window.
    explicit MainWindow(DesignDocument* doc, QWidget* parent = nullptr);
    /// Remembers the geometry and the splitter positions (QSettings "window/...").
    ~MainWindow() override;

    QSize sizeHint() const override { return {1400, 900}; }

    FileController* files() const { return m_files; }
    PlotsWidget* plots() const { return m_plots; }
    QTabWidget* tabs() const { return m_tabs; }
    SimulationTab* simulation() const { return m_simulation; }
    LoopEditor* loopEditor() const { return m_loop; }

    /// Presentation mode: larger fonts and lines everywhere (View menu, F5).
    void setPresentation(bool on);
    bool presentation() const { return m_presentation; }

    /// Shows the Export dialog (File > Export coefficients).
    void showExportDialog();

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
    void closeEvent(QCloseEvent* event) override;

private:
    void buildMenus();
    void fitPanelWidth();
    void restoreLayout();
    void saveLayout() const;
    void updateStatus();
    void showError(const QString& message);
    /// "requirements: N of M met" (or the worst violation) from the document (issue 16).
    void updateRequirementsStatus();

    DesignDocument* m_doc;
    FileController* m_files;
    QTabWidget* m_tabs;
    DesignPanel* m_panel;
    QScrollArea* m_panelScroll = nullptr;
    ZPlaneEditor* m_zplane;
    PlotsWidget* m_plots;
    SimulationTab* m_simulation;
    LoopEditor* m_loop;
    BlockDiagram* m_diagram;
    QDockWidget* m_diagramDock;
    ElidingLabel* m_stability;
    ElidingLabel* m_robust;
    ElidingLabel* m_warnings;
    QAction* m_presentationAction = nullptr;
    bool m_presentation = false;
    QFont m_normalFont;
    ElidingLabel* m_requirementsStatus = nullptr;
};

}  // namespace waterbed::ui
