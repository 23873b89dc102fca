// io/number_text.h: the shortest text that reads back as the same double (issue 12 item 9).
// Oracles: strtod gives the same bits back; no shorter %.Ng reads back; the spelling is Qt's
// QJsonDocument spelling, so the text exports and the JSON agree.

#include "io/number_text.h"

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace waterbed::io {
namespace {

std::uint64_t bits(double v) {
    return std::bit_cast<std::uint64_t>(v);
}

int significantDigits(const std::string& s) {
    int n = 0;
    bool leading = true;
    for (char c : s) {
        if (c == 'e') {
            break;
        }
        if (c >= '1' && c <= '9') {
            leading = false;
        }
        if (c >= '0' && c <= '9' && !leading) {
            ++n;
        }
    }
    return n;
}

TEST(NumberText, ExamplesFromTheIssue) {      // issue 12 item 9
    EXPECT_EQ(shortestDouble(0.99), "0.99");  // %.17g: 0.98999999999999999
    EXPECT_EQ(shortestDouble(422.4), "422.4");
    EXPECT_EQ(shortestDouble(0.1 + 0.2), "0.30000000000000004");
    EXPECT_EQ(shortestDouble(2500.0), "2500");
    EXPECT_EQ(shortestDouble(1e-7), "1e-07");
    EXPECT_EQ(shortestDouble(-0.0), "-0");
    EXPECT_EQ(shortestDouble(0.0), "0");
    EXPECT_EQ(shortestDouble(1.5e22), "1.5e+22");
    EXPECT_EQ(shortestDouble(4e-5), "4e-05");
    EXPECT_EQ(shortestDouble(5e-324), "5e-324");
    EXPECT_EQ(shortestDouble(1.7976931348623157e308), "1.7976931348623157e+308");
    EXPECT_EQ(shortestFloat(0.99f), "0.99");
}

void checkRoundTripAndShortest(double v) {
    const std::string s = shortestDouble(v);
    ASSERT_EQ(bits(std::strtod(s.c_str(), nullptr)), bits(v)) << s;
    const int digits = significantDigits(s);
    if (digits > 1 && std::trunc(v) != v) {
        char buf[400];  // %g of a double is at most ~330 characters
        std::snprintf(buf, sizeof buf, "%.*g", digits - 1, v);
        EXPECT_NE(std::strtod(buf, nullptr), v) << s << " is not the shortest: " << buf;
    }
}

TEST(NumberText, RandomBitPatternsRoundTripWithTheFewestDigits) {
    std::mt19937_64 rng(12);
    for (int i = 0; i < 200000; ++i) {
        const double v = std::bit_cast<double>(rng());
        if (std::isfinite(v)) {
            checkRoundTripAndShortest(v);
        }
    }
    std::uniform_real_distribution<double> u(-1e4, 1e4);
    for (int i = 0; i < 100000; ++i) {
        checkRoundTripAndShortest(u(rng));
        checkRoundTripAndShortest(std::round(u(rng) * 1000.0) / 1000.0);  // typed-in values
    }
}

TEST(NumberText, SpelledAsQJsonDocumentSpellsIt) {
    for (double v : {0.0004, 0.004, 4e-5, 1e20, 1.2345678901234568e20, 1e16, 9007199254740992.0,
                     9007199254740994.0, 123.456, -0.5, 1e-300, 2500.0, 0.99}) {
        const QByteArray qt = QJsonDocument(QJsonArray{v}).toJson(QJsonDocument::Compact);
        EXPECT_EQ(QByteArray("[") + QByteArray::fromStdString(shortestDouble(v)) + "]", qt) << v;
    }
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> e(-330, 310);
    std::uniform_real_distribution<double> m(1.0, 10.0);
    for (int i = 0; i < 50000; ++i) {
        double v = m(rng) * std::pow(10.0, e(rng));
        if (i % 3 == 0) {
            v = std::round(v * 1e3) / 1e3;
        }
        if (!std::isfinite(v) || v == 0.0) {
            continue;
        }
        const QByteArray qt = QJsonDocument(QJsonArray{v}).toJson(QJsonDocument::Compact);
        ASSERT_EQ(QByteArray("[") + QByteArray::fromStdString(shortestDouble(v)) + "]", qt);
    }
}

}  // namespace
}  // namespace waterbed::io
