#pragma once
/// @file
/// A one-line label that elides its text to the width it gets ("…") and keeps the full text in
/// its tool tip, so a long status message never widens the window or is cut off silently
/// (issue 12 item 5).

#include <QFontMetrics>
#include <QLabel>
#include <QResizeEvent>

namespace waterbed::ui {

class ElidingLabel : public QLabel {
    Q_OBJECT
public:
    using QLabel::QLabel;

    void setFullText(const QString& text) {
        m_full = text;
        setToolTip(text);
        updateText();
    }
    QString fullText() const { return m_full; }
    QSize minimumSizeHint() const override { return {20, QLabel::minimumSizeHint().height()}; }
    QSize sizeHint() const override {
        return {fontMetrics().horizontalAdvance(m_full) + 8, QLabel::sizeHint().height()};
    }

protected:
    void resizeEvent(QResizeEvent* event) override {
        QLabel::resizeEvent(event);
        updateText();
    }

private:
    void updateText() {
        const QString shown = fontMetrics().elidedText(m_full, Qt::ElideRight, width() - 4);
        if (shown != text()) {
            setText(shown);
        }
    }
    QString m_full;
};

}  // namespace waterbed::ui
