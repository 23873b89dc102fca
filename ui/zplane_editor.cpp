#include "ui/zplane_editor.h"

#include <QContextMenuEvent>
#include <QHelpEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "core/design.h"
#include "ui/design_document.h"

namespace waterbed::ui {

namespace {

using cplx = std::complex<double>;

constexpr double kPi = std::numbers::pi;
constexpr double kExtent = 1.3;    // half-width of the visible square, in units of z
constexpr double kHitPx = 9.0;     // pick radius of markers
constexpr double kSnapPx = 6.0;    // a dragged pair closer than this to the real axis becomes real
constexpr double kBreakPx = 18.0;  // a dragged real zero farther than this becomes a pair
constexpr double kMarkerPx = 5.0;  // half size of markers

/// Colours derived from the palette, so the plot reads in light and dark themes; the accents are
/// lightened on dark backgrounds.
struct Colours {
    QColor base, text, muted, grid, axis, circle, pole, zero, band, fixed, highlight;
};

QColor mix(const QColor& a, const QColor& b, double t) {
    return QColor::fromRgbF(static_cast<float>(a.redF() + (b.redF() - a.redF()) * t),
                            static_cast<float>(a.greenF() + (b.greenF() - a.greenF()) * t),
                            static_cast<float>(a.blueF() + (b.blueF() - a.blueF()) * t));
}

Colours coloursFor(const QPalette& pal) {
    Colours c;
    c.base = pal.color(QPalette::Base);
    c.text = pal.color(QPalette::Text);
    const bool dark = c.base.lightnessF() < 0.5;
    c.muted = mix(c.base, c.text, 0.65);
    c.grid = mix(c.base, c.text, 0.10);
    c.axis = mix(c.base, c.text, 0.35);
    c.circle = mix(c.base, c.text, 0.80);
    c.pole = dark ? QColor(0xff, 0x6e, 0x6e) : QColor(0xc6, 0x28, 0x28);
    c.zero = dark ? QColor(0x6c, 0xb8, 0xff) : QColor(0x15, 0x5f, 0xc0);
    c.band = dark ? QColor(0x4c, 0xd0, 0x8a) : QColor(0x1b, 0x8a, 0x4a);
    c.fixed = dark ? QColor(0xff, 0xb7, 0x4d) : QColor(0xd9, 0x65, 0x00);
    c.highlight = pal.color(QPalette::Highlight);
    return c;
}

QColor faded(QColor c) {
    c.setAlphaF(0.40f);
    return c;
}

QFont smallFont(const QWidget* w) {
    QFont f = w->font();
    if (f.pointSizeF() > 0) {
        f.setPointSizeF(f.pointSizeF() * 0.9);
    }
    return f;
}

/// Rounds to a multiple of `step` (a power of ten), exactly as the decimal would read.
double roundToStep(double v, double step) {
    const int e = static_cast<int>(std::lround(std::log10(step)));
    if (e < 0) {
        const double p = std::pow(10.0, -e);
        return std::round(v * p) / p;
    }
    return std::round(v / step) * step;
}

double powerOfTenBelow(double x) {
    return std::pow(10.0, std::floor(std::log10(x)));
}

/// Finite z-plane roots of the section c0 + c1 z^-1 + c2 z^-2, i.e. of c0 z^2 + c1 z + c2.
/// Roots at z = 0 are counted in `origin` instead of listed; a vanishing c0 puts a root at
/// infinity, which has no place in the plot. The quadratic uses the cancellation-free form
/// q = -(c1 + sign(c1) sqrt(disc)) / 2, roots q / c0 and c2 / q.
void sectionRoots(double c0, double c1, double c2, std::vector<cplx>& out, int& origin) {
    if (c0 == 0.0 && c1 == 0.0) {
        return;  // constant (or zero) section: no finite root
    }
    if (c2 == 0.0) {
        ++origin;  // z (c0 z + c1)
        if (c0 != 0.0) {
            if (c1 == 0.0) {
                ++origin;
            } else {
                out.emplace_back(-c1 / c0, 0.0);
            }
        }
        return;
    }
    if (c0 == 0.0) {
        out.emplace_back(-c2 / c1, 0.0);
        return;
    }
    const double disc = c1 * c1 - 4.0 * c0 * c2;
    if (disc < 0.0) {
        const cplx r(-c1 / (2.0 * c0), std::sqrt(-disc) / (2.0 * std::abs(c0)));
        out.push_back(r);
        out.push_back(std::conj(r));
        return;
    }
    const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
    out.emplace_back(q / c0, 0.0);
    out.emplace_back(c2 / q, 0.0);
}

void drawCross(QPainter& p, QPointF c, double s) {
    p.drawLine(QPointF(c.x() - s, c.y() - s), QPointF(c.x() + s, c.y() + s));
    p.drawLine(QPointF(c.x() - s, c.y() + s), QPointF(c.x() + s, c.y() - s));
}

void drawDiamond(QPainter& p, QPointF c, double s) {
    const QPointF pts[4] = {
        {c.x(), c.y() - s}, {c.x() + s, c.y()}, {c.x(), c.y() + s}, {c.x() - s, c.y()}};
    p.drawPolygon(pts, 4);
}

/// Legend entries: symbol kind and text.
enum class Symbol { Pole, Zero, Band, Fixed };
struct LegendItem {
    Symbol symbol;
    QString text;
};

std::vector<LegendItem> legendItems() {
    return {{Symbol::Pole, QObject::tr("pole of Q")},
            {Symbol::Zero, QObject::tr("zero of Q")},
            {Symbol::Band, QObject::tr("band")},
            {Symbol::Fixed, QObject::tr("fixed zero B0")}};
}

constexpr double kItemGap = 14.0;

/// Room for the symbol(s) before the text (the fixed zeros show a square and a diamond).
double symbolWidth(Symbol s) {
    return s == Symbol::Fixed ? 36.0 : 22.0;
}

/// Flows the legend into rows of `width`; returns the top-left of every item relative to the
/// legend's origin and the number of rows.
int legendLayout(double width, const QFontMetricsF& fm, std::vector<QPointF>* pos) {
    const double line = fm.height() + 2.0;
    double x = 0.0;
    int row = 0;
    for (const LegendItem& item : legendItems()) {
        const double w = symbolWidth(item.symbol) + fm.horizontalAdvance(item.text);
        if (x > 0.0 && x + w > width) {
            x = 0.0;
            ++row;
        }
        if (pos) {
            pos->emplace_back(x, row * line);
        }
        x += w + kItemGap;
    }
    return row + 1;
}

QString num(double v, int precision) {
    return QString::number(v, 'g', precision);
}

QString complexText(cplx z, int precision) {
    const double im = z.imag();
    if (im == 0.0) {
        return num(z.real(), precision);
    }
    return QStringLiteral("%1 %2 %3j")
        .arg(num(z.real(), precision), im < 0 ? QStringLiteral("-") : QStringLiteral("+"),
             num(std::abs(im), precision));
}

}  // namespace

ZPlaneEditor::ZPlaneEditor(DesignDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    connect(doc, &DesignDocument::changed, this, &ZPlaneEditor::onDocumentChanged);
    onDocumentChanged();
    updateLayout();
}

QPointF ZPlaneEditor::toWidget(std::complex<double> z) const {
    return {m_centre.x() + z.real() * m_scale, m_centre.y() - z.imag() * m_scale};
}

std::complex<double> ZPlaneEditor::toZ(QPointF p) const {
    return {(p.x() - m_centre.x()) / m_scale, (m_centre.y() - p.y()) / m_scale};
}

void ZPlaneEditor::onDocumentChanged() {
    m_poles.clear();
    m_zeros.clear();
    int zerosAtOrigin = 0;
    int polesAtOrigin = 0;
    const Sos& q = m_doc->built().loop.q.qSos();
    for (const Biquad& s : q.sections()) {
        if (q.gain() != 0.0) {
            sectionRoots(s.b0, s.b1, s.b2, m_zeros, zerosAtOrigin);
        }
        sectionRoots(s.a0, s.a1, s.a2, m_poles, polesAtOrigin);
    }
    // Zeros and poles at the origin cancel; what is left is drawn once with its order.
    m_originOrder = zerosAtOrigin - polesAtOrigin;
    if (m_originOrder > 0) {
        m_zeros.emplace_back(0.0, 0.0);
    } else if (m_originOrder < 0) {
        m_poles.emplace_back(0.0, 0.0);
    }
    const DesignSpec& d = m_doc->project().design;
    if (d.fs != m_backgroundFs) {
        m_backgroundValid = false;
    }
    if (m_selBand >= static_cast<int>(d.bandsHz.size())) {
        m_selBand = -1;
    }
    if (m_selZero >= static_cast<int>(d.fixedZeros.size())) {
        m_selZero = -1;
    }
    if (m_drag.kind == Hit::Kind::Band && m_drag.index >= static_cast<int>(d.bandsHz.size())) {
        m_drag = {};
    }
    if (m_drag.kind == Hit::Kind::FixedZero &&
        m_drag.index >= static_cast<int>(d.fixedZeros.size())) {
        m_drag = {};
    }
    if (m_mouseInside && m_drag.kind == Hit::Kind::None) {
        m_hover = hitTest(m_mouse);
    }
    update();
}

void ZPlaneEditor::updateLayout() {
    const QFontMetricsF fm(smallFont(this));
    const double line = fm.height() + 2.0;
    m_topStrip = 2.0 * line + 6.0;
    const double w = width();
    const int rows = legendLayout(std::max(50.0, w - 12.0), fm, nullptr);
    const double legendH = rows * line + 6.0;
    const QRectF avail(0.0, m_topStrip, w, std::max(10.0, height() - m_topStrip - legendH));
    const double side = std::max(10.0, std::min(avail.width(), avail.height()));
    m_square = QRectF(avail.center().x() - side / 2, avail.center().y() - side / 2, side, side);
    m_centre = m_square.center();
    m_scale = side / (2.0 * kExtent);
    m_legendRect = QRectF(6.0, height() - legendH + 3.0, std::max(50.0, w - 12.0), rows * line);
    m_backgroundValid = false;
}

void ZPlaneEditor::resizeEvent(QResizeEvent* e) {
    QWidget::resizeEvent(e);
    updateLayout();
}

void ZPlaneEditor::changeEvent(QEvent* e) {
    QWidget::changeEvent(e);
    if (e->type() == QEvent::PaletteChange || e->type() == QEvent::FontChange ||
        e->type() == QEvent::StyleChange) {
        updateLayout();
        update();
    }
}

void ZPlaneEditor::rebuildBackground() {
    const qreal dpr = devicePixelRatioF();
    m_background = QPixmap(size() * dpr);
    m_background.setDevicePixelRatio(dpr);
    const Colours c = coloursFor(palette());
    m_background.fill(c.base);
    QPainter p(&m_background);
    p.setRenderHint(QPainter::Antialiasing);
    const QFont font = smallFont(this);
    p.setFont(font);
    const QFontMetricsF fm(font);

    // Light grid: lines every 0.5 and the circle |z| = 0.5, clipped to the square.
    p.save();
    p.setClipRect(m_square);
    p.setPen(QPen(c.grid, 1.0));
    for (int k = -2; k <= 2; ++k) {
        if (k == 0) {
            continue;
        }
        const QPointF a = toWidget({0.5 * k, 0.0});
        const QPointF b = toWidget({0.0, 0.5 * k});
        p.drawLine(QPointF(a.x(), m_square.top()), QPointF(a.x(), m_square.bottom()));
        p.drawLine(QPointF(m_square.left(), b.y()), QPointF(m_square.right(), b.y()));
    }
    p.drawEllipse(m_centre, 0.5 * m_scale, 0.5 * m_scale);
    p.setPen(QPen(c.axis, 1.0));
    p.drawLine(QPointF(m_square.left(), m_centre.y()), QPointF(m_square.right(), m_centre.y()));
    p.drawLine(QPointF(m_centre.x(), m_square.top()), QPointF(m_centre.x(), m_square.bottom()));
    p.restore();

    p.setPen(QPen(c.circle, 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(m_centre, m_scale, m_scale);

    // Axis names and the real-axis values +-1 (below the axis, outside the circle).
    p.setPen(c.muted);
    const double pad = 3.0;
    if (m_square.width() >= 300.0) {  // smaller, they would crowd the markers near z = 1
        p.drawText(QRectF(m_square.right() - 40.0, m_centre.y() + pad, 40.0 - pad, fm.height()),
                   Qt::AlignRight | Qt::AlignTop, tr("Re"));
        p.drawText(QRectF(m_centre.x() - 40.0 - pad, m_square.top(), 40.0, fm.height()),
                   Qt::AlignRight | Qt::AlignTop, tr("Im"));
    }
    const QPointF one = toWidget({1.0, 0.0});
    const QPointF minusOne = toWidget({-1.0, 0.0});
    p.drawText(QRectF(one.x() + pad, one.y() + pad, 30.0, fm.height()), Qt::AlignLeft, "1");
    p.drawText(QRectF(minusOne.x() - 30.0 - pad, minusOne.y() + pad, 30.0, fm.height()),
               Qt::AlignRight, QStringLiteral("\u22121"));

    // Frequencies around the upper half of the circle: angle 2 pi f / fs.
    const double fs = m_doc->project().design.fs;
    for (int k = 0; k <= 4; ++k) {
        const double theta = kPi * k / 4.0;
        const QPointF tick0 = toWidget(std::polar(1.0, theta));
        const QPointF tick1 = toWidget(std::polar(1.0 + 5.0 / m_scale, theta));
        p.setPen(QPen(c.circle, 1.0));
        p.drawLine(tick0, tick1);
        const QString text = tr("%1 Hz").arg(num(fs * k / 8.0, 6));
        const double tw = fm.horizontalAdvance(text);
        const QPointF a = toWidget(std::polar(1.0 + 8.0 / m_scale, theta));
        const double cx = std::cos(theta);
        double x = cx > 0.3 ? a.x() : (cx < -0.3 ? a.x() - tw : a.x() - tw / 2.0);
        double y = a.y() - fm.height();
        if (k == 0 || k == 4) {
            y = m_centre.y() - fm.height() - 1.0;  // just above the real axis
        }
        x = std::clamp(x, 1.0, std::max(1.0, width() - tw - 1.0));
        p.setPen(c.muted);
        p.drawText(QRectF(x, y, tw + 1.0, fm.height()), Qt::AlignLeft | Qt::AlignVCenter, text);
    }

    // Legend.
    std::vector<QPointF> pos;
    legendLayout(m_legendRect.width(), fm, &pos);
    const std::vector<LegendItem> items = legendItems();
    for (std::size_t i = 0; i < items.size(); ++i) {
        const QPointF o = m_legendRect.topLeft() + pos[i];
        const QPointF sym(o.x() + 8.0, o.y() + fm.height() / 2.0 + 1.0);
        switch (items[i].symbol) {
            case Symbol::Pole:
                p.setPen(QPen(c.pole, 1.6));
                drawCross(p, sym, kMarkerPx - 1.0);
                break;
            case Symbol::Zero:
                p.setPen(QPen(c.zero, 1.6));
                p.setBrush(Qt::NoBrush);
                p.drawEllipse(sym, kMarkerPx - 0.5, kMarkerPx - 0.5);
                break;
            case Symbol::Band:
                p.setPen(QPen(c.band.darker(130), 1.0));
                p.setBrush(c.band);
                p.drawEllipse(sym, kMarkerPx, kMarkerPx);
                break;
            case Symbol::Fixed:
                p.setPen(QPen(c.fixed.darker(130), 1.0));
                p.setBrush(c.fixed);
                p.drawRect(QRectF(sym.x() - 4.0, sym.y() - 4.0, 8.0, 8.0));
                drawDiamond(p, QPointF(sym.x() + 11.0, sym.y()), 5.0);
                break;
        }
        p.setPen(c.text);
        p.drawText(QRectF(o.x() + symbolWidth(items[i].symbol), o.y(), m_legendRect.width(),
                          fm.height() + 2.0),
                   Qt::AlignLeft | Qt::AlignVCenter, items[i].text);
    }
    p.end();
    m_backgroundValid = true;
    m_backgroundFs = fs;
}

void ZPlaneEditor::paintEvent(QPaintEvent*) {
    if (!m_backgroundValid || m_background.devicePixelRatio() != devicePixelRatioF() ||
        m_background.deviceIndependentSize() != QSizeF(size())) {
        rebuildBackground();
    }
    QPainter p(this);
    p.drawPixmap(0, 0, m_background);
    p.setRenderHint(QPainter::Antialiasing);
    const Colours c = coloursFor(palette());
    const DesignSpec& d = m_doc->project().design;
    const double s = kMarkerPx;

    // Points outside the visible square are drawn at its border as a triangle pointing outwards.
    const double lim = kExtent * 0.96;
    auto visible = [&](cplx z, bool& outside) {
        const double m = std::max(std::abs(z.real()), std::abs(z.imag()));
        outside = m > lim;
        return outside ? z * (lim / m) : z;
    };
    auto drawOutside = [&](cplx z) {
        const QPointF q = toWidget(z);
        const double a = std::arg(z);
        const QPointF dir(std::cos(a), -std::sin(a));
        const QPointF nrm(-dir.y(), dir.x());
        const QPointF tip = q + dir * 5.0;
        const QPointF pts[3] = {tip, q - dir * 3.0 + nrm * 4.0, q - dir * 3.0 - nrm * 4.0};
        p.drawPolygon(pts, 3);
    };

    // Fixed zeros B0 (beneath the zeros of Q, which include them).
    p.setPen(QPen(c.fixed.darker(130), 1.0));
    for (std::size_t i = 0; i < d.fixedZeros.size(); ++i) {
        const FixedZero& z = d.fixedZeros[i];
        if (z.kind == FixedZero::Kind::Pair) {
            const cplx r = std::polar(z.value, toRad(z.hz, d.fs));
            p.setBrush(faded(c.fixed));
            drawDiamond(p, toWidget(std::conj(r)), s + 1.0);
            p.setBrush(c.fixed);
            drawDiamond(p, toWidget(r), s + 1.0);
        } else {
            const double x = z.kind == FixedZero::Kind::Dc
                                 ? 1.0
                                 : (z.kind == FixedZero::Kind::Nyquist ? -1.0 : z.value);
            const QPointF q = toWidget({x, 0.0});
            p.setBrush(c.fixed);
            p.drawRect(QRectF(q.x() - s + 0.5, q.y() - s + 0.5, 2 * s - 1.0, 2 * s - 1.0));
        }
    }

    // Band markers on the circle; the conjugates lighter.
    for (std::size_t i = 0; i < d.bandsHz.size(); ++i) {
        const double w = toRad(d.bandsHz[i], d.fs);
        p.setPen(QPen(faded(c.band.darker(130)), 1.0));
        p.setBrush(faded(c.band));
        p.drawEllipse(toWidget(std::polar(1.0, -w)), s, s);
        p.setPen(QPen(c.band.darker(130), 1.0));
        p.setBrush(c.band);
        p.drawEllipse(toWidget(std::polar(1.0, w)), s, s);
    }

    // Zeros (o) and poles (x) of Q, over the band markers (poles sit just inside them).
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(c.zero, 1.6));
    for (const cplx& z : m_zeros) {
        bool outside = false;
        const cplx v = visible(z, outside);
        if (outside) {
            p.setBrush(c.zero);
            drawOutside(v);
            p.setBrush(Qt::NoBrush);
        } else {
            p.drawEllipse(toWidget(v), s - 0.5, s - 0.5);
        }
    }
    p.setPen(QPen(c.pole, 1.6));
    for (const cplx& z : m_poles) {
        bool outside = false;
        const cplx v = visible(z, outside);
        if (outside) {
            p.setBrush(c.pole);
            drawOutside(v);
            p.setBrush(Qt::NoBrush);
        } else {
            drawCross(p, toWidget(v), s - 1.0);
        }
    }
    if (std::abs(m_originOrder) > 1) {
        p.setFont(smallFont(this));
        p.setPen(m_originOrder > 0 ? c.zero : c.pole);
        const QPointF o = toWidget({0.0, 0.0});
        p.drawText(QPointF(o.x() + s + 2.0, o.y() - s - 1.0),
                   QString::number(std::abs(m_originOrder)));
    }

    // Selection and hover rings; the selected / hovered band's frequency beside it.
    auto itemPos = [&](Hit::Kind kind, int index, bool conj) -> std::optional<QPointF> {
        if (kind == Hit::Kind::Band && index >= 0 && index < static_cast<int>(d.bandsHz.size())) {
            const double w = toRad(d.bandsHz[static_cast<std::size_t>(index)], d.fs);
            return toWidget(std::polar(1.0, conj ? -w : w));
        }
        if (kind == Hit::Kind::FixedZero && index >= 0 &&
            index < static_cast<int>(d.fixedZeros.size())) {
            const FixedZero& z = d.fixedZeros[static_cast<std::size_t>(index)];
            switch (z.kind) {
                case FixedZero::Kind::Dc:
                    return toWidget({1.0, 0.0});
                case FixedZero::Kind::Nyquist:
                    return toWidget({-1.0, 0.0});
                case FixedZero::Kind::Real:
                    return toWidget({z.value, 0.0});
                case FixedZero::Kind::Pair: {
                    const cplx r = std::polar(z.value, toRad(z.hz, d.fs));
                    return toWidget(conj ? std::conj(r) : r);
                }
            }
        }
        const std::vector<cplx>* roots =
            kind == Hit::Kind::Pole ? &m_poles : (kind == Hit::Kind::Zero ? &m_zeros : nullptr);
        if (roots && index >= 0 && index < static_cast<int>(roots->size())) {
            bool outside = false;
            return toWidget(visible((*roots)[static_cast<std::size_t>(index)], outside));
        }
        return std::nullopt;
    };
    p.setBrush(Qt::NoBrush);
    if (m_hover.kind != Hit::Kind::None && m_drag.kind == Hit::Kind::None) {
        if (auto q = itemPos(m_hover.kind, m_hover.index, m_hover.conjugate)) {
            p.setPen(QPen(c.muted, 1.0));
            p.drawEllipse(*q, s + 4.0, s + 4.0);
        }
    }
    p.setPen(QPen(c.highlight, 2.0));
    if (auto q = itemPos(Hit::Kind::Band, m_selBand, false)) {
        p.drawEllipse(*q, s + 4.0, s + 4.0);
    }
    if (auto q = itemPos(Hit::Kind::FixedZero, m_selZero, false)) {
        p.drawEllipse(*q, s + 4.0, s + 4.0);
    }
    // While a band is hovered or dragged, its frequency in a box just outside its marker (over
    // the tick labels; the selection's value stays in the readout).
    const Hit labelled = m_drag.kind == Hit::Kind::Band
                             ? Hit{Hit::Kind::Band, m_drag.index, m_drag.conjugate}
                             : (m_hover.kind == Hit::Kind::Band ? m_hover : Hit{});
    if (labelled.kind == Hit::Kind::Band && labelled.index >= 0 &&
        labelled.index < static_cast<int>(d.bandsHz.size())) {
        const QFont font = smallFont(this);
        const QFontMetricsF fm(font);
        p.setFont(font);
        const double hz = d.bandsHz[static_cast<std::size_t>(labelled.index)];
        const double w = toRad(hz, d.fs) * (labelled.conjugate ? -1.0 : 1.0);
        const QString text = tr("%1 Hz").arg(num(hz, 8));
        const double bw = fm.horizontalAdvance(text) + 6.0;
        const double bh = fm.height() + 2.0;
        const QPointF a = toWidget(std::polar(1.0 + (s + 5.0) / m_scale, w));
        const QPointF centre(a.x() + std::cos(w) * bw / 2.0, a.y() - std::sin(w) * bh / 2.0);
        const double x = std::clamp(centre.x() - bw / 2.0, 0.0, std::max(0.0, width() - bw));
        const double y = std::clamp(centre.y() - bh / 2.0, 0.0, std::max(0.0, height() - bh));
        const QRectF r(x, y, bw, bh);
        p.setPen(QPen(c.band, 1.0));
        p.setBrush(c.base);
        p.drawRoundedRect(r, 3.0, 3.0);
        p.setPen(c.text);
        p.drawText(r, Qt::AlignCenter, text);
    }

    // Readout strip at the top.
    const QFont font = smallFont(this);
    const QFontMetricsF fm(font);
    p.setFont(font);
    const QStringList lines = readout().split(QLatin1Char('\n'));
    const double line = fm.height() + 2.0;
    for (int i = 0; i < lines.size() && i < 2; ++i) {
        p.setPen(i == 0 && !m_mouseInside ? c.muted : c.text);
        const QString t = fm.elidedText(lines[i], Qt::ElideRight, width() - 12.0);
        p.drawText(QRectF(6.0, 3.0 + i * line, width() - 12.0, line),
                   Qt::AlignLeft | Qt::AlignVCenter, t);
    }
}

// ---- geometry helpers ----

double ZPlaneEditor::hzStep() const {
    return powerOfTenBelow(m_doc->project().design.fs / (2.0 * kPi * m_scale));
}

double ZPlaneEditor::radiusStep() const {
    return powerOfTenBelow(1.0 / m_scale);
}

double ZPlaneEditor::snapHz(double hz) const {
    const double nyq = m_doc->project().design.fs / 2.0;
    const double step = hzStep();
    const double margin = std::min(step, nyq / 4.0);
    return std::clamp(roundToStep(hz, step), margin, nyq - margin);
}

double ZPlaneEditor::angleToHz(std::complex<double> z) const {
    const double fs = m_doc->project().design.fs;
    const double w = std::abs(std::arg(z));  // the lower half mirrors the upper
    return snapHz(w * fs / (2.0 * kPi));
}

bool ZPlaneEditor::nearAxis(std::complex<double> z, double px) const {
    return std::abs(z.imag()) * m_scale < px;
}

bool ZPlaneEditor::nearCircle(std::complex<double> z) const {
    return std::abs(std::abs(z) - 1.0) * m_scale <= kHitPx;
}

bool ZPlaneEditor::zeroAt(std::complex<double> z, bool onAxis, FixedZero& out) const {
    const double step = radiusStep();
    if (onAxis) {
        const double x = std::clamp(z.real(), -1.0, 1.0);
        if ((1.0 - x) * m_scale < kSnapPx) {
            out = {FixedZero::Kind::Dc, 0.0, 0.0};
        } else if ((x + 1.0) * m_scale < kSnapPx) {
            out = {FixedZero::Kind::Nyquist, 0.0, 0.0};
        } else {
            const double v = std::clamp(roundToStep(x, step), -1.0, 1.0);
            if (v == 0.0) {
                return false;  // z = 0 is no zero of B0 (the core refuses r = 0)
            }
            out = {FixedZero::Kind::Real, v, 0.0};
        }
        return true;
    }
    double r = std::min(roundToStep(std::abs(z), step), 1.0);
    if (r <= 0.0) {
        r = step;
    }
    out = {FixedZero::Kind::Pair, r, angleToHz(z)};
    return true;
}

ZPlaneEditor::Hit ZPlaneEditor::hitTest(QPointF p) const {
    const DesignSpec& d = m_doc->project().design;
    Hit best;
    double bestDist = kHitPx;
    auto consider = [&](Hit::Kind kind, int index, bool conj, cplx z) {
        const QPointF q = toWidget(z);
        const double dist = std::hypot(q.x() - p.x(), q.y() - p.y());
        if (dist <= bestDist) {
            bestDist = dist;
            best = {kind, index, conj};
        }
    };
    // Draggable items first: they win over the (read-only) poles and zeros beneath them.
    for (std::size_t i = 0; i < d.bandsHz.size(); ++i) {
        const double w = toRad(d.bandsHz[i], d.fs);
        consider(Hit::Kind::Band, static_cast<int>(i), false, std::polar(1.0, w));
        consider(Hit::Kind::Band, static_cast<int>(i), true, std::polar(1.0, -w));
    }
    for (std::size_t i = 0; i < d.fixedZeros.size(); ++i) {
        const FixedZero& z = d.fixedZeros[i];
        const int idx = static_cast<int>(i);
        switch (z.kind) {
            case FixedZero::Kind::Dc:
                consider(Hit::Kind::FixedZero, idx, false, 1.0);
                break;
            case FixedZero::Kind::Nyquist:
                consider(Hit::Kind::FixedZero, idx, false, -1.0);
                break;
            case FixedZero::Kind::Real:
                consider(Hit::Kind::FixedZero, idx, false, z.value);
                break;
            case FixedZero::Kind::Pair: {
                const cplx r = std::polar(z.value, toRad(z.hz, d.fs));
                consider(Hit::Kind::FixedZero, idx, false, r);
                consider(Hit::Kind::FixedZero, idx, true, std::conj(r));
                break;
            }
        }
    }
    if (best.kind != Hit::Kind::None) {
        return best;
    }
    const double lim = kExtent * 0.96;
    auto visible = [&](cplx z) {
        const double m = std::max(std::abs(z.real()), std::abs(z.imag()));
        return m > lim ? z * (lim / m) : z;
    };
    for (std::size_t i = 0; i < m_poles.size(); ++i) {
        consider(Hit::Kind::Pole, static_cast<int>(i), false, visible(m_poles[i]));
    }
    for (std::size_t i = 0; i < m_zeros.size(); ++i) {
        consider(Hit::Kind::Zero, static_cast<int>(i), false, visible(m_zeros[i]));
    }
    return best;
}

// ---- text ----

QString ZPlaneEditor::positionText(std::complex<double> z) const {
    const double fs = m_doc->project().design.fs;
    const double w = std::arg(z);
    return tr("z = %1   |z| = %2   \u2220 %3\u00b0 = %4 Hz")
        .arg(complexText(z, 4), num(std::abs(z), 4), num(w * 180.0 / kPi, 4),
             num(w * fs / (2.0 * kPi), 5));
}

QString ZPlaneEditor::describe(const Hit& h, int precision) const {
    const DesignSpec& d = m_doc->project().design;
    const double fs = d.fs;
    auto rootText = [&](cplx z) {
        const double w = std::arg(z);
        return tr("z = %1, |z| = %2, \u2220 %3\u00b0 = %4 Hz")
            .arg(complexText(z, precision), num(std::abs(z), precision),
                 num(w * 180.0 / kPi, precision), num(w * fs / (2.0 * kPi), precision));
    };
    switch (h.kind) {
        case Hit::Kind::None:
            return {};
        case Hit::Kind::Band: {
            if (h.index < 0 || h.index >= static_cast<int>(d.bandsHz.size())) {
                return {};
            }
            const double hz = d.bandsHz[static_cast<std::size_t>(h.index)];
            QString t = tr("Band %1 of %2: %3 Hz (\u2220 %4\u00b0)")
                            .arg(h.index + 1)
                            .arg(d.bandsHz.size())
                            .arg(num(hz, precision + 4),
                                 num((h.conjugate ? -360.0 : 360.0) * hz / fs, precision));
            if (h.conjugate) {
                t += tr(", conjugate");
            }
            return t;
        }
        case Hit::Kind::FixedZero: {
            if (h.index < 0 || h.index >= static_cast<int>(d.fixedZeros.size())) {
                return {};
            }
            const FixedZero& z = d.fixedZeros[static_cast<std::size_t>(h.index)];
            const QString head = tr("Fixed zero %1").arg(h.index + 1);
            switch (z.kind) {
                case FixedZero::Kind::Dc:
                    return tr("%1: DC, z = 1").arg(head);
                case FixedZero::Kind::Nyquist:
                    return tr("%1: Nyquist, z = \u22121").arg(head);
                case FixedZero::Kind::Real:
                    return tr("%1: real, z = %2").arg(head, num(z.value, precision));
                case FixedZero::Kind::Pair: {
                    const cplx r = std::polar(z.value, toRad(z.hz, fs));
                    return tr("%1: pair, \u03c1 = %2 at %3 Hz (z = %4)%5")
                        .arg(head, num(z.value, precision), num(z.hz, precision + 4),
                             complexText(h.conjugate ? std::conj(r) : r, precision),
                             h.conjugate ? tr(", conjugate") : QString());
                }
            }
            return {};
        }
        case Hit::Kind::Pole:
        case Hit::Kind::Zero: {
            const bool pole = h.kind == Hit::Kind::Pole;
            const std::vector<cplx>& roots = pole ? m_poles : m_zeros;
            if (h.index < 0 || h.index >= static_cast<int>(roots.size())) {
                return {};
            }
            const cplx z = roots[static_cast<std::size_t>(h.index)];
            QString t = (pole ? tr("Pole of Q: %1") : tr("Zero of Q: %1")).arg(rootText(z));
            if (z == cplx(0.0, 0.0) && std::abs(m_originOrder) > 1) {
                t += tr(" (order %1)").arg(std::abs(m_originOrder));
            }
            return t;
        }
    }
    return {};
}

QString ZPlaneEditor::readout() const {
    QString first;
    if (m_mouseInside) {
        first = positionText(toZ(m_mouse));
    } else {
        first = tr("Drag markers; double-click adds, Delete removes");
    }
    QString second;
    const Hit shown =
        m_drag.kind != Hit::Kind::None ? Hit{m_drag.kind, m_drag.index, m_drag.conjugate} : m_hover;
    if (shown.kind != Hit::Kind::None) {
        second = describe(shown, 6);
    } else if (m_selBand >= 0) {
        second = tr("Selected: %1").arg(describe({Hit::Kind::Band, m_selBand, false}, 6));
    } else if (m_selZero >= 0) {
        second = tr("Selected: %1").arg(describe({Hit::Kind::FixedZero, m_selZero, false}, 6));
    }
    return first + QLatin1Char('\n') + second;
}

// ---- interaction ----

bool ZPlaneEditor::event(QEvent* e) {
    if (e->type() == QEvent::ToolTip) {
        auto* he = static_cast<QHelpEvent*>(e);
        const Hit h = hitTest(he->pos());
        if (h.kind == Hit::Kind::None) {
            QToolTip::hideText();
            e->ignore();
        } else {
            QToolTip::showText(he->globalPos(), describe(h, 17), this);
        }
        return true;
    }
    return QWidget::event(e);
}

void ZPlaneEditor::mousePressEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton) {
        QWidget::mousePressEvent(e);
        return;
    }
    m_mouse = e->position();
    m_mouseInside = true;
    const Hit h = hitTest(e->position());
    if (h.kind == Hit::Kind::Band || h.kind == Hit::Kind::FixedZero) {
        m_selBand = h.kind == Hit::Kind::Band ? h.index : -1;
        m_selZero = h.kind == Hit::Kind::FixedZero ? h.index : -1;
        m_drag = {h.kind, h.index, h.conjugate};
        m_doc->beginGesture();
        setCursor(Qt::ClosedHandCursor);
    } else {
        m_selBand = -1;
        m_selZero = -1;
    }
    e->accept();
    update();
}

