#include "ui/plot_helper.h"

#include <QApplication>
#include <QAreaSeries>
#include <QBuffer>
#include <QChart>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGraphicsLayout>
#include <QGuiApplication>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QPen>
#include <QResizeEvent>
#include <QScatterSeries>
#include <QSvgGenerator>
#include <QValueAxis>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "io/atomic_file.h"
#include "io/errors.h"
#include "ui/chart_min_size.h"
#include "ui/number_format.h"
#include "ui/plot_svg_clip.h"

namespace waterbed::ui {

PlotView::PlotView(const QString& title, const QString& valueTitle, FrequencyScale scale,
                   QWidget* parent)
    : QChartView(parent), m_scale(scale) {
    auto* chart = new QChart();
    chart->setTitle(title);
    QFont titleFont = chart->titleFont();
    titleFont.setBold(true);
    chart->setTitleFont(titleFont);
    chart->setAnimationOptions(QChart::NoAnimation);
    chart->legend()->setAlignment(Qt::AlignBottom);
    chart->setMargins(QMargins(4, 4, 4, 4));
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    chart->setBackgroundRoundness(0);
    if (scale == FrequencyScale::Log) {
        auto* x = new QLogValueAxis();
        x->setBase(10.0);
        x->setLabelFormat(QStringLiteral("%g"));
        x->setMinorTickCount(8);
        m_x = x;
    } else {
        auto* x = new QValueAxis();
        x->setLabelFormat(QStringLiteral("%g"));
        x->setTickType(QValueAxis::TicksDynamic);
        m_x = x;
    }
    m_x->setTitleText(tr("Frequency (Hz)"));
    chart->addAxis(m_x, Qt::AlignBottom);
    m_y = new QValueAxis();
    m_y->setTitleText(valueTitle);
    m_y->setLabelFormat(QStringLiteral("%g"));
    m_y->setTickType(QValueAxis::TicksDynamic);
    chart->addAxis(m_y, Qt::AlignLeft);
    setChart(chart);  // the view owns the chart
    connect(chart, &QChart::plotAreaChanged, this, [this](const QRectF& area) {
        // Decimation follows the width in pixel columns, simplification the height too.
        const QSize size(static_cast<int>(std::ceil(area.width())),
                         static_cast<int>(std::ceil(area.height())));
        if (size != m_areaSize) {
            m_areaSize = size;
            emit columnsChanged();
        }
    });
    setRenderHint(QPainter::Antialiasing);
    setMouseTracking(true);
    setDragMode(QGraphicsView::NoDrag);
    setRubberBand(QChartView::NoRubberBand);
    setToolTip(
        tr("Wheel: zoom frequency (Shift: values, Ctrl: both) · drag: pan · "
           "double-click: fit · right-click: save image"));
    applyPalette();
}

double PlotView::toKey(double hz) const {
    return m_scale == FrequencyScale::Log ? std::log10(std::max(hz, 1e-300)) : hz;
}

double PlotView::fromKey(double key) const {
    return m_scale == FrequencyScale::Log ? std::pow(10.0, key) : key;
}

void PlotView::applyRanges() {
    m_x->setRange(m_xLo, m_xHi);
}

void PlotView::fit() {
    m_zoomed = false;
    setFrequencyRange(m_autoX.lo, m_autoX.hi);
    setValueRange(m_autoY.lo, m_autoY.hi, Side::Left);
    if (m_y2) {
        setValueRange(m_autoY2.lo, m_autoY2.hi, Side::Right);
    }
    emit columnsChanged();
}

void PlotView::zoom(double factor, QPointF at, Qt::Orientations orientations) {
    const QRectF area = chart()->plotArea();
    if (area.width() < 1 || area.height() < 1 || !(factor > 0) || !std::isfinite(factor)) {
        return;
    }
    const QPointF p = chart()->mapFromScene(mapToScene(at.toPoint()));
    m_zoomed = true;
    if (orientations & Qt::Horizontal) {
        const double fx = std::clamp((p.x() - area.left()) / area.width(), 0.0, 1.0);
        const double k0 = toKey(m_xLo), k1 = toKey(m_xHi);
        const double k = k0 + fx * (k1 - k0);
        double n0 = k - (k - k0) * factor, n1 = k + (k1 - k) * factor;
        // No zooming in below a millionth of the span of the automatic range.
        const double minSpan = 1e-6 * std::max(toKey(m_autoX.hi) - toKey(m_autoX.lo), 1e-12);
        if (n1 - n0 >= minSpan) {
            m_xLo = fromKey(n0);
            m_xHi = fromKey(n1);
            applyRanges();
        }
    }
    if (orientations & Qt::Vertical) {
        const double fy = std::clamp((area.bottom() - p.y()) / area.height(), 0.0, 1.0);
        for (QValueAxis* a : {m_y, m_y2}) {
            if (!a) {
                continue;
            }
            const double v = a->min() + fy * (a->max() - a->min());
            const double lo = v - (v - a->min()) * factor, hi = v + (a->max() - v) * factor;
            if (hi - lo > 1e-9 && std::isfinite(lo) && std::isfinite(hi)) {
                a->setTickInterval(niceStep(hi - lo, 5));
                a->setRange(lo, hi);
            }
        }
    }
    if (m_scale == FrequencyScale::Linear) {
        static_cast<QValueAxis*>(m_x)->setTickInterval(niceStep(m_xHi - m_xLo, 6));
    }
    emit columnsChanged();
}

void PlotView::pan(QPointF delta) {
    const QRectF area = chart()->plotArea();
    if (area.width() < 1 || area.height() < 1) {
        return;
    }
    m_zoomed = true;
    const double dk = -delta.x() / area.width() * (toKey(m_xHi) - toKey(m_xLo));
    m_xLo = fromKey(toKey(m_xLo) + dk);
    m_xHi = fromKey(toKey(m_xHi) + dk);
    applyRanges();
    for (QValueAxis* a : {m_y, m_y2}) {
        if (a) {
            const double dv = delta.y() / area.height() * (a->max() - a->min());
            a->setRange(a->min() + dv, a->max() + dv);
        }
    }
    emit columnsChanged();
}

void PlotView::setHoverFormatter(std::function<QString(QPointF)> text) {
    m_hoverFormatter = std::move(text);
}

QString PlotView::hoverText(QPointF at) const {
    const QRectF area = chart()->plotArea();
    const QPointF p = chart()->mapFromScene(mapToScene(at.toPoint()));
    if (!area.contains(p) || area.width() < 1) {
        return {};
    }
    if (m_hoverFormatter) {
        return m_hoverFormatter(at);
    }
    const double fx = (p.x() - area.left()) / area.width();
    const double hz = fromKey(toKey(m_xLo) + fx * (toKey(m_xHi) - toKey(m_xLo)));
    QStringList lines{tr("f = %1 Hz").arg(readableNumber(hz, 5))};
    for (QAbstractSeries* a : chart()->series()) {
        auto* s = qobject_cast<QLineSeries*>(a);
        if (!s || !s->isVisible() || s->name().isEmpty() || s->count() < 2) {
            continue;
        }
        // The full curve given to setData, not the decimated and simplified points drawn: the
        // readout is the value at that frequency, not at a quarter pixel from it.
        const auto full = m_fullData.constFind(s);
        const QList<QPointF> pts = full != m_fullData.constEnd() ? *full : s->points();
        const auto it = std::lower_bound(pts.begin(), pts.end(), hz,
                                         [](const QPointF& q, double x) { return q.x() < x; });
        if (it == pts.begin() || it == pts.end()) {
            continue;
        }
        const QPointF b = *it, a0 = *(it - 1);
        const double t = b.x() > a0.x() ? (hz - a0.x()) / (b.x() - a0.x()) : 0.0;
        const double y = a0.y() + t * (b.y() - a0.y());
        lines << QStringLiteral("%1: %2").arg(s->name(), readableNumber(y, 5));
    }
    return lines.join(QLatin1Char('\n'));
}

void PlotView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0) {
        event->ignore();
        return;
    }
    Qt::Orientations o = Qt::Horizontal;
    if (event->modifiers() & Qt::ShiftModifier) {
        o = Qt::Vertical;
    }
    if (event->modifiers() & Qt::ControlModifier) {
        o = Qt::Horizontal | Qt::Vertical;
    }
    zoom(std::pow(0.8, steps), event->position(), o);
    event->accept();
}

