#include "ui/block_diagram.h"

#include <QEvent>
#include <QFontMetricsF>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QRegularExpression>
#include <QTextBrowser>
#include <QToolButton>
#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include "ui/design_document.h"

namespace waterbed::ui {

namespace {

using Runs = LabelRuns;

QColor blend(const QColor& a, const QColor& b, double t) {
    return QColor::fromRgbF(static_cast<float>(a.redF() * (1 - t) + b.redF() * t),
                            static_cast<float>(a.greenF() * (1 - t) + b.greenF() * t),
                            static_cast<float>(a.blueF() * (1 - t) + b.blueF() * t));
}

void drawArrowHead(QPainter& p, QPointF from, QPointF tip, double len, const QColor& c) {
    const QPointF d = tip - from;
    const double n = std::hypot(d.x(), d.y());
    if (n <= 0) {
        return;
    }
    const QPointF u = d / n;
    const QPointF perp(-u.y(), u.x());
    const QPointF back = tip - u * len;
    QPolygonF tri({tip, back + perp * (len * 0.38), back - perp * (len * 0.38)});
    p.save();
    p.setPen(Qt::NoPen);
    p.setBrush(c);
    p.drawPolygon(tri);
    p.restore();
}

}  // namespace

// ---- widget ----------------------------------------------------------------------------------

BlockDiagram::BlockDiagram(DesignDocument* doc, QWidget* parent)
    : QWidget(parent),
      m_doc(doc),
      m_fig1Button(new QToolButton(this)),
      m_fig7Button(new QToolButton(this)),
      m_info(new QTextBrowser(this)) {
    registerCurveIdConversion();  // a QVariant of a CurveId (QSignalSpy) reads as its name
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    m_fig1Button->setText(tr("Fig. 1: DOB loop"));
    m_fig1Button->setToolTip(tr("Narrow-band disturbance observer (overview paper, Fig. 1)"));
    m_fig7Button->setText(tr("Fig. 7: adaptive DOB"));
    m_fig7Button->setToolTip(
        tr("Adaptive narrow-band DOB with noise reduction and PAA (overview paper, Fig. 7)"));
    for (QToolButton* b : {m_fig1Button, m_fig7Button}) {
        b->setCheckable(true);
        b->setAutoExclusive(true);
        b->installEventFilter(this);
    }
    m_fig1Button->setChecked(true);
    connect(m_fig1Button, &QToolButton::clicked, this, [this] { setFigure(Figure::Fig1); });
    connect(m_fig7Button, &QToolButton::clicked, this, [this] { setFigure(Figure::Fig7); });

    m_info->setReadOnly(true);
    m_info->setOpenLinks(false);
    m_info->setFrameShape(QFrame::StyledPanel);
    m_info->installEventFilter(this);
    m_info->viewport()->installEventFilter(this);

    connect(m_doc, &DesignDocument::changed, this, [this] {
        m_noiseBlock.reset();
        updateInfo();
        update();
    });
    // The loop analysis (margins, robust stability) runs on a worker thread in the window and
    // arrives after changed(): the text follows it too (issue 12 item 4: the robust-margin line
    // kept the value of an earlier design).
    connect(m_doc, &DesignDocument::analysisChanged, this, [this] {
        updateInfo();
        update();
    });
    relayout();
    updateInfo();
}

BlockDiagram::~BlockDiagram() = default;

void BlockDiagram::setFigure(Figure figure) {
    m_fig1Button->setChecked(figure == Figure::Fig1);
    m_fig7Button->setChecked(figure == Figure::Fig7);
    if (figure == m_figure) {
        return;
    }
    m_figure = figure;
    relayout();
    if (!m_selected.isEmpty() && !item(m_selected)) {
        m_selected.clear();
    }
    if (!m_hovered.isEmpty() && !item(m_hovered)) {
        setHovered({});
    }
    updateInfo();
    update();
    emit figureChanged(figure);
}

QStringList BlockDiagram::blockIds() const {
    QStringList ids;
    for (const Item& it : m_items) {
        ids << it.id;
    }
    return ids;
}

const BlockDiagram::Item* BlockDiagram::item(const QString& id) const {
    for (const Item& it : m_items) {
        if (it.id == id) {
            return &it;
        }
    }
    return nullptr;
}

QRectF BlockDiagram::blockRect(const QString& id) const {
    const Item* it = item(id);
    return it ? it->rect : QRectF();
}

QRectF BlockDiagram::labelRect(const QString& id) const {
    const Item* it = item(id);
    return it ? it->labelRect : QRectF();
}

QString BlockDiagram::blockLabel(const QString& id) const {
    const Item* it = item(id);
    return it && !it->junction ? runsPlain(it->label) : QString();
}

CurveId BlockDiagram::curveFor(const QString& blockId) {
    static const std::map<QString, CurveId> curves = {
        {QStringLiteral("Q"), CurveId::Q},
        {QStringLiteral("PAA"), CurveId::Q},
        {QStringLiteral("C"), CurveId::S0},
        {QStringLiteral("P"), CurveId::S0},
        {QStringLiteral("SumR"), CurveId::S0},
        {QStringLiteral("NoiseReduction"), CurveId::S0},
        {QStringLiteral("Delay"), CurveId::OneMinusZmQ},
        {QStringLiteral("SumU"), CurveId::OneMinusZmQ},
        {QStringLiteral("SumDr"), CurveId::OneMinusZmQ},
        {QStringLiteral("SumD"), CurveId::S},
        {QStringLiteral("PnInv"), CurveId::Bound},
    };
    const auto it = curves.find(blockId);
    return it == curves.end() ? CurveId::None : it->second;
}

QString BlockDiagram::infoText() const {
    return m_info->toPlainText();
}

QSize BlockDiagram::sizeHint() const {
    return {900, 480};
}

QSize BlockDiagram::minimumSizeHint() const {
    return {600, 300};
}

// ---- texts -----------------------------------------------------------------------------------

QString BlockDiagram::blockText(const QString& id) const {
    if (!item(id)) {
        return {};
    }
    return blockInfoText(id, *m_doc, m_figure == Figure::Fig7, m_noiseBlock);
}

QString BlockDiagram::blockHtml(const QString& id) const {
    const QStringList lines = blockText(id).split(QLatin1Char('\n'));
    QString html = QStringLiteral("<b>") + toHtml(lines.value(0)) + QStringLiteral("</b>");
    for (qsizetype i = 1; i < lines.size(); ++i) {
        html += QStringLiteral("<br>") + toHtml(lines[i]);
    }
    const QString curve = curveIdFor(id);
    if (!curve.isEmpty()) {
        html +=
            QStringLiteral("<br><i>") + tr("plot curve: %1").arg(curve) + QStringLiteral("</i>");
    }
    return html;
}

void BlockDiagram::updateInfo() {
    const QString id = !m_hovered.isEmpty() ? m_hovered : m_selected;
    if (!id.isEmpty()) {
        m_info->setHtml(blockHtml(id));
        return;
    }
    const QString intro =
        m_figure == Figure::Fig1
            ? tr("<b>Narrow-band disturbance observer</b> (overview paper, Fig. 1). The bold "
                 "line feeds the disturbance back: d_r ~ z<sup>\u2212m</sup>d is filtered by Q "
                 "into d\u0302, which cancels d at the plant input.")
            : tr("<b>Adaptive narrow-band DOB</b> (overview paper, Fig. 7). The noise-reduction "
                 "block turns d<sub>r</sub> into w ~ y<sub>o</sub>; the PAA estimates \u03b8 from "
                 "w and Q(\u03b8) is rebuilt from it.");
    m_info->setHtml(intro + tr(" Hover over or click a block to see its transfer function with "
                               "the current coefficients."));
}

// ---- layout ----------------------------------------------------------------------------------

void BlockDiagram::relayout() {
    const QFontMetricsF fm(font());
    const double lh = fm.height();
    const double margin = std::round(0.4 * lh);
    const QSize bs = m_fig1Button->sizeHint().expandedTo(m_fig7Button->sizeHint());
    m_fig1Button->setGeometry(static_cast<int>(margin), static_cast<int>(margin),
                              m_fig1Button->sizeHint().width(), bs.height());
    m_fig7Button->setGeometry(static_cast<int>(margin) + m_fig1Button->sizeHint().width() + 4,
                              static_cast<int>(margin), m_fig7Button->sizeHint().width(),
                              bs.height());
    const double barBottom = margin + bs.height();
    const double h = height();
    const double panelH =
        std::clamp(4.4 * fm.lineSpacing() + 10.0, 0.2 * h, std::max(0.2 * h, 0.34 * h));
    const QRectF panel(margin, h - margin - panelH, width() - 2 * margin, panelH);
    m_info->setGeometry(panel.toRect());
    m_diagramRect = QRectF(QPointF(margin, barBottom + 0.3 * lh),
                           QPointF(width() - margin, panel.top() - 0.3 * lh));
    // Fonts shrink only when the diagram cannot hold them (a presentation font in a small window).
    for (double scale = 1.0; scale > 0.45; scale *= 0.92) {
        if (layoutAt(scale)) {
            return;
        }
    }
    layoutAt(0.45);
}

// One function for the whole figure (about 220 lines) on purpose: every block, junction and
// wire is placed relative to the ones before it (columns x1 .. xYo, rows y0 .. y2, the block
// height bh), and the final checks need all of them; split, the pieces would pass two dozen
// coordinates to each other.
bool BlockDiagram::layoutAt(double scale) {
    m_items.clear();
    m_wires.clear();
    m_texts.clear();
    m_dots.clear();
    QFont f = font();
    if (scale != 1.0) {
        if (f.pointSizeF() > 0) {
            f.setPointSizeF(f.pointSizeF() * scale);
        } else {
            f.setPixelSize(std::max(5, static_cast<int>(f.pixelSize() * scale)));
        }
    }
    m_labelFont = f;
    const QFontMetricsF fm(f);
    const double lh = fm.height();
    const QRectF D = m_diagramRect;
    const bool fig7 = m_figure == Figure::Fig7;
    const double rj = 0.5 * lh;
    const double padX = 0.6 * lh;
    const double minBlockW = 2.8 * lh;
    bool fits = true;

    // Rows: forward path y0, the z^-m block yMid, the DOB row y1, the adaptation row y2 (Fig. 7),
    // and the outer feedback wire yFb.
    const int k = fig7 ? 3 : 2;
    const double topPad = 2.2 * lh;
    const double bhMax = (D.height() - lh - topPad - k * lh) / (k + 1);
    const double bh = std::min(std::clamp(0.1 * D.height(), 1.9 * lh, 2.5 * lh), bhMax);
    if (bh < 1.3 * lh) {
        fits = false;
    }
    const double y0 = D.top() + topPad + bh / 2;
    const double yFb = D.bottom() - 0.3 * lh;
    const double s = (yFb - bh / 2 - 0.7 * lh - y0) / k;
    const double yMid = y0 + s;
    const double y1 = y0 + 2 * s;
    const double y2 = y0 + 3 * s;

    const Runs rRuns = plainRuns(QStringLiteral("r = 0"));
    const double rLabelW = runsWidth(rRuns, f);
    const double x1 = D.left() + rLabelW + 0.3 * lh + 1.4 * lh + rj;
    const double R = D.right() - x1;
    auto col = [&](double t) { return x1 + t * R; };
    const double xS2 = col(0.25);
    const double xU = col(0.44);
    const double xS3 = col(0.55);
    const double xYi = col(0.82);
    const double xYo = col(0.90);
    const double xEnd = D.right();
    if (xS3 - xU < rj + 1.4 * lh || xYo - xYi < 1.0 * lh) {
        fits = false;
    }

    auto addBlock = [&](const QString& id, const QString& label, QPointF c, double maxW) {
        Item it;
        it.id = id;
        it.label = parseLabel(label);
        const double lw = runsWidth(it.label, f);
        // Blocks grow a little with the widget, within the room their column leaves.
        double w = std::max({minBlockW, lw + 2 * padX, 0.07 * R});
        if (std::max(minBlockW, lw + 2 * padX) > maxW) {
            fits = false;
            w = std::max(maxW, lw + 0.2 * lh);
        } else {
            w = std::min(w, maxW);
        }
        it.rect = QRectF(c.x() - w / 2, c.y() - bh / 2, w, bh);
        it.labelRect = QRectF(c.x() - lw / 2, c.y() - lh / 2, lw, lh);
        m_items.push_back(it);
        return it.rect;
    };
    auto addJunction = [&](const QString& id, QPointF c) {
        Item it;
        it.id = id;
        it.junction = true;
        it.rect = QRectF(c.x() - rj, c.y() - rj, 2 * rj, 2 * rj);
        m_items.push_back(it);
    };
    auto wire = [&](std::vector<QPointF> pts, bool emphasis = false, bool arrow = true) {
        m_wires.push_back({std::move(pts), arrow, emphasis});
    };
    auto text = [&](const QString& label, QPointF anchor, Qt::Alignment align) {
        Text t;
        t.runs = parseLabel(label);
        const double w = runsWidth(t.runs, f);
        double x = anchor.x() - w / 2;
        double y = anchor.y() - lh / 2;
        if (align & Qt::AlignLeft) {
            x = anchor.x();
        } else if (align & Qt::AlignRight) {
            x = anchor.x() - w;
        }
        if (align & Qt::AlignTop) {
            y = anchor.y();
        } else if (align & Qt::AlignBottom) {
            y = anchor.y() - lh;
        }
        t.rect = QRectF(x, y, w, lh);
        m_texts.push_back(t);
    };
    auto sign = [&](const QString& sg, QPointF c) {
        Text t;
        t.runs = plainRuns(sg);
        t.sign = true;
        const double w = runsWidth(t.runs, f);
        t.rect = QRectF(c.x() - w / 2, c.y() - lh / 2, w, lh);
        m_texts.push_back(t);
    };
    const QString minus = QStringLiteral("\u2212");
    const QString plus = QStringLiteral("+");

    // Forward path.
    addJunction(QStringLiteral("SumR"), {x1, y0});
    const QRectF c = addBlock(QStringLiteral("C"), QStringLiteral("C(z^{\u22121})"),
                              {(x1 + xS2) / 2, y0}, xS2 - x1 - 2 * rj - 2.4 * lh);
    addJunction(QStringLiteral("SumU"), {xS2, y0});
    addJunction(QStringLiteral("SumD"), {xS3, y0});
    const QRectF p = addBlock(QStringLiteral("P"), QStringLiteral("P(z^{\u22121})"),
                              {(xS3 + xYi) / 2, y0}, xYi - xS3 - rj - 2.4 * lh);
    // z^-m on the u path, between the tap and the d_r junction.
    const double delayMaxW = 2 * std::min(xU - xS2 - 0.6 * lh, xYi - xU - 0.6 * lh);
    const QRectF delay =
        addBlock(QStringLiteral("Delay"), QStringLiteral("z^{\u2212m}"), {xU, yMid}, delayMaxW);
    // DOB row.
    addJunction(QStringLiteral("SumDr"), {xU, y1});
    const QRectF pn =
        addBlock(QStringLiteral("PnInv"), QStringLiteral("z^{\u2212m} #P^{\u22121}(z^{\u22121})"),
                 {(xU + xYi) / 2, y1}, xYi - xU - rj - 2.4 * lh);
    const double qMaxW = 2 * std::min(xS2 - x1 - 0.8 * lh, xU - rj - 2.6 * lh - xS2);
    const QRectF qr =
        addBlock(QStringLiteral("Q"), QStringLiteral("Q(z^{\u22121})"), {xS2, y1}, qMaxW);
    const double xDr = (qr.right() + xU - rj) / 2;

    wire({{D.left() + rLabelW + 0.3 * lh, y0}, {x1 - rj, y0}});
    wire({{x1 + rj, y0}, {c.left(), y0}});
    wire({{c.right(), y0}, {xS2 - rj, y0}});
    wire({{xS2 + rj, y0}, {xS3 - rj, y0}}, true);
    wire({{xS3 + rj, y0}, {p.left(), y0}}, true);
    wire({{p.right(), y0}, {xYi, y0}}, true, false);
    wire({{xYi, y0}, {xEnd, y0}});
    wire({{xYi, y0}, {xYi, y1}, {pn.right(), y1}}, true);
    wire({{pn.left(), y1}, {xU + rj, y1}}, true);
    wire({{xU, y0}, {xU, delay.top()}});
    wire({{xU, delay.bottom()}, {xU, y1 - rj}});
    wire({{xU - rj, y1}, {qr.right(), y1}}, true);
    wire({{xS2, qr.top()}, {xS2, y0 + rj}}, true);
    wire({{xYo, y0}, {xYo, yFb}, {x1, yFb}, {x1, y0 + rj}});
    wire({{xS3, D.top() + 1.05 * lh}, {xS3, y0 - rj}}, true);
    m_dots = {{xU, y0}, {xYi, y0}, {xYo, y0}};

    text(QStringLiteral("r = 0"), {D.left(), y0}, Qt::AlignLeft | Qt::AlignVCenter);
    text(QStringLiteral("u"), {(xS2 + rj + xU) / 2, y0 - 0.12 * lh}, Qt::AlignBottom);
    text(QStringLiteral("d"), {xS3, D.top()}, Qt::AlignTop);
    text(QStringLiteral("y"), {(xYo + xEnd) / 2, y0 - 0.12 * lh}, Qt::AlignBottom);
    text(QStringLiteral("#d"), {xS2 - 0.3 * lh, (qr.top() + y0 + rj) / 2},
         Qt::AlignRight | Qt::AlignVCenter);
    text(QStringLiteral("d_{r}"), {xDr, y1 - 0.12 * lh}, Qt::AlignBottom);

    sign(plus, {x1 - rj - 0.45 * lh, y0 - rj - 0.25 * lh});
    sign(minus, {x1 - rj - 0.4 * lh, y0 + rj + 0.45 * lh});
    sign(plus, {xS2 - rj - 0.45 * lh, y0 - rj - 0.25 * lh});
    sign(minus, {xS2 + rj + 0.4 * lh, y0 + rj + 0.45 * lh});
    sign(plus, {xS3 - rj - 0.45 * lh, y0 - rj - 0.25 * lh});
    sign(plus, {xS3 + rj + 0.45 * lh, y0 - rj - 0.35 * lh});
    sign(plus, {xU + rj + 0.45 * lh, y1 - rj - 0.25 * lh});
    sign(minus, {xU - rj - 0.4 * lh, y1 - rj - 0.45 * lh});

    if (fig7) {
        const QPointF diagStart(qr.left() - 0.35 * bh, qr.bottom() + 0.35 * bh);
        const QPointF diagEnd(qr.right() + 0.35 * bh, qr.top() - 0.35 * bh);
        const double xPaa = diagStart.x();
        const QRectF paa = addBlock(QStringLiteral("PAA"), QStringLiteral("PAA"), {xPaa, y2}, 1e9);
        if (paa.left() < x1 + 0.6 * lh) {
            fits = false;
        }
        const Runs nrRuns = parseLabel(QStringLiteral("Noise reduction"));
        const double nrW = std::max(minBlockW, runsWidth(nrRuns, f) + 2 * padX);
        const double nrLeft = std::max(xDr - nrW / 2, paa.right() + 2.4 * lh);
        if (nrLeft > xDr - 0.5 * lh || nrLeft + nrW > xYo - 0.8 * lh) {
            fits = false;
        }
        const QRectF nr = addBlock(QStringLiteral("NoiseReduction"),
                                   QStringLiteral("Noise reduction"), {nrLeft + nrW / 2, y2}, 1e9);
        wire({{xDr, y1}, {xDr, nr.top()}});
        wire({{nr.left(), y2}, {paa.right(), y2}});
        m_wires.push_back({{{xPaa, paa.top()}, diagStart, diagEnd}, true, false});
        m_dots.push_back({xDr, y1});
        text(QStringLiteral("w"), {(nr.left() + paa.right()) / 2, y2 - 0.12 * lh}, Qt::AlignBottom);
        text(QStringLiteral("\u03b8"), {xPaa - 0.3 * lh, (paa.top() + diagStart.y()) / 2},
             Qt::AlignRight | Qt::AlignVCenter);
    }

    // Everything must lie inside the diagram area, and no two items may overlap.
    for (const Item& it : m_items) {
        if (!D.contains(it.rect)) {
            fits = false;
        }
    }
    for (std::size_t i = 0; i < m_items.size(); ++i) {
        for (std::size_t j = i + 1; j < m_items.size(); ++j) {
            if (m_items[i].rect.intersects(m_items[j].rect)) {
                fits = false;
            }
        }
    }
    for (const Text& t : m_texts) {
        if (!D.adjusted(-1, -1, 1, 1).contains(t.rect)) {
            fits = false;
        }
        for (const Item& it : m_items) {
            if (t.rect.intersects(it.rect)) {
                fits = false;
            }
        }
    }
    return fits;
}

// ---- painting --------------------------------------------------------------------------------

void BlockDiagram::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QPalette& pal = palette();
    p.fillRect(rect(), pal.color(QPalette::Window));
    const QFontMetricsF fm(m_labelFont);
    const double lh = fm.height();
    const QColor fg = pal.color(QPalette::WindowText);
    const QColor base = pal.color(QPalette::Base);
    const QColor hi = pal.color(QPalette::Highlight);
    const bool dark = pal.color(QPalette::Window).lightness() < 128;
    const QColor accent = dark ? QColor(255, 120, 110) : QColor(196, 32, 32);
    const double lw = std::max(1.0, lh / 12);
    const double arrow = 0.55 * lh;

