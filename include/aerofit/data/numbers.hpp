// Text <-> double at the boundary: strict parsing (the whole cell, finite only) and
// exact printing (shortest text that reads back to the same double).
#pragma once

#include <string>
#include <string_view>

namespace aerofit::data {

inline constexpr double kPi = 3.14159265358979323846;
/// Degrees are accepted only when reading, and converted here at once.
inline constexpr double kRadPerDeg = kPi / 180.0;
// 180/pi and 1/(pi/180) are the same double, so every file that converted either way
// gets the same numbers from this one.
inline constexpr double kDegPerRad = 180.0 / kPi;

/// Parses all of `text` (surrounding blanks allowed) as a finite double.
/// \return false for empty text, trailing characters, NaN or infinity.
bool ParseFiniteNumber(std::string_view text, double* value);

/// The shortest decimal text that parses back to exactly `value` (std::to_chars):
/// as exact as %.17g, but 0.1 stays "0.1". Non-finite values print as nan/inf.
std::string FormatExact(double value);

/// A CSV cell of a number: FormatExact, or empty for a value not computed
/// (non-finite), as every results table writes it.
std::string CsvCell(double value);

/// A JSON number: FormatExact, or null for a value not computed (non-finite).
std::string JsonNumberText(double value);

/// printf-style %.*g, for human-facing output (trajectory CSV).
std::string FormatG(double value, int significant_digits);

}  // namespace aerofit::data
