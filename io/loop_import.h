#pragma once
/// @file
/// Text files engineers bring for their loop: a measured frequency response (CSV, core/frf.h)
/// and a coefficient file (`num: ...`, `den: ...`, core/tf_text.h). Reading is here, parsing in
/// the core (Qt-free, shared with the window).

#include <QString>
#include <optional>

#include "core/frf.h"
#include "core/tf_text.h"

namespace waterbed::io {

/// Files above this size are refused before they are read (a 10^6-row FRF is ~60 MB).
constexpr qint64 kMaxImportBytes = 256LL * 1024 * 1024;

/// Reads and parses an FRF CSV (parseFrfCsv); MeasuredFrf::source is the file name.
/// @throws IoError (cannot read, too large), InputError ("FILE:LINE")
MeasuredFrf readFrfFile(const QString& path,
                        std::optional<MeasuredFrf::Convention> convention = std::nullopt);

/// Reads a coefficient file or a file holding one tf/zpk/filt line (parseCoefficientText).
/// @throws IoError, InputError ("FILE:LINE")
ParsedTf readCoefficientFile(const QString& path);

}  // namespace waterbed::io
