#include "io/loop_import.h"

#include <QFile>
#include <QFileInfo>

#include "io/errors.h"

namespace waterbed::io {

namespace {

QByteArray readAll(const QString& path, qint64 limit, const char* what) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        throw IoError(std::string("cannot read ") + what + " " + path.toStdString() + ": " +
                      f.errorString().toStdString());
    }
    if (f.size() > limit) {
        throw IoError(std::string("cannot read ") + what + " " + path.toStdString() + ": " +
                      std::to_string(f.size()) + " bytes, more than the limit of " +
                      std::to_string(limit));
    }
    // read() with the limit + 1 also bounds a device or a growing file whose size() is 0.
    QByteArray bytes = f.read(limit + 1);
    if (bytes.size() > limit) {
        throw IoError(std::string("cannot read ") + what + " " + path.toStdString() +
                      ": more than " + std::to_string(limit) + " bytes");
    }
    return bytes;
}

}  // namespace

MeasuredFrf readFrfFile(const QString& path, std::optional<MeasuredFrf::Convention> convention) {
    const QByteArray bytes = readAll(path, kMaxImportBytes, "frequency response");
    FrfCsvOptions opt;
    opt.convention = convention;
    opt.source = QFileInfo(path).fileName().toStdString();
    return parseFrfCsv(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                       opt);
}

ParsedTf readCoefficientFile(const QString& path) {
    const QByteArray bytes =
        readAll(path, static_cast<qint64>(kMaxTfTextBytes), "coefficient file");
    return parseCoefficientText(
        std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
        QFileInfo(path).fileName().toStdString());
}

}  // namespace waterbed::io