void ZPlaneEditor::mouseMoveEvent(QMouseEvent* e) {
    m_mouse = e->position();
    m_mouseInside = true;
    if (m_drag.kind != Hit::Kind::None) {
        dragTo(e->position());
    } else {
        m_hover = hitTest(e->position());
        if (m_hover.kind == Hit::Kind::Band || m_hover.kind == Hit::Kind::FixedZero) {
            setCursor(Qt::OpenHandCursor);
        } else if (m_square.contains(e->position())) {
            setCursor(Qt::CrossCursor);
        } else {
            unsetCursor();
        }
    }
    e->accept();
    update();
}

void ZPlaneEditor::mouseReleaseEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton && m_drag.kind != Hit::Kind::None) {
        m_doc->endGesture();
        m_drag = {};
        m_hover = hitTest(e->position());
        setCursor(Qt::OpenHandCursor);
        update();
    }
    e->accept();
}

void ZPlaneEditor::dragTo(QPointF p) {
    const DesignSpec& d = m_doc->project().design;
    cplx z = toZ(p);
    if (m_drag.kind == Hit::Kind::Band) {
        if (m_drag.index < 0 || m_drag.index >= static_cast<int>(d.bandsHz.size())) {
            return;
        }
        const double hz = angleToHz(z);
        const double nyq = d.fs / 2.0;
        for (std::size_t j = 0; j < d.bandsHz.size(); ++j) {
            // The core would refuse a duplicate; skip it quietly and keep the last position.
            if (static_cast<int>(j) != m_drag.index && std::abs(d.bandsHz[j] - hz) <= 1e-9 * nyq) {
                return;
            }
        }
        if (m_doc->setBandFrequency(m_drag.index, hz)) {
            const int idx = m_doc->indexOfBand(hz);
            if (idx >= 0) {
                m_drag.index = idx;
                m_selBand = idx;
            }
        }
        return;
    }
    if (m_drag.kind == Hit::Kind::FixedZero) {
        if (m_drag.index < 0 || m_drag.index >= static_cast<int>(d.fixedZeros.size())) {
            return;
        }
        if (m_drag.conjugate) {
            z = std::conj(z);
        }
        const FixedZero current = d.fixedZeros[static_cast<std::size_t>(m_drag.index)];
        // Hysteresis: a pair snaps onto the axis when close; a real zero leaves it only when
        // dragged well away, so sliding along the axis never flickers into a pair.
        const bool onAxis =
            current.kind == FixedZero::Kind::Pair ? nearAxis(z, kSnapPx) : nearAxis(z, kBreakPx);
        FixedZero next;
        if (!zeroAt(z, onAxis, next)) {
            return;
        }
        if (next.kind == FixedZero::Kind::Pair && z.imag() < 0.0) {
            // Dragged across the axis: the mouse now holds the other member of the pair.
            m_drag.conjugate = !m_drag.conjugate;
        }
        if (!(next == current)) {
            m_doc->setFixedZero(m_drag.index, next);
        }
    }
}

