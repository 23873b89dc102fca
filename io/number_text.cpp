#include "io/number_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace waterbed::io {

namespace {

constexpr double kTwoTo53 = 9007199254740992.0;

/// Decimal digits of a non-negative exponent.
int digitCount(int x) {
    int n = 1;
    while (x >= 10) {
        x /= 10;
        ++n;
    }
    return n;
}

}  // namespace

void appendShortestDouble(std::string& out, double v) {
    // The shortest round-trip digits come from to_chars in scientific form ("d.ddde±xx"); the
    // layout is then chosen as QJsonDocument (Qt's qdtoa with FloatingPointShortest) chooses it.
    char buf[40];
    const std::to_chars_result r =
        std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
    if (r.ec != std::errc()) {
        out += "nan";  // unreachable for a finite value: 40 characters hold any double
        return;
    }
    const char* p = buf;
    if (*p == '-') {
        out += '-';
        ++p;
    }
    char digits[20];
    int n = 0;
    for (; p < r.ptr && *p != 'e'; ++p) {
        if (*p != '.') {
            digits[n++] = *p;
        }
    }
    // p at 'e': sign and exponent (to_chars does not terminate its text: parse up to r.ptr).
    int x = 0;
    {
        const char* q = p + 1;
        const bool negative = q < r.ptr && *q == '-';
        if (q < r.ptr && (*q == '-' || *q == '+')) {
            ++q;
        }
        for (; q < r.ptr; ++q) {
            x = 10 * x + (*q - '0');
        }
        x = negative ? -x : x;
    }
    const int fixedLen = x >= 0 ? (n <= x + 1 ? x + 1 : n + 1) : n + 1 - x;
    const int sciLen = n + (n > 1 ? 1 : 0) + 2 + std::max(2, digitCount(std::abs(x)));
    const bool integral = std::trunc(v) == v && std::abs(v) <= kTwoTo53;
    if (integral || fixedLen <= sciLen) {
        if (x < 0) {
            out += "0.";
            out.append(static_cast<std::size_t>(-x - 1), '0');
            out.append(digits, static_cast<std::size_t>(n));
        } else if (n <= x + 1) {
            out.append(digits, static_cast<std::size_t>(n));
            out.append(static_cast<std::size_t>(x + 1 - n), '0');
        } else {
            out.append(digits, static_cast<std::size_t>(x) + 1);
            out += '.';
            out.append(digits + x + 1, static_cast<std::size_t>(n - x - 1));
        }
        return;
    }
    out += digits[0];
    if (n > 1) {
        out += '.';
        out.append(digits + 1, static_cast<std::size_t>(n - 1));
    }
    out += 'e';
    out += x < 0 ? '-' : '+';
    if (std::abs(x) < 10) {
        out += '0';
    }
    const int ax = std::abs(x);
    for (int d = digitCount(ax) - 1, q = ax; d >= 0; --d) {
        int pow10 = 1;
        for (int i = 0; i < d; ++i) {
            pow10 *= 10;
        }
        out += static_cast<char>('0' + q / pow10);
        q %= pow10;
    }
}

std::string shortestDouble(double v) {
    std::string s;
    appendShortestDouble(s, v);
    return s;
}

std::string shortestFloat(float v) {
    char buf[32];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
    return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("nan");
}

}  // namespace waterbed::io
