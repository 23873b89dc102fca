#pragma once
/// @file
/// A measured frequency response of the plant (a dynamic signal analyser's export): the CSV
/// parser, the checks and the points a sample rate can use. The analysis with it lives in
/// core/measured_analysis.h.
///
/// CSV layout (docs/project-format.md, "Measured frequency response"): three columns, either
/// `hz, mag_db, phase_deg` (magnitude in dB, phase in degrees) or `hz, re, im`; fields separated
/// by commas, semicolons, tabs or spaces; an optional header line naming the columns; `#` starts a
/// comment; frequencies strictly increasing and > 0.

#include <complex>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace waterbed {

/// A measured plant as imported: the convention is kept, so that saving writes back the
/// numbers the user gave.
struct MeasuredFrf {
    enum class Convention {
        MagDbPhaseDeg,  ///< a = 20 log10 |P| (dB), b = arg P (degrees)
        ReIm,           ///< a = Re P, b = Im P
    };
    Convention convention = Convention::ReIm;
    std::vector<double> hz;  ///< strictly increasing, > 0
    std::vector<double> a;   ///< magnitude (dB) or real part
    std::vector<double> b;   ///< phase (degrees) or imaginary part
    std::string source;      ///< where it came from (a file name), informational only
    friend bool operator==(const MeasuredFrf&, const MeasuredFrf&) = default;

    /// P at point i.
    std::complex<double> value(std::size_t i) const;
};

/// More points are refused (a measurement has a few thousand).
constexpr std::size_t kMaxFrfPoints = 1000000;
/// Magnitudes beyond this (dB) are refused: no measurement spans 800 dB.
constexpr double kMaxFrfDb = 400.0;

struct FrfCsvOptions {
    /// The columns' meaning. A header names it too; a file without a header needs it given.
    std::optional<MeasuredFrf::Convention> convention;
    /// File name for messages and MeasuredFrf::source.
    std::string source = "frf";
};

/// Parses FRF CSV text (see the file comment). Every refusal names the source, the line and the
/// column: "m.csv:7: wrong column count: 4 fields, expected 3 (hz, re, im)", "m.csv:9: im = 'x'
/// is not a number", "m.csv:12: hz = 10 is not above the previous frequency 10 (duplicate)".
/// Refused: an empty file (no data rows), a wrong column count, text in a number field, NaN or
/// infinity, f <= 0, non-increasing or duplicate frequencies, |mag_db| > kMaxFrfDb, more than
/// kMaxFrfPoints rows (stops reading there: the time is linear in the input), a header that names
/// neither convention or contradicts `opt.convention`, no header and no convention.
/// @throws InputError whose field() is "SOURCE:LINE"
MeasuredFrf parseFrfCsv(std::string_view text, const FrfCsvOptions& opt = {});

/// The rules of parseFrfCsv for data that did not come from a CSV (a project file): equal lengths,
/// 1 to kMaxFrfPoints points, finite values, frequencies > 0 and strictly increasing.
/// @throws InputError naming `field` ("measuredPlant.hz[3]")
void validateFrf(const MeasuredFrf& frf, const std::string& field);

/// The points below fs/2 in rad/sample, with P there; those at or above fs/2 are counted.
struct MeasuredPoints {
    std::vector<double> w;  ///< rad/sample, in (0, pi)
    std::vector<double> hz;
    std::vector<std::complex<double>> p;
    std::size_t dropped = 0;  ///< points at or above fs/2
    bool empty() const { return w.empty(); }
};
/// @pre validateFrf passed.
MeasuredPoints usablePoints(const MeasuredFrf& frf, double fs);
/// "measured plant: N of M points at or above fs/2 = X Hz are not used".
std::string frfDroppedWarning(const MeasuredPoints& pts, double fs);

/// The column names of a convention, for messages and the CSV header ("hz, mag_db, phase_deg").
const char* frfColumns(MeasuredFrf::Convention c);

}  // namespace waterbed
