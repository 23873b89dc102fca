#include "ui/simulation_tab.h"

#include <QBuffer>
#include <QChart>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegend>
#include <QLegendMarker>
#include <QLineEdit>
#include <QLineSeries>
#include <QMenu>
#include <QPainter>
#include <QPixmap>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QSaveFile>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.h"
#include "core/sim/simulator.h"
#include "ui/decimate.h"
#include "ui/design_document.h"
#include "ui/plot_helper.h"

namespace waterbed::ui {

namespace {

constexpr int kMaxTrueSeries = 8;
constexpr double kPlotLimit = 1e30;  // |values| beyond this are clamped before Qt Charts

/// Shortest text that reads back to exactly `v`, so showing a value and leaving the field never
/// changes it.
QString num(double v) {
    return QString::number(v, 'g', QLocale::FloatingPointShortest);
}

/// Parses a finite or non-finite number (the document's validation names the field and range).
std::optional<double> parseNumber(const QString& text) {
    bool ok = false;
    const double v = text.trimmed().toDouble(&ok);
    return ok ? std::optional<double>(v) : std::nullopt;
}

QString notANumber(const QString& text) {
    return QObject::tr("\"%1\" is not a number").arg(text);
}

QString formatEvents(const std::vector<sim::FrequencyEvent>& events) {
    QStringList parts;
    for (const sim::FrequencyEvent& e : events) {
        parts << (e.durationSeconds > 0.0
                      ? QStringLiteral("%1+%2:%3")
                            .arg(num(e.atSeconds), num(e.durationSeconds), num(e.hz))
                      : QStringLiteral("%1:%2").arg(num(e.atSeconds), num(e.hz)));
    }
    return parts.join(QStringLiteral("; "));
}

/// "AT:HZ" (step) or "AT+DURATION:HZ" (chirp), separated by ';'. Empty text: no events.
std::optional<std::vector<sim::FrequencyEvent>> parseEvents(const QString& text, QString* error) {
    static const QRegularExpression re(
        QStringLiteral("^\\s*([^+:]+?)\\s*(?:\\+\\s*([^:]+?)\\s*)?:\\s*(.+?)\\s*$"));
    std::vector<sim::FrequencyEvent> events;
    for (const QString& part : text.split(QLatin1Char(';'), Qt::SkipEmptyParts)) {
        if (part.trimmed().isEmpty()) {
            continue;
        }
        const QRegularExpressionMatch m = re.match(part);
        const auto at = m.hasMatch() ? parseNumber(m.captured(1)) : std::nullopt;
        const auto dur = m.hasMatch() && !m.captured(2).isEmpty() ? parseNumber(m.captured(2))
                                                                  : std::optional<double>(0.0);
        const auto hz = m.hasMatch() ? parseNumber(m.captured(3)) : std::nullopt;
        if (!at || !dur || !hz) {
            *error = QObject::tr(
                         "\"%1\" is not AT:HZ (a step at AT s) or AT+DURATION:HZ (a chirp "
                         "over DURATION s)")
                         .arg(part.trimmed());
            return std::nullopt;
        }
        events.push_back({*at, *dur, *hz});
    }
    return events;
}

/// Model order n the scenario runs with: its guesses, or the design's bands.
int effectiveOrder(const sim::Scenario& s, const Project& p) {
    return static_cast<int>(s.paa.guessHz.empty() ? p.design.bandsHz.size() : s.paa.guessHz.size());
}

/// A padded, rounded value range covering every point of `lists`.
std::pair<double, double> rangeOf(const std::vector<const QList<QPointF>*>& lists) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const QList<QPointF>* l : lists) {
        for (const QPointF& p : *l) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
    }
    if (!(lo <= hi)) {
        return {-1.0, 1.0};
    }
    if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
        const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
        lo -= pad;
        hi += pad;
    }
    const double step = niceStep(hi - lo, 5);
    const double pad = 0.03 * (hi - lo);
    return {step * std::floor((lo - pad) / step), step * std::ceil((hi + pad) / step)};
}

/// The SI prefix (of metres, seconds, ...) in which the tick step over `span` is an integer in
/// [1, 1000): exact tick arithmetic, so 0 reads "0" and not "-1.35525e-20".
std::pair<double, QString> siScale(double span) {
    if (!(span > 0.0) || !std::isfinite(span)) {
        return {1.0, QString()};
    }
    const double step = niceStep(span, 5);
    const int e3 = std::clamp(static_cast<int>(std::ceil(-std::log10(step) / 3.0 - 1e-9)), -2, 5);
    static const QString prefixes[] = {
        QStringLiteral("M"), QStringLiteral("k"), QString(),           QStringLiteral("m"),
        QStringLiteral("µ"), QStringLiteral("n"), QStringLiteral("p"), QStringLiteral("f")};
    return {std::pow(10.0, 3 * e3), prefixes[e3 + 2]};
}

/// Scales the points' values into the SI prefix that suits their range (siScale), sets the
/// value axis title "<quantity> (<prefix><unit>)" and a range covering them.
void showScaled(PlotView* view, const QString& quantity, const QString& unit,
                std::vector<std::pair<QLineSeries*, QList<QPointF>>> series) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& [s, pts] : series) {
        for (const QPointF& p : pts) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
    }
    const auto [scale, prefix] = siScale(hi - lo);
    std::vector<const QList<QPointF>*> lists;
    for (auto& [s, pts] : series) {
        for (QPointF& p : pts) {
            p.setY(p.y() * scale);
        }
        s->replace(pts);
        lists.push_back(&pts);
    }
    view->valueAxis()->setTitleText(QStringLiteral("%1 (%2%3)").arg(quantity, prefix, unit));
    const auto [a, b] = rangeOf(lists);
    view->setValueRange(a, b);
}

QList<QPointF> clampList(QList<QPointF> pts) {
    for (QPointF& p : pts) {
        p.setY(std::clamp(p.y(), -kPlotLimit, kPlotLimit));
    }
    return pts;
}

int plotColumns(const PlotView* v) {
    const qreal w = v->chart()->plotArea().width();
    return std::max(100, static_cast<int>(w > 10 ? w : v->width()));
}

void showOnlyFirstMarker(QChart* chart, const std::vector<QLineSeries*>& series) {
    for (std::size_t i = 1; i < series.size(); ++i) {
        for (QLegendMarker* m : chart->legend()->markers(series[i])) {
            m->setVisible(false);
        }
    }
}

/// x rounded to 3 significant digits, so that a generated guess reads "62.4", not
/// "62.400000000000006" (divides by an exact power of ten).
double roundTo3Digits(double x) {
    if (!(x > 0.0) || !std::isfinite(x)) {
        return x;
    }
    const int e = 2 - static_cast<int>(std::floor(std::log10(x)));
    return e >= 0 ? std::round(x * std::pow(10.0, e)) / std::pow(10.0, e)
                  : std::round(x / std::pow(10.0, -e)) * std::pow(10.0, -e);
}

QString formatSigma(double v) {
    return QString::number(v, 'e', 2);
}

QString formatPercent(double fraction) {
    return QString::number(100.0 * fraction, 'f', 2) + QStringLiteral(" %");
}

QString formatHzList(const std::vector<double>& hz) {
    QStringList parts;
    for (const double f : hz) {
        parts << QString::number(f, 'f', 3);
    }
    return parts.isEmpty() ? QObject::tr("none") : parts.join(QStringLiteral(", "));
}

}  // namespace

