#pragma once
/// @file
/// Export of the current design's coefficients (Q, K, 1 - z^-m Q, z^-m Phat^-1) in any format of
/// io/export.h: a read-only monospace preview of exactly what the file will hold, Copy to
/// clipboard, and Save… (atomic, writeExport). The preview follows the document while the dialog
/// is open. Errors (non-finite coefficients, write failures) are shown in the dialog.

#include <QDialog>
#include <QFont>
#include <QPointer>
#include <QString>
#include <functional>
#include <vector>

#include "io/export.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;

namespace waterbed::ui {

class DesignDocument;

/// A fixed-pitch font wherever the program runs (the export preview, code-like text).
QFont monospaceFont();

class ExportDialog : public QDialog {
    Q_OBJECT
public:
    /// Every export format, in the order the dialog lists them.
    static std::vector<io::ExportFormat> formats();
    /// File-name extension without the dot: json, csv, m, py, h.
    static QString extension(io::ExportFormat format);
    /// Human-readable name, e.g. "Octave / MATLAB script (.m)".
    static QString title(io::ExportFormat format);

    /// `doc` must outlive the dialog.
    explicit ExportDialog(DesignDocument* doc, QWidget* parent = nullptr);

    io::ExportFormat format() const;
    void setFormat(io::ExportFormat format);
    /// The preview: the complete file contents for format(); empty while there is an error.
    QString text() const;
    /// The error shown in the dialog (rendering or the last save/copy), empty when there is none.
    QString errorText() const;

    /// Puts text() on the clipboard; false (and an error shown) if there is nothing to copy.
    bool copyToClipboard();
    /// Writes the current format atomically to `path` (writeExport); false with the error shown.
    bool saveTo(const QString& path);
    /// The project file the design came from (may be empty): Save… suggests its folder and a
    /// name derived from it.
    void setProjectPath(const QString& path) { m_projectPath = path; }
    /// Replaces the Save… file dialog (tests): returns the chosen path, empty to cancel.
    void setSavePathHandler(std::function<QString(const QString& suggestion)> handler) {
        m_savePathHandler = std::move(handler);
    }

public slots:
    /// Re-renders the preview from the document (done automatically on every change).
    void refresh();

private:
    void saveClicked();
    void showError(const QString& message);
    void showStatus(const QString& message);
    QString suggestedFileName() const;

    QPointer<DesignDocument> m_doc;
    QComboBox* m_format;
    QLabel* m_info;
    QPlainTextEdit* m_preview;
    QLabel* m_status;
    QPushButton* m_copy;
    QPushButton* m_save;
    QString m_error;
    bool m_renderFailed = true;
    QString m_projectPath;
    std::function<QString(const QString&)> m_savePathHandler;
};

}  // namespace waterbed::ui