void PlotView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton) {
        m_panning = true;
        m_lastPan = event->position();
        m_pressAt = event->position();
        setCursor(Qt::ClosedHandCursor);
        event->accept();
        return;
    }
    QChartView::mousePressEvent(event);
}

void PlotView::mouseMoveEvent(QMouseEvent* event) {
    if (m_panning) {
        pan(event->position() - m_lastPan);
        m_lastPan = event->position();
    }
    m_hover = event->position();
    viewport()->update();
    event->accept();
}

void PlotView::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && m_panning) {
        m_panning = false;
        unsetCursor();
        event->accept();
        if ((event->position() - m_pressAt).manhattanLength() <= 3) {
            emit clicked(event->position());
        }
        return;
    }
    QChartView::mouseReleaseEvent(event);
}

void PlotView::mouseDoubleClickEvent(QMouseEvent* event) {
    fit();
    event->accept();
}

void PlotView::leaveEvent(QEvent* event) {
    m_hover = QPointF(-1, -1);
    viewport()->update();
    QChartView::leaveEvent(event);
}

void PlotView::contextMenuEvent(QContextMenuEvent* event) {
    QMenu menu(this);
    menu.addAction(tr("Fit"), this, &PlotView::fit);
    menu.addSeparator();
    const auto save = [this](const QString& filter, const QString& suffix) {
        QString path = QFileDialog::getSaveFileName(
            this, tr("Save plot"), chart()->title() + QLatin1Char('.') + suffix, filter);
        if (path.isEmpty()) {
            return;
        }
        if (QFileInfo(path).suffix().isEmpty()) {
            path += QLatin1Char('.') + suffix;
        }
        QString error;
        if (!saveImage(path, &error)) {
            QMessageBox::warning(this, tr("Save plot"), error);
        }
    };
    menu.addAction(tr("Save image as PNG…"), this,
                   [save] { save(tr("PNG image (*.png)"), QStringLiteral("png")); });
    menu.addAction(tr("Save image as SVG…"), this,
                   [save] { save(tr("SVG image (*.svg)"), QStringLiteral("svg")); });
    menu.addAction(tr("Copy image"), this,
                   [this] { QGuiApplication::clipboard()->setPixmap(grab()); });
    menu.exec(event->globalPos());
}

