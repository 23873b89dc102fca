#pragma once
/// @file
/// How Waterbed spells a double in the files that must read back exactly (project files, every
/// coefficient export): the shortest digits that read back as the same double (issue 12 item 9;
/// %.17g writes 0.99 as 0.98999999999999999). Measured series (the simulation CSV) keep their
/// documented %.15g.
///
/// The spelling is the one QJsonDocument uses, so a value reads the same in the JSON and in the
/// text exports: an integral value of magnitude <= 2^53 as an integer ("2500"); otherwise the
/// shortest round-trip digits in fixed or exponent notation, whichever is shorter, fixed on a tie
/// ("0.99", "1e-07", "1.5e+22", "12345678901234567000"). One difference from Qt: -0 is written
/// "-0" (QJsonDocument writes "0", which reads back as +0). std::strtod / std::from_chars /
/// QByteArray::toDouble of the text give the same bits back (tests/io/number_text_test.cpp).

#include <string>

namespace waterbed::io {

/// The shortest round-trip spelling of `v` (see the file comment). @pre v is finite
std::string shortestDouble(double v);
/// Appends shortestDouble(v) to `out` without a temporary string (the CSV writers' hot path).
void appendShortestDouble(std::string& out, double v);

/// The shortest round-trip spelling of a float (to_chars), for C `float` literals.
/// @pre v is finite
std::string shortestFloat(float v);

}  // namespace waterbed::io
