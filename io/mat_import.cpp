#include "io/mat_import.h"

#include <QFile>
#include <QFileInfo>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>

#include "core/errors.h"
#include "io/errors.h"
#include "io/mat_reader.h"

namespace waterbed::io {

namespace {

constexpr qint64 kMaxMatFileMiB = 64;
constexpr qint64 kMaxMatFileBytes = kMaxMatFileMiB * 1024 * 1024;
constexpr std::uint32_t kMiMatrix = 14;
constexpr std::uint32_t kMiCompressed = 15;

/// Reads the little- or big-endian uint32 at `at` (the file's byte order).
std::uint32_t u32(const QByteArray& b, qint64 at, bool big) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
        const auto byte = static_cast<std::uint8_t>(b[at + (big ? i : 3 - i)]);
        v = (v << 8) | byte;
    }
    return v;
}

/// Whether the data element tags of a v5 file fit in the file. libmatio allocates what a tag
/// claims before it reads (a 612-byte file claimed 3.6 GB of dimensions, found by
/// tests/fuzz/mat_fuzz, issue 11), so every top-level element, and the array flags, dimensions
/// and name of an uncompressed matrix, are checked against the bytes that are there. Other
/// files (v7.3 is HDF5) are left to libmatio.
bool v5TagsFit(const QByteArray& b) {
    if (b.size() < 128 || b[124] != 0 || b[125] != 1) {
        return true;  // not a v5 header: libmatio decides
    }
    const bool big = b[126] == 'M' && b[127] == 'I';
    qint64 off = 128;
    while (off + 8 <= b.size()) {
        const std::uint32_t type = u32(b, off, big);
        const qint64 n = u32(b, off + 4, big);
        if ((type >> 16) != 0) {
            if ((type >> 16) > 4) {
                return false;  // a small data element holds at most 4 bytes
            }
            off += 8;  // small data element: the data are in the tag
            continue;
        }
        if (n > b.size() - off - 8) {
            return false;
        }
        if (type == kMiMatrix) {
            const qint64 end = off + 8 + n;
            qint64 sub = off + 8;
            for (int k = 0; k < 3 && sub + 8 <= end; ++k) {  // flags, dimensions, name
                const std::uint32_t subType = u32(b, sub, big);
                if ((subType >> 16) > 4) {
                    return false;  // a small element claiming more than its 4 bytes
                }
                const qint64 subBytes = (subType >> 16) != 0 ? 0 : u32(b, sub + 4, big);
                // With its padding to 8 bytes: libmatio takes what follows from the rest of the
                // matrix, which went negative (a 4 GB malloc from a 494-byte file, mat_fuzz).
                if ((subBytes + 7) / 8 * 8 > end - sub - 8) {
                    return false;
                }
                // No dimension larger than the file: libmatio sizes buffers from the dimensions
                // (a 248-byte file claimed 4294508547 rows and made it malloc 4 GB, mat_fuzz).
                for (qint64 j = 0; k == 1 && j + 4 <= subBytes; j += 4) {
                    if (u32(b, sub + 8 + j, big) > static_cast<std::uint32_t>(b.size())) {
                        return false;
                    }
                }
                sub += 8 + (subBytes + 7) / 8 * 8;
            }
        }
        off += 8 + (type == kMiCompressed ? n : (n + 7) / 8 * 8);
    }
    return true;
}

/// The variables of `path`, read in a separate process (io/mat_reader.h) after the checks that
/// give a precise message: a regular file, at most kMaxMatFileMiB, v5 tags that fit.
std::vector<MatEntry> readEntries(const QString& path) {
    const std::string p = path.toStdString();
    const QFileInfo info(path);
    if (info.exists() && !info.isFile()) {
        throw IoError("cannot read " + p + ": not a regular file");
    }
    QFile file(path);
    if (file.open(QIODevice::ReadOnly)) {
        if (file.size() > kMaxMatFileBytes) {
            throw IoError("cannot read " + p + ": larger than " + std::to_string(kMaxMatFileMiB) +
                          " MiB (a .mat file of transfer functions is a few KB)");
        }
        if (!v5TagsFit(file.readAll())) {
            throw IoError("cannot read " + p +
                          ": not a valid .mat file (a data element claims more bytes than the "
                          "file holds)");
        }
    }
    return readMatEntries(p, kMaxMatVectorElements);
}

/// The number of elements of a variable with at most one dimension above 1 (nullopt: a matrix).
std::optional<std::size_t> vectorLength(const MatEntry& v) {
    std::size_t n = 1, big = 0;
    for (const std::size_t d : v.dims) {
        n = d != 0 && n > SIZE_MAX / d ? SIZE_MAX : n * d;
        big += d > 1 ? 1 : 0;
    }
    if (big > 1) {
        return std::nullopt;
    }
    return n;
}

std::string dimsText(const MatEntry& v) {
    std::string s;
    for (std::size_t i = 0; i < v.dims.size(); ++i) {
        s += (i ? "x" : "") + std::to_string(v.dims[i]);
    }
    return s;
}

std::vector<MatVariable> numericVariables(const std::vector<MatEntry>& entries) {
    std::vector<MatVariable> out;
    for (const MatEntry& v : entries) {
        if (!v.numeric || v.name.empty()) {
            continue;
        }
        MatVariable m;
        m.name = v.name;
        m.rows = v.dims.empty() ? 0 : v.dims[0];
        m.cols = 1;
        for (std::size_t i = 1; i < v.dims.size(); ++i) {
            m.cols *= v.dims[i];
        }
        m.complex = v.complex;
        m.className = v.className;
        out.push_back(std::move(m));
    }
    return out;
}