void PlotView::changeEvent(QEvent* event) {
    if (event->type() == QEvent::PaletteChange || event->type() == QEvent::FontChange) {
        applyPalette();
    }
    QChartView::changeEvent(event);
}

void PlotView::drawForeground(QPainter* painter, const QRectF& rect) {
    QChartView::drawForeground(painter, rect);
    if (m_hover.x() < 0 || m_panning) {
        return;
    }
    const QString text = hoverText(m_hover);
    if (text.isEmpty()) {
        return;
    }
    painter->save();
    const QRectF area = chart()->mapToScene(chart()->plotArea()).boundingRect();
    const QPointF at = mapToScene(m_hover.toPoint());
    QPen cross(palette().color(QPalette::Text));
    cross.setStyle(Qt::DotLine);
    painter->setPen(cross);
    painter->drawLine(QPointF(at.x(), area.top()), QPointF(at.x(), area.bottom()));
    const QFontMetricsF fm(font());
    QRectF box = fm.boundingRect(QRectF(0, 0, 1000, 1000), Qt::AlignLeft, text);
    box.adjust(-4, -3, 4, 3);
    // Top corner of the plot area away from the cursor.
    const bool left = at.x() > area.center().x();
    box.moveTopLeft(
        QPointF(left ? area.left() + 6 : area.right() - box.width() - 6, area.top() + 6));
    QColor bg = palette().color(QPalette::ToolTipBase);
    bg.setAlphaF(0.9f);
    painter->setPen(palette().color(QPalette::Mid));
    painter->setBrush(bg);
    painter->drawRoundedRect(box, 3, 3);
    painter->setPen(palette().color(QPalette::ToolTipText));
    painter->drawText(box.adjusted(4, 3, -4, -3), Qt::AlignLeft | Qt::AlignTop, text);
    painter->restore();
}

