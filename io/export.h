#pragma once
/// @file
/// Coefficient export of a design: Q, K, 1 - z^-m Q and the nominal inverse z^-m Phat^-1, as
/// JSON, CSV, an Octave/MATLAB script, a Python (NumPy) module or a C99 header. Formats are
/// documented in docs/export-formats.md.
///
/// Coefficient convention (every format): polynomials in z^-1 with ascending powers,
/// p[0] + p[1] z^-1 + ...; second-order sections as rows [b0, b1, b2, a0, a1, a2] (SciPy's
/// `sos` layout) with a0 = 1 and the overall gain folded into the first row's b coefficients.
/// Doubles are written with 17 significant digits, so they read back bit-identically.

#include <QByteArray>
#include <QJsonObject>
#include <QString>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/design.h"
#include "core/plant.h"
#include "core/quantize.h"
#include "io/names.h"

namespace waterbed::io {

enum class ExportFormat { Json, Csv, Matlab, Python, C };

inline constexpr EnumName<ExportFormat> kExportFormatNames[] = {{ExportFormat::Json, "json"},
                                                                {ExportFormat::Csv, "csv"},
                                                                {ExportFormat::Matlab, "matlab"},
                                                                {ExportFormat::Python, "python"},
                                                                {ExportFormat::C, "c"}};

/// json | csv | matlab | python | c (case and surrounding blanks ignored).
/// @throws InputError naming `field`
ExportFormat parseExportFormat(const QString& name, const std::string& field);
QString exportFormatName(ExportFormat f);

/// Rows are core's SosRow ([b0, b1, b2, a0, a1, a2], SciPy layout: Sos::rows()); second-order
/// sections of a transfer function come from Sos::fromTransferFunction().
using waterbed::SosRow;

struct ExportFilter {
    std::string id;           ///< JSON / CSV key: "q", "k", "oneMinusZmQ", "nominalInverse"
    std::string snakeName;    ///< Python / C identifier part: q, k, one_minus_zmq, zm_phat_inv
    std::string matlabName;   ///< Q, K, OneMinusZmQ, ZmPhatInv
    std::string description;  ///< what it is, with the equation it comes from
    Polynomial num, den;      ///< expanded, ascending in z^-1
    std::vector<SosRow> sos;  ///< the accurate realization
    /// Set by quantizeBundle: the sections as the target holds them (sos, num and den are then
    /// the quantized filter's, its output gain folded into the first row).
    std::optional<QuantizedFilter> quantized;
};

/// Everything one export file holds.
struct ExportBundle {
    std::string projectName;
    DesignSpec spec;
    /// Header lines "name = value" with the design parameters.
    std::vector<std::pair<std::string, std::string>> parameters;
    std::vector<ExportFilter> filters;
    std::vector<std::string> warnings;
    /// The delay m of d_r = z^-m Phat^-1 y - z^-m u (the simulator's inverse delay).
    int dobDelay = 0;
    /// Set by quantizeBundle: the target arithmetic of every filter.
    std::optional<ImplementationSpec> implementation;
};

/// Collects the filters: Q, K (direct method; the multi-Q K of O eq. (14) is IIR and is not
/// exported), 1 - z^-m Q, and z^-m Phat^-1 when a nominal inverse is given.
ExportBundle makeExportBundle(const std::string& projectName, const QDesign& design,
                              const std::optional<NominalInverse>& inverse,
                              const std::vector<std::string>& warnings);

/// Replaces every filter's coefficients by the quantized ones of `report` (K, which the report
/// does not hold, is quantized from its rows with the same spec) and adds the report's warnings.
void quantizeBundle(ExportBundle& bundle, const ImplementationReport& report);

/// The figures of a target-arithmetic analysis (`implementation` of `waterbed design --json`):
/// label, stability, per band the notch shift and attenuation, per filter and section the pole
/// radius, stability and fraction length. @throws NumericError naming a non-finite field
QJsonObject implementationJson(const ImplementationReport& r);

/// The file contents. @throws NumericError if a coefficient is not finite
QByteArray renderExport(const ExportBundle& bundle, ExportFormat format);

/// Renders and writes atomically (io/atomic_file.h): no partial file on any error, the old file
/// intact. @throws NumericError, IoError (naming the path, not a command-line option)
void writeExport(const ExportBundle& bundle, ExportFormat format, const QString& path);

}  // namespace waterbed::io
