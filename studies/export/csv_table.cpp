#include "studies/export/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "base/input_error.h"

namespace famvr {

namespace {

/// Splits one record starting at text[*pos]; advances *pos past its line end.
/// A quoted field may span lines; *line counts the newlines consumed.
std::vector<std::string> NextRecord(const std::string& text, size_t* pos, int* line, const std::string& file) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  const int start_line = *line;
  size_t i = *pos;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++*line;
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      break;
    } else if (c != '\r') {
      field += c;
    }
  }
  if (quoted) throw InputError(file + ":" + std::to_string(start_line) + ": unterminated quoted field");
  fields.push_back(std::move(field));
  *pos = i < text.size() ? i + 1 : i;
  ++*line;
  return fields;
}

}  // namespace

CsvTable ParseCsvTable(const std::string& text, const std::string& file) {
  CsvTable table;
  size_t pos = 0;
  int line = 1;
  bool header = true;
  while (pos < text.size()) {
    const int record_line = line;
    // Comment and blank lines.
    if (text[pos] == '#' || text[pos] == '\n' || text[pos] == '\r') {
      const size_t end = text.find('\n', pos);
      pos = end == std::string::npos ? text.size() : end + 1;
      ++line;
      continue;
    }
    std::vector<std::string> fields = NextRecord(text, &pos, &line, file);
    if (header) {
      std::set<std::string> seen;
      for (const std::string& name : fields) {
        if (name.empty()) throw InputError(file + ":" + std::to_string(record_line) + ": empty column name");
        if (!seen.insert(name).second) {
          throw InputError(file + ":" + std::to_string(record_line) + ": column \"" + name + "\" appears twice");
        }
      }
      table.columns = std::move(fields);
      header = false;
      continue;
    }
    if (fields.size() != table.columns.size()) {
      throw InputError(file + ":" + std::to_string(record_line) + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(table.columns.size()));
    }
    table.rows.push_back(std::move(fields));
  }
  if (header) throw InputError(file + ": no header row");
  return table;
}

CsvTable ReadCsvTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsvTable(text.str(), path);
}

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