bool PlotView::saveImage(const QString& path, QString* error) {
    const QString suffix = QFileInfo(path).suffix().toLower();
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    const QPointF hover = m_hover;
    m_hover = QPointF(-1, -1);  // no crosshair in the file
    bool ok = false;
    if (suffix == QLatin1String("png")) {
        ok = grab().save(&buffer, "PNG");
    } else if (suffix == QLatin1String("svg")) {
        QSvgGenerator svg;
        svg.setOutputDevice(&buffer);
        svg.setSize(size());
        svg.setViewBox(QRect(QPoint(0, 0), size()));
        svg.setTitle(chart()->title());
        svg.setDescription(tr("Waterbed plot"));
        {
            const svg_clip::ClipSeriesToPlotArea clip(chart());
            // The legend without the extra pieces' markers (no event loop turn: the export
            // must not let anything else run in between).
            if (chart()->layout()) {
                chart()->layout()->activate();
            }
            QPainter painter(&svg);
            render(&painter);
            ok = painter.end();
        }
    } else {
        m_hover = hover;
        if (error) {
            *error = tr("%1: unknown image type '%2': use .png or .svg").arg(path, suffix);
        }
        return false;
    }
    m_hover = hover;
    if (!ok) {
        if (error) {
            *error = tr("%1: could not render the image").arg(path);
        }
        return false;
    }
    try {
        io::writeFileAtomically(path, bytes);
    } catch (const io::IoError& e) {
        if (error) {
            *error = QString::fromStdString(e.what());
        }
        return false;
    }
    return true;
}

QColor mixColors(const QColor& from, const QColor& to, double t) {
    const auto mix = [t](float a, float b) { return static_cast<float>(a + t * (b - a)); };
    return QColor::fromRgbF(mix(from.redF(), to.redF()), mix(from.greenF(), to.greenF()),
                            mix(from.blueF(), to.blueF()));
}

void PlotView::applyPalette() {
    const QPalette pal = palette();
    QChart* c = chart();
    c->setBackgroundBrush(pal.color(QPalette::Base));
    c->setPlotAreaBackgroundVisible(false);
    c->setTitleBrush(pal.color(QPalette::Text));
    c->legend()->setLabelColor(pal.color(QPalette::Text));
    // Opaque grid colours, pre-mixed with the background. A translucent pen makes the raster
    // engine blend every line span by span, and Qt 6.4 splits each blend of more than 95 spans
    // (any vertical grid line taller than 95 px) across QThreadPool::globalInstance() and waits
    // for it: about 600 thread hand-offs per frame for the four plots' ~130 vertical lines, half
    // the frame time on a 2-core machine. An opaque pen is a plain fill, with no hand-off
    // (bench-ui at 10 bands: p50 24 -> 11 ms).
    const QColor grid = mixColors(pal.color(QPalette::Base), pal.color(QPalette::Text), 0.15);
    const QColor minor = mixColors(pal.color(QPalette::Base), pal.color(QPalette::Text), 0.06);
    for (QAbstractAxis* a : c->axes()) {
        a->setLabelsColor(pal.color(QPalette::Text));
        a->setTitleBrush(pal.color(QPalette::Text));
        a->setLinePenColor(pal.color(QPalette::Mid));
        a->setGridLineColor(grid);
        a->setMinorGridLineColor(minor);
    }
    for (const Area& a : m_areas) {
        applyAreaBrush(a);
    }
    applyStyle();
}

void PlotView::applyStyle() {
    QChart* c = chart();
    // The application's font, not the inherited one: a window that enlarges its own font for a
    // presentation must not scale the charts twice.
    QFont base = QApplication::font(this);
    if (m_presentation) {
        base.setPointSizeF(base.pointSizeF() * 1.6);
    }
    QFont title = base;
    title.setBold(true);
    c->setTitleFont(title);
    c->legend()->setFont(base);
    for (QAbstractAxis* a : c->axes()) {
        a->setLabelsFont(base);
        a->setTitleFont(base);
    }
    for (QAbstractSeries* s : c->series()) {
        if (auto* l = qobject_cast<QLineSeries*>(s)) {
            QPen pen = l->pen();
            pen.setWidthF(m_presentation ? 2.5 : 1.0);
            l->setPen(pen);
        }
    }
    applyMinimumSize();  // larger fonts need a larger minimum size
}

