#include "fitting/characterization_csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "base/csv.h"
#include "base/input_error.h"

namespace famvr {

namespace {

constexpr std::string_view kKnownColumns =
    "pressure_Pa|kPa|bar|psi, blocked_force_N|lbf (or force_N|lbf), free_strain or free_strain_percent";
constexpr double kNewtonPerLbf = 4.4482216152605;  // 0.45359237 kg x 9.80665 m/s^2

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

class Location {
 public:
  Location(const std::string& source, int line, std::string_view text) : source_(source), line_(line), text_(text) {}
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(source_ + ":" + std::to_string(line_) + ": " + message + " (line: \"" + EscapeInvisible(text_) +
                     "\")");
  }

 private:
  const std::string& source_;
  int line_;
  std::string_view text_;
};

enum class Column { kPressure, kBlockedForce, kFreeStrain, kIgnored };

struct HeaderColumn {
  Column kind = Column::kIgnored;
  double to_si = 1.0;  ///< factor to Pa, N or strain fraction
};

/// Classifies one header name (case-insensitive). Unknown units of a measurement are errors.
HeaderColumn ClassifyColumn(const std::string& name, const Location& where) {
  const std::string n = AsciiLowerCase(name);
  const auto unit_after = [&n](std::string_view stem) -> std::optional<std::string> {
    if (n == stem) return std::string();
    if (n.size() > stem.size() + 1 && n.compare(0, stem.size(), stem) == 0 && n[stem.size()] == '_') {
      return n.substr(stem.size() + 1);
    }
    return std::nullopt;
  };
  if (const auto unit = unit_after("pressure")) {
    if (const auto to_pa = PressureUnitToPa(*unit)) return {Column::kPressure, *to_pa};
    where.Fail(
        "column \"" + EscapeInvisible(name) +
        "\": the pressure needs a known unit in its name (pressure_Pa, pressure_kPa, pressure_bar, pressure_psi)");
  }
  for (std::string_view stem : {std::string_view("blocked_force"), std::string_view("force")}) {
    if (const auto unit = unit_after(stem)) {
      if (*unit == "n") return {Column::kBlockedForce, 1.0};
      if (*unit == "lbf") return {Column::kBlockedForce, kNewtonPerLbf};
      where.Fail("column \"" + EscapeInvisible(name) + "\": the force needs a known unit in its name (" +
                 std::string(stem) + "_N or " + std::string(stem) + "_lbf)");
    }
  }
  if (const auto unit = unit_after("free_strain")) {
    if (unit->empty()) return {Column::kFreeStrain, 1.0};
    if (*unit == "percent" || *unit == "pct") return {Column::kFreeStrain, 0.01};
    where.Fail("column \"" + EscapeInvisible(name) +
               "\": free strain is a fraction (free_strain) or in percent (free_strain_percent)");
  }
  return {Column::kIgnored, 1.0};
}

const char* ColumnName(Column c) {
  switch (c) {
    case Column::kPressure:
      return "pressure";
    case Column::kBlockedForce:
      return "blocked_force";
    case Column::kFreeStrain:
      return "free_strain";
    case Column::kIgnored:
      break;
  }
  return "ignored";
}

}  // namespace

