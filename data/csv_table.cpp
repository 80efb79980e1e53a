#include "data/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/csv_cells.hpp"
#include "data/echo_value.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {}  // namespace

int CsvTable::Find(std::string_view name) const {
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j] == name) return static_cast<int>(j);
  return -1;
}

std::string CsvTable::ColumnKey(int index) const {
  const std::string name =
      (index >= 0 && index < static_cast<int>(columns.size())) ? columns[index] : "";
  return (name.empty() ? std::string("column ") : EchoValue(name) + " (column ") +
         std::to_string(index + 1) + (name.empty() ? "" : ")");
}

CsvTable ReadCsvTable(const std::string& path, const CsvOptions& options) {
  CsvTable table;
  table.path = path;
  // A line at a time: the parsed rows and one line in memory, not the text beside them.
  TextLines lines(path);
  std::string line;
  std::vector<bool> numeric;  // per column: read as a number
  while (lines.Next(&line)) {
    const int line_number = lines.line_number();
    if (SkippableLine(line)) continue;
    const std::vector<std::string_view> cells = SplitCells(line);
    if (table.header_line == 0) {
      table.header_line = line_number;
      for (std::string_view c : cells) {
        if (c.size() >= 2 && c.front() == '"' && c.back() == '"') c = c.substr(1, c.size() - 2);
        const int j = static_cast<int>(table.columns.size());
        if (c.empty())
          throw InputError(path, line_number, "column " + std::to_string(j + 1),
                           "empty column name in the header");
        if (table.Find(c) >= 0)
          throw InputError(path, line_number,
                           EchoValue(c) + " (column " + std::to_string(j + 1) + ")",
                           "column name repeated in the header");
        table.columns.emplace_back(c);
      }
      for (const std::string& name : options.numeric_columns)
        if (table.Find(name) < 0) throw InputError(path, line_number, name, "missing column");
      numeric.assign(table.columns.size(), options.numeric_columns.empty());
      for (const std::string& name : options.numeric_columns) numeric[table.Find(name)] = true;
      continue;
    }
    CheckCellCount(path, line_number, cells.size(), table.columns, table.header_line);
    CsvRow row{line_number, {}};
    row.cells.reserve(cells.size());
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const int col = static_cast<int>(j);
      if (!numeric[j]) {
        row.cells.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      if (cells[j].empty()) {
        if (!options.allow_empty_cells)
          throw InputError(path, line_number, table.ColumnKey(col), "empty cell");
        row.cells.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      double v = 0.0;
      if (!ParseFiniteNumber(cells[j], &v)) {
        const std::string cell(cells[j]);
        throw InputError(
            path, line_number, table.ColumnKey(col),
            "'" + EchoValue(cell) +
                (IsNonFiniteNumber(cell) ? "' is not a finite number" : "' is not a number"));
      }
      row.cells.push_back(v);
    }
    table.rows.push_back(std::move(row));
  }
  if (table.header_line == 0)
    throw InputError(path, 0, "", "empty file: expected a header line naming the columns");
  if (table.rows.empty())
    throw InputError(path, table.header_line, "", "no data rows after the header");
  return table;
}

}  // namespace aerofit::data