void ZPlaneEditor::addAt(QPointF p) {
    const cplx z = toZ(p);
    if (nearCircle(z)) {
        const double hz = angleToHz(z);
        if (m_doc->addBand(hz)) {
            m_selBand = m_doc->indexOfBand(hz);
            m_selZero = -1;
        }
    } else if (std::abs(z) < 1.0) {
        FixedZero fz;
        if (zeroAt(z, nearAxis(z, kSnapPx), fz) && m_doc->addFixedZero(fz)) {
            m_selZero = static_cast<int>(m_doc->project().design.fixedZeros.size()) - 1;
            m_selBand = -1;
        }
    }
    update();
}

void ZPlaneEditor::mouseDoubleClickEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton) {
        QWidget::mouseDoubleClickEvent(e);
        return;
    }
    // The first click of the pair already selected what is under the mouse; only empty places
    // add something.
    const Hit h = hitTest(e->position());
    if (h.kind != Hit::Kind::Band && h.kind != Hit::Kind::FixedZero) {
        addAt(e->position());
    }
    e->accept();
}

void ZPlaneEditor::removeSelected() {
    if (m_selBand >= 0) {
        const int i = m_selBand;
        if (m_doc->removeBand(i)) {
            m_selBand = -1;
        }
    } else if (m_selZero >= 0) {
        const int i = m_selZero;
        if (m_doc->removeFixedZero(i)) {
            m_selZero = -1;
        }
    }
    m_hover = {};
    update();
}