    auto drawWire = [&](const Wire& w) {
        const QColor col = w.emphasis ? accent : fg;
        QPen pen(col, w.emphasis ? 2.4 * lw : 1.2 * lw);
        pen.setJoinStyle(Qt::MiterJoin);
        pen.setCapStyle(Qt::FlatCap);
        p.setPen(pen);
        p.setBrush(Qt::NoBrush);
        std::vector<QPointF> pts = w.points;
        if (w.arrow && pts.size() >= 2) {
            // Stop the line at the arrow's base so that the thick line does not blunt the tip.
            const QPointF d = pts.back() - pts[pts.size() - 2];
            const double n = std::hypot(d.x(), d.y());
            if (n > arrow) {
                pts.back() -= d / n * (arrow * 0.8);
            }
        }
        p.drawPolyline(pts.data(), static_cast<int>(pts.size()));
        if (w.arrow && w.points.size() >= 2) {
            drawArrowHead(p, w.points[w.points.size() - 2], w.points.back(), arrow, col);
        }
    };
    // The adaptation arrow (last wire in Fig. 7) crosses Q and is drawn over it.
    const bool fig7 = m_figure == Figure::Fig7;
    for (std::size_t i = 0; i < m_wires.size(); ++i) {
        if (!(fig7 && i + 1 == m_wires.size())) {
            drawWire(m_wires[i]);
        }
    }
    p.setPen(Qt::NoPen);
    p.setBrush(fg);
    for (const QPointF& d : m_dots) {
        p.drawEllipse(d, 0.16 * lh, 0.16 * lh);
    }

