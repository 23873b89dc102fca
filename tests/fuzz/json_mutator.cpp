#include "json_mutator.h"

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>
#include <QStringList>
#include <cstring>
#include <iterator>
#include <random>
#include <vector>

namespace waterbed::fuzz {

namespace {

/// Numbers at the edges of what the format allows or a double holds.
constexpr double kBoundaries[] = {0.0,
                                  -0.0,
                                  1.0,
                                  -1.0,
                                  0.5,
                                  2.0,
                                  1e-300,
                                  -1e-300,
                                  1e300,
                                  -1e300,
                                  1e308,
                                  4.9e-324,
                                  1e6,
                                  1e9,
                                  2147483647.0,
                                  2147483648.0,
                                  9007199254740993.0,
                                  0.999999,
                                  1.0000001,
                                  100.0,
                                  26400.0};

class Mutation {
public:
    explicit Mutation(unsigned int seed) : rng_(seed) {}

    /// Walks `v` in pre-order; at node number `target` (counted down) applies one change.
    QJsonValue visit(const QJsonValue& v, long& target) {
        if (target-- == 0) {
            return change(v);
        }
        if (v.isObject()) {
            QJsonObject o = v.toObject();
            const QStringList keys = o.keys();
            for (const QString& k : keys) {
                if (target < 0) {
                    break;
                }
                const bool drop = target == 0 && pick(4) == 0;  // the member itself goes
                const QJsonValue c = visit(o.value(k), target);
                if (drop) {
                    o.remove(k);
                } else {
                    o.insert(k, c);
                }
            }
            return o;
        }
        if (v.isArray()) {
            QJsonArray a = v.toArray();
            for (qsizetype i = 0; i < a.size() && target >= 0; ++i) {
                a[i] = visit(a.at(i), target);
            }
            return a;
        }
        return v;
    }

    /// Collects strings (keys and values) and subtrees to borrow from.
    void collect(const QJsonValue& v) {
        subtrees_.push_back(v);
        if (v.isString()) {
            words_.push_back(v.toString());
        } else if (v.isObject()) {
            const QJsonObject o = v.toObject();
            for (auto it = o.begin(); it != o.end(); ++it) {
                words_.push_back(it.key());
                collect(it.value());
            }
        } else if (v.isArray()) {
            for (const QJsonValue x :
                 v.toArray()) {  // by value: the iterator yields a reference proxy
                collect(x);
            }
        }
    }

    long nodes() const { return static_cast<long>(subtrees_.size()); }

private:
    QJsonValue change(const QJsonValue& v) {
        switch (pick(6)) {
            case 0:
                return number(v);
            case 1:
                return words_.empty() ? QJsonValue(QString())
                                      : QJsonValue(words_[pick(words_.size())]);
            case 2:
                return otherType();
            case 3:
                return subtrees_[pick(subtrees_.size())];
            case 4:
                return arrayEdit(v);
            default:
                return v.isDouble() ? number(v) : otherType();
        }
    }

    QJsonValue number(const QJsonValue& v) {
        if (v.isDouble() && pick(2) == 0) {
            const double scale[] = {-1.0, 0.5, 2.0, 10.0, 0.1, 1.0 + 1e-9, 1e3};
            return v.toDouble() * scale[pick(std::size(scale))];
        }
        return kBoundaries[pick(std::size(kBoundaries))];
    }

    QJsonValue otherType() {
        switch (pick(5)) {
            case 0:
                return QJsonValue::Null;
            case 1:
                return pick(2) == 0;
            case 2:
                return QJsonArray{};
            case 3:
                return QJsonObject{};
            default:
                return QString(static_cast<qsizetype>(pick(300)), QLatin1Char('x'));
        }
    }

    QJsonValue arrayEdit(const QJsonValue& v) {
        if (!v.isArray() || v.toArray().isEmpty()) {
            return QJsonArray{v};
        }
        QJsonArray a = v.toArray();
        const qsizetype i = static_cast<qsizetype>(pick(static_cast<std::size_t>(a.size())));
        if (pick(2) == 0) {
            a.removeAt(i);
        } else {
            a.insert(i, a.at(i));
        }
        return a;
    }

    std::size_t pick(std::size_t n) {
        return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
    }

    std::mt19937 rng_;
    std::vector<QString> words_;
    std::vector<QJsonValue> subtrees_;
};

}  // namespace

std::size_t mutateJson(std::uint8_t* data, std::size_t size, std::size_t maxSize,
                       unsigned int seed) {
    QJsonParseError err{};
    const QJsonDocument doc = QJsonDocument::fromJson(
        QByteArray(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size)), &err);
    if (err.error != QJsonParseError::NoError || doc.isNull()) {
        return 0;
    }
    const QJsonValue root = doc.isObject() ? QJsonValue(doc.object()) : QJsonValue(doc.array());
    Mutation m(seed);
    m.collect(root);
    std::mt19937 where(seed ^ 0x9e3779b9u);
    long target = std::uniform_int_distribution<long>(0, m.nodes() - 1)(where);
    const QJsonValue out = m.visit(root, target);
    if (!out.isObject() && !out.isArray()) {
        return 0;  // the root became a scalar: not a document
    }
    const QByteArray bytes = out.isObject()
                                 ? QJsonDocument(out.toObject()).toJson(QJsonDocument::Compact)
                                 : QJsonDocument(out.toArray()).toJson(QJsonDocument::Compact);
    if (static_cast<std::size_t>(bytes.size()) > maxSize) {
        return 0;
    }
    std::memcpy(data, bytes.constData(), static_cast<std::size_t>(bytes.size()));
    return static_cast<std::size_t>(bytes.size());
}

}  // namespace waterbed::fuzz
