#include "data/csv_cells.hpp"

#include <cmath>
#include <cstdlib>

#include "aerofit/data/input_error.hpp"
#include "data/echo_value.hpp"

namespace aerofit::data {

std::string_view TrimCell(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string_view UnquoteCell(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(TrimCell(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool SkippableLine(std::string_view line) {
  const std::string_view t = TrimCell(line);
  return t.empty() || t.front() == '#';
}

bool IsNonFiniteNumber(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && !std::isfinite(v);
}

std::string ColumnKeyAt(const std::vector<std::string>& columns, std::size_t j) {
  return EchoValue(columns[j]) + " (column " + std::to_string(j + 1) + ")";
}

void CheckCellCount(const std::string& path, int line, std::size_t cells,
                    const std::vector<std::string>& columns, int header_line) {
  if (cells == columns.size()) return;
  const std::string key = cells > columns.size() ? "column " + std::to_string(columns.size() + 1)
                                                 : ColumnKeyAt(columns, cells);
  throw InputError(path, line, key,
                   std::to_string(cells) + " cells, but the header (line " +
                       std::to_string(header_line) + ") names " + std::to_string(columns.size()) +
                       " columns");
}

}  // namespace aerofit::data