    for (const Item& it : m_items) {
        const bool hov = it.id == m_hovered;
        const bool sel = it.id == m_selected;
        const QColor fill = hov ? blend(base, hi, 0.35) : sel ? blend(base, hi, 0.18) : base;
        QPen pen(hov || sel ? hi : fg, (hov ? 2.6 : sel ? 2.0 : 1.3) * lw);
        if (sel && !hov) {
            pen.setStyle(Qt::DashLine);
        }
        p.setPen(pen);
        p.setBrush(fill);
        if (it.junction) {
            p.drawEllipse(it.rect);
        } else {
            p.drawRoundedRect(it.rect, 0.3 * lh, 0.3 * lh);
        }
    }
    if (fig7 && !m_wires.empty()) {
        drawWire(m_wires.back());
    }
    paintLabels(p);
    for (const Text& t : m_texts) {
        p.setPen(fg);
        drawRuns(p, t.runs, t.rect, m_labelFont);
    }
    paintCaption(p);
}

void BlockDiagram::paintLabels(QPainter& p) const {
    const QPalette& pal = palette();
    const double lh = QFontMetricsF(m_labelFont).height();
    const QColor base = pal.color(QPalette::Base);
    const QColor text = pal.color(QPalette::Text);
    const QColor hi = pal.color(QPalette::Highlight);
    const bool fig7 = m_figure == Figure::Fig7;
    for (const Item& it : m_items) {
        if (it.junction) {
            continue;
        }
        const bool hov = it.id == m_hovered;
        const bool sel = it.id == m_selected;
        const QColor fill = hov ? blend(base, hi, 0.35) : sel ? blend(base, hi, 0.18) : base;
        if (fig7 && it.id == QLatin1String("Q")) {
            // Keep the label readable where the adaptation arrow crosses it.
            p.setPen(Qt::NoPen);
            p.setBrush(fill);
            p.drawRoundedRect(it.labelRect.adjusted(-0.15 * lh, 0, 0.15 * lh, 0), 0.2 * lh,
                              0.2 * lh);
        }
        p.setPen(text);
        drawRuns(p, it.label, it.rect, m_labelFont);
    }
}

