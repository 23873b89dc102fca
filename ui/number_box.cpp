#include "ui/number_box.h"

#include <QLineEdit>
#include <QLocale>
#include <QSignalBlocker>
#include <cmath>

namespace waterbed::ui {

namespace {

QLocale displayLocale() {
    QLocale l;
    l.setNumberOptions(QLocale::OmitGroupSeparator);
    return l;
}

bool parseNumber(const QString& text, double* out) {
    bool ok = false;
    double v = displayLocale().toDouble(text, &ok);
    if (!ok) {
        v = QLocale::c().toDouble(text, &ok);
    }
    if (ok && std::isfinite(v)) {
        *out = v;
        return true;
    }
    return false;
}

}  // namespace

QString displayNumber(double v, int digits) {
    if (!std::isfinite(v)) {
        return QString::number(v);
    }
    const QLocale l = displayLocale();
    const QString shortest = QString::number(v, 'g', QLocale::FloatingPointShortest);
    int significant = 0;
    bool leading = true;
    const QString mantissa = shortest.section(QLatin1Char('e'), 0, 0);
    for (const QChar c : mantissa) {
        if (c.isDigit()) {
            if (c != QLatin1Char('0')) {
                leading = false;
            }
            if (!leading) {
                ++significant;
            }
        }
    }
    // Trailing zeros of an integer ("1250") are not digits anyone has to read.
    if (!mantissa.contains(QLatin1Char('.'))) {
        for (qsizetype i = mantissa.size() - 1; i >= 0 && mantissa[i] == QLatin1Char('0'); --i) {
            --significant;
        }
    }
    if (significant <= digits) {
        // Plain notation where people write it so: 1250, 0.0001, not 1.25e+03.
        const double a = std::abs(v);
        if (a == 0 || (a >= 1e-4 && a < 1e9)) {
            return l.toString(v, 'f', QLocale::FloatingPointShortest);
        }
        return l.toString(v, 'g', QLocale::FloatingPointShortest);
    }
    const double a = std::abs(v);
    if (a >= 1e-4 && a < 1e9) {
        // 'g' would switch to exponent form for 1.32e+04; keep positional digits instead.
        const int intDigits = a >= 1 ? static_cast<int>(std::floor(std::log10(a))) + 1 : 0;
        int decimals = digits - intDigits;
        if (a < 1) {
            decimals = digits - static_cast<int>(std::floor(std::log10(a))) - 1;
        }
        QString t = l.toString(v, 'f', std::max(decimals, 0));
        if (t.contains(l.decimalPoint())) {
            while (t.endsWith(QLatin1Char('0'))) {
                t.chop(1);
            }
            if (t.endsWith(l.decimalPoint())) {
                t.chop(1);
            }
        }
        return t;
    }
    return l.toString(v, 'g', digits);
}

NumberBox::NumberBox(int digits, QWidget* parent) : QDoubleSpinBox(parent), m_digits(digits) {
    // Any number can be typed: the range is checked by the document, whose refusal names it.
    setDecimals(40);
    setRange(-1e15, 1e15);
}

void NumberBox::setRefusal(const QString& message) {
    const bool on = !message.isEmpty();
    if (on && !refused()) {
        m_tip = toolTip();
    }
    if (!on && refused()) {
        setToolTip(m_tip);
    }
    setProperty("refused", on);
    if (on) {
        setToolTip(message);
    }
    setStyleSheet(on ? QStringLiteral("QDoubleSpinBox { border: 2px solid #d62728; }") : QString());
}

void NumberBox::showValue(double v) {
    if (refused()) {
        return;
    }
    const QSignalBlocker b(this);
    setValue(v);
}

QString NumberBox::stripped(const QString& text) const {
    QString t = text;
    if (!prefix().isEmpty() && t.startsWith(prefix())) {
        t.remove(0, prefix().size());
    }
    if (!suffix().isEmpty() && t.endsWith(suffix())) {
        t.chop(suffix().size());
    }
    return t.trimmed();
}

QString NumberBox::textFromValue(double value) const {
    return displayNumber(value, m_digits);
}

double NumberBox::valueFromText(const QString& text) const {
    const QString t = stripped(text);
    // The text shown for the current value stands for that value (it may be rounded for
    // display): leaving the field never changes the value.
    if (t == textFromValue(value())) {
        return value();
    }
    double v = 0;
    return parseNumber(t, &v) ? v : value();
}

QValidator::State NumberBox::validate(QString& text, int& /*pos*/) const {
    const QString t = stripped(text);
    double v = 0;
    if (parseNumber(t, &v)) {
        return QValidator::Acceptable;
    }
    // Partial numbers while typing.
    static const QString partial = QStringLiteral("+-.,eE0123456789");
    for (const QChar c : t) {
        if (!partial.contains(c)) {
            return QValidator::Invalid;
        }
    }
    return QValidator::Intermediate;
}

void NumberBox::fixup(QString& /*text*/) const {}

QLabel* messageLabel(const QString& name) {
    auto* l = new QLabel();
    l->setObjectName(name);
    l->setWordWrap(true);
    l->setStyleSheet(QStringLiteral("color: #d62728"));
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->hide();
    return l;
}

QString ExactNumberDelegate::displayText(const QVariant& value, const QLocale& locale) const {
    bool ok = false;
    const double v = value.toDouble(&ok);
    if (!ok) {
        return value.toString();
    }
    // People read "17.9997", not "17.999658047061516" (issue 12 item 9); the editor holds the
    // exact value.
    Q_UNUSED(locale);
    return displayNumber(v, 6);
}

QWidget* ExactNumberDelegate::createEditor(QWidget* parent, const QStyleOptionViewItem&,
                                           const QModelIndex&) const {
    auto* e = new QLineEdit(parent);
    e->setFrame(false);
    return e;
}

void ExactNumberDelegate::setEditorData(QWidget* editor, const QModelIndex& index) const {
    static_cast<QLineEdit*>(editor)->setText(
        QString::number(index.data(Qt::EditRole).toDouble(), 'g', QLocale::FloatingPointShortest));
}

void ExactNumberDelegate::setModelData(QWidget* editor, QAbstractItemModel* model,
                                       const QModelIndex& index) const {
    const QString text = static_cast<QLineEdit*>(editor)->text().trimmed();
    bool ok = false;
    double v = QLocale().toDouble(text, &ok);
    if (!ok) {
        v = QLocale::c().toDouble(text, &ok);
    }
    if (ok && (v != index.data(Qt::EditRole).toDouble() || index.data(kRefusedCellRole).toBool())) {
        model->setData(index, v, Qt::EditRole);
    }
}

}  // namespace waterbed::ui