struct SimulationTab::Field {
    QLineEdit* edit = nullptr;
    QString label;
    std::function<QString(const sim::Scenario&)> show;
    std::function<QString(sim::Scenario&, const QString&)> apply;  // error text, empty if ok
    QString shown;
};

SimulationTab::SimulationTab(DesignDocument* doc, QWidget* parent)
    : QWidget(parent), m_doc(doc), m_runner(new SimRunner(this)) {
    setObjectName(QStringLiteral("simulationTab"));
    m_autoTimer = new QTimer(this);
    m_autoTimer->setSingleShot(true);
    m_autoTimer->setInterval(150);
    connect(m_autoTimer, &QTimer::timeout, this, [this] {
        // A hidden tab (the design tab in front) runs when it is shown (showEvent).
        if (isVisible() && !resultIsCurrent() && m_auto->isChecked() &&
            estimatedRunSeconds() < kAutoRunSeconds) {
            run();
        }
    });
    m_replotTimer = new QTimer(this);
    m_replotTimer->setSingleShot(true);
    m_replotTimer->setInterval(0);
    connect(m_replotTimer, &QTimer::timeout, this, &SimulationTab::replot);

    auto* splitter = new QSplitter(Qt::Horizontal);
    splitter->addWidget(buildEditor());
    splitter->addWidget(buildResults());
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 1);
    splitter->setSizes({400, 1000});
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(splitter);

    connect(m_runner, &SimRunner::progress, this,
            [this](double f) { m_progress->setValue(static_cast<int>(std::lround(1000.0 * f))); });
    connect(m_runner, &SimRunner::finished, this, &SimulationTab::onFinished);
    connect(m_runner, &SimRunner::failed, this, &SimulationTab::onFailed);
    connect(m_doc, &DesignDocument::error, this, [this](const QString& message) {
        if (m_committing) {
            m_lastError = message;
        }
    });
    connect(m_doc, &DesignDocument::scenarioChanged, this, [this] {
        refreshEditor();
        inputsChanged();
    });
    connect(m_doc, &DesignDocument::changed, this, [this] {
        // The default scenario and the order follow the design. Behind the design tab this
        // waits for showEvent: it rebuilt the loop for every step of a drag (bench-ui).
        if (!isVisible()) {
            m_designChangedWhileHidden = true;
            return;
        }
        refreshEditor();
        inputsChanged();
    });
    connect(m_doc, &DesignDocument::wasReset, this, [this] {
        refreshEditor();
        inputsChanged();
    });
    refreshEditor();
    showRun();
    inputsChanged();
}

SimulationTab::~SimulationTab() {
    m_runner->cancel();
    // Children outlive the members: no signal of theirs (a focus-out editingFinished while the
    // widgets are torn down) may reach this object any more.
    for (QObject* child : findChildren<QObject*>()) {
        QObject::disconnect(child, nullptr, this, nullptr);
    }
    QObject::disconnect(m_doc, nullptr, this, nullptr);
}

// ---------------------------------------------------------------------------------------------
// Scenario

sim::Scenario SimulationTab::defaultScenario(const Project& project) {
    const double fs = project.design.fs;
    sim::Scenario s;
    sim::Tone t;
    t.hz = 0.016 * fs;  // 40 Hz at 2500 Hz (O Table I)
    t.amplitude = 1.0;
    s.tones = {t};
    s.sensorNoiseStd = 1e-7;
    s.seconds = 10.0;
    s.settleSeconds = 2.0;
    s.paa.guessHz = {1.2 * t.hz};  // 20 % high, as in docs/simulation.md's Table I runs
    try {
        sim::scaleTonesToBaseline3Sigma(sim::LoopDescription::fromProject(project), s.tones, 2e-4);
    } catch (const std::exception&) {
        // An invalid project or a loop that hides the tone: keep the unit amplitude; the run
        // reports the project's error.
    }
    return s;
}

sim::Scenario SimulationTab::scenario() const {
    if (m_doc->scenario()) {
        return *m_doc->scenario();
    }
    if (!m_defaultFor || !(*m_defaultFor == m_doc->project())) {
        m_default = defaultScenario(m_doc->project());
        m_defaultFor = m_doc->project();
    }
    return m_default;
}

QLineEdit* SimulationTab::addField(QFormLayout* form, const QString& label, const QString& tip,
                                   std::function<QString(const sim::Scenario&)> show,
                                   std::function<QString(sim::Scenario&, const QString&)> apply) {
    auto field = std::make_unique<Field>();
    field->edit = new QLineEdit();
    field->edit->setToolTip(tip);
    field->label = label;
    field->show = std::move(show);
    field->apply = std::move(apply);
    Field* f = field.get();
    connect(f->edit, &QLineEdit::editingFinished, this, [this, f] {
        if (m_updating) {
            return;
        }
        const QString text = f->edit->text().trimmed();
        if (text == f->shown) {
            return;
        }
        sim::Scenario s = scenario();
        const QString err = f->apply(s, text);
        if (!err.isEmpty()) {
            showStatus(f->label + QStringLiteral(": ") + err, true);
            refreshEditor();
            return;
        }
        commit(s, f->label);
    });
    form->addRow(label, f->edit);
    m_fields.push_back(std::move(field));
    return f->edit;
}

namespace {

/// apply() for a double field.
std::function<QString(sim::Scenario&, const QString&)> numeric(
    std::function<void(sim::Scenario&, double)> set) {
    return [set = std::move(set)](sim::Scenario& s, const QString& text) {
        const auto v = parseNumber(text);
        if (!v) {
            return notANumber(text);
        }
        set(s, *v);
        return QString();
    };
}

}  // namespace

