#include "fitting/recording_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "base/csv.h"
#include "base/input_error.h"
#include "core/units.h"
#include "fitting/characterization_csv.h"

namespace famvr {

namespace recording_csv_internal {

constexpr double kAtmospherePa = 101325.0;

[[noreturn]] void Fail(const std::string& source, const CsvRecord& r, const std::string& message) {
  ThrowCsvError(source, r.line, message + " (line: \"" + EscapeInvisible(r.text) + "\")");
}

struct PressureColumn {
  int column = 0;
  double pa_per_unit = 1.0;
};

}  // namespace recording_csv_internal
using namespace recording_csv_internal;

Recording ParseRecordingCsv(std::string_view text, const std::string& source) {
  Recording rec;
  rec.source = source;
  CsvReader reader(text, source, CsvReader::kDetectSeparator);
  CsvRecord header;
  if (!reader.Next(&header)) {
    throw InputError(source + ": empty file (expected a header t_s,theta_deg,P_plus_1_Pa,...,P_minus_1_Pa,...)");
  }
  const size_t columns = header.cells.size();
  int t_column = -1, theta_column = -1;
  std::map<int, PressureColumn> plus, minus;
  std::vector<int> extra;
  for (size_t c = 0; c < columns; ++c) {
    const std::string name = AsciiLowerCase(header.cells[c]);
    const auto duplicate = [&] { Fail(source, header, "column \"" + header.cells[c] + "\" appears twice"); };
    if (name == "t_s") {
      if (t_column >= 0) duplicate();
      t_column = static_cast<int>(c);
      continue;
    }
    if (name == "theta_deg") {
      if (theta_column >= 0) duplicate();
      theta_column = static_cast<int>(c);
      continue;
    }
    const bool is_plus = name.rfind("p_plus_", 0) == 0, is_minus = name.rfind("p_minus_", 0) == 0;
    if (is_plus || is_minus) {
      const std::string rest = name.substr(is_plus ? 7 : 8);  // "<i>_<unit>"
      const auto underscore = rest.find('_');
      int index = 0;
      const bool numbered =
          underscore != std::string::npos && underscore > 0 &&
          std::from_chars(rest.data(), rest.data() + underscore, index).ptr == rest.data() + underscore && index >= 1;
      if (!numbered) {
        // P_plus_1_actual_kPa and the like stay extra columns only when they do not look like a pressure.
        extra.push_back(static_cast<int>(c));
        continue;
      }
      const std::string unit = rest.substr(underscore + 1);
      const std::optional<double> scale = PressureUnitToPa(unit);
      if (!scale) {
        if (unit.find('_') != std::string::npos) {  // e.g. P_plus_1_actual_kPa: kept, not fitted
          extra.push_back(static_cast<int>(c));
          continue;
        }
        Fail(source, header,
             "column \"" + header.cells[c] + "\": a pressure needs a known unit in its name (Pa, kPa, bar, psi)");
      }
      std::map<int, PressureColumn>& side = is_plus ? plus : minus;
      if (side.count(index)) duplicate();
      side[index] = {static_cast<int>(c), *scale};
      continue;
    }
    extra.push_back(static_cast<int>(c));
  }
  if (t_column < 0) Fail(source, header, "no t_s column in the header");
  if (theta_column < 0) Fail(source, header, "no theta_deg column in the header");
  if (plus.empty()) Fail(source, header, "no P_plus_1_<unit> column (pressures of the + bundle's MUs)");
  const int units = static_cast<int>(plus.size());
  if (static_cast<int>(minus.size()) != units) {
    Fail(source, header,
         "wrong MU count: " + std::to_string(units) + " P_plus columns but " + std::to_string(minus.size()) +
             " P_minus columns (both bundles have N MUs)");
  }
  for (const auto* side : {&plus, &minus}) {
    int expected = 1;
    for (const auto& [index, column] : *side) {
      if (index != expected) {
        Fail(source, header,
             std::string("wrong MU count: the ") + (side == &plus ? "P_plus" : "P_minus") +
                 " columns are not numbered 1.." + std::to_string(units) + " (missing " + std::to_string(expected) +
                 ")");
      }
      ++expected;
    }
  }
  rec.units = units;
  for (int c : extra) rec.extra_columns.push_back(header.cells[static_cast<size_t>(c)]);
  rec.extra_values.assign(extra.size(), {});

  std::vector<PressureColumn> pressure_columns;
  for (const auto& [index, column] : plus) pressure_columns.push_back(column);
  for (const auto& [index, column] : minus) pressure_columns.push_back(column);

  CsvRecord r;
  while (reader.Next(&r)) {
    if (r.cells.size() != columns) {
      Fail(source, r,
           "expected " + std::to_string(columns) + " cells as in the header, found " + std::to_string(r.cells.size()));
    }
    const auto number = [&](int c, const char* what) {
      const std::string& cell = r.cells[static_cast<size_t>(c)];
      if (cell.empty())
        Fail(
            source, r,
            std::string("missing value (a gap) in column ") + header.cells[static_cast<size_t>(c)] + " (" + what + ")");
      const std::optional<double> x = ParseCsvNumber(cell);
      if (!x || !std::isfinite(*x)) {
        Fail(source, r,
             "column " + header.cells[static_cast<size_t>(c)] + ": \"" + cell + "\" is not a finite number (" + what +
                 ")");
      }
      return *x;
    };
    const double t = number(t_column, "time");
    if (!rec.t_s.empty() && !(t > rec.t_s.back())) {
      Fail(source, r,
           "t_s = " + r.cells[static_cast<size_t>(t_column)] + (t == rec.t_s.back() ? " repeats" : " decreases from") +
               " the previous sample's time (line " + std::to_string(rec.line.back()) + "); times must increase");
    }
    rec.t_s.push_back(t);
    rec.theta_rad.push_back(number(theta_column, "angle") * kDegToRad);
    for (const PressureColumn& p : pressure_columns) {
      const double pa = number(p.column, "pressure") * p.pa_per_unit;
      if (pa < -kAtmospherePa) {
        Fail(source, r,
             "column " + header.cells[static_cast<size_t>(p.column)] + ": " + r.cells[static_cast<size_t>(p.column)] +
                 " is below -1 atm (not a gauge pressure)");
      }
      rec.pressure_pa.push_back(pa);
    }
    for (size_t e = 0; e < extra.size(); ++e) {
      const std::optional<double> x = ParseCsvNumber(r.cells[static_cast<size_t>(extra[e])]);
      rec.extra_values[e].push_back(x ? *x : std::nan(""));
    }
    rec.line.push_back(r.line);
  }
  if (rec.samples() < 2)
    throw InputError(source + ": a recording needs at least 2 samples, found " + std::to_string(rec.samples()));
  // Gaps: a step longer than kMaxStepRatio median steps.
  std::vector<double> steps(rec.samples() - 1);
  for (size_t k = 0; k + 1 < rec.samples(); ++k) steps[k] = rec.t_s[k + 1] - rec.t_s[k];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] > kMaxStepRatio * median) {
      ThrowCsvError(source, rec.line[k + 1],
                    "a gap in the recording: " + std::to_string(steps[k]) + " s since the previous sample (line " +
                        std::to_string(rec.line[k]) + "), more than " +
                        std::to_string(static_cast<int>(kMaxStepRatio)) + " times the median step " +
                        std::to_string(median) + " s");
    }
  }
  SetPressureNoiseFloor(rec);
  return rec;
}

void SetPressureNoiseFloor(Recording& rec) {
  // The transducer noise around 0 from the negative readings (half-normal: E[P^2 | P < 0] = sigma^2).
  double sum_sq = 0.0;
  long negative = 0;
  for (double p : rec.pressure_pa) {
    if (p < 0.0) {
      sum_sq += p * p;
      ++negative;
    }
  }
  if (negative >= kMinNoiseReadings) {
    rec.pressure_noise_estimate_pa = std::sqrt(sum_sq / static_cast<double>(negative));
    rec.pressure_floor_pa = kNoiseFloorSigmas * rec.pressure_noise_estimate_pa;
  }
}

Recording ReadRecordingCsv(const std::string& path) {
  const std::string text = ReadCsvFile(path);
  return ParseRecordingCsv(text, path);
}

}  // namespace famvr
