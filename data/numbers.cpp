#include "aerofit/data/numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace aerofit::data {

bool ParseFiniteNumber(std::string_view text, double* value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  // from_chars takes no leading '+', which YAML and CSV writers sometimes emit.
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  if (text.empty()) return false;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return false;
  if (!std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::string FormatExact(double value) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  if (ec != std::errc()) return FormatG(value, 17);
  return std::string(buf, end);
}

std::string CsvCell(double value) { return std::isfinite(value) ? FormatExact(value) : ""; }

std::string JsonNumberText(double value) {
  return std::isfinite(value) ? FormatExact(value) : "null";
}

std::string FormatG(double value, int significant_digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", significant_digits, value);
  return buf;
}

}  // namespace aerofit::data