QWidget* SimulationTab::buildEditor() {
    auto* content = new QWidget();
    auto* v = new QVBoxLayout(content);
    v->setContentsMargins(2, 2, 2, 2);

    // Disturbance ------------------------------------------------------------------------------
    auto* dist = new QGroupBox(tr("Disturbance (O eq. 8)"));
    auto* dv = new QVBoxLayout(dist);
    m_tones = new QTableWidget(0, 4);
    m_tones->setObjectName(QStringLiteral("tones"));
    m_tones->setHorizontalHeaderLabels(
        {tr("Hz"), tr("Amplitude"), tr("Phase (°)"), tr("Steps / chirps")});
    m_tones->horizontalHeaderItem(0)->setToolTip(tr("Initial frequency of the tone, in (0, fs/2)"));
    m_tones->horizontalHeaderItem(1)->setToolTip(
        tr("Amplitude C in plant-input units (>= 0); see Scale below"));
    m_tones->horizontalHeaderItem(2)->setToolTip(tr("Phase at t = 0, in degrees"));
    m_tones->horizontalHeaderItem(3)->setToolTip(
        tr("Frequency changes: AT:HZ steps to HZ at AT s; AT+DURATION:HZ chirps linearly to HZ "
           "over DURATION s. Separate several with ';', in time order, e.g. 5:53; 7+2:40"));
    m_tones->verticalHeader()->setVisible(false);
    m_tones->horizontalHeader()->setStretchLastSection(true);
    m_tones->setColumnWidth(0, 70);
    m_tones->setColumnWidth(1, 85);
    m_tones->setColumnWidth(2, 65);
    m_tones->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_tones->setMinimumHeight(90);
    m_tones->setMaximumHeight(140);
    connect(m_tones, &QTableWidget::cellChanged, this, &SimulationTab::onToneEdited);
    dv->addWidget(m_tones);

    auto* toneButtons = new QHBoxLayout();
    auto* addTone = new QPushButton(tr("Add tone"));
    addTone->setObjectName(QStringLiteral("addTone"));
    m_removeTone = new QPushButton(tr("Remove tone"));
    m_removeTone->setObjectName(QStringLiteral("removeTone"));
    toneButtons->addWidget(addTone);
    toneButtons->addWidget(m_removeTone);
    toneButtons->addStretch();
    dv->addLayout(toneButtons);
    connect(addTone, &QPushButton::clicked, this, [this] {
        sim::Scenario s = scenario();
        const double fs = m_doc->project().design.fs;
        sim::Tone t =
            s.tones.empty() ? defaultScenario(m_doc->project()).tones.front() : s.tones.back();
        if (!s.tones.empty()) {
            t.hz = roundTo3Digits(std::min(t.hz * 1.3, 0.45 * fs));
        }
        t.phaseRad = 0.0;
        t.events.clear();
        s.tones.push_back(t);
        commit(s, tr("Add tone"));
    });
    connect(m_removeTone, &QPushButton::clicked, this, [this] {
        sim::Scenario s = scenario();
        if (s.tones.empty()) {
            return;
        }
        const int row = m_tones->currentRow();
        const auto i = row >= 0 && row < static_cast<int>(s.tones.size())
                           ? static_cast<std::size_t>(row)
                           : s.tones.size() - 1;
        s.tones.erase(s.tones.begin() + static_cast<std::ptrdiff_t>(i));
        commit(s, tr("Remove tone"));
    });

    auto* scaleRow = new QHBoxLayout();
    m_scaleSigma = new QLineEdit(QStringLiteral("2e-4"));
    m_scaleSigma->setObjectName(QStringLiteral("scaleSigma"));
    m_scaleSigma->setToolTip(
        tr("Scales all amplitudes by one factor so that the noise-free baseline output has this "
           "3 sigma (from |P/(1+PC)| at each tone)"));
    auto* scale = new QPushButton(tr("Scale"));
    scale->setObjectName(QStringLiteral("scaleTones"));
    scale->setToolTip(m_scaleSigma->toolTip());
    scaleRow->addWidget(new QLabel(tr("Baseline 3σ (m)")));
    scaleRow->addWidget(m_scaleSigma, 1);
    scaleRow->addWidget(scale);
    dv->addLayout(scaleRow);
    connect(scale, &QPushButton::clicked, this, [this] {
        const auto v = parseNumber(m_scaleSigma->text());
        if (!v) {
            showStatus(tr("Baseline 3σ: %1").arg(notANumber(m_scaleSigma->text())), true);
            return;
        }
        sim::Scenario s = scenario();
        try {
            sim::scaleTonesToBaseline3Sigma(sim::LoopDescription::fromProject(m_doc->project()),
                                            s.tones, *v);
        } catch (const std::exception& e) {
            showStatus(tr("Baseline 3σ: %1").arg(QString::fromStdString(e.what())), true);
            return;
        }
        commit(s, tr("Scale tones"));
    });

    auto* distForm = new QFormLayout();
    m_injection = new QComboBox();
    m_injection->setObjectName(QStringLiteral("injection"));
    m_injection->addItems({tr("Plant input (O Fig. 1)"), tr("Plant output")});
    connect(m_injection, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (m_updating) {
            return;
        }
        sim::Scenario s = scenario();
        s.injection = i == 1 ? sim::Injection::Output : sim::Injection::Input;
        commit(s, tr("Injection"));
    });
    distForm->addRow(tr("Enters at"), m_injection);
    dv->addLayout(distForm);
    v->addWidget(dist);

    // Noise and length -------------------------------------------------------------------------
    auto* noise = new QGroupBox(tr("Noise and length"));
    auto* nf = new QFormLayout(noise);
    addField(
        nf, tr("Sensor noise σ (m)"), tr("White noise at the measured output (>= 0)"),
        [](const sim::Scenario& s) { return num(s.sensorNoiseStd); },
        numeric([](sim::Scenario& s, double v) { s.sensorNoiseStd = v; }))
        ->setObjectName(QStringLiteral("sensorNoise"));
    addField(
        nf, tr("Input noise σ"), tr("White broadband noise at the plant input (>= 0)"),
        [](const sim::Scenario& s) { return num(s.inputNoiseStd); },
        numeric([](sim::Scenario& s, double v) { s.inputNoiseStd = v; }))
        ->setObjectName(QStringLiteral("inputNoise"));
    addField(
        nf, tr("Length (s)"), tr("Duration of the run after the DOB is switched on"),
        [this](const sim::Scenario& s) {
            return num(s.samples > 0 ? static_cast<double>(s.samples) / m_doc->project().design.fs
                                     : s.seconds);
        },
        numeric([](sim::Scenario& s, double v) {
            s.samples = 0;
            s.seconds = v;
        }))
        ->setObjectName(QStringLiteral("seconds"));
    addField(
        nf, tr("Settling time (s)"),
        tr("Start of the steady-state window of the metrics, in [0, length)"),
        [](const sim::Scenario& s) { return num(s.settleSeconds); },
        numeric([](sim::Scenario& s, double v) { s.settleSeconds = v; }))
        ->setObjectName(QStringLiteral("settle"));
    addField(
        nf, tr("Seed"), tr("Random seed of the noise (an integer in [0, 2^64))"),
        [](const sim::Scenario& s) { return QString::number(s.seed); },
        [](sim::Scenario& s, const QString& text) {
            bool ok = false;
            const qulonglong seed = text.toULongLong(&ok);
            if (!ok) {
                return QObject::tr("\"%1\" is not an integer in [0, 2^64)").arg(text);
            }
            s.seed = seed;
            return QString();
        })
        ->setObjectName(QStringLiteral("seed"));
    v->addWidget(noise);

    // Adaptation -------------------------------------------------------------------------------
    auto* paa = new QGroupBox(tr("Adaptation (O sec. 3)"));
    auto* pf = new QFormLayout(paa);
    m_qInfo = new QLabel();
    m_qInfo->setObjectName(QStringLiteral("qInfo"));
    m_qInfo->setWordWrap(true);
    m_qInfo->setToolTip(
        tr("Q(theta) is rebuilt from the identified frequencies with the design "
           "tab's settings; edit them there"));
    pf->addRow(m_qInfo);
    m_algorithm = new QComboBox();
    m_algorithm->setObjectName(QStringLiteral("algorithm"));
    m_algorithm->addItems(
        {tr("RLS (O eq. 16-24)"), tr("Output error (O eq. 25-36)"), tr("RLS, then output error")});
    connect(m_algorithm, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (m_updating) {
            return;
        }
        sim::Scenario s = scenario();
        s.paa.algorithm = i == 0   ? sim::PaaAlgorithm::Rls
                          : i == 1 ? sim::PaaAlgorithm::OutputError
                                   : sim::PaaAlgorithm::RlsThenOe;
        commit(s, tr("Adaptation algorithm"));
    });
    pf->addRow(tr("PAA"), m_algorithm);
    m_order = new QSpinBox();
    m_order->setObjectName(QStringLiteral("order"));
    m_order->setRange(1, sim::kMaxPaaOrder);
    m_order->setKeyboardTracking(false);
    m_order->setToolTip(tr("Number of frequencies the adaptation identifies (O eq. 37)"));
    connect(m_order, &QSpinBox::valueChanged, this, &SimulationTab::onOrderChanged);
    pf->addRow(tr("Order n"), m_order);
    m_guesses = new QLineEdit();
    m_guesses->setObjectName(QStringLiteral("guesses"));
    m_guesses->setToolTip(
        tr("Initial frequency guesses in Hz, separated by commas; their number is n. Empty: the "
           "design's bands"));
    connect(m_guesses, &QLineEdit::editingFinished, this, &SimulationTab::onGuessesEdited);
    pf->addRow(tr("Initial guesses (Hz)"), m_guesses);
    addField(
        pf, tr("Forgetting λ"), tr("Final forgetting factor lambda, in (0.5, 1]"),
        [](const sim::Scenario& s) { return num(s.paa.lambda); },
        numeric([](sim::Scenario& s, double v) { s.paa.lambda = v; }))
        ->setObjectName(QStringLiteral("lambda"));
    addField(
        pf, tr("Initial λ"),
        tr("lambda(0) of the variable forgetting lambda(k) = r lambda(k-1) + (1 - r) lambda"),
        [](const sim::Scenario& s) { return num(s.paa.lambdaStart); },
        numeric([](sim::Scenario& s, double v) { s.paa.lambdaStart = v; }))
        ->setObjectName(QStringLiteral("lambdaStart"));
    addField(
        pf, tr("F0, RLS"), tr("Initial RLS gain F(0) = f0 R^-1 (normalized units, > 0)"),
        [](const sim::Scenario& s) { return num(s.paa.f0); },
        numeric([](sim::Scenario& s, double v) { s.paa.f0 = v; }))
        ->setObjectName(QStringLiteral("f0"));
    addField(
        pf, tr("F0, output error"), tr("Initial output-error gain F(0) = f0 I (> 0)"),
        [](const sim::Scenario& s) { return num(s.paa.f0Oe); },
        numeric([](sim::Scenario& s, double v) { s.paa.f0Oe = v; }))
        ->setObjectName(QStringLiteral("f0Oe"));
    addField(
        pf, tr("PAA α"),
        tr("alpha of the adaptation's A(theta, alpha z^-1), in (0, 1); Q keeps the design's "
           "alpha"),
        [](const sim::Scenario& s) { return num(s.paa.alpha); },
        numeric([](sim::Scenario& s, double v) { s.paa.alpha = v; }))
        ->setObjectName(QStringLiteral("paaAlpha"));
    v->addWidget(paa);

    // Run --------------------------------------------------------------------------------------
    auto* runBox = new QGroupBox(tr("Run"));
    auto* rv = new QVBoxLayout(runBox);
    auto* buttons = new QHBoxLayout();
    m_runButton = new QPushButton(tr("Run"));
    m_runButton->setObjectName(QStringLiteral("run"));
    m_cancelButton = new QPushButton(tr("Cancel"));
    m_cancelButton->setObjectName(QStringLiteral("cancel"));
    auto* defaults = new QPushButton(tr("Default scenario"));
    defaults->setObjectName(QStringLiteral("defaultScenario"));
    defaults->setToolTip(tr("Forget the edits: the starting scenario of this design"));
    buttons->addWidget(m_runButton);
    buttons->addWidget(m_cancelButton);
    buttons->addStretch();
    buttons->addWidget(defaults);
    rv->addLayout(buttons);
    m_progress = new QProgressBar();
    m_progress->setObjectName(QStringLiteral("progress"));
    m_progress->setRange(0, 1000);
    m_progress->setTextVisible(false);
    rv->addWidget(m_progress);
    m_auto = new QCheckBox(
        tr("Re-run on every change when a run takes < %1 ms").arg(kAutoRunSeconds * 1000.0));
    m_auto->setObjectName(QStringLiteral("autoRun"));
    m_auto->setChecked(true);
    rv->addWidget(m_auto);
    m_status = new QLabel();
    m_status->setObjectName(QStringLiteral("status"));
    m_status->setWordWrap(true);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    rv->addWidget(m_status);
    connect(m_runButton, &QPushButton::clicked, this, &SimulationTab::run);
    connect(m_cancelButton, &QPushButton::clicked, this, &SimulationTab::cancel);
    connect(defaults, &QPushButton::clicked, this,
            [this] { m_doc->setScenario(std::nullopt, tr("Default scenario")); });
    connect(m_auto, &QCheckBox::toggled, this, [this] { inputsChanged(); });
    v->addStretch();

    // The scenario scrolls; Run, Cancel and the progress stay in view.
    auto* scroll = new QScrollArea();
    scroll->setWidget(content);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setMinimumWidth(content->sizeHint().width() + 16);
    auto* left = new QWidget();
    auto* lv = new QVBoxLayout(left);
    lv->setContentsMargins(0, 0, 0, 0);
    lv->addWidget(scroll, 1);
    lv->addWidget(runBox);
    return left;
}