CharacterizationData ParseCharacterizationCsv(std::string_view text, const std::string& source) {
  CharacterizationData data;
  data.source = source;
  std::vector<HeaderColumn> columns;
  std::vector<std::string> ignored;
  bool have_header = false;
  // Records as base/csv.h reads them (BOM, LF / CRLF / CR, quotes, comments, blank lines); the
  // separator is the header's.
  CsvReader reader(text, source, CsvReader::kDetectSeparator);
  CsvRecord record;
  while (reader.Next(&record)) {
    const int line_number = record.line;
    const Location where(source, line_number, Trim(record.text));

    if (!have_header) {
      const std::vector<std::string>& names = record.cells;
      if (ParseCsvNumber(names.front())) {
        where.Fail("missing header row: expected column names (" + std::string(kKnownColumns) + "), got numbers");
      }
      std::map<Column, int> count;
      for (size_t i = 0; i < names.size(); ++i) {
        const HeaderColumn column = ClassifyColumn(names[i], where);
        if (column.kind == Column::kIgnored) {
          ignored.push_back(names[i].empty() ? "(unnamed column " + std::to_string(i + 1) + ")"
                                             : "\"" + EscapeInvisible(names[i]) + "\"");
        } else if (++count[column.kind] > 1) {
          if (column.kind == Column::kPressure) where.Fail("more than one pressure column in the header");
          where.Fail("duplicate column: \"" + EscapeInvisible(names[i]) + "\" is a second " + ColumnName(column.kind) +
                     " column");
        }
        columns.push_back(column);
      }
      if (count[Column::kPressure] == 0) {
        where.Fail(
            "no pressure column in the header (need one of pressure_Pa, pressure_kPa, pressure_bar, "
            "pressure_psi)");
      }
      data.has_blocked_force_column = count[Column::kBlockedForce] > 0;
      data.has_free_strain_column = count[Column::kFreeStrain] > 0;
      if (!data.has_blocked_force_column && !data.has_free_strain_column) {
        where.Fail("no measurement column in the header (need blocked_force_N or _lbf and/or free_strain)");
      }
      if (!ignored.empty()) {
        std::string list;
        for (const std::string& name : ignored) list += (list.empty() ? "" : ", ") + name;
        data.warnings.push_back(source + ":" + std::to_string(line_number) + ": ignored " +
                                std::to_string(ignored.size()) + " extra column" + (ignored.size() == 1 ? "" : "s") +
                                ": " + list);
      }
      have_header = true;
      continue;
    }

    const std::vector<std::string>& cells = record.cells;
    if (cells.size() != columns.size()) {
      where.Fail("expected " + std::to_string(columns.size()) + " cells, got " + std::to_string(cells.size()));
    }
    double pressure_pa = 0.0;
    std::optional<double> force, strain;
    for (size_t i = 0; i < cells.size(); ++i) {
      const Column kind = columns[i].kind;
      if (kind == Column::kIgnored) continue;
      const std::string& cell = cells[i];
      const std::string shown = EscapeInvisible(cell);
      const std::string name = kind == Column::kPressure ? "pressure" : ColumnName(kind);
      if (cell.empty()) {
        if (kind == Column::kPressure) where.Fail("the pressure cell is empty");
        continue;
      }
      const std::optional<double> raw = ParseCsvNumber(cell);
      if (!raw) where.Fail(name + ": \"" + shown + "\" is not a number");
      if (!std::isfinite(*raw)) where.Fail(name + ": \"" + shown + "\" is not a finite number");
      const double x = *raw * columns[i].to_si;
      switch (kind) {
        case Column::kPressure:
          if (x < 0.0) where.Fail("negative pressure \"" + shown + "\"");
          pressure_pa = x;
          break;
        case Column::kBlockedForce:
          force = x;
          break;
        case Column::kFreeStrain:
          if (!(x >= 0.0 && x < 1.0)) where.Fail("free_strain \"" + shown + "\" is outside [0, 1)");
          strain = x;
          break;
        case Column::kIgnored:
          break;
      }
    }
    if (!force && !strain) where.Fail("the row has no measurement (blocked force and free strain both empty)");
    if (force) data.blocked_force.push_back({pressure_pa, *force, line_number});
    if (strain) data.free_strain.push_back({pressure_pa, *strain, line_number});
  }
  if (!have_header) {
    throw InputError(source + ":" + std::to_string(reader.lines_read()) +
                     ": empty file (no header row; expected columns such as pressure_kPa,blocked_force_N,free_strain)");
  }
  return data;
}

CharacterizationData ReadCharacterizationCsv(const std::string& path) {
  return ParseCharacterizationCsv(ReadCsvFile(path), path);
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
  AppendCsvRow(out, {"pressure_kPa", "blocked_force_N", "free_strain"});
  // Fixed digits, whole however large the number.
  const auto fixed = [](const char* format, double x) {
    std::string text(static_cast<size_t>(std::snprintf(nullptr, 0, format, x)), '\0');
    std::snprintf(text.data(), text.size() + 1, format, x);
    return text;
  };
  for (const auto& [line, row] : rows) {
    AppendCsvRow(out, {fixed("%.3f", row.first / 1e3), row.second.first ? fixed("%.2f", *row.second.first) : "",
                       row.second.second ? fixed("%.5f", *row.second.second) : ""});
  }
  return out;
}

std::optional<double> PressureUnitToPa(std::string_view unit) {
  constexpr double kPaPerPsi = 6894.757293168361;  // 0.45359237 kg x 9.80665 m/s^2 / (0.0254 m)^2
  if (unit == "pa") return 1.0;
  if (unit == "kpa") return 1e3;
  if (unit == "bar") return 1e5;
  if (unit == "psi") return kPaPerPsi;
  return std::nullopt;
}

}  // namespace famvr
