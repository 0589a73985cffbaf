#include "fitting/characterization_csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "base/input_error.h"

namespace famvr {

namespace {

constexpr std::string_view kKnownColumns =
    "pressure_Pa|kPa|bar|psi, blocked_force_N|lbf (or force_N|lbf), free_strain or free_strain_percent";
constexpr double kPaPerPsi = 6894.757293168361;    // 0.45359237 kg x 9.80665 m/s^2 / (0.0254 m)^2
constexpr double kNewtonPerLbf = 4.4482216152605;  // 0.45359237 kg x 9.80665 m/s^2

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

/// Invisible or space-like code points a spreadsheet may leave in a cell.
bool IsInvisible(char32_t cp) {
  return (cp >= 0x80 && cp <= 0x9F) || cp == 0xA0 || cp == 0xAD || cp == 0x34F || cp == 0x61C || cp == 0x115F ||
         cp == 0x1160 || cp == 0x17B4 || cp == 0x17B5 || cp == 0x180E || (cp >= 0x2000 && cp <= 0x200F) ||
         (cp >= 0x2028 && cp <= 0x202F) || (cp >= 0x205F && cp <= 0x206F) || cp == 0x3000 || cp == 0x3164 ||
         cp == 0xFEFF || cp == 0xFFA0 || (cp >= 0xFFF9 && cp <= 0xFFFB);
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

/// Cells of one line: quoted cells ("a, b", "say ""x""") keep their separators and quotes;
/// blanks around a cell are dropped.
std::vector<std::string> SplitCells(std::string_view line, char separator, const Location& where) {
  std::vector<std::string> cells;
  size_t i = 0;
  while (true) {
    while (i < line.size() && IsBlank(line[i]) && line[i] != separator) ++i;
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        cell += line[i++];
      }
      if (!closed) where.Fail("a quoted cell is not closed (a \" without its closing \")");
      while (i < line.size() && IsBlank(line[i]) && line[i] != separator) ++i;
      if (i < line.size() && line[i] != separator) {
        where.Fail("text after the closing quote of cell " + std::to_string(cells.size() + 1));
      }
    } else {
      const size_t end = line.find(separator, i);
      cell = std::string(Trim(line.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i)));
      i = end == std::string_view::npos ? line.size() : end;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the separator
  }
  return cells;
}

/// The separator of the file: a comma, or a semicolon / tab when the header has no comma
/// outside quotes (spreadsheets in locales with a decimal comma).
char DetectSeparator(std::string_view header) {
  bool quoted = false;
  bool semicolon = false, tab = false;
  for (char c : header) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (c == ',') return ',';
    semicolon = semicolon || c == ';';
    tab = tab || c == '\t';
  }
  return semicolon ? ';' : tab ? '\t' : ',';
}

enum class Column { kPressure, kBlockedForce, kFreeStrain, kIgnored };

struct HeaderColumn {
  Column kind = Column::kIgnored;
  double to_si = 1.0;  ///< factor to Pa, N or strain fraction
};

/// Classifies one header name (case-insensitive). Unknown units of a measurement are errors.
HeaderColumn ClassifyColumn(const std::string& name, const Location& where) {
  const std::string n = Lower(name);
  const auto unit_after = [&n](std::string_view stem) -> std::optional<std::string> {
    if (n == stem) return std::string();
    if (n.size() > stem.size() + 1 && n.compare(0, stem.size(), stem) == 0 && n[stem.size()] == '_') {
      return n.substr(stem.size() + 1);
    }
    return std::nullopt;
  };
  if (const auto unit = unit_after("pressure")) {
    if (*unit == "pa") return {Column::kPressure, 1.0};
    if (*unit == "kpa") return {Column::kPressure, 1e3};
    if (*unit == "bar") return {Column::kPressure, 1e5};
    if (*unit == "psi") return {Column::kPressure, kPaPerPsi};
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

std::string EscapeInvisible(std::string_view text) {
  std::string out;
  char buffer[16];
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '\t') {
        out += "\\t";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c == '\n') {
        out += "\\n";
      } else if (c < 0x20 || c == 0x7F) {
        std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
        out += buffer;
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, then continuation bytes 10xxxxxx.
    const int length = (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    char32_t cp = length == 2 ? c & 0x1F : length == 3 ? c & 0x0F : c & 0x07;
    for (int k = 1; valid && k < length; ++k) {
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      valid = (cc >> 6) == 0x2;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!valid) {
      std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
      out += buffer;
      ++i;
      continue;
    }
    if (IsInvisible(cp)) {
      std::snprintf(buffer, sizeof buffer, "\\u{%04X}", static_cast<unsigned>(cp));
      out += buffer;
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  return out;
}

CharacterizationData ParseCharacterizationCsv(std::string_view text, const std::string& source) {
  CharacterizationData data;
  data.source = source;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark

  std::vector<HeaderColumn> columns;
  std::vector<std::string> ignored;
  char separator = ',';
  bool have_header = false;
  int line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    // One physical line, ended by LF, CRLF or CR.
    size_t end = text.find_first_of("\r\n", start);
    const std::string_view line =
        text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    if (end == std::string_view::npos) {
      start = text.size();
    } else {
      start = end + (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
    }
    ++line_number;
    const std::string_view content = Trim(line);
    if (content.empty() || content.front() == '#') continue;
    const Location where(source, line_number, content);

    if (!have_header) {
      separator = DetectSeparator(content);
      const std::vector<std::string> names = SplitCells(content, separator, where);
      if (ParseNumber(names.front())) {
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

    const std::vector<std::string> cells = SplitCells(content, separator, where);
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
      const std::optional<double> raw = ParseNumber(cell);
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
