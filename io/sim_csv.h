#pragma once
/// @file
/// The one CSV layout of a simulation result, written by `waterbed simulate --csv` and the
/// window's "Export CSV…" alike (docs/simulation.md).
///
/// Columns: t, y_baseline, y, then, when the run recorded its series (SimOptions::recordSeries),
/// u, d, d_hat, w, theta_1..theta_n, f_est_1..f_est_n, f_true_1..f_true_T and last e, the
/// adaptation error of O eq. (25). This is the order `waterbed simulate --csv` has always written
/// (scripts may index its columns by position); e, which only the window wrote, comes last so
/// that no earlier column moves. A run that recorded only y has the first three columns.
/// Numbers are %.15g; t = k / fs. Only finite values are written: a NaN or infinity anywhere is
/// refused (NumericError naming the column and the time) before any byte is written.

#include <QByteArray>
#include <QString>
#include <functional>
#include <vector>

#include "core/sim/simulator.h"
#include "core/sim/trace.h"

namespace waterbed::io {

/// The column names of `r` (see the file comment). `withAdaptationError`: the e column.
std::vector<QByteArray> simulationCsvColumns(const sim::SimResult& r, bool withAdaptationError);

/// Renders the CSV of `r` in chunks of about 1 MiB handed to `sink` (header first).
/// `adaptationError`: e(k) of O eq. (25) (sim::adaptationError), or empty for no e column.
/// @throws NumericError naming the first non-finite value's column and time; `sink` is then never
/// called.
void renderSimulationCsv(const sim::SimResult& r, const std::vector<double>& adaptationError,
                         const std::function<void(const QByteArray&)>& sink);

/// renderSimulationCsv into `path`, atomically. Returns the number of rows.
/// @throws NumericError (nothing written), IoError (naming the path; the old file intact)
std::size_t writeSimulationCsv(const sim::SimResult& r, const std::vector<double>& adaptationError,
                               const QString& path);

/// The same CSV as renderSimulationCsv of a run that recorded its series, written while the run
/// is computed (SimOptions::sink) in bounded memory, whatever its length (issue 11 item 4): the
/// columns of the recorded layout, e (O eq. 25) computed along as sim::adaptationError computes
/// it, numbers %.15g, chunks of about 1 MiB handed to `sink` (which may throw: the run stops).
/// A non-finite value stops the run with NumericError naming its column and time; what `sink`
/// received before stays received (a file written through AtomicFile is then never committed,
/// so the old file is kept).
class SimulationCsvStream : public sim::TraceSink {
public:
    /// `alphaPaa`: the alpha of the adaptation's A(theta, alpha z^-1) (PaaSettings::alpha). The
    /// order n is the number of theta_ channels begin() is given.
    SimulationCsvStream(double alphaPaa, std::function<void(const QByteArray&)> sink);
    void begin(const std::vector<std::string>& names) override;
    void sample(double t, const double* values) override;
    void end() override;
    std::size_t rows() const { return m_rows; }

private:
    std::function<void(const QByteArray&)> m_sink;
    double m_alpha;
    std::size_t m_n = 0;
    std::vector<QByteArray> m_names;  // the CSV's columns, e last
    std::vector<double> m_alphaPow, m_c;
    std::vector<double> m_w, m_e;  // w(k), w(k-1), ... and e(k-1), e(k-2), ... (2n each)
    std::size_t m_lags = 0;        // samples since the start or the last restart of e, at most 2n
    std::size_t m_rows = 0;
    QByteArray m_buf;
};

}  // namespace waterbed::io
