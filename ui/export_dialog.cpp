#include "ui/export_dialog.h"

#include <QClipboard>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QFormLayout>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QPalette>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollBar>
#include <QVBoxLayout>
#include <exception>
#include <optional>

#include "io/errors.h"
#include "ui/design_document.h"

namespace waterbed::ui {

QFont monospaceFont() {
    // QFontDatabase::systemFont(FixedFont) is not fixed-pitch under the offscreen platform on a
    // machine with other fonts installed (issue 12 item 11): ask for a fixed-pitch font by style
    // hint and by the usual monospace families, then the system's fixed font as the fallback.
    QFont f = QFontDatabase::systemFont(QFontDatabase::FixedFont);
    QStringList families = {QStringLiteral("DejaVu Sans Mono"), QStringLiteral("Liberation Mono"),
                            QStringLiteral("Noto Mono"),        QStringLiteral("Noto Sans Mono"),
                            QStringLiteral("FreeMono"),         QStringLiteral("Nimbus Mono PS"),
                            QStringLiteral("Courier New"),      QStringLiteral("monospace")};
    for (const QString& family : QFontDatabase::families()) {
        if (QFontDatabase::isFixedPitch(family) && !families.contains(family)) {
            families << family;  // whatever this machine has
        }
    }
    families << f.family();
    f.setFamilies(families);
    f.setStyleHint(QFont::Monospace, QFont::PreferMatch);
    f.setFixedPitch(true);
    return f;
}

using io::ExportFormat;

namespace {

/// The filters as the plots name them (ids from io/export.h).
QString filterLabel(const std::string& id) {
    if (id == "q") {
        return QStringLiteral("Q");
    }
    if (id == "k") {
        return QStringLiteral("K");
    }
    if (id == "oneMinusZmQ") {
        return QStringLiteral("1 - z^-m Q");
    }
    if (id == "nominalInverse") {
        return QStringLiteral("z^-m Phat^-1");
    }
    return QString::fromStdString(id);
}

}  // namespace

std::vector<ExportFormat> ExportDialog::formats() {
    return {ExportFormat::Json, ExportFormat::Csv, ExportFormat::Matlab, ExportFormat::Python,
            ExportFormat::C};
}

// The switches have no default, so -Wswitch (-Werror) flags a format added to io/export.h and
// missing here; tst_export_dialog checks that formats() covers every name parseExportFormat knows.
QString ExportDialog::extension(ExportFormat format) {
    switch (format) {
        case ExportFormat::Json:
            return QStringLiteral("json");
        case ExportFormat::Csv:
            return QStringLiteral("csv");
        case ExportFormat::Matlab:
            return QStringLiteral("m");
        case ExportFormat::Python:
            return QStringLiteral("py");
        case ExportFormat::C:
            return QStringLiteral("h");
    }
    return QStringLiteral("txt");
}

QString ExportDialog::title(ExportFormat format) {
    QString name;
    switch (format) {
        case ExportFormat::Json:
            name = tr("JSON");
            break;
        case ExportFormat::Csv:
            name = tr("CSV");
            break;
        case ExportFormat::Matlab:
            name = tr("Octave / MATLAB script");
            break;
        case ExportFormat::Python:
            name = tr("Python (NumPy) module");
            break;
        case ExportFormat::C:
            name = tr("C99 header");
            break;
    }
    return tr("%1 (.%2)").arg(name, extension(format));
}

ExportDialog::ExportDialog(DesignDocument* doc, QWidget* parent) : QDialog(parent), m_doc(doc) {
    setWindowTitle(tr("Export coefficients — Waterbed"));
    setObjectName(QStringLiteral("exportDialog"));

    m_format = new QComboBox();
    m_format->setObjectName(QStringLiteral("exportFormat"));
    for (ExportFormat f : formats()) {
        m_format->addItem(title(f), io::exportFormatName(f));
    }
    m_info = new QLabel();
    m_info->setObjectName(QStringLiteral("exportInfo"));
    m_info->setWordWrap(true);
    m_info->setTextInteractionFlags(Qt::TextSelectableByMouse);

    m_preview = new QPlainTextEdit();
    m_preview->setObjectName(QStringLiteral("exportPreview"));
    m_preview->setReadOnly(true);
    m_preview->setLineWrapMode(QPlainTextEdit::NoWrap);
    m_preview->setFont(monospaceFont());
    m_preview->setMinimumSize(640, 360);

    m_status = new QLabel();
    m_status->setObjectName(QStringLiteral("exportStatus"));
    m_status->setWordWrap(true);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);

