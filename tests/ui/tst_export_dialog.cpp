// ExportDialog on the offscreen platform: the preview is exactly the core's renderExport for
// every format, follows the document, Copy puts that text on the clipboard and Save… writes the
// same bytes atomically; write errors are shown in the dialog (#4).

#include <QClipboard>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFontDatabase>
#include <QFontInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QPalette>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <memory>

#include "core/presets.h"
#include "io/export.h"
#include "ui/design_document.h"
#include "ui/export_dialog.h"

using waterbed::io::ExportFormat;
using waterbed::ui::DesignDocument;
using waterbed::ui::ExportDialog;

Q_DECLARE_METATYPE(waterbed::io::ExportFormat)

namespace {

/// What `waterbed export` writes for the document's design (app/cmd_export.cpp builds it alike).
QByteArray expectedExport(DesignDocument& doc, ExportFormat f) {
    doc.recomputeNow();
    const waterbed::BuiltProject& b = doc.built();
    return waterbed::io::renderExport(
        waterbed::io::makeExportBundle(doc.project().name, b.loop.q, b.inverse, doc.warnings()), f);
}

QByteArray readBytes(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        return {};
    }
    return f.readAll();
}

}  // namespace

class TestExportDialog : public QObject {
    Q_OBJECT
private slots:
    void init();
    void cleanup();
    void listsEveryFormat();
    void previewIsTheExport_data();
    void previewIsTheExport();
    void previewFollowsTheDocument();
    void copyPutsTheTextOnTheClipboard();
    void saveWritesTheSameBytes_data();
    void saveWritesTheSameBytes();
    void saveErrorIsShown();
    void screenshot();

private:
    std::unique_ptr<DesignDocument> m_doc;
    std::unique_ptr<ExportDialog> m_dut;
    QComboBox* combo() const {
        return m_dut->findChild<QComboBox*>(QStringLiteral("exportFormat"));
    }
};

void TestExportDialog::init() {
    waterbed::Project p = waterbed::preset("wafer-stage");
    p.design.bandsHz = {100.0, 320.0};
    m_doc = std::make_unique<DesignDocument>(p);
    m_dut = std::make_unique<ExportDialog>(m_doc.get());
    m_dut->resize(900, 640);
    m_dut->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_dut.get()));
}

void TestExportDialog::cleanup() {
    m_dut.reset();
    m_doc.reset();
}

void TestExportDialog::listsEveryFormat() {
    QVERIFY(combo());
    const std::vector<ExportFormat> all = ExportDialog::formats();
    QCOMPARE(combo()->count(), static_cast<int>(all.size()));
    // Every name the core's parser accepts is offered, in the dialog's order.
    const QStringList names = {QStringLiteral("json"), QStringLiteral("csv"),
                               QStringLiteral("matlab"), QStringLiteral("python"),
                               QStringLiteral("c")};
    QCOMPARE(combo()->count(), names.size());
    for (const QString& n : names) {
        const ExportFormat f = waterbed::io::parseExportFormat(n, "test");
        QVERIFY(std::find(all.begin(), all.end(), f) != all.end());
        QCOMPARE(combo()->itemData(combo()->findData(n)).toString(), n);
    }
    QCOMPARE(ExportDialog::extension(ExportFormat::Matlab), QStringLiteral("m"));
    QCOMPARE(ExportDialog::extension(ExportFormat::Python), QStringLiteral("py"));
    QCOMPARE(ExportDialog::extension(ExportFormat::C), QStringLiteral("h"));
}

void TestExportDialog::previewIsTheExport_data() {
    QTest::addColumn<ExportFormat>("format");
    for (ExportFormat f : ExportDialog::formats()) {
        QTest::newRow(qPrintable(waterbed::io::exportFormatName(f))) << f;
    }
}

