#pragma once
/// @file
/// A number field that never turns what was typed into a different value (issue 12 items 6
/// and 9): any number can be typed (the allowed range is the document's to check, so a refusal
/// can name it), the value keeps full precision, and it is shown in its shortest round-trip text
/// unless that needs more than `digits` significant digits.

#include <QDoubleSpinBox>
#include <QLabel>
#include <QStyledItemDelegate>

namespace waterbed::ui {

class NumberBox : public QDoubleSpinBox {
    Q_OBJECT
public:
    explicit NumberBox(int digits, QWidget* parent = nullptr);

    /// Marks the field as refused (red frame; property "refused") with `message` as its tool
    /// tip, or clears the mark (empty message).
    void setRefusal(const QString& message);
    bool refused() const { return property("refused").toBool(); }
    /// Sets the value without signals unless the field holds a refused entry.
    void showValue(double v);

    QString textFromValue(double value) const override;
    double valueFromText(const QString& text) const override;
    QValidator::State validate(QString& text, int& pos) const override;
    void fixup(QString& text) const override;

private:
    QString stripped(const QString& text) const;
    int m_digits;
    QString m_tip;
};

/// The text of `v` for people: the shortest text that reads back exactly if it has at most
/// `digits` significant digits, else `digits` significant digits ("17.9997", not
/// "17.999658047061516").
QString displayNumber(double v, int digits = 6);

/// The red, selectable, word-wrapped line under a group that names a refused entry (the field
/// and the allowed range); hidden until there is one. `name` is its object name.
QLabel* messageLabel(const QString& name);

/// Item data role of a table cell holding a refused entry (issue 12 item 6).
constexpr int kRefusedCellRole = Qt::UserRole + 1;

/// Number cells of a table (bands, fixed zeros, requirements) shown in displayNumber's text and
/// edited in the shortest text that reads back exactly, so opening an editor and leaving it never
/// rounds a value (the default double editor keeps 2 decimals). Unreadable text is dropped (the
/// cell keeps its value); range checks are the document's. A changed value, or an entry in a cell
/// marked kRefusedCellRole, is set on the model.
class ExactNumberDelegate : public QStyledItemDelegate {
public:
    using QStyledItemDelegate::QStyledItemDelegate;
    QString displayText(const QVariant& value, const QLocale& locale) const override;
    QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem& option,
                          const QModelIndex& index) const override;
    void setEditorData(QWidget* editor, const QModelIndex& index) const override;
    void setModelData(QWidget* editor, QAbstractItemModel* model,
                      const QModelIndex& index) const override;
};

}  // namespace waterbed::ui