QWidget* SimulationTab::buildResults() {
    auto* w = new QWidget();
    auto* v = new QVBoxLayout(w);
    v->setContentsMargins(2, 2, 2, 2);
    auto* grid = new QGridLayout();

    const QColor base(0x80, 0x80, 0x80), dob(0x1f, 0x6f, 0xd0), est(0xd0, 0x4a, 0x1f);
    m_errorPlot = new PlotView(tr("Position error"), tr("y (m)"), PlotView::FrequencyScale::Linear);
    m_errorPlot->setObjectName(QStringLiteral("errorPlot"));
    m_errorPlot->frequencyAxis()->setTitleText(tr("Time (s)"));
    m_yBase = m_errorPlot->addSeries(tr("without DOB"), base);
    m_y = m_errorPlot->addSeries(tr("with DOB"), dob);

    m_freqPlot = new PlotView(tr("Identified frequencies"), tr("Frequency (Hz)"),
                              PlotView::FrequencyScale::Linear);
    m_freqPlot->setObjectName(QStringLiteral("frequencyPlot"));
    m_freqPlot->frequencyAxis()->setTitleText(tr("Time (s)"));
    for (int i = 0; i < kMaxTrueSeries; ++i) {
        m_true.push_back(m_freqPlot->addSeries(tr("true"), QColor(0x30, 0x30, 0x30), Qt::DashLine));
    }
    const QColor palette[] = {est, dob, QColor(0x2a, 0x9d, 0x3a), QColor(0x8e, 0x44, 0xad)};
    for (int i = 0; i < sim::kMaxPaaOrder; ++i) {
        m_estimated.push_back(m_freqPlot->addSeries(tr("estimated"), palette[i % 4]));
    }
    showOnlyFirstMarker(m_freqPlot->chart(), m_true);
    showOnlyFirstMarker(m_freqPlot->chart(), m_estimated);

    m_spectrumPlot = new PlotView(tr("Spectrum of y, steady state"), tr("PSD (dB re 1 m²/Hz)"),
                                  PlotView::FrequencyScale::Log);
    m_spectrumPlot->setObjectName(QStringLiteral("spectrumPlot"));
    m_psdBefore = m_spectrumPlot->addSeries(tr("without DOB"), base);
    m_psdAfter = m_spectrumPlot->addSeries(tr("with DOB"), dob);

    m_adaptPlot = new PlotView(tr("Adaptation error e(k), O eq. 25"), tr("e (m)"),
                               PlotView::FrequencyScale::Linear);
    m_adaptPlot->setObjectName(QStringLiteral("adaptationPlot"));
    m_adaptPlot->frequencyAxis()->setTitleText(tr("Time (s)"));
    m_adapt = m_adaptPlot->addSeries(tr("e = A(θ)/A(θ, αz⁻¹) w"), est);

    grid->addWidget(m_errorPlot, 0, 0);
    grid->addWidget(m_freqPlot, 0, 1);
    grid->addWidget(m_spectrumPlot, 1, 0);
    grid->addWidget(m_adaptPlot, 1, 1);
    v->addLayout(grid, 1);

    m_stale = new QLabel();
    m_stale->setObjectName(QStringLiteral("stale"));
    m_stale->setWordWrap(true);
    v->addWidget(m_stale);

    m_metrics = new QTableWidget(1, ColumnCount);
    m_metrics->setObjectName(QStringLiteral("metrics"));
    m_metrics->setHorizontalHeaderLabels(
        {tr("Disturbance\n(Hz)"), tr("3σ before\n(m)"), tr("3σ after,\noverall (m)"),
         tr("Reduction,\noverall"), tr("3σ after,\nsteady (m)"), tr("Reduction,\nsteady"),
         tr("Transient\n(s)"), tr("Global atten-\nuation (dB)"), tr("Identified\n(Hz)")});
    m_metrics->horizontalHeaderItem(ColBefore)->setToolTip(
        tr("3 sigma of the baseline error (no DOB) over the whole run (O Tables I, II)"));
    m_metrics->horizontalHeaderItem(ColReductionSteady)
        ->setToolTip(tr("1 - 3σ after / 3σ before, both over the steady-state window"));
    m_metrics->horizontalHeaderItem(ColAttenuation)
        ->setToolTip(tr("20 log10(||y without|| / ||y with||) over the steady-state window"));
    m_metrics->verticalHeader()->setVisible(false);
    m_metrics->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_metrics->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_metrics->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    m_metrics->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_metrics->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    v->addWidget(m_metrics);

    m_warnings = new QLabel();
    m_warnings->setObjectName(QStringLiteral("warnings"));
    m_warnings->setWordWrap(true);
    m_warnings->setTextFormat(Qt::RichText);
    v->addWidget(m_warnings);

    auto* buttons = new QHBoxLayout();
    m_useFrequencies = new QPushButton(tr("Use identified frequencies"));
    m_useFrequencies->setObjectName(QStringLiteral("useFrequencies"));
    m_useFrequencies->setToolTip(
        tr("Set the design's bands to the frequencies identified at the end of the run"));
    m_exportCsv = new QPushButton(tr("Export CSV…"));
    m_exportCsv->setObjectName(QStringLiteral("exportCsv"));
    m_exportPlot = new QPushButton(tr("Save plot…"));
    m_exportPlot->setObjectName(QStringLiteral("exportPlot"));
    auto* menu = new QMenu(m_exportPlot);
    const std::pair<QString, Plot> plots[] = {{tr("Position error"), Plot::PositionError},
                                              {tr("Identified frequencies"), Plot::Frequencies},
                                              {tr("Spectra"), Plot::Spectra},
                                              {tr("Adaptation error"), Plot::AdaptationError}};
    for (const auto& [name, plot] : plots) {
        const Plot p = plot;
        menu->addAction(name, this, [this, p] { choosePlot(p); });
    }
    m_exportPlot->setMenu(menu);
    buttons->addWidget(m_useFrequencies);
    buttons->addStretch();
    buttons->addWidget(m_exportCsv);
    buttons->addWidget(m_exportPlot);
    v->addLayout(buttons);
    connect(m_useFrequencies, &QPushButton::clicked, this,
            &SimulationTab::useIdentifiedFrequencies);
    connect(m_exportCsv, &QPushButton::clicked, this, &SimulationTab::chooseCsv);
    return w;
}