void ZPlaneEditor::nudgeSelectedBand(double steps) {
    const DesignSpec& d = m_doc->project().design;
    if (m_selBand < 0 || m_selBand >= static_cast<int>(d.bandsHz.size())) {
        return;
    }
    const double cur = d.bandsHz[static_cast<std::size_t>(m_selBand)];
    const double hz = snapHz(cur + steps * hzStep());
    if (hz == cur) {
        return;
    }
    if (m_doc->setBandFrequency(m_selBand, hz)) {
        m_selBand = m_doc->indexOfBand(hz);
    }
    update();
}

bool ZPlaneEditor::nudgeSelectedZero(int key, double steps) {
    const DesignSpec& d = m_doc->project().design;
    if (m_selZero < 0 || m_selZero >= static_cast<int>(d.fixedZeros.size())) {
        return false;
    }
    const FixedZero cur = d.fixedZeros[static_cast<std::size_t>(m_selZero)];
    const bool up = key == Qt::Key_Right || key == Qt::Key_Up;
    const bool alongAngle = key == Qt::Key_Left || key == Qt::Key_Right;
    FixedZero next = cur;
    switch (cur.kind) {
        case FixedZero::Kind::Dc:
        case FixedZero::Kind::Nyquist:
            return false;  // pinned at z = +-1
        case FixedZero::Kind::Real: {
            // Along the axis, either way round; z = 0 is no zero of B0, so it is stepped over.
            const double step = radiusStep();
            double v =
                std::clamp(roundToStep(cur.value + (up ? steps : -steps) * step, step), -1.0, 1.0);
            if (v == 0.0) {
                v = up ? step : -step;
            }
            next.value = v;
            break;
        }
        case FixedZero::Kind::Pair:
            if (alongAngle) {
                // Left / Right: the angle, in the circle's frequency steps (as a band).
                next.hz = snapHz(cur.hz + (up ? steps : -steps) * hzStep());
            } else {
                // Up / Down: the radius, inside the disk.
                const double step = radiusStep();
                next.value = std::clamp(roundToStep(cur.value + (up ? steps : -steps) * step, step),
                                        step, 1.0);
            }
            break;
    }
    if (!(next == cur)) {
        m_doc->setFixedZero(m_selZero, next);
    }
    update();
    return true;
}