std::vector<cplx> vectorOf(const std::vector<MatEntry>& entries, const QString& path,
                           const std::string& name, const std::string& field, bool allowComplex) {
    const std::string what = field + ": variable '" + name + "' of " + path.toStdString();
    const auto v = std::find_if(entries.begin(), entries.end(),
                                [&](const MatEntry& e) { return e.name == name; });
    if (v == entries.end()) {
        std::string names;
        for (const MatVariable& m : numericVariables(entries)) {
            names += (names.empty() ? "" : ", ") + m.name;
        }
        throw InputError(field, what + " does not exist (numeric variables: " +
                                    (names.empty() ? std::string("none") : names) + ")");
    }
    if (!v->numeric) {
        throw InputError(field, what + " is " + v->className + ", not numeric");
    }
    const std::optional<std::size_t> n = vectorLength(*v);
    if (!n) {
        throw InputError(
            field, what + " is a " + dimsText(*v) + " matrix; expected a row or column vector");
    }
    if (*n > kMaxMatVectorElements) {
        throw InputError(field, what + " has " + std::to_string(*n) +
                                    " elements: allowed at most " +
                                    std::to_string(kMaxMatVectorElements));
    }
    if (v->complex && !allowComplex) {
        throw InputError(field, what + " is complex; coefficients must be real");
    }
    if (!v->loaded || v->data.size() != *n) {
        throw IoError("cannot read " + what + ": its data could not be loaded");
    }
    for (std::size_t i = 0; i < v->data.size(); ++i) {
        if (!std::isfinite(v->data[i].real()) || !std::isfinite(v->data[i].imag())) {
            throw InputError(
                field, what + ": element " + std::to_string(i + 1) + " is not finite (NaN or Inf)");
        }
    }
    return v->data;
}

std::vector<std::string> splitNames(const std::string& names) {
    std::vector<std::string> out;
    std::stringstream ss(names);
    std::string item;
    while (std::getline(ss, item, ',')) {
        const auto b = item.find_first_not_of(" \t");
        const auto e = item.find_last_not_of(" \t");
        out.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
    }
    return out;
}

}  // namespace

std::vector<MatVariable> listMatVariables(const QString& path) {
    return numericVariables(readEntries(path));
}

std::vector<cplx> readMatVector(const QString& path, const std::string& name,
                                const std::string& field, bool allowComplex) {
    return vectorOf(readEntries(path), path, name, field, allowComplex);
}

std::pair<QString, std::string> splitMatSpec(const QString& spec, const std::string& field) {
    const qsizetype colon = spec.lastIndexOf(QLatin1Char(':'));
    if (colon <= 0 || colon + 1 >= spec.size() ||
        (colon == 1 && spec.size() > 2 && (spec[2] == QLatin1Char('\\') || spec[2] == '/'))) {
        throw InputError(field, field + " = \"" + spec.toStdString() +
                                    "\": expected FILE.mat:NUM,DEN or FILE.mat:Z,P,K");
    }
    return {spec.left(colon), spec.mid(colon + 1).toStdString()};
}

ParsedTf importMatTf(const QString& path, const std::string& names, TfSpec::Form form,
                     const std::string& field) {
    const std::vector<std::string> n = splitNames(names);
    for (const std::string& s : n) {
        if (s.empty()) {
            throw InputError(field, field + ": empty variable name in '" + names + "'");
        }
    }
    const std::vector<MatEntry> entries = readEntries(path);  // one read for all the variables
    ParsedTf out;
    auto reals = [&](const std::string& name) {
        std::vector<double> r;
        for (const cplx& c : vectorOf(entries, path, name, field, false)) {
            r.push_back(c.real());
        }
        return r;
    };
    if (n.size() == 2) {
        if (form == TfSpec::Form::Zpk) {
            throw InputError(field, field + ": two names read num,den; give Z,P,K for zpk");
        }
        out.spec.form = form;
        out.spec.num = reals(n[0]);
        out.spec.den = reals(n[1]);
    } else if (n.size() == 3) {
        out.spec.form = form == TfSpec::Form::S ? TfSpec::Form::S : TfSpec::Form::Zpk;
        out.spec.sFactored = form == TfSpec::Form::S;
        out.spec.zeros = vectorOf(entries, path, n[0], field, true);
        out.spec.poles = vectorOf(entries, path, n[1], field, true);
        const std::vector<double> k = reals(n[2]);
        if (k.size() != 1) {
            throw InputError(field, field + ": variable '" + n[2] + "' (k) must be a scalar");
        }
        out.spec.k = k.front();
    } else {
        throw InputError(field, field +
                                    ": expected two variable names (NUM,DEN) or three "
                                    "(Z,P,K), got '" +
                                    names + "'");
    }
    for (const MatVariable& m : numericVariables(entries)) {
        if ((m.name == "Ts" || m.name == "ts") && m.rows * m.cols == 1 && !m.complex) {
            const double ts = reals(m.name).front();
            if (ts > 0) {
                out.ts = ts;
            }
            break;
        }
    }
    return out;
}

}  // namespace waterbed::io