void SimulationTab::refreshEditor() {
    if (m_updating) {
        return;
    }
    m_updating = true;
    const sim::Scenario s = scenario();
    for (const auto& f : m_fields) {
        f->shown = f->show(s);
        if (f->edit->text() != f->shown) {
            f->edit->setText(f->shown);
        }
    }
    refreshTones(s);
    m_injection->setCurrentIndex(s.injection == sim::Injection::Output ? 1 : 0);
    m_algorithm->setCurrentIndex(s.paa.algorithm == sim::PaaAlgorithm::Rls           ? 0
                                 : s.paa.algorithm == sim::PaaAlgorithm::OutputError ? 1
                                                                                     : 2);
    m_order->setValue(std::max(1, effectiveOrder(s, m_doc->project())));
    QStringList guesses;
    for (const double g : s.paa.guessHz) {
        guesses << num(g);
    }
    m_guessesShown = guesses.join(QStringLiteral(", "));
    m_guesses->setText(m_guessesShown);
    QStringList bands;
    for (const double b : m_doc->project().design.bandsHz) {
        bands << num(b);
    }
    m_guesses->setPlaceholderText(tr("design bands: %1").arg(bands.join(QStringLiteral(", "))));
    const DesignSpec& d = m_doc->project().design;
    m_qInfo->setText(tr("Q from the design tab: %1, α = %2, β = %3, g = %4, m = %5, fs = %6 Hz")
                         .arg(d.method == Method::Direct ? tr("direct") : tr("multi-Q"),
                              num(d.alpha), num(d.beta), num(d.g))
                         .arg(d.m)
                         .arg(num(d.fs)));
    m_updating = false;
}

void SimulationTab::refreshTones(const sim::Scenario& s) {
    m_tones->setRowCount(static_cast<int>(s.tones.size()));
    for (std::size_t i = 0; i < s.tones.size(); ++i) {
        const sim::Tone& t = s.tones[i];
        // Six digits fit the columns; the value changes only when the text is edited.
        const QString cells[] = {
            QString::number(t.hz, 'g', 6), QString::number(t.amplitude, 'g', 6),
            QString::number(t.phaseRad * 180.0 / std::numbers::pi, 'g', 6), formatEvents(t.events)};
        for (int c = 0; c < 4; ++c) {
            QTableWidgetItem* item = m_tones->item(static_cast<int>(i), c);
            if (!item) {
                item = new QTableWidgetItem();
                m_tones->setItem(static_cast<int>(i), c, item);
            }
            item->setText(cells[c]);
            item->setData(Qt::UserRole, cells[c]);
            if (c < 3) {
                item->setToolTip(num(c == 0   ? t.hz
                                     : c == 1 ? t.amplitude
                                              : t.phaseRad * 180.0 / std::numbers::pi));
            }
        }
    }
    m_removeTone->setEnabled(!s.tones.empty());
}