QSize PlotView::minimumSizeHint() const {
    // Never smaller than what keeps every text of the chart whole (issue 12 item 5).
    return chartMinimumSize(*chart()).expandedTo(QSize(240, 180));
}

void PlotView::applyMinimumSize() {
    // QChartView sets its minimum size to the chart's own on every resize (which lets the chart
    // elide); an explicit minimum overrides minimumSizeHint in every layout, so set ours.
    setMinimumSize(minimumSizeHint());
}

void PlotView::resizeEvent(QResizeEvent* event) {
    QChartView::resizeEvent(event);
    applyMinimumSize();
}

void PlotView::watchName(QAbstractSeries* series) {
    // A longer legend entry needs a wider plot.
    connect(series, &QAbstractSeries::nameChanged, this, &PlotView::applyMinimumSize);
    connect(series, &QAbstractSeries::visibleChanged, this, &PlotView::applyMinimumSize);
}

void PlotView::applyAreaBrush(const Area& a) {
    // Translucent, so the grid shows through; while drafting, the same colour pre-mixed with the
    // background: a translucent fill is blended span by span and split across the thread pool
    // (see applyPalette), about 1 ms per frame in bench-ui.
    QColor c = a.fill;
    if (m_draft) {
        c = mixColors(palette().color(QPalette::Base), a.fill, a.opacity);
    } else {
        c.setAlphaF(static_cast<float>(a.opacity));
    }
    a.series->setBrush(c);
}

void PlotView::trackArea(QAreaSeries* area, const QColor& fill) {
    QColor opaque = fill;
    opaque.setAlpha(255);
    m_areas.append({area, opaque, fill.alphaF()});
    applyAreaBrush(m_areas.constLast());
}

void PlotView::setDraft(bool on) {
    if (on != m_draft) {
        m_draft = on;
        setRenderHint(QPainter::Antialiasing, !on);
        for (const Area& a : m_areas) {
            applyAreaBrush(a);
        }
        if (!on) {
            viewport()->update();  // the final frame in full quality
        }
    }
}

void PlotView::setPresentation(bool on) {
    if (m_presentation != on) {
        m_presentation = on;
        applyStyle();
    }
}

QValueAxis* PlotView::addRightAxis(const QString& title) {
    if (!m_y2) {
        m_y2 = new QValueAxis();
        m_y2->setTitleText(title);
        m_y2->setLabelFormat(QStringLiteral("%g"));
        m_y2->setGridLineVisible(false);
        m_y2->setTickType(QValueAxis::TicksDynamic);
        chart()->addAxis(m_y2, Qt::AlignRight);
        applyPalette();
    }
    return m_y2;
}

QValueAxis* PlotView::valueAxis(Side side) const {
    return side == Side::Right ? m_y2 : m_y;
}

QLineSeries* PlotView::addSeries(const QString& name, const QColor& color, Qt::PenStyle style,
                                 Side side) {
    auto* s = new QLineSeries();
    s->setName(name);
    QPen pen(color);
    // Width 1: the raster engine draws a pen no wider than one device pixel with its fast
    // cosmetic stroker (dashes included); wider pens go through QStroker and cost about 8 ms per
    // frame for the design window's ~10 curves (bench-ui). Not a cosmetic pen: its width is in
    // logical pixels, so on a high-DPI screen the curves are as wide as the grid lines, not half.
    pen.setWidthF(m_presentation ? 2.5 : 1.0);
    pen.setCosmetic(false);
    pen.setStyle(style);
    s->setPen(pen);
    chart()->addSeries(s);  // the chart owns the series
    watchName(s);
    s->attachAxis(m_x);
    s->attachAxis(side == Side::Right && m_y2 ? m_y2 : m_y);
    return s;
}

QAreaSeries* PlotView::addArea(const QString& name, const QColor& fill) {
    auto* area = new QAreaSeries();
    // The boundary series belong to the area; it does not take ownership itself.
    area->setUpperSeries(new QLineSeries(area));
    area->setLowerSeries(new QLineSeries(area));
    area->setName(name);
    area->setPen(Qt::NoPen);
    m_areas.append({area, fill});
    applyAreaBrush(m_areas.constLast());
    chart()->addSeries(area);
    watchName(area);
    area->attachAxis(m_x);
    area->attachAxis(m_y);
    return area;
}