void ZPlaneEditor::keyPressEvent(QKeyEvent* e) {
    const double factor = (e->modifiers() & Qt::ShiftModifier) ? 10.0 : 1.0;
    if (m_selZero >= 0 && (e->key() == Qt::Key_Left || e->key() == Qt::Key_Right ||
                           e->key() == Qt::Key_Up || e->key() == Qt::Key_Down)) {
        if (nudgeSelectedZero(e->key(), factor)) {
            e->accept();
            return;
        }
    }
    switch (e->key()) {
        case Qt::Key_Delete:
        case Qt::Key_Backspace:
            if (m_selBand < 0 && m_selZero < 0) {
                break;
            }
            removeSelected();
            e->accept();
            return;
        case Qt::Key_Right:
        case Qt::Key_Up:
            if (m_selBand < 0) {
                break;
            }
            nudgeSelectedBand(factor);
            e->accept();
            return;
        case Qt::Key_Left:
        case Qt::Key_Down:
            if (m_selBand < 0) {
                break;
            }
            nudgeSelectedBand(-factor);
            e->accept();
            return;
        case Qt::Key_Escape:
            if (m_selBand < 0 && m_selZero < 0) {
                break;
            }
            m_selBand = -1;
            m_selZero = -1;
            update();
            e->accept();
            return;
        default:
            break;
    }
    QWidget::keyPressEvent(e);
}

