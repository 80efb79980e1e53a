// A small numeric CSV reader: a header naming the columns (with their units), then
// rows of finite numbers. Every row keeps its line number so that later checks
// (monotonic nodes, grids) can still point at the line. Lines starting with '#' and
// blank lines are skipped; no quoting (cells are numbers).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace aerofit::data {

struct CsvRow {
  int line;                   // 1-based line in the file
  std::vector<double> cells;  // one per column; NaN only for an allowed empty cell
};

struct CsvTable {
  std::string path;
  int header_line = 0;
  std::vector<std::string> columns;
  std::vector<CsvRow> rows;

  /// Index of the column with this name, or -1.
  int Find(std::string_view name) const;
  /// "name (column N)", 1-based, the key of an InputError about that column.
  std::string ColumnKey(int index) const;
};

struct CsvOptions {
  /// An empty cell reads as NaN ("not measured") instead of being an error.
  bool allow_empty_cells = false;
  /// When not empty, only these columns are read as numbers (and must be there: a
  /// missing one is an error at the header); the cells of the others are not looked
  /// at and read as NaN, so a log's text columns (a sensor id) may stand beside them.
  std::vector<std::string> numeric_columns;
};

/// Reads a numeric CSV file. Throws InputError naming the file, line and column for:
/// an unreadable or empty file, a header without data rows, an empty or repeated
/// column name, a row with the wrong number of cells, a cell that is not a number,
/// a NaN or infinite cell.
CsvTable ReadCsvTable(const std::string& path, const CsvOptions& options = {});

}  // namespace aerofit::data