void PlotView::setAreaToBase(QAreaSeries* area, const QList<QPointF>& points, double base,
                             bool above) {
    QList<QPointF> edge = points;
    for (QPointF& p : edge) {
        p.setY(above ? std::max(p.y(), base) : std::min(p.y(), base));
    }
    QList<QPointF> line;
    if (!points.isEmpty()) {
        line = {QPointF(points.constFirst().x(), base), QPointF(points.constLast().x(), base)};
    }
    // The area is the polygon of one boundary followed by the other reversed.
    (above ? area->upperSeries() : area->lowerSeries())->replace(edge);
    (above ? area->lowerSeries() : area->upperSeries())->replace(line);
}

void PlotView::setFrequencyRange(double loHz, double hiHz) {
    if (m_scale == FrequencyScale::Log) {
        loHz = std::max(loHz, 1e-12);
        // An exact power of ten as the minimum loses its tick label (Qt Charts 6.4).
        const double e = std::log10(loHz);
        if (std::abs(e - std::round(e)) < 1e-9) {
            loHz *= 0.999;
        }
        hiHz = std::max(hiHz, loHz * 10.0);
    } else {
        hiHz = std::max(hiHz, loHz + 1e-9);
        if (!m_zoomed) {
            auto* x = static_cast<QValueAxis*>(m_x);
            x->setTickAnchor(0.0);
            x->setTickInterval(niceStep(hiHz - loHz, 6));
        }
    }
    m_autoX = {loHz, hiHz};
    applyMinimumSize();  // a log axis labels every decade in the range
    if (!m_zoomed && (m_xLo != loHz || m_xHi != hiHz)) {
        m_xLo = loHz;
        m_xHi = hiHz;
        m_x->setRange(loHz, hiHz);
    }
}

void PlotView::setValueRange(double lo, double hi, Side side) {
    (side == Side::Right ? m_autoY2 : m_autoY) = {lo, hi};
    QValueAxis* a = valueAxis(side);
    if (a && !m_zoomed && (a->min() != lo || a->max() != hi)) {
        a->setTickAnchor(0.0);
        a->setTickInterval(niceStep(hi - lo, 5));
        a->setRange(lo, hi);
    }
}

QList<QPointF> PlotView::setData(QLineSeries* series, const std::vector<double>& x,
                                 const std::vector<double>& y, double lo, double hi) {
    // Before the first layout the plot area is empty: assume a wide plot.
    const int columns = this->columns() > 1 ? std::max(this->columns(), 100) : 2000;
    const QList<QPointF> full = clampedPoints(x, y, lo, hi);
    m_fullData.insert(series, full);
    QList<QPointF> pts =
        decimateColumns(full, m_xLo, m_xHi, columns, m_scale == FrequencyScale::Log);
    // A quarter of a device pixel is below what antialiasing shows; smooth stretches of a response
    // shrink to a few points, which Qt Charts turns into a path and strokes again for its hit-test
    // shape on every replace (bench-ui).
    const bool right = m_y2 && series->attachedAxes().contains(m_y2);
    if (const std::optional<PixelMap> map = pixelMap(right ? m_y2 : m_y)) {
        pts = simplifyCurve(pts, *map, 0.25 / std::max(1.0, devicePixelRatioF()));
    }
    series->replace(pts);
    return pts;
}

std::optional<PixelMap> PlotView::pixelMap(const QValueAxis* axis) const {
    const QRectF area = chart()->plotArea();
    const double kSpan = toKey(m_xHi) - toKey(m_xLo);
    const double ySpan = axis ? axis->max() - axis->min() : 0.0;
    if (area.width() < 2 || area.height() < 2 || !(kSpan > 0) || !(ySpan > 0)) {
        return std::nullopt;
    }
    PixelMap map;
    map.logKey = m_scale == FrequencyScale::Log;
    map.xLo = toKey(m_xLo);
    map.sx = area.width() / kSpan;
    map.yLo = axis->min();
    map.sy = area.height() / ySpan;
    return map;
}

}  // namespace waterbed::ui