void SimulationTab::onToneEdited(int row, int column) {
    if (m_updating) {
        return;
    }
    sim::Scenario s = scenario();
    if (row < 0 || row >= static_cast<int>(s.tones.size())) {
        return;
    }
    sim::Tone& t = s.tones[static_cast<std::size_t>(row)];
    QTableWidgetItem* item = m_tones->item(row, column);
    const QString text = item->text().trimmed();
    if (text == item->data(Qt::UserRole).toString()) {
        return;  // unchanged: the shown (rounded) text must not overwrite the exact value
    }
    const QString names[] = {tr("frequency"), tr("amplitude"), tr("phase"), tr("steps / chirps")};
    const QString label = tr("Tone %1 %2").arg(row + 1).arg(names[column]);
    if (column == 3) {
        QString err;
        const auto events = parseEvents(text, &err);
        if (!events) {
            showStatus(label + QStringLiteral(": ") + err, true);
            refreshEditor();
            return;
        }
        t.events = *events;
    } else {
        const auto v = parseNumber(text);
        if (!v) {
            showStatus(label + QStringLiteral(": ") + notANumber(text), true);
            refreshEditor();
            return;
        }
        if (column == 0) {
            t.hz = *v;
        } else if (column == 1) {
            t.amplitude = *v;
        } else {
            t.phaseRad = *v * std::numbers::pi / 180.0;
        }
    }
    commit(s, label);
}

void SimulationTab::onOrderChanged(int n) {
    if (m_updating) {
        return;
    }
    sim::Scenario s = scenario();
    const double fs = m_doc->project().design.fs;
    std::vector<double> g = s.paa.guessHz.empty() ? m_doc->project().design.bandsHz : s.paa.guessHz;
    while (static_cast<int>(g.size()) < n) {
        g.push_back(roundTo3Digits(g.empty() ? 0.02 * fs : std::min(1.3 * g.back(), 0.45 * fs)));
    }
    g.resize(static_cast<std::size_t>(n));
    s.paa.guessHz = g;
    commit(s, tr("Order n"));
}

void SimulationTab::onGuessesEdited() {
    if (m_updating) {
        return;
    }
    const QString text = m_guesses->text().trimmed();
    if (text == m_guessesShown) {
        return;
    }
    std::vector<double> g;
    for (const QString& part :
         text.split(QRegularExpression(QStringLiteral("[,;\\s]+")), Qt::SkipEmptyParts)) {
        const auto v = parseNumber(part);
        if (!v) {
            showStatus(tr("Initial guesses: %1").arg(notANumber(part)), true);
            refreshEditor();
            return;
        }
        g.push_back(*v);
    }
    sim::Scenario s = scenario();
    s.paa.guessHz = g;
    commit(s, tr("Initial guesses"));
}

void SimulationTab::commit(const sim::Scenario& s, const QString& label) {
    m_committing = true;
    m_lastError.clear();
    // The default scenario (nothing edited) is stored as "none", so presets stay clean.
    const bool isDefault = !m_doc->scenario() && s == scenario();
    const bool ok = isDefault || m_doc->setScenario(s, label);
    m_committing = false;
    if (!ok) {
        showStatus(label + QStringLiteral(": ") + m_lastError, true);
        refreshEditor();
        return;
    }
    if (m_statusIsError) {
        showStatus(QString(), false);
    }
}

void SimulationTab::showStatus(const QString& text, bool error) {
    m_statusIsError = error && !text.isEmpty();
    m_status->setText(text);
    m_status->setStyleSheet(m_statusIsError ? QStringLiteral("color: #c0392b;") : QString());
}

QString SimulationTab::statusText() const {
    return m_status->text();
}

// ---------------------------------------------------------------------------------------------
// Running

double SimulationTab::estimatedRunSeconds() const {
    const sim::Scenario s = scenario();
    const Project& p = m_doc->project();
    const double samples = static_cast<double>(sim::scenarioSamples(s, p.design.fs));
    return samples * std::max(1, effectiveOrder(s, p)) / m_rate;
}

bool SimulationTab::resultIsCurrent() const {
    return m_run && m_run->project == m_doc->project() && m_run->scenario == scenario();
}

bool SimulationTab::isRunning() const {
    return m_runner->isRunning();
}

void SimulationTab::run() {
    m_autoTimer->stop();
    m_progress->setValue(0);
    m_runner->start(m_doc->project(), scenario());
    showStatus(tr("Running…"), false);
    updateState();
}

bool SimulationTab::runAndWait(int timeoutMs) {
    run();
    QEventLoop loop;
    QTimer timeout;
    timeout.setSingleShot(true);
    connect(&timeout, &QTimer::timeout, &loop, &QEventLoop::quit);
    connect(this, &SimulationTab::finished, &loop, &QEventLoop::quit);
    connect(this, &SimulationTab::stopped, &loop, &QEventLoop::quit);
    timeout.start(timeoutMs);
    if (isRunning()) {
        loop.exec();
    }
    if (isRunning()) {
        cancel();
        return false;
    }
    return resultIsCurrent();
}

void SimulationTab::cancel() {
    const bool was = m_runner->isRunning();
    m_runner->cancel();
    if (was) {
        m_progress->setValue(0);
        showStatus(tr("Run cancelled."), false);
        updateState();
        emit stopped();
    }
}

void SimulationTab::inputsChanged() {
    updateState();
    if (!resultIsCurrent() && m_auto->isChecked() && estimatedRunSeconds() < kAutoRunSeconds) {
        m_autoTimer->start();
    }
}

void SimulationTab::onFinished(std::shared_ptr<const SimRun> run) {
    m_run = std::move(run);
    const sim::SimResult& r = m_run->result;
    if (m_run->elapsedSeconds > 0.02) {
        m_rate = static_cast<double>(r.samples) * std::max(1, r.order) / m_run->elapsedSeconds;
    }
    m_progress->setValue(m_progress->maximum());
    showStatus(tr("%1 samples (n = %2) in %3 ms.")
                   .arg(r.samples)
                   .arg(r.order)
                   .arg(std::lround(m_run->elapsedSeconds * 1000.0)),
               false);
    showRun();
    emit finished();
    inputsChanged();  // settings may have changed while it ran
}

void SimulationTab::onFailed(const QString& message) {
    m_progress->setValue(0);
    showStatus(tr("The run failed: %1").arg(message), true);
    updateState();
    emit stopped();
}

void SimulationTab::updateState() {
    const bool running = m_runner->isRunning();
    m_cancelButton->setEnabled(running);
    m_useFrequencies->setEnabled(m_run && !m_run->result.finalEstimatedHz.empty());
    m_exportCsv->setEnabled(m_run != nullptr);
    m_exportPlot->setEnabled(m_run != nullptr);
    QString stale;
    if (!m_run) {
        stale = running ? tr("Running…") : tr("No run yet: press Run.");
    } else if (!resultIsCurrent()) {
        stale = running ? tr("Running with the new settings; the plots show the previous run.")
                        : tr("The plots show a run with earlier settings: press Run.");
    }
    m_stale->setText(stale);
    m_stale->setVisible(!stale.isEmpty());
}

// ---------------------------------------------------------------------------------------------
// Results

void SimulationTab::showRun() {
    replot();
    fillMetrics();
    updateState();
}

void SimulationTab::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (m_designChangedWhileHidden) {
        m_designChangedWhileHidden = false;
        refreshEditor();
    }
    inputsChanged();  // the settings may have changed while the tab was hidden
}

void SimulationTab::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    m_replotTimer->start();  // columns follow the plot width (fitMetrics runs there too)
}

void SimulationTab::replot() {
    QElapsedTimer timer;
    timer.start();
    replotSeries();
    m_lastReplotMs = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    fitMetrics();
}

