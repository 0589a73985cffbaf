#include "studies/sampling/design_csv.h"

#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

#include "base/csv.h"
#include "base/input_error.h"
#include "studies/io/number_format.h"

namespace famvr {

namespace {

std::string CellText(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number_unsigned()) return std::to_string(v.get<unsigned long long>());
  if (v.is_number()) return FormatNumber(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s.empty()) throw std::invalid_argument("design CSV: the empty text cannot be written (it reads as no value)");
    return s;  // quoted by AppendCsvRow when it needs it
  }
  throw std::invalid_argument("design CSV: cannot write the value " + v.dump());
}

}  // namespace

std::string DesignCsv(const DesignTable& design) {
  std::string text;
  AppendCsvRow(text, design.fields);
  std::vector<std::string> cells;
  for (const auto& row : design.rows) {
    cells.clear();
    for (const nlohmann::json& v : row) cells.push_back(CellText(v));
    AppendCsvRow(text, cells);
  }
  return text;
}

DesignTable ParseDesignCsv(const std::string& text, const std::string& file, bool allow_nonfinite) {
  DesignTable design;
  bool have_header = false;
  CsvReader reader(text, file);
  CsvRecord record;
  while (reader.Next(&record)) {
    const std::string where = file + ":" + std::to_string(record.line);
    std::vector<std::string>& cells = record.cells;
    if (!have_header) {
      std::set<std::string> seen;
      for (size_t j = 0; j < cells.size(); ++j) {
        if (cells[j].empty()) throw InputError(where + ": column " + std::to_string(j + 1) + " of the header is empty");
        if (!seen.insert(cells[j]).second) {
          throw InputError(where + ": column \"" + cells[j] + "\" appears twice in the header");
        }
      }
      design.fields = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != design.fields.size()) {
      throw InputError(where + ": expected " + std::to_string(design.fields.size()) + " cells (" +
                       std::to_string(design.fields.size()) + " columns in the header), got " +
                       std::to_string(cells.size()));
    }
    std::vector<nlohmann::json> row;
    row.reserve(cells.size());
    for (size_t j = 0; j < cells.size(); ++j) {
      const std::string& c = cells[j];
      const std::string cell_where = where + ", column \"" + design.fields[j] + "\"";
      if (c.empty()) throw InputError(cell_where + ": empty cell");
      double x = 0.0;
      const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), x);
      const bool numeric = ec == std::errc() && end == c.data() + c.size();
      const bool looks_numeric =
          c.find_first_not_of("0123456789+-.eE") == std::string::npos || c == "nan" || c == "inf" || c == "-inf";
      if (numeric && (std::isfinite(x) || allow_nonfinite)) {
        row.emplace_back(x);
      } else if (looks_numeric || (ec == std::errc::result_out_of_range)) {
        throw InputError(cell_where + ": expected a finite number, got \"" + c + "\"");
      } else if (c == "true" || c == "false") {
        row.emplace_back(c == "true");
      } else {
        row.emplace_back(c);
      }
    }
    design.rows.push_back(std::move(row));
    design.lines.push_back(static_cast<long>(record.line));
  }
  if (!have_header) throw InputError(file + ": empty design (expected a header naming the fields)");
  if (design.rows.empty()) throw InputError(file + ": the design has a header but no rows");
  return design;
}

DesignTable ReadDesignCsv(const std::string& path, bool allow_nonfinite) {
  return ParseDesignCsv(ReadCsvFile(path), path, allow_nonfinite);
}

}  // namespace famvr