void TestExportDialog::previewIsTheExport() {
    QFETCH(ExportFormat, format);
    const QString expected = QString::fromUtf8(expectedExport(*m_doc, format));
    QVERIFY(!expected.isEmpty());

    // Through the combo box, as a user picks it.
    const int row = combo()->findData(waterbed::io::exportFormatName(format));
    QVERIFY(row >= 0);
    combo()->setCurrentIndex(row == 0 ? 1 : 0);
    combo()->setCurrentIndex(row);
    QCOMPARE(m_dut->format(), format);
    QCOMPARE(m_dut->text(), expected);
    auto* preview = m_dut->findChild<QPlainTextEdit*>(QStringLiteral("exportPreview"));
    QVERIFY(preview);
    QCOMPARE(preview->toPlainText(), expected);
    QVERIFY(preview->isReadOnly());
    // Issue 12 item 11: QFontDatabase::systemFont(FixedFont) is not fixed-pitch under the
    // offscreen platform on a machine with other fonts installed. What the code controls: it asks
    // for a fixed-pitch monospace font by style hint and by name; the font it gets is
    // fixed-pitch wherever the machine has one at all.
    const QFont font = preview->font();
    QVERIFY(font.fixedPitch());
    QVERIFY(font.styleHint() == QFont::Monospace || font.styleHint() == QFont::TypeWriter);
    QVERIFY2(font.families().size() >= 2, qPrintable(font.families().join(',')));
    bool anyFixed = false;
    for (const QString& family : QFontDatabase::families()) {
        anyFixed = anyFixed || QFontDatabase::isFixedPitch(family);
    }
    if (anyFixed) {
        QVERIFY2(QFontInfo(font).fixedPitch(),
                 qPrintable(QStringLiteral("got %1 for %2")
                                .arg(QFontInfo(font).family(), font.families().join(','))));
    }
    QVERIFY(m_dut->errorText().isEmpty());

    // And through setFormat().
    m_dut->setFormat(format == ExportFormat::Json ? ExportFormat::C : ExportFormat::Json);
    QVERIFY(m_dut->text() != expected);
    m_dut->setFormat(format);
    QCOMPARE(combo()->currentIndex(), row);
    QCOMPARE(m_dut->text(), expected);
}

void TestExportDialog::previewFollowsTheDocument() {
    m_dut->setFormat(ExportFormat::Python);
    const QString before = m_dut->text();
    QVERIFY(m_doc->setAlpha(0.9));
    QTRY_VERIFY(m_dut->text() != before);
    QCOMPARE(m_dut->text(), QString::fromUtf8(expectedExport(*m_doc, ExportFormat::Python)));
    QVERIFY(m_dut->text().contains(QStringLiteral("0.9")));
}

void TestExportDialog::copyPutsTheTextOnTheClipboard() {
    QClipboard* clipboard = QGuiApplication::clipboard();
    if (!clipboard) {
        QSKIP("this platform has no clipboard");
    }
    clipboard->setText(QStringLiteral("probe"));
    if (clipboard->text() != QStringLiteral("probe")) {
        QSKIP("the platform clipboard does not keep text within the process");
    }
    m_dut->setFormat(ExportFormat::Matlab);
    auto* copy = m_dut->findChild<QPushButton*>(QStringLiteral("exportCopy"));
    QVERIFY(copy && copy->isEnabled());
    QTest::mouseClick(copy, Qt::LeftButton);
    const QString expected = QString::fromUtf8(expectedExport(*m_doc, ExportFormat::Matlab));
    QCOMPARE(clipboard->text(), expected);
    auto* status = m_dut->findChild<QLabel*>(QStringLiteral("exportStatus"));
    QVERIFY(status->text().contains(QStringLiteral("clipboard")));
}

void TestExportDialog::saveWritesTheSameBytes_data() {
    previewIsTheExport_data();
}