void SimulationTab::replotSeries() {
    if (!m_run) {
        for (QLineSeries* s : {m_yBase, m_y, m_psdBefore, m_psdAfter, m_adapt}) {
            s->clear();
        }
        for (QLineSeries* s : m_estimated) {
            s->setVisible(false);
        }
        for (QLineSeries* s : m_true) {
            s->setVisible(false);
        }
        return;
    }
    const sim::SimResult& r = m_run->result;
    const double dt = 1.0 / r.fs;
    const double tEnd = static_cast<double>(std::max<std::int64_t>(r.samples - 1, 1)) * dt;
    const auto signal = [&](const std::vector<double>& v, std::size_t offset, std::size_t stride) {
        SampledSignal s;
        s.data = v.data() + offset;
        s.count = stride > 0 && v.size() > offset ? (v.size() - offset + stride - 1) / stride : 0;
        s.stride = stride;
        s.dt = dt;
        return s;
    };

    {  // position error
        const int cols = plotColumns(m_errorPlot);
        m_errorPlot->setFrequencyRange(0.0, tEnd);
        showScaled(m_errorPlot, tr("y"), tr("m"),
                   {{m_yBase, clampList(decimateMinMax(signal(r.yBaseline, 0, 1), cols))},
                    {m_y, clampList(decimateMinMax(signal(r.y, 0, 1), cols))}});
    }
    {  // frequencies
        const int cols = plotColumns(m_freqPlot);
        std::vector<QList<QPointF>> lists;
        const auto n = static_cast<std::size_t>(r.order);
        const auto nt = static_cast<std::size_t>(r.tones);
        for (std::size_t i = 0; i < m_true.size(); ++i) {
            const bool on = i < nt && !r.trueHz.empty();
            lists.push_back(on ? clampList(decimateMinMax(signal(r.trueHz, i, nt), cols))
                               : QList<QPointF>());
            m_true[i]->replace(lists.back());
            m_true[i]->setVisible(on);
        }
        for (std::size_t i = 0; i < m_estimated.size(); ++i) {
            const bool on = i < n && !r.freqHz.empty();
            lists.push_back(on ? clampList(decimateMinMax(signal(r.freqHz, i, n), cols))
                               : QList<QPointF>());
            m_estimated[i]->replace(lists.back());
            m_estimated[i]->setVisible(on);
        }
        showOnlyFirstMarker(m_freqPlot->chart(), m_true);
        showOnlyFirstMarker(m_freqPlot->chart(), m_estimated);
        std::vector<const QList<QPointF>*> ptrs;
        for (const QList<QPointF>& l : lists) {
            ptrs.push_back(&l);
        }
        m_freqPlot->setFrequencyRange(0.0, tEnd);
        const auto [lo, hi] = rangeOf(ptrs);
        m_freqPlot->setValueRange(std::max(0.0, lo), hi);
    }
    {  // spectra (the DC bin cannot go on a log axis)
        std::vector<double> hz, before, after;
        const sim::Spectrum& sb = r.spectrumBefore;
        const sim::Spectrum& sa = r.spectrumAfter;
        const std::size_t count = std::min({sb.hz.size(), sb.psd.size(), sa.psd.size()});
        for (std::size_t i = 0; i < count; ++i) {
            if (sb.hz[i] > 0.0) {
                hz.push_back(sb.hz[i]);
                before.push_back(10.0 * std::log10(std::max(sb.psd[i], 1e-300)));
                after.push_back(10.0 * std::log10(std::max(sa.psd[i], 1e-300)));
            }
        }
        if (!hz.empty()) {
            m_spectrumPlot->setFrequencyRange(hz.front(), hz.back());
        }
        m_spectrumPlot->setData(m_psdBefore, hz, before, -400.0, 400.0);
        m_spectrumPlot->setData(m_psdAfter, hz, after, -400.0, 400.0);
        const QList<QPointF> pb = m_psdBefore->points(), pa = m_psdAfter->points();
        const auto [lo, hi] = rangeOf({&pb, &pa});
        m_spectrumPlot->setValueRange(lo, hi);
    }
    {  // adaptation error
        const int cols = plotColumns(m_adaptPlot);
        m_adaptPlot->setFrequencyRange(0.0, tEnd);
        showScaled(
            m_adaptPlot, tr("e"), tr("m"),
            {{m_adapt, clampList(decimateMinMax(signal(m_run->adaptationError, 0, 1), cols))}});
    }
}

void SimulationTab::fillMetrics() {
    const auto set = [this](int column, const QString& text, std::optional<double> value) {
        auto* item = new QTableWidgetItem(text);
        item->setTextAlignment(Qt::AlignCenter);
        if (value) {
            item->setData(Qt::UserRole, *value);
        }
        m_metrics->setItem(0, column, item);
    };
    if (!m_run) {
        for (int c = 0; c < ColumnCount; ++c) {
            set(c, QStringLiteral("—"), std::nullopt);
        }
        m_warnings->setText(QString());
    } else {
        const sim::SimResult& r = m_run->result;
        QStringList dist;
        for (const sim::Tone& t : m_run->scenario.tones) {
            QString d = num(t.hz);
            for (const sim::FrequencyEvent& e : t.events) {
                d += QStringLiteral(" → ") + num(e.hz);
            }
            dist << d;
        }
        set(ColDisturbance, dist.isEmpty() ? tr("none") : dist.join(QStringLiteral(", ")),
            std::nullopt);
        set(ColBefore, formatSigma(r.sigma3Before), r.sigma3Before);
        set(ColAfterOverall, formatSigma(r.sigma3AfterOverall), r.sigma3AfterOverall);
        set(ColReductionOverall, formatPercent(r.reductionOverall), r.reductionOverall);
        set(ColAfterSteady, formatSigma(r.sigma3AfterSteady), r.sigma3AfterSteady);
        set(ColReductionSteady, formatPercent(r.reductionSteady), r.reductionSteady);
        set(ColTransient, QString::number(r.transientSeconds, 'f', 3), r.transientSeconds);
        set(ColAttenuation, QString::number(r.globalAttenuationDb, 'f', 1), r.globalAttenuationDb);
        set(ColIdentified, formatHzList(r.finalEstimatedHz), std::nullopt);

        QStringList lines;
        if (r.diverged) {
            lines << tr("<b style=\"color:#c0392b\">Diverged</b>: %1 PAA reset(s)%2.")
                         .arg(r.paaDivergences)
                         .arg(r.loopDiverged ? tr("; the loop with the DOB blew up and the DOB "
                                                  "was switched off")
                                             : QString());
        }
        QString info = tr("3σ before in the steady state %1 m; true final frequencies %2 Hz")
                           .arg(formatSigma(r.sigma3BeforeSteady), formatHzList(r.finalTrueHz));
        if (r.switchSample >= 0) {
            info += tr("; RLS → output error at %1 s")
                        .arg(QString::number(static_cast<double>(r.switchSample) / r.fs, 'f', 3));
        }
        info += tr("; %1 projection(s).").arg(r.projections);
        lines << info.toHtmlEscaped();
        if (!m_run->options.recordSeries) {
            lines << tr("Only y was recorded (more than %1 samples): no frequency or adaptation "
                        "plot, and the CSV holds t, y_baseline, y.")
                         .arg(kMaxRecordedSamples)
                         .toHtmlEscaped();
        }
        for (const std::string& w : m_run->warnings) {
            lines << tr("Warning: %1").arg(QString::fromStdString(w).toHtmlEscaped());
        }
        m_warnings->setText(lines.join(QStringLiteral("<br>")));
    }
    fitMetrics();
}

