// The cell level of aerofit's CSV files (tables, range data, flight data): one line
// split at commas, cells trimmed of blanks, '#' comment lines and blank lines
// skipped. Quoting is not part of the format beyond a header cell in double quotes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace aerofit::data {

/// The text without leading and trailing blanks, tabs and a trailing '\r'.
std::string_view TrimCell(std::string_view s);

/// A cell without one pair of surrounding double quotes ("x_m" -> x_m).
std::string_view UnquoteCell(std::string_view s);

/// The cells of one line, trimmed: "a, b,,c" -> {a, b, "", c}.
std::vector<std::string_view> SplitCells(std::string_view line);

/// A blank line or a comment ('#' first after blanks).
bool SkippableLine(std::string_view line);

/// "nan", "inf", "-Infinity": text that is a number, but not a finite one.
bool IsNonFiniteNumber(const std::string& cell);

/// The key an error names for column j: "x_m (column 3)".
std::string ColumnKeyAt(const std::vector<std::string>& columns, std::size_t j);

/// Throws InputError(path, line, ...) unless a data line has one cell per header
/// column, naming the first cell too many or the first column without a cell.
void CheckCellCount(const std::string& path, int line, std::size_t cells,
                    const std::vector<std::string>& columns, int header_line);

}  // namespace aerofit::data
