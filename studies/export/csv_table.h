#pragma once
// The CSV tables famvr writes (a header row, then one record per row; cells as
// base/csv.h writes and reads them: quoted when they hold a comma, a quote or a line
// break, ...; `#` starts a comment line), read back as text columns.

#include <string>
#include <vector>

namespace famvr {

struct CsvTable {
  std::vector<std::string> columns;            ///< header names, in file order
  std::vector<std::vector<std::string>> rows;  ///< each row has columns.size() fields
};

/// Parses CSV text; `file` names it in messages. Throws InputError naming the
/// file and line for a row whose field count differs from the header's, a quote
/// that is not closed, text after a closing quote or an empty or duplicated header name.
CsvTable ParseCsvTable(const std::string& text, const std::string& file);
/// Reads and parses the file at `path` (InputError when it cannot be opened).
CsvTable ReadCsvTable(const std::string& path);

/// True when `field` is a whole number text (what FormatNumber writes, "nan",
/// "inf", "-inf" included); sets *value. An empty field is not a number.
bool ParseCsvNumber(const std::string& field, double* value);

}  // namespace famvr
