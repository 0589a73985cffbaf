#include "fitting/characterization_csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "studies/io/input_error.h"

namespace famvr {

namespace {

constexpr std::string_view kKnownColumns = "pressure_Pa, pressure_kPa, pressure_bar, blocked_force_N, free_strain";

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::optional<double> ParseNumber(std::string_view cell) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  double x = 0.0;
  const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), x);
  if (result.ec != std::errc() || result.ptr != cell.data() + cell.size()) return std::nullopt;
  return x;
}

class Location {
 public:
  Location(const std::string& source, int line, std::string_view text)
      : source_(source), line_(line), text_(Trim(text)) {}
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(source_ + ":" + std::to_string(line_) + ": " + message + " (line: \"" + std::string(text_) +
                     "\")");
  }

 private:
  const std::string& source_;
  int line_;
  std::string_view text_;
};

enum class Column { kPressure, kBlockedForce, kFreeStrain };

}  // namespace

CharacterizationData ParseCharacterizationCsv(std::string_view text, const std::string& source) {
  CharacterizationData data;
  data.source = source;
  std::vector<Column> columns;
  double pressure_to_pa = 1.0;
  bool have_header = false;
  int line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const std::string_view line =
        text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    start = end == std::string_view::npos ? text.size() : end + 1;
    ++line_number;
    const std::string_view content = Trim(line);
    if (content.empty() || content.front() == '#') continue;
    const Location where(source, line_number, content);
    const std::vector<std::string_view> cells = SplitCells(content);

    if (!have_header) {
      if (ParseNumber(cells.front())) {
        where.Fail("missing header row: expected column names (" + std::string(kKnownColumns) + "), got numbers");
      }
      std::map<std::string_view, int> seen;
      int pressure_columns = 0;
      for (const std::string_view name : cells) {
        if (seen[name]++ > 0) where.Fail("duplicate column \"" + std::string(name) + "\"");
        if (name == "pressure_Pa" || name == "pressure_kPa" || name == "pressure_bar") {
          pressure_to_pa = name == "pressure_Pa" ? 1.0 : name == "pressure_kPa" ? 1e3 : 1e5;
          ++pressure_columns;
          columns.push_back(Column::kPressure);
        } else if (name == "blocked_force_N") {
          data.has_blocked_force_column = true;
          columns.push_back(Column::kBlockedForce);
        } else if (name == "free_strain") {
          data.has_free_strain_column = true;
          columns.push_back(Column::kFreeStrain);
        } else {
          where.Fail("unknown column \"" + std::string(name) +
                     "\" in the header (known: " + std::string(kKnownColumns) + ")");
        }
      }
      if (pressure_columns == 0) {
        where.Fail("no pressure column in the header (need one of pressure_Pa, pressure_kPa, pressure_bar)");
      }
      if (pressure_columns > 1) where.Fail("more than one pressure column in the header");
      if (!data.has_blocked_force_column && !data.has_free_strain_column) {
        where.Fail("no measurement column in the header (need blocked_force_N and/or free_strain)");
      }
      have_header = true;
      continue;
    }

    if (cells.size() != columns.size()) {
      where.Fail("expected " + std::to_string(columns.size()) + " cells, got " + std::to_string(cells.size()));
    }
    double pressure_pa = 0.0;
    std::optional<double> force, strain;
    for (size_t i = 0; i < cells.size(); ++i) {
      const std::string_view cell = cells[i];
      const char* name = columns[i] == Column::kPressure       ? "pressure"
                         : columns[i] == Column::kBlockedForce ? "blocked_force_N"
                                                               : "free_strain";
      if (cell.empty()) {
        if (columns[i] == Column::kPressure) where.Fail("the pressure cell is empty");
        continue;
      }
      const std::optional<double> x = ParseNumber(cell);
      if (!x) where.Fail(std::string(name) + ": \"" + std::string(cell) + "\" is not a number");
      if (!std::isfinite(*x)) where.Fail(std::string(name) + ": \"" + std::string(cell) + "\" is not a finite number");
      switch (columns[i]) {
        case Column::kPressure:
          if (*x < 0.0) where.Fail("negative pressure \"" + std::string(cell) + "\"");
          pressure_pa = *x * pressure_to_pa;
          break;
        case Column::kBlockedForce:
          force = *x;
          break;
        case Column::kFreeStrain:
          if (!(*x >= 0.0 && *x < 1.0)) where.Fail("free_strain \"" + std::string(cell) + "\" is outside [0, 1)");
          strain = *x;
          break;
      }
    }
    if (!force && !strain) where.Fail("the row has no measurement (blocked_force_N and free_strain both empty)");
    if (force) data.blocked_force.push_back({pressure_pa, *force, line_number});
    if (strain) data.free_strain.push_back({pressure_pa, *strain, line_number});
  }
  if (!have_header) {
    throw InputError(source + ":" + std::to_string(line_number) +
                     ": empty file (no header row; expected columns such as pressure_kPa,blocked_force_N,free_strain)");
  }
  return data;
}

CharacterizationData ReadCharacterizationCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCharacterizationCsv(text.str(), path);
}

std::string CharacterizationCsvText(const CharacterizationData& data, const std::vector<std::string>& comment) {
  // Rows in pressure order of the union of both series, matched by line.
  std::map<int, std::pair<double, std::pair<std::optional<double>, std::optional<double>>>> rows;
  for (const Measurement& m : data.blocked_force) {
    rows[m.line].first = m.pressure_pa;
    rows[m.line].second.first = m.value;
  }
  for (const Measurement& m : data.free_strain) {
    rows[m.line].first = m.pressure_pa;
    rows[m.line].second.second = m.value;
  }
  std::string out;
  for (const std::string& c : comment) out += "# " + c + "\n";
  out += "pressure_kPa,blocked_force_N,free_strain\n";
  char buffer[96];
  for (const auto& [line, row] : rows) {
    std::snprintf(buffer, sizeof buffer, "%.3f,", row.first / 1e3);
    out += buffer;
    if (row.second.first) {
      std::snprintf(buffer, sizeof buffer, "%.2f", *row.second.first);
      out += buffer;
    }
    out += ",";
    if (row.second.second) {
      std::snprintf(buffer, sizeof buffer, "%.5f", *row.second.second);
      out += buffer;
    }
    out += "\n";
  }
  return out;
}

}  // namespace famvr
