#include "io/sim_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>

#include "io/atomic_file.h"
#include "io/errors.h"

namespace waterbed::io {

namespace {

/// The run recorded u, d, d_hat, w, theta and the frequencies (SimOptions::recordSeries).
bool recordedSeries(const sim::SimResult& r) {
    return !r.u.empty() && r.u.size() == r.y.size();
}

/// One row's values in column order, `row` reused between calls.
class RowSource {
public:
    RowSource(const sim::SimResult& r, const std::vector<double>& e)
        : m_r(r),
          m_e(e),
          m_full(recordedSeries(r)),
          m_n(static_cast<std::size_t>(m_full ? r.order : 0)),
          m_nt(static_cast<std::size_t>(m_full && !r.trueHz.empty() ? r.tones : 0)),
          m_withE(m_full && e.size() == r.y.size()) {}

    bool withE() const { return m_withE; }
    std::size_t rows() const { return m_r.y.size(); }

    void fill(std::size_t k, std::vector<double>& row) const {
        const sim::SimResult& r = m_r;
        row.clear();
        row.push_back(static_cast<double>(k) / r.fs);
        row.push_back(r.yBaseline[k]);
        row.push_back(r.y[k]);
        if (!m_full) {
            return;
        }
        row.insert(row.end(), {r.u[k], r.d[k], r.dHat[k], r.w[k]});
        for (std::size_t i = 0; i < m_n; ++i) {
            row.push_back(r.theta[k * m_n + i]);
        }
        for (std::size_t i = 0; i < m_n; ++i) {
            row.push_back(r.freqHz[k * m_n + i]);
        }
        for (std::size_t i = 0; i < m_nt; ++i) {
            row.push_back(r.trueHz[k * m_nt + i]);
        }
        if (m_withE) {
            row.push_back(m_e[k]);
        }
    }

private:
    const sim::SimResult& m_r;
    const std::vector<double>& m_e;
    bool m_full;
    std::size_t m_n, m_nt;
    bool m_withE;
};

constexpr qsizetype kChunkBytes = qsizetype{1} << 20;

[[noreturn]] void nonFinite(const QByteArray& column, double t) {
    throw NumericError(column.toStdString() +
                       " at t = " + QByteArray::number(t, 'g', 15).toStdString() +
                       " s is not finite; nothing written");
}

/// %.15g of a finite value, through std::to_chars (printf's %g by the standard's definition,
/// without the locale and ~10x faster than QByteArray::number: 1e8-sample runs are streamed).
void appendNumber(QByteArray& buf, double v) {
    char num[32];
    const std::to_chars_result r =
        std::to_chars(num, num + sizeof num, v, std::chars_format::general, 15);
    buf.append(num, r.ptr - num);
}

/// One CSV row of `count` values.
void appendRow(QByteArray& buf, const double* row, std::size_t count) {
    for (std::size_t c = 0; c < count; ++c) {
        if (c > 0) {
            buf += ',';
        }
        appendNumber(buf, row[c]);
    }
    buf += '\n';
}

}  // namespace

std::vector<QByteArray> simulationCsvColumns(const sim::SimResult& r, bool withAdaptationError) {
    std::vector<QByteArray> names = {"t", "y_baseline", "y"};
    if (!recordedSeries(r)) {
        return names;
    }
    for (const char* n : {"u", "d", "d_hat", "w"}) {
        names.emplace_back(n);
    }
    const auto group = [&names](const char* prefix, int count) {
        for (int i = 0; i < count; ++i) {
            names.push_back(QByteArray(prefix) + QByteArray::number(i + 1));
        }
    };
    group("theta_", r.order);
    group("f_est_", r.order);
    group("f_true_", r.trueHz.empty() ? 0 : r.tones);
    if (withAdaptationError) {
        names.emplace_back("e");
    }
    return names;
}

void renderSimulationCsv(const sim::SimResult& r, const std::vector<double>& adaptationError,
                         const std::function<void(const QByteArray&)>& sink) {
    const RowSource src(r, adaptationError);
    const std::vector<QByteArray> names = simulationCsvColumns(r, src.withE());
    std::vector<double> row;
    // First pass: refuse before anything is written (standard output cannot be taken back).
    for (std::size_t k = 0; k < src.rows(); ++k) {
        src.fill(k, row);
        for (std::size_t c = 0; c < row.size(); ++c) {
            if (!std::isfinite(row[c])) {
                nonFinite(names[c], row[0]);
            }
        }
    }
    QByteArray buf;
    buf.reserve(1 << 21);
    for (std::size_t c = 0; c < names.size(); ++c) {
        buf += (c > 0 ? "," : "") + names[c];
    }
    buf += '\n';
    for (std::size_t k = 0; k < src.rows(); ++k) {
        src.fill(k, row);
        appendRow(buf, row.data(), row.size());
        if (buf.size() > kChunkBytes) {
            sink(buf);
            buf.clear();
        }
    }
    sink(buf);
}

std::size_t writeSimulationCsv(const sim::SimResult& r, const std::vector<double>& adaptationError,
                               const QString& path) {
    std::optional<AtomicFile> file;
    renderSimulationCsv(r, adaptationError, [&](const QByteArray& chunk) {
        if (!file) {
            file.emplace(path);  // opened only once every value passed the finiteness check
        }
        file->write(chunk);
    });
    file->commit();
    return r.y.size();
}

SimulationCsvStream::SimulationCsvStream(double alphaPaa,
                                         std::function<void(const QByteArray&)> sink)
    : m_sink(std::move(sink)), m_alpha(alphaPaa) {
    m_buf.reserve(kChunkBytes + 4096);
}

void SimulationCsvStream::begin(const std::vector<std::string>& names) {
    m_names = {"t"};
    m_n = 0;
    for (const std::string& n : names) {
        m_names.push_back(QByteArray::fromStdString(n));
        m_n += n.rfind("theta_", 0) == 0 ? 1 : 0;
    }
    const std::size_t len = 2 * m_n;
    m_alphaPow.assign(len + 1, 1.0);
    for (std::size_t i = 1; i <= len; ++i) {
        m_alphaPow[i] = m_alphaPow[i - 1] * m_alpha;
    }
    m_c.assign(len + 1, 0.0);
    m_w.assign(len + 1, 0.0);
    m_e.assign(len + 1, 0.0);
    m_lags = 0;
    if (m_n > 0) {
        m_names.emplace_back("e");
    }
    for (std::size_t c = 0; c < m_names.size(); ++c) {
        m_buf += (c > 0 ? "," : "") + m_names[c];
    }
    m_buf += '\n';
}

void SimulationCsvStream::sample(double t, const double* values) {
    // Channels (core/sim/trace.h): y_baseline, y, u, d, d_hat, w, theta_1..n, ...
    const std::size_t channels = m_names.size() - 1 - (m_n > 0 ? 1 : 0);
    if (!std::isfinite(t)) {
        nonFinite(m_names[0], t);
    }
    for (std::size_t c = 0; c < channels; ++c) {
        if (!std::isfinite(values[c])) {
            nonFinite(m_names[c + 1], t);
        }
    }
    double e = 0.0;
    if (m_n > 0) {
        // sim::adaptationError's recursion (O eq. 25), one sample at a time: m_w[i] = w(k - i),
        // m_e[i] = e(k - i) for i >= 1, both taken as 0 before the last restart.
        const std::size_t len = 2 * m_n;
        const double* a = values + 6;
        m_c[0] = 1.0;
        m_c[len] = 1.0;
        for (std::size_t i = 1; i <= m_n; ++i) {
            m_c[i] = a[i - 1];
            m_c[len - i] = a[i - 1];
        }
        std::copy_backward(m_w.begin(), m_w.end() - 1, m_w.end());
        m_w[0] = values[5];
        double acc = 0.0;
        for (std::size_t i = 0; i <= m_lags; ++i) {
            acc += m_c[i] * m_w[i];
        }
        for (std::size_t i = 1; i <= m_lags; ++i) {
            acc -= m_c[i] * m_alphaPow[i] * m_e[i];
        }
        std::copy_backward(m_e.begin() + 1, m_e.end() - 1, m_e.end());
        if (std::isfinite(acc)) {
            m_lags = std::min(len, m_lags + 1);
        } else {
            acc = 0.0;
            m_lags = 0;
            std::fill(m_w.begin(), m_w.end(), 0.0);
            std::fill(m_e.begin(), m_e.end(), 0.0);
        }
        m_e[1] = acc;
        e = acc;
    }
    appendNumber(m_buf, t);
    m_buf += ',';
    appendRow(m_buf, values, channels);
    if (m_n > 0) {
        m_buf.chop(1);  // the row's newline: e follows
        m_buf += ',';
        appendNumber(m_buf, e);
        m_buf += '\n';
    }
    ++m_rows;
    if (m_buf.size() >= kChunkBytes) {
        m_sink(m_buf);
        m_buf.clear();
    }
}

void SimulationCsvStream::end() {
    if (!m_buf.isEmpty()) {
        m_sink(m_buf);
        m_buf.clear();
    }
}

}  // namespace waterbed::io