    m_copy = new QPushButton(tr("&Copy to clipboard"));
    m_copy->setObjectName(QStringLiteral("exportCopy"));
    m_save = new QPushButton(tr("&Save…"));
    m_save->setObjectName(QStringLiteral("exportSave"));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    buttons->addButton(m_copy, QDialogButtonBox::ActionRole);
    buttons->addButton(m_save, QDialogButtonBox::ActionRole);
    // Enter must not close the dialog or press Copy by accident.
    for (QAbstractButton* b : buttons->buttons()) {
        if (auto* pb = qobject_cast<QPushButton*>(b)) {
            pb->setAutoDefault(false);
            pb->setDefault(false);
        }
    }

    auto* form = new QFormLayout();
    form->addRow(tr("&Format:"), m_format);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(m_info);
    layout->addWidget(m_preview, 1);
    layout->addWidget(m_status);
    layout->addWidget(buttons);

    connect(m_format, &QComboBox::currentIndexChanged, this, &ExportDialog::refresh);
    connect(m_copy, &QPushButton::clicked, this, &ExportDialog::copyToClipboard);
    connect(m_save, &QPushButton::clicked, this, &ExportDialog::saveClicked);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    if (doc) {
        connect(doc, &DesignDocument::changed, this, &ExportDialog::refresh);
    }
    refresh();
}

ExportFormat ExportDialog::format() const {
    return formats().at(static_cast<std::size_t>(std::max(0, m_format->currentIndex())));
}

void ExportDialog::setFormat(ExportFormat format) {
    const std::vector<ExportFormat> all = formats();
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (all[i] == format) {
            m_format->setCurrentIndex(static_cast<int>(i));
        }
    }
}

QString ExportDialog::text() const {
    return m_renderFailed ? QString() : m_preview->toPlainText();
}

QString ExportDialog::errorText() const {
    return m_error;
}

void ExportDialog::showError(const QString& message) {
    m_error = message;
    m_status->setText(message);
    QPalette pal = m_status->palette();
    pal.setColor(QPalette::WindowText, QColor(0xd6, 0x27, 0x28));
    m_status->setPalette(pal);
}

void ExportDialog::showStatus(const QString& message) {
    m_status->setText(message);
    m_status->setPalette(palette());
}

void ExportDialog::refresh() {
    m_error.clear();
    m_renderFailed = true;
    showStatus(QString());
    if (!m_doc) {
        m_preview->clear();
        showError(tr("No design to export."));
        m_copy->setEnabled(false);
        m_save->setEnabled(false);
        return;
    }
    m_doc->recomputeNow();  // built() must describe project(), not the previous edit
    const ExportFormat f = format();
    try {
        const BuiltProject& built = m_doc->built();
        const io::ExportBundle bundle = io::makeExportBundle(m_doc->project().name, built.loop.q,
                                                             built.inverse, m_doc->warnings());
        const QByteArray bytes = io::renderExport(bundle, f);
        // setPlainText resets the scroll position; keep it when only the numbers changed.
        const int scroll = m_preview->verticalScrollBar()->value();
        m_preview->setPlainText(QString::fromUtf8(bytes));
        m_preview->verticalScrollBar()->setValue(scroll);
        QStringList names;
        for (const io::ExportFilter& filter : bundle.filters) {
            const int n = static_cast<int>(filter.sos.size());
            const QString label = filterLabel(filter.id);
            names << (n == 1 ? tr("%1 (1 section)").arg(label)
                             : tr("%1 (%2 sections)").arg(label).arg(n));
        }
        QString info = tr("Exports %1 as polynomials in z^-1 (ascending powers) and second-order "
                          "sections [b0, b1, b2, a0, a1, a2].")
                           .arg(names.join(QStringLiteral(", ")));
        if (!bundle.warnings.empty()) {
            QStringList w;
            for (const std::string& s : bundle.warnings) {
                w << QString::fromStdString(s);
            }
            info += QLatin1Char('\n') + tr("Warning: %1").arg(w.join(QStringLiteral("; ")));
        }
        m_info->setText(info);
        m_renderFailed = false;
        m_copy->setEnabled(true);
        m_save->setEnabled(true);
    } catch (const std::exception& e) {
        m_preview->clear();
        m_info->clear();
        showError(tr("Cannot export as %1: %2").arg(io::exportFormatName(f), e.what()));
        m_copy->setEnabled(false);
        m_save->setEnabled(false);
    }
}