void SimulationTab::fitMetrics() {
    // Columns share the width while their contents fit; below that they keep their contents'
    // width and the table scrolls sideways (nothing is clipped).
    QHeaderView* h = m_metrics->horizontalHeader();
    int need = 0;
    for (int c = 0; c < ColumnCount; ++c) {
        const QTableWidgetItem* item = m_metrics->item(0, c);
        const int cell = item ? m_metrics->fontMetrics().horizontalAdvance(item->text()) + 12 : 0;
        need += std::max(h->sectionSizeHint(c), cell);
    }
    const bool fits = need <= m_metrics->viewport()->width();
    h->setSectionResizeMode(fits ? QHeaderView::Stretch : QHeaderView::ResizeToContents);
    m_metrics->setHorizontalScrollBarPolicy(fits ? Qt::ScrollBarAlwaysOff : Qt::ScrollBarAlwaysOn);
    m_metrics->resizeRowsToContents();
    m_metrics->setFixedHeight(h->sizeHint().height() + m_metrics->rowHeight(0) +
                              2 * m_metrics->frameWidth() +
                              (fits ? 0 : m_metrics->horizontalScrollBar()->sizeHint().height()));
}

bool SimulationTab::useIdentifiedFrequencies() {
    if (!m_run || m_run->result.finalEstimatedHz.empty()) {
        showStatus(tr("Use identified frequencies: no run with identified frequencies yet."), true);
        return false;
    }
    m_committing = true;
    m_lastError.clear();
    const bool ok =
        m_doc->setBands(m_run->result.finalEstimatedHz, tr("Use identified frequencies"));
    m_committing = false;
    if (!ok) {
        showStatus(tr("Use identified frequencies: %1").arg(m_lastError), true);
    }
    return ok;
}

// ---------------------------------------------------------------------------------------------
// Export

bool SimulationTab::exportCsv(const QString& path) {
    if (!m_run) {
        showStatus(tr("Export CSV: no run to export yet."), true);
        return false;
    }
    const sim::SimResult& r = m_run->result;
    const bool full = m_run->options.recordSeries;
    const auto n = static_cast<std::size_t>(full ? r.order : 0);
    const auto nt = static_cast<std::size_t>(full ? r.tones : 0);
    QByteArray header = full ? "t,d,y_baseline,y,u,d_hat,w,e" : "t,y_baseline,y";
    for (std::size_t i = 0; i < n; ++i) {
        header += ",f_est_" + QByteArray::number(static_cast<qulonglong>(i + 1));
    }
    for (std::size_t i = 0; i < nt; ++i) {
        header += ",f_true_" + QByteArray::number(static_cast<qulonglong>(i + 1));
    }
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) {
        showStatus(tr("Export CSV: %1: %2").arg(path, file.errorString()), true);
        return false;
    }
    QByteArray buf = header + '\n';
    buf.reserve(1 << 21);
    const QList<QByteArray> names = header.split(',');
    std::vector<double> row;
    for (std::size_t k = 0; k < r.y.size(); ++k) {
        row.clear();
        row.push_back(static_cast<double>(k) / r.fs);
        if (full) {
            row.insert(row.end(), {r.d[k], r.yBaseline[k], r.y[k], r.u[k], r.dHat[k], r.w[k],
                                   m_run->adaptationError[k]});
        } else {
            row.insert(row.end(), {r.yBaseline[k], r.y[k]});
        }
        for (std::size_t i = 0; i < n; ++i) {
            row.push_back(r.freqHz[k * n + i]);
        }
        for (std::size_t i = 0; i < nt; ++i) {
            row.push_back(r.trueHz[k * nt + i]);
        }
        for (std::size_t c = 0; c < row.size(); ++c) {
            if (!std::isfinite(row[c])) {
                file.cancelWriting();
                showStatus(tr("Export CSV: %1 at t = %2 s is not finite; nothing written.")
                               .arg(QString::fromLatin1(names[static_cast<qsizetype>(c)]))
                               .arg(row[0]),
                           true);
                return false;
            }
            if (c > 0) {
                buf += ',';
            }
            buf += QByteArray::number(row[c], 'g', 15);
        }
        buf += '\n';
        if (buf.size() > (1 << 20)) {
            file.write(buf);
            buf.clear();
        }
    }
    file.write(buf);
    if (!file.commit()) {
        showStatus(tr("Export CSV: %1: %2").arg(path, file.errorString()), true);
        return false;
    }
    showStatus(tr("Wrote %1 rows to %2.").arg(r.y.size()).arg(path), false);
    return true;
}

PlotView* SimulationTab::plotView(Plot plot) const {
    switch (plot) {
        case Plot::PositionError:
            return m_errorPlot;
        case Plot::Frequencies:
            return m_freqPlot;
        case Plot::Spectra:
            return m_spectrumPlot;
        case Plot::AdaptationError:
            return m_adaptPlot;
    }
    return m_errorPlot;
}

bool SimulationTab::exportPlot(Plot plot, const QString& path) {
    PlotView* view = plotView(plot);
    const QString suffix = QFileInfo(path).suffix().toLower();
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    if (suffix == QLatin1String("svg")) {
        QSvgGenerator svg;
        svg.setOutputDevice(&buffer);
        svg.setSize(view->size());
        svg.setViewBox(QRect(QPoint(0, 0), view->size()));
        svg.setTitle(view->chart()->title());
        svg.setDescription(tr("Waterbed simulation plot"));
        QPainter painter;
        if (!painter.begin(&svg)) {
            showStatus(tr("Save plot: could not start the SVG painter."), true);
            return false;
        }
        view->render(&painter);
        painter.end();
    } else if (suffix == QLatin1String("png")) {
        if (!view->grab().save(&buffer, "PNG")) {
            showStatus(tr("Save plot: could not encode the PNG image."), true);
            return false;
        }
    } else {
        showStatus(
            tr("Save plot: \"%1\" has suffix \"%2\": allowed .png or .svg").arg(path, suffix),
            true);
        return false;
    }
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly) || file.write(bytes) != bytes.size() || !file.commit()) {
        showStatus(tr("Save plot: %1: %2").arg(path, file.errorString()), true);
        return false;
    }
    showStatus(tr("Saved %1.").arg(path), false);
    return true;
}

void SimulationTab::chooseCsv() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export time series"), QStringLiteral("simulation.csv"), tr("CSV files (*.csv)"));
    if (!path.isEmpty()) {
        exportCsv(path);
    }
}

void SimulationTab::choosePlot(Plot plot) {
    QString filter;
    QString path =
        QFileDialog::getSaveFileName(this, tr("Save plot"), QStringLiteral("plot.png"),
                                     tr("PNG image (*.png);;SVG image (*.svg)"), &filter);
    if (path.isEmpty()) {
        return;
    }
    if (QFileInfo(path).suffix().isEmpty()) {
        path +=
            filter.contains(QLatin1String("svg")) ? QStringLiteral(".svg") : QStringLiteral(".png");
    }
    exportPlot(plot, path);
}

}  // namespace waterbed::ui
