#include "studies/sweep/sweep_space.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/input_error.h"
#include "studies/io/input_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_path.h"
#include "studies/io/number_format.h"
#include "studies/sampling/design_csv.h"
#include "studies/sweep/sweep_results.h"

namespace famvr {

namespace {

using nlohmann::json;

std::string Indexed(const std::string& prefix, size_t i) { return prefix + "[" + std::to_string(i) + "]"; }

/// An error about a whole space entry (not one of its keys).
[[noreturn]] void FailAt(const std::string& file, const std::string& path, const std::string& message) {
  throw InputError(file + ": field \"" + path + "\": " + message);
}

/// Reads "field" of a dimension: a valid dotted path, not inside "space", not swept twice.
std::string ReadField(const FieldReader& entry, std::set<std::string>& seen) {
  const std::string field = entry.String("field");
  try {
    SplitJsonPath(field);
  } catch (const InputError& e) {
    entry.Fail("field", e.what());
  }
  if (field == "space" || field.rfind("space.", 0) == 0) entry.Fail("field", "cannot sweep the space itself");
  if (!seen.insert(field).second) {
    entry.Fail("field", "\"" + field + "\" is swept twice");
  }
  return field;
}

/// Calls the caller's check and names the space entry when it fails.
void CheckValue(const SweepFieldCheck& check, const FieldReader& entry, std::string_view key, const std::string& field,
                const json& value) {
  if (!check) return;
  try {
    check(field, value);
  } catch (const InputError& e) {
    entry.Fail(key, "sweeping \"" + field + "\" to " + JsonValueText(value) + " gives an invalid study: " + e.what());
  }
}

/// A swept value listed in the file: a finite number, a string or a boolean.
void RequireScalar(const FieldReader& entry, const std::string& key, const json& value) {
  const bool ok = value.is_string() || value.is_boolean() || (value.is_number() && std::isfinite(value.get<double>()));
  if (!ok) entry.Fail(key, "expected a finite number, a string or true/false, got " + JsonValueText(value));
}

struct Range {
  double from = 0.0;
  double to = 0.0;
  bool log = false;
};

/// from, to and spacing of a grid dimension or an LHS range.
Range ReadRange(const FieldReader& entry) {
  Range r;
  r.from = entry.Number("from");
  r.to = entry.Number("to");
  const std::string spacing = entry.Has("spacing") ? entry.String("spacing") : "linear";
  if (spacing == "log") {
    r.log = true;
  } else if (spacing != "linear") {
    entry.Fail("spacing", "expected \"linear\" or \"log\", got " + JsonValueText(entry.Get("spacing")));
  }
  if (r.log) {
    if (!(r.from > 0.0)) entry.Fail("from", "log spacing needs values > 0, got " + JsonValueText(entry.Get("from")));
    if (!(r.to > 0.0)) entry.Fail("to", "log spacing needs values > 0, got " + JsonValueText(entry.Get("to")));
  }
  return r;
}

double MapUnit(const Range& r, double unit) {
  if (r.log) {
    const double lo = std::log10(r.from);
    const double hi = std::log10(r.to);
    return std::pow(10.0, lo + unit * (hi - lo));
  }
  return r.from + unit * (r.to - r.from);
}

SweepSpace ParseGrid(const FieldReader& space, const SweepFieldCheck& check) {
  const json& grid = space.Get("grid");
  if (!grid.is_array()) space.Fail("grid", "expected an array of dimensions, got " + JsonValueText(grid));
  if (grid.empty()) space.Fail("grid", "expected at least one dimension, got []");
  SweepSpace result;
  result.kind = SweepSpaceKind::kGrid;
  std::vector<std::vector<json>> dimensions;
  std::set<std::string> seen;
  size_t total = 1;
  for (size_t d = 0; d < grid.size(); ++d) {
    const std::string path = Indexed(space.FieldPath("grid"), d);
    const FieldReader entry(grid[d], space.file(), path);
    const std::string field = ReadField(entry, seen);
    std::vector<json> values;
    if (entry.Has("values")) {
      entry.RejectUnknownKeys({"field", "values"});
      const json& list = entry.Get("values");
      if (!list.is_array()) entry.Fail("values", "expected an array, got " + JsonValueText(list));
      if (list.empty()) entry.Fail("values", "expected at least one value, got []");
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string key = Indexed("values", i);
        RequireScalar(entry, key, list[i]);
        CheckValue(check, entry, key, field, list[i]);
        values.push_back(list[i]);
      }
    } else {
      entry.RejectUnknownKeys({"field", "from", "to", "count", "spacing"});
      if (!entry.Has("from") && !entry.Has("to") && !entry.Has("count")) {
        entry.Fail("values", "missing: give \"values\": [...] or \"from\", \"to\" and \"count\"");
      }
      const int count = entry.Integer("count", 1, static_cast<int>(kMaxSweepPoints));
      const Range range = ReadRange(entry);
      if (count == 1 && range.from != range.to) {
        entry.Fail("count", "count 1 needs from == to (got from " + FormatNumber(range.from) + ", to " +
                                FormatNumber(range.to) + ")");
      }
      CheckValue(check, entry, "from", field, range.from);
      CheckValue(check, entry, "to", field, range.to);
      const std::vector<double> numbers =
          range.log ? LogSpacedValues(range.from, range.to, count) : LinearSpacedValues(range.from, range.to, count);
      values.assign(numbers.begin(), numbers.end());
    }
    total *= values.size();
    if (total > kMaxSweepPoints) {
      FailAt(space.file(), path,
             "the grid has more than " + std::to_string(kMaxSweepPoints) + " points; split the study");
    }
    result.fields.push_back(field);
    result.shape.push_back(values.size());
    dimensions.push_back(std::move(values));
  }
  // Row-major: the last dimension varies fastest.
  result.points.reserve(total);
  std::vector<size_t> index(dimensions.size(), 0);
  for (size_t p = 0; p < total; ++p) {
    std::vector<json> point;
    point.reserve(dimensions.size());
    for (size_t d = 0; d < dimensions.size(); ++d) point.push_back(dimensions[d][index[d]]);
    result.points.push_back(std::move(point));
    for (size_t d = dimensions.size(); d-- > 0;) {
      if (++index[d] < dimensions[d].size()) break;
      index[d] = 0;
    }
  }
  return result;
}

SweepSpace ParseLatinHypercube(const FieldReader& space, const SweepFieldCheck& check) {
  const FieldReader lhs = space.Object("lhs");
  lhs.RejectUnknownKeys({"samples", "seed", "ranges"});
  const int samples = lhs.Integer("samples", 1, static_cast<int>(kMaxSweepPoints));
  const json& seed_value = lhs.Get("seed");
  const bool seed_ok =
      seed_value.is_number_unsigned() || (seed_value.is_number_integer() && seed_value.get<int64_t>() >= 0);
  if (!seed_ok) {
    lhs.Fail("seed", "expected an integer >= 0, got " + JsonValueText(seed_value));
  }
  const uint64_t seed = seed_value.get<uint64_t>();
  const json& ranges = lhs.Get("ranges");
  if (!ranges.is_array()) lhs.Fail("ranges", "expected an array of ranges, got " + JsonValueText(ranges));
  if (ranges.empty()) lhs.Fail("ranges", "expected at least one range, got []");

  SweepSpace result;
  result.kind = SweepSpaceKind::kLatinHypercube;
  std::vector<Range> parsed;
  std::set<std::string> seen;
  for (size_t d = 0; d < ranges.size(); ++d) {
    const FieldReader entry(ranges[d], space.file(), Indexed(lhs.FieldPath("ranges"), d));
    entry.RejectUnknownKeys({"field", "from", "to", "spacing"});
    const std::string field = ReadField(entry, seen);
    const Range range = ReadRange(entry);
    if (!(range.from < range.to)) {
      entry.Fail("to", "must be > from (" + FormatNumber(range.from) + "), got " + JsonValueText(entry.Get("to")));
    }
    CheckValue(check, entry, "from", field, range.from);
    CheckValue(check, entry, "to", field, range.to);
    result.fields.push_back(field);
    parsed.push_back(range);
  }
  const auto unit = LatinHypercubeUnitSamples(samples, static_cast<int>(parsed.size()), seed);
  result.points.reserve(samples);
  for (int i = 0; i < samples; ++i) {
    std::vector<json> point;
    for (size_t d = 0; d < parsed.size(); ++d) point.push_back(MapUnit(parsed[d], unit[i][d]));
    result.points.push_back(std::move(point));
  }
  result.shape = {result.points.size()};
  return result;
}

/// "points_file": a design CSV (header = field paths), relative to the study file's folder.
SweepSpace ParsePointsFile(const FieldReader& space, const SweepFieldCheck& check) {
  const std::string name = space.String("points_file");
  if (name.empty()) space.Fail("points_file", "expected a file name, got \"\"");
  std::filesystem::path path(name);
  if (path.is_relative()) path = std::filesystem::path(space.file()).parent_path() / path;
  std::string text;
  try {
    text = ReadInputFile(path.string());  // noted in the run's files read: provenance, rerun, output check
  } catch (const InputError& e) {
    space.Fail("points_file", e.what());
  }
  DesignTable design;
  try {
    design = ParseDesignCsv(text, path.string());
  } catch (const InputError& e) {
    space.Fail("points_file", e.what());
  }
  if (design.rows.size() > kMaxSweepPoints) {
    space.Fail("points_file", "more than " + std::to_string(kMaxSweepPoints) + " points");
  }
  SweepSpace result;
  result.kind = SweepSpaceKind::kPoints;
  for (const std::string& field : design.fields) {
    try {
      SplitJsonPath(field);
    } catch (const InputError& e) {
      space.Fail("points_file", path.string() + ": column \"" + field + "\": " + e.what());
    }
    if (field == "space" || field.rfind("space.", 0) == 0) {
      space.Fail("points_file", path.string() + ": column \"" + field + "\": cannot sweep the space itself");
    }
  }
  // Like the ends of an lhs range: each column's smallest and largest number and
  // every distinct other value are checked (each row's fields are parsed again by the run).
  if (check) {
    for (size_t j = 0; j < design.fields.size(); ++j) {
      std::vector<std::pair<size_t, json>> probes;  // (row, value)
      size_t lo = SIZE_MAX, hi = SIZE_MAX;
      std::set<std::string> texts;
      for (size_t i = 0; i < design.rows.size(); ++i) {
        const json& v = design.rows[i][j];
        if (v.is_number()) {
          if (lo == SIZE_MAX || v.get<double>() < design.rows[lo][j].get<double>()) lo = i;
          if (hi == SIZE_MAX || v.get<double>() > design.rows[hi][j].get<double>()) hi = i;
        } else if (texts.insert(v.dump()).second) {
          probes.emplace_back(i, v);
        }
      }
      if (lo != SIZE_MAX) probes.emplace_back(lo, design.rows[lo][j]);
      if (hi != SIZE_MAX && hi != lo) probes.emplace_back(hi, design.rows[hi][j]);
      for (const auto& [row, value] : probes) {
        try {
          check(design.fields[j], value);
        } catch (const InputError& e) {
          space.Fail("points_file", path.string() + " row " + std::to_string(row + 1) + ": setting \"" +
                                        design.fields[j] + "\" to " + JsonValueText(value) +
                                        " gives an invalid study: " + e.what());
        }
      }
    }
  }
  result.fields = design.fields;
  result.points = std::move(design.rows);
  result.shape = {result.points.size()};
  result.source_digest = StudyIdentity(nlohmann::json(text));
  return result;
}

SweepSpace ParsePoints(const FieldReader& space, const SweepFieldCheck& check) {
  const json& list = space.Get("points");
  if (!list.is_array()) space.Fail("points", "expected an array of objects, got " + JsonValueText(list));
  if (list.empty()) space.Fail("points", "expected at least one point, got []");
  if (list.size() > kMaxSweepPoints) space.Fail("points", "more than " + std::to_string(kMaxSweepPoints) + " points");
  SweepSpace result;
  result.kind = SweepSpaceKind::kPoints;
  for (size_t p = 0; p < list.size(); ++p) {
    const std::string path = Indexed(space.FieldPath("points"), p);
    const FieldReader entry(list[p], space.file(), path);
    if (list[p].empty()) FailAt(space.file(), path, "expected at least one field, got {}");
    std::vector<std::string> fields;
    std::vector<json> point;
    for (const auto& item : list[p].items()) {
      const std::string& field = item.key();
      try {
        SplitJsonPath(field);
      } catch (const InputError& e) {
        entry.Fail(field, e.what());
      }
      if (field == "space" || field.rfind("space.", 0) == 0) entry.Fail(field, "cannot sweep the space itself");
      RequireScalar(entry, field, item.value());
      CheckValue(check, entry, field, field, item.value());
      fields.push_back(field);
      point.push_back(item.value());
    }
    if (p == 0) {
      result.fields = fields;
    } else if (fields != result.fields) {
      std::string expected;
      for (const std::string& f : result.fields) expected += (expected.empty() ? "" : ", ") + f;
      FailAt(space.file(), path,
             "every point must set the same fields as " + space.FieldPath("points") + "[0] (" + expected + "), got " +
                 JsonValueText(list[p]));
    }
    result.points.push_back(std::move(point));
  }
  result.shape = {result.points.size()};
  return result;
}

}  // namespace