bool ExportDialog::copyToClipboard() {
    const QString t = text();
    if (m_renderFailed || t.isEmpty()) {
        if (m_error.isEmpty()) {
            showError(tr("Nothing to copy."));
        }
        return false;
    }
    QClipboard* clipboard = QGuiApplication::clipboard();
    if (!clipboard) {
        showError(tr("No clipboard is available."));
        return false;
    }
    clipboard->setText(t);
    showStatus(tr("Copied %1 lines to the clipboard.").arg(t.count(QLatin1Char('\n'))));
    return true;
}

QString ExportDialog::suggestedFileName() const {
    QString base;
    QString dir;
    if (!m_projectPath.isEmpty()) {
        const QFileInfo fi(m_projectPath);
        base = fi.completeBaseName();
        dir = fi.absolutePath();
    } else if (m_doc) {
        base = QString::fromStdString(m_doc->project().name);
    }
    // Octave/MATLAB scripts and Python modules are run/imported by name: keep it an identifier.
    base.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9_]+")), QStringLiteral("_"));
    base = base.toLower();
    if (base.isEmpty() || base.front().isDigit()) {
        base.prepend(QStringLiteral("design_"));
    }
    if (dir.isEmpty()) {
        dir = QDir::homePath();
    }
    return QDir(dir).filePath(base + QStringLiteral("_q.") + extension(format()));
}

void ExportDialog::saveClicked() {
    const QString suggestion = suggestedFileName();
    QString path;
    if (m_savePathHandler) {
        path = m_savePathHandler(suggestion);
    } else {
        const ExportFormat f = format();
        path = QFileDialog::getSaveFileName(
            this, tr("Export as %1").arg(title(f)), suggestion,
            tr("%1 (*.%2);;All files (*)").arg(title(f), extension(f)));
    }
    if (path.isEmpty()) {
        return;
    }
    if (QFileInfo(path).suffix().isEmpty()) {
        path += QLatin1Char('.') + extension(format());
    }
    saveTo(path);
}

bool ExportDialog::saveTo(const QString& path) {
    if (!m_doc) {
        showError(tr("No design to export."));
        return false;
    }
    m_doc->recomputeNow();
    const ExportFormat f = format();
    try {
        const BuiltProject& built = m_doc->built();
        const io::ExportBundle bundle = io::makeExportBundle(m_doc->project().name, built.loop.q,
                                                             built.inverse, m_doc->warnings());
        io::writeExport(bundle, f, path);
    } catch (const io::IoError& e) {
        // The I/O layer names the file and the reason ("cannot write PATH: reason").
        showError(tr("Cannot save: %1").arg(QString::fromStdString(e.what())));
        return false;
    } catch (const std::exception& e) {
        showError(tr("Cannot save %1: %2").arg(QDir::toNativeSeparators(path), e.what()));
        return false;
    }
    m_error.clear();
    showStatus(tr("Saved %1.").arg(QDir::toNativeSeparators(path)));
    return true;
}

}  // namespace waterbed::ui
