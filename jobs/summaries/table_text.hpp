// What the summary writers' tables and printed reports share (internal): a cell
// padded to its column, a line appended piece by piece, and the probable error of
// range tables. Before, group_table.cpp, lintheory_table.cpp, fit_summary.cpp and
// validate_range.cpp each had a copy.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

namespace aerofit::jobs {

/// A probable error is 0.6745 sigma (the half-width of the central 50 % of a normal
/// distribution), as DREV-TM-9703 and McCoy print them.
inline constexpr double kProbableErrorPerSigma = 0.6745;

/// `s` padded with spaces to `width`: on the left (right-aligned) or on the right.
inline std::string Pad(const std::string& s, std::size_t width, bool right = true) {
  if (s.size() >= width) return s;
  return right ? std::string(width - s.size(), ' ') + s : s + std::string(width - s.size(), ' ');
}

/// Appends `parts` to `out` piece by piece: GCC 12 warns falsely (-Wrestrict) on a +
/// chain.
inline void Append(std::string* out, std::initializer_list<std::string_view> parts) {
  for (std::string_view p : parts) out->append(p);
}

}  // namespace aerofit::jobs