std::vector<double> LinearSpacedValues(double from, double to, int count) {
  std::vector<double> values(count);
  for (int i = 0; i < count; ++i) values[i] = from + (to - from) * (static_cast<double>(i) / (count - 1));
  values[0] = from;
  values[count - 1] = to;
  return values;
}

std::vector<double> LogSpacedValues(double from, double to, int count) {
  std::vector<double> values(count);
  const double lo = std::log10(from);
  const double hi = std::log10(to);
  for (int i = 0; i < count; ++i) values[i] = std::pow(10.0, lo + (hi - lo) * (static_cast<double>(i) / (count - 1)));
  values[0] = from;
  values[count - 1] = to;
  return values;
}

std::string SweepValueText(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_unsigned()) return std::to_string(value.get<uint64_t>());
  if (value.is_number_integer()) return std::to_string(value.get<int64_t>());
  if (value.is_number_float()) return FormatNumber(value.get<double>());
  return value.dump();
}

SweepSpace ParseSweepSpace(const json& space, const std::string& file, const SweepFieldCheck& check,
                           const std::string& prefix) {
  const FieldReader reader(space, file, prefix);
  reader.RejectUnknownKeys({"description", "grid", "lhs", "points", "points_file"});
  const int kinds =
      static_cast<int>(reader.Has("grid")) + reader.Has("lhs") + reader.Has("points") + reader.Has("points_file");
  if (kinds != 1) {
    throw InputError(file + ": field \"" + prefix +
                     "\": give exactly one of \"grid\", \"lhs\", \"points\" or \"points_file\", got " +
                     JsonValueText(space));
  }
  if (reader.Has("points_file")) return ParsePointsFile(reader, check);
  if (reader.Has("grid")) return ParseGrid(reader, check);
  if (reader.Has("lhs")) return ParseLatinHypercube(reader, check);
  return ParsePoints(reader, check);
}

}  // namespace famvr
