#include "studies/export/csv_table.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>

#include "base/csv.h"
#include "base/input_error.h"

namespace famvr {

CsvTable ParseCsvTable(const std::string& text, const std::string& file) {
  CsvTable table;
  bool header = true;
  CsvReader reader(text, file);
  CsvRecord record;
  while (reader.Next(&record)) {
    if (header) {
      std::set<std::string> seen;
      for (const std::string& name : record.cells) {
        if (name.empty()) ThrowCsvError(file, record.line, "empty column name");
        if (!seen.insert(name).second) ThrowCsvError(file, record.line, "column \"" + name + "\" appears twice");
      }
      table.columns = std::move(record.cells);
      header = false;
      continue;
    }
    if (record.cells.size() != table.columns.size()) {
      ThrowCsvError(
          file, record.line,
          std::to_string(record.cells.size()) + " fields, the header has " + std::to_string(table.columns.size()));
    }
    table.rows.push_back(std::move(record.cells));
  }
  if (header) throw InputError(file + ": no header row");
  return table;
}

CsvTable ReadCsvTable(const std::string& path) { return ParseCsvTable(ReadCsvFile(path), path); }

bool ParseCsvNumber(const std::string& field, double* value) {
  if (field.empty()) return false;
  if (field == "nan" || field == "-nan") {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (field == "inf" || field == "-inf") {
    *value = field[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  const char* end = field.data() + field.size();
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data() + (field[0] == '+' ? 1 : 0), end, x);
  if (ec != std::errc() || ptr != end) return false;
  *value = x;
  return true;
}

}  // namespace famvr