void TestExportDialog::saveWritesTheSameBytes() {
    QFETCH(ExportFormat, format);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    m_dut->setFormat(format);
    QString suggestion;
    const QString base = QDir(dir.path()).filePath(QStringLiteral("coeffs"));
    m_dut->setSavePathHandler([&](const QString& s) {
        suggestion = s;
        return base;  // no extension: the format's is added
    });
    const QString target = base + QLatin1Char('.') + ExportDialog::extension(format);
    // An older file of the same name is replaced as a whole.
    {
        QFile old(target);
        QVERIFY(old.open(QIODevice::WriteOnly));
        old.write("old contents that are longer than nothing at all");
    }
    auto* save = m_dut->findChild<QPushButton*>(QStringLiteral("exportSave"));
    QVERIFY(save && save->isEnabled());
    QTest::mouseClick(save, Qt::LeftButton);
    QVERIFY2(m_dut->errorText().isEmpty(), qPrintable(m_dut->errorText()));
    QVERIFY2(suggestion.endsWith(QLatin1Char('.') + ExportDialog::extension(format)),
             qPrintable(suggestion));
    // An identifier, so that run('x.m') and `import x` work.
    QVERIFY2(QFileInfo(suggestion)
                 .completeBaseName()
                 .contains(QRegularExpression(QStringLiteral("^[a-z_][a-z0-9_]*$"))),
             qPrintable(suggestion));
    const QByteArray expected = expectedExport(*m_doc, format);
    QCOMPARE(readBytes(target), expected);
    QCOMPARE(QString::fromUtf8(readBytes(target)), m_dut->text());
    // QSaveFile leaves no temporary file behind.
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden),
             QStringList{QFileInfo(target).fileName()});
}

void TestExportDialog::saveErrorIsShown() {
    QTemporaryDir dir;
    const QString target = QDir(dir.path()).filePath(QStringLiteral("missing/dir/q.json"));
    m_dut->setFormat(ExportFormat::Json);
    const QString preview = m_dut->text();
    m_dut->setSavePathHandler([&](const QString&) { return target; });
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("exportSave")), Qt::LeftButton);
    QVERIFY(!m_dut->errorText().isEmpty());
    QVERIFY2(m_dut->errorText().contains(QStringLiteral("q.json")), qPrintable(m_dut->errorText()));
    QCOMPARE(m_dut->findChild<QLabel*>(QStringLiteral("exportStatus"))->text(), m_dut->errorText());
    QVERIFY(!QFileInfo::exists(target));
    QCOMPARE(m_dut->text(), preview);  // the preview is still there
    QVERIFY(m_dut->isVisible());

    // A cancelled file dialog writes nothing and shows nothing new.
    m_dut->setSavePathHandler([](const QString&) { return QString(); });
    QVERIFY(m_dut->saveTo(QDir(dir.path()).filePath(QStringLiteral("ok.json"))));
    QVERIFY(m_dut->errorText().isEmpty());
    QTest::mouseClick(m_dut->findChild<QPushButton*>(QStringLiteral("exportSave")), Qt::LeftButton);
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files), QStringList{QStringLiteral("ok.json")});
}

void TestExportDialog::screenshot() {
    const QByteArray out = qgetenv("WATERBED_SCREENSHOT_DIR");
    if (out.isEmpty()) {
        QSKIP("set WATERBED_SCREENSHOT_DIR to write export_dialog.png");
    }
    m_dut->setFormat(ExportFormat::Python);
    const QString file = QDir(QString::fromUtf8(out)).filePath(QStringLiteral("export_dialog.png"));
    QVERIFY(m_dut->grab().save(file));

    // The error state in a dark palette: the message must stay readable.
    QPalette dark;
    dark.setColor(QPalette::Window, QColor(0x2b, 0x2b, 0x2b));
    dark.setColor(QPalette::WindowText, QColor(0xe0, 0xe0, 0xe0));
    dark.setColor(QPalette::Base, QColor(0x1e, 0x1e, 0x1e));
    dark.setColor(QPalette::Text, QColor(0xe0, 0xe0, 0xe0));
    dark.setColor(QPalette::Button, QColor(0x3c, 0x3c, 0x3c));
    dark.setColor(QPalette::ButtonText, QColor(0xe0, 0xe0, 0xe0));
    m_dut->setPalette(dark);
    m_dut->setFormat(ExportFormat::C);
    QVERIFY(!m_dut->saveTo(QStringLiteral("/nonexistent-dir/q.h")));
    QVERIFY(m_dut->grab().save(
        QDir(QString::fromUtf8(out)).filePath(QStringLiteral("export_dialog_error.png"))));
}

QTEST_MAIN(TestExportDialog)
#include "tst_export_dialog.moc"