void ZPlaneEditor::leaveEvent(QEvent* e) {
    QWidget::leaveEvent(e);
    if (m_drag.kind == Hit::Kind::None) {
        m_mouseInside = false;
        m_hover = {};
        update();
    }
}

void ZPlaneEditor::hideEvent(QHideEvent* e) {
    QWidget::hideEvent(e);
    // A drag cut short (window hidden, tab switched) gets no release: close its gesture here so
    // later edits do not merge into it.
    if (m_drag.kind != Hit::Kind::None) {
        m_doc->endGesture();
        m_drag = {};
    }
    m_mouseInside = false;
    m_hover = {};
}

void ZPlaneEditor::fillMenu(QMenu& menu, QPointF p) {
    const DesignSpec& d = m_doc->project().design;
    const cplx z = toZ(p);
    const Hit h = hitTest(p);
    const bool direct = d.method == Method::Direct;
    const QString directOnly = tr(" (direct method only)");
    if (h.kind != Hit::Kind::Band && h.kind != Hit::Kind::FixedZero) {
        if (nearCircle(z)) {
            const double hz = angleToHz(z);
            QAction* a = menu.addAction(tr("Add band at %1 Hz").arg(num(hz, 8)));
            a->setObjectName(QStringLiteral("addBand"));
            connect(a, &QAction::triggered, this, [this, p] { addAt(p); });
        } else if (std::abs(z) < 1.0) {
            FixedZero fz;
            if (zeroAt(z, nearAxis(z, kSnapPx), fz)) {
                QAction* a = menu.addAction(tr("Add fixed zero here") + (direct ? "" : directOnly));
                a->setObjectName(QStringLiteral("addFixedZero"));
                a->setEnabled(direct);
                connect(a, &QAction::triggered, this, [this, p] { addAt(p); });
            }
        }
    }
    auto hasKind = [&](FixedZero::Kind k) {
        return std::any_of(d.fixedZeros.begin(), d.fixedZeros.end(),
                           [k](const FixedZero& f) { return f.kind == k; });
    };
    QAction* dc = menu.addAction(tr("Add DC zero (z = 1)") + (direct ? "" : directOnly));
    dc->setObjectName(QStringLiteral("addDcZero"));
    dc->setEnabled(direct && !hasKind(FixedZero::Kind::Dc));
    connect(dc, &QAction::triggered, this, [this] {
        if (m_doc->addFixedZero({FixedZero::Kind::Dc, 0.0, 0.0})) {
            m_selZero = static_cast<int>(m_doc->project().design.fixedZeros.size()) - 1;
            m_selBand = -1;
        }
    });
    QAction* ny = menu.addAction(tr("Add Nyquist zero (z = \u22121)") + (direct ? "" : directOnly));
    ny->setObjectName(QStringLiteral("addNyquistZero"));
    ny->setEnabled(direct && !hasKind(FixedZero::Kind::Nyquist));
    connect(ny, &QAction::triggered, this, [this] {
        if (m_doc->addFixedZero({FixedZero::Kind::Nyquist, 0.0, 0.0})) {
            m_selZero = static_cast<int>(m_doc->project().design.fixedZeros.size()) - 1;
            m_selBand = -1;
        }
    });
    menu.addSeparator();
    // "Remove" acts on the item under the mouse, else on the selection.
    int band = h.kind == Hit::Kind::Band ? h.index : -1;
    int zero = h.kind == Hit::Kind::FixedZero ? h.index : -1;
    if (band < 0 && zero < 0) {
        band = m_selBand;
        zero = m_selZero;
    }
    QAction* rm = nullptr;
    if (band >= 0) {
        rm = menu.addAction(tr("Remove band %1 (%2 Hz)")
                                .arg(band + 1)
                                .arg(num(d.bandsHz[static_cast<std::size_t>(band)], 8)));
        rm->setEnabled(d.bandsHz.size() > 1);
    } else if (zero >= 0) {
        rm = menu.addAction(tr("Remove fixed zero %1").arg(zero + 1));
    } else {
        rm = menu.addAction(tr("Remove"));
        rm->setEnabled(false);
    }
    rm->setObjectName(QStringLiteral("remove"));
    connect(rm, &QAction::triggered, this, [this, band, zero] {
        m_selBand = band;
        m_selZero = band >= 0 ? -1 : zero;
        removeSelected();
    });
}

void ZPlaneEditor::contextMenuEvent(QContextMenuEvent* e) {
    QMenu menu(this);
    fillMenu(menu, e->pos());
    menu.exec(e->globalPos());
    update();
    e->accept();
}

}  // namespace waterbed::ui