void BlockDiagram::paintCaption(QPainter& p) const {
    const QColor fg = palette().color(QPalette::WindowText);
    // Caption right of the figure buttons, only when it fits whole.
    const QString caption = m_figure == Figure::Fig1
                                ? tr("Overview paper, Fig. 1: narrow-band disturbance observer")
                                : tr("Overview paper, Fig. 7: adaptive narrow-band DOB");
    const QFontMetricsF wfm(font());
    const QRectF bar(m_fig7Button->geometry().right() + wfm.height(), m_fig7Button->y(),
                     width() - m_fig7Button->geometry().right() - 1.4 * wfm.height(),
                     m_fig7Button->height());
    if (wfm.horizontalAdvance(caption) <= bar.width()) {
        p.setFont(font());
        p.setPen(fg);
        p.drawText(bar, Qt::AlignRight | Qt::AlignVCenter, caption);
    }
}

// ---- events ----------------------------------------------------------------------------------

void BlockDiagram::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    relayout();
}

void BlockDiagram::changeEvent(QEvent* event) {
    QWidget::changeEvent(event);
    if (event->type() == QEvent::FontChange) {
        relayout();
        update();
    } else if (event->type() == QEvent::PaletteChange) {
        update();
    }
}

QString BlockDiagram::itemAt(const QPointF& pos) const {
    const double slack = 0.25 * QFontMetricsF(m_labelFont).height();
    for (const Item& it : m_items) {
        if (it.junction) {
            const QPointF d = pos - it.rect.center();
            if (std::hypot(d.x(), d.y()) <= it.rect.width() / 2 + slack) {
                return it.id;
            }
        } else if (it.rect.contains(pos)) {
            return it.id;
        }
    }
    return {};
}

void BlockDiagram::setHovered(const QString& id) {
    if (id == m_hovered) {
        return;
    }
    m_hovered = id;
    setCursor(id.isEmpty() ? Qt::ArrowCursor : Qt::PointingHandCursor);
    updateInfo();
    update();
    emit blockHovered(curveFor(id));
}

void BlockDiagram::mouseMoveEvent(QMouseEvent* event) {
    setHovered(itemAt(event->position()));
    QWidget::mouseMoveEvent(event);
}

void BlockDiagram::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) {
        QWidget::mousePressEvent(event);
        return;
    }
    const QString id = itemAt(event->position());
    m_selected = id;
    setHovered(id);
    updateInfo();
    update();
    emit blockActivated(curveFor(id));
}

void BlockDiagram::leaveEvent(QEvent* event) {
    setHovered({});
    QWidget::leaveEvent(event);
}

bool BlockDiagram::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() == QEvent::Enter) {
        setHovered({});
    }
    return QWidget::eventFilter(watched, event);
}

}  // namespace waterbed::ui
