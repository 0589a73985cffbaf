#include "studies/sweep/sweep_results.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "base/csv.h"
#include "base/input_error.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"

namespace famvr {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "famvr sweep results 1";

std::string MetricKindName(SweepMetricKind kind) {
  switch (kind) {
    case SweepMetricKind::kReal:
      return "real";
    case SweepMetricKind::kInteger:
      return "integer";
    case SweepMetricKind::kBoolean:
      return "boolean";
  }
  return "real";
}

SweepMetricKind ParseMetricKind(const FieldReader& r, std::string_view key) {
  const std::string name = r.String(key);
  if (name == "real") return SweepMetricKind::kReal;
  if (name == "integer") return SweepMetricKind::kInteger;
  if (name == "boolean") return SweepMetricKind::kBoolean;
  r.Fail(key, "expected real, integer or boolean, got " + JsonValueText(r.Get(key)));
}

SweepSpaceKind ParseSpaceKind(const FieldReader& r, std::string_view key) {
  const std::string name = r.String(key);
  if (name == "grid") return SweepSpaceKind::kGrid;
  if (name == "lhs") return SweepSpaceKind::kLatinHypercube;
  if (name == "points") return SweepSpaceKind::kPoints;
  r.Fail(key, "expected grid, lhs or points, got " + JsonValueText(r.Get(key)));
}

json MetricJson(double x, SweepMetricKind kind) {
  if (!std::isfinite(x)) return nullptr;
  switch (kind) {
    case SweepMetricKind::kInteger:
      return static_cast<int64_t>(x);
    case SweepMetricKind::kBoolean:
      return x != 0.0;
    case SweepMetricKind::kReal:
      break;
  }
  return x;
}

double MetricFromJson(const FieldReader& row, const std::string& key, SweepMetricKind kind) {
  const json& v = row.Get(key);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (kind == SweepMetricKind::kBoolean) return row.Boolean(key) ? 1.0 : 0.0;
  return row.Number(key);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::string SweepSpaceKindName(SweepSpaceKind kind) {
  switch (kind) {
    case SweepSpaceKind::kGrid:
      return "grid";
    case SweepSpaceKind::kLatinHypercube:
      return "lhs";
    case SweepSpaceKind::kPoints:
      return "points";
  }
  return "grid";
}

std::string MetricValueProblem(const SweepMetric& m, double x) {
  if (std::isnan(x)) return {};
  if (std::isinf(x)) return "expected a finite number or null, got " + FormatNumber(x);
  if (m.kind == SweepMetricKind::kBoolean && !(x == 0.0 || x == 1.0)) {
    return "expected a boolean (0 or 1), got " + FormatNumber(x);
  }
  if (m.kind == SweepMetricKind::kInteger && !(x >= 0.0 && x <= 9007199254740992.0 && x == std::floor(x))) {
    return "expected a whole number >= 0, got " + FormatNumber(x);
  }
  return {};
}

std::string MetricRowProblem(const std::vector<SweepMetric>& metrics, const std::vector<double>& values) {
  const auto column = [&](std::string_view name) -> const double* {
    for (size_t m = 0; m < metrics.size() && m < values.size(); ++m) {
      if (metrics[m].name == name) return &values[m];
    }
    return nullptr;
  };
  for (size_t m = 0; m < metrics.size() && m < values.size(); ++m) {
    const std::string problem = MetricValueProblem(metrics[m], values[m]);
    if (!problem.empty()) return "column " + metrics[m].name + ": " + problem;
  }
  for (const char* name : {"IAE_rad_s", "max_abs_error_deg", "simulated_time_s", "air_mass_drawn_kg",
                           "air_mass_vented_kg", "peak_valve_flow_kg_per_s"}) {
    const double* x = column(name);
    if (x != nullptr && *x < 0.0) return std::string("column ") + name + ": expected >= 0, got " + FormatNumber(*x);
  }
  const double* efficiency = column("efficiency");
  const double* w_out = column("W_out_J");
  const double* e_in = column("E_in_J");
  if (e_in != nullptr && !std::isfinite(*e_in)) {
    return "column E_in_J: expected a finite energy, got " + FormatNumber(*e_in);
  }
  // W_out undefined (a non-finite value is written nan): the efficiency cannot be checked.
  if (efficiency != nullptr && w_out != nullptr && e_in != nullptr && !std::isnan(*w_out)) {
    if (!(*e_in > 0.0)) {
      if (!std::isnan(*efficiency)) {
        return "column efficiency: expected nan (undefined) where E_in_J = " + FormatNumber(*e_in) + ", got " +
               FormatNumber(*efficiency);
      }
    } else {
      const double expected = *w_out / *e_in;  // E5, as the simulation computes it
      if (!(std::fabs(*efficiency - expected) <= 1e-12 * std::fabs(expected) + 1e-300)) {
        return "column efficiency: " + FormatNumber(*efficiency) +
               " is not W_out_J / E_in_J = " + FormatNumber(*w_out) + " / " + FormatNumber(*e_in) + " = " +
               FormatNumber(expected) + " (E5)";
      }
    }
  }
  return {};
}

namespace {
/// For a grid with one field per dimension: every row with the same index along a
/// dimension has the same value of its field (an edited value is off the grid).
void CheckGridValuesConsistent(const SweepTable& t, const std::string& file) {
  if (t.kind != SweepSpaceKind::kGrid || t.shape.size() != t.fields.size() || t.rows.empty()) return;
  size_t product = 1;
  for (size_t n : t.shape) product *= n;
  if (product != t.total_points) {
    throw InputError(file + ": field \"space.shape\": its product " + std::to_string(product) +
                     " is not the number of points " + std::to_string(t.total_points));
  }
  for (size_t d = 0; d < t.shape.size(); ++d) {
    size_t stride = 1;  // the last dimension varies fastest
    for (size_t e = d + 1; e < t.shape.size(); ++e) stride *= t.shape[e];
    std::vector<const nlohmann::json*> seen(t.shape[d], nullptr);
    std::vector<size_t> seen_at(t.shape[d], 0);
    for (const SweepRow& row : t.rows) {
      const size_t index = (row.point / stride) % t.shape[d];
      if (seen[index] == nullptr) {
        seen[index] = &row.values[d];
        seen_at[index] = row.point;
      } else if (*seen[index] != row.values[d]) {
        throw InputError(file + ": point " + std::to_string(row.point) + ": field \"" + t.fields[d] + "\" = " +
                         JsonValueText(row.values[d]) + " is not on the grid (point " + std::to_string(seen_at[index]) +
                         " at the same grid index has " + JsonValueText(*seen[index]) + ")");
      }
    }
  }
}
}  // namespace

SweepShard ParseSweepShard(const std::string& text, const std::string& flag) {
  const auto fail = [&](const std::string& why) -> SweepShard { throw InputError(flag + " " + text + ": " + why); };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return fail("expected K/M (shard K of M, 0 <= K < M), e.g. 0/4");
  const auto parse = [&](std::string_view part, int& out) {
    const auto r = std::from_chars(part.data(), part.data() + part.size(), out);
    return !part.empty() && r.ec == std::errc() && r.ptr == part.data() + part.size();
  };
  SweepShard shard;
  const std::string_view whole(text);
  if (!parse(whole.substr(0, slash), shard.index) || !parse(whole.substr(slash + 1), shard.count)) {
    return fail("expected two integers K/M, e.g. 0/4");
  }
  if (shard.count < 1) return fail("M must be >= 1, got " + std::to_string(shard.count));
  if (shard.index < 0) return fail("K must be >= 0, got " + std::to_string(shard.index));
  if (shard.index >= shard.count) {
    return fail("K must be < M (shards are numbered 0 to " + std::to_string(shard.count - 1) +
                "), got K = " + std::to_string(shard.index));
  }
  return shard;
}

std::string StudyIdentity(const json& resolved_study) { return "fnv1a64:" + Fnv1a64Hex(resolved_study.dump()); }

void WriteSweepTableCsv(const SweepTable& table, std::ostream& out) {
  SweepTableStreamWriter writer(table, &out, nullptr);
  for (const SweepRow& row : table.rows) writer.Row(row.point, row.values, row.metrics.data());
  writer.Finish();
}

std::string SweepTableCsv(const SweepTable& table) {
  std::ostringstream out;
  WriteSweepTableCsv(table, out);
  return std::move(out).str();
}

namespace {

/// results.json without its rows ("rows" is an empty array).
json SweepTableHeadJson(const SweepTable& table) {
  json metrics = json::array();
  for (const SweepMetric& m : table.metrics) metrics.push_back({{"name", m.name}, {"kind", MetricKindName(m.kind)}});
  json out = {{"format", kFormat},
              {"study", {{"id", table.study_id}, {"file", table.study_file}}},
              {"space",
               {{"kind", SweepSpaceKindName(table.kind)},
                {"fields", table.fields},
                {"shape", table.shape},
                {"points", table.total_points}}},
              {"shard", {{"index", table.shard.index}, {"count", table.shard.count}}},
              {"metrics", metrics},
              {"rows", json::array()}};
  if (!table.provenance.is_null()) out["provenance"] = table.provenance;
  return out;
}

json SweepRowJson(const SweepTable& table, const SweepRow& row) {
  json r = json::object();
  r["point"] = row.point;
  for (size_t j = 0; j < table.fields.size(); ++j) r[table.fields[j]] = row.values[j];
  for (size_t j = 0; j < table.metrics.size(); ++j) {
    r[table.metrics[j].name] = MetricJson(row.metrics[j], table.metrics[j].kind);
  }
  return r;
}

}  // namespace

json SweepTableJson(const SweepTable& table) {
  json out = SweepTableHeadJson(table);
  json& rows = out["rows"];
  for (const SweepRow& row : table.rows) rows.push_back(SweepRowJson(table, row));
  return out;
}

void WriteSweepTableJson(const SweepTable& table, std::ostream& out) {
  SweepTableStreamWriter writer(table, nullptr, &out);
  for (const SweepRow& row : table.rows) writer.Row(row.point, row.values, row.metrics.data());
  writer.Finish();
}

SweepTableStreamWriter::SweepTableStreamWriter(const SweepTable& head, std::ostream* csv, std::ostream* json,
                                               bool json_rows)
    : head_(head), csv_(csv), json_(json), json_rows_(json_rows) {
  if (csv_ != nullptr) {
    for (size_t i = 0; i < head.fields.size() + head.metrics.size(); ++i) {
      if (i) line_ += ',';
      line_ += CsvCell(i < head.fields.size() ? head.fields[i] : head.metrics[i - head.fields.size()].name);
    }
    line_ += '\n';
    *csv_ << line_;
  }
  if (json_ == nullptr) return;
  // dump(1) of the head, with the rows spliced in where nlohmann prints the empty
  // "rows" array. Structural newlines are the only raw '\n' of a dump (strings
  // escape theirs), and only top-level keys follow a newline and one space.
  nlohmann::json head_json = SweepTableHeadJson(head);
  if (!json_rows_) {
    head_json.erase("rows");
    head_json[kRowsFileKey] = "results.csv";
    json_head_ = head_json.dump(1);
    return;
  }
  json_head_ = head_json.dump(1);
  const std::string marker = "\n \"rows\": []";
  const size_t at = json_head_.find(marker);
  if (at == std::string::npos) throw std::logic_error("results.json: no rows array in the head");
  rows_at_ = at + marker.size() - 2;  // the "[]"
  json_->write(json_head_.data(), static_cast<std::streamsize>(rows_at_));
}

void SweepTableStreamWriter::Row(size_t point, const std::vector<nlohmann::json>& values, const double* metrics) {
  if (csv_ != nullptr) {
    line_.clear();
    for (size_t j = 0; j < values.size(); ++j) {
      if (j) line_ += ',';
      line_ += CsvCell(SweepValueText(values[j]));
    }
    char number[32];  // FormatNumber without its string
    for (size_t m = 0; m < head_.metrics.size(); ++m) {
      line_ += ',';
      line_.append(number, std::to_chars(number, number + sizeof number, metrics[m]).ptr);
    }
    line_ += '\n';
    *csv_ << line_;
  }
  if (json_ == nullptr || !json_rows_) return;
  // Pretty printing with indent 1: each row is an array element at depth 2.
  std::ostream& out = *json_;
  out << (rows_ == 0 ? "[\n" : ",\n");
  json r = json::object();
  r["point"] = point;
  for (size_t j = 0; j < head_.fields.size(); ++j) r[head_.fields[j]] = values[j];
  for (size_t j = 0; j < head_.metrics.size(); ++j)
    r[head_.metrics[j].name] = MetricJson(metrics[j], head_.metrics[j].kind);
  const std::string text = r.dump(1);
  out << "  ";
  size_t from = 0;
  for (size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', from)) {
    out.write(text.data() + from, static_cast<std::streamsize>(nl + 1 - from));
    out << "  ";
    from = nl + 1;
  }
  out.write(text.data() + from, static_cast<std::streamsize>(text.size() - from));
  ++rows_;
}

void SweepTableStreamWriter::Finish() {
  if (json_ == nullptr) return;
  if (!json_rows_) {
    *json_ << json_head_ << '\n';
    return;
  }
  *json_ << (rows_ == 0 ? "[]" : "\n ]");
  json_->write(json_head_.data() + rows_at_ + 2, static_cast<std::streamsize>(json_head_.size() - rows_at_ - 2));
  *json_ << '\n';
}

SweepTable SweepTableFromJson(const json& j, const std::string& file) {
  const FieldReader top(j, file);
  if (top.String("format") != kFormat) {
    top.Fail("format", "expected \"" + std::string(kFormat) + "\", got " + JsonValueText(top.Get("format")));
  }
  SweepTable t;
  const FieldReader study = top.Object("study");
  t.study_id = study.String("id");
  t.study_file = study.String("file");
  const FieldReader space = top.Object("space");
  t.kind = ParseSpaceKind(space, "kind");
  t.total_points = static_cast<size_t>(space.Integer("points", 1, static_cast<int>(kMaxSweepPoints)));
  for (double n : space.NumberArray("shape")) t.shape.push_back(static_cast<size_t>(n));
  const json& fields = space.Get("fields");
  if (!fields.is_array()) space.Fail("fields", "expected an array of field paths, got " + JsonValueText(fields));
  for (const json& f : fields) {
    if (!f.is_string()) space.Fail("fields", "expected strings, got " + JsonValueText(f));
    t.fields.push_back(f.get<std::string>());
  }
  const FieldReader shard = top.Object("shard");
  t.shard.count = shard.Integer("count", 1, std::numeric_limits<int>::max());
  t.shard.index = shard.Integer("index", 0, t.shard.count - 1);
  const json& metrics = top.Get("metrics");
  if (!metrics.is_array()) top.Fail("metrics", "expected an array, got " + JsonValueText(metrics));
  for (size_t i = 0; i < metrics.size(); ++i) {
    const FieldReader m(metrics[i], file, "metrics[" + std::to_string(i) + "]");
    t.metrics.push_back({m.String("name"), ParseMetricKind(m, "kind")});
  }
  if (top.Has("provenance")) t.provenance = top.Get("provenance");
  if (!top.Has("rows") && top.Has(kRowsFileKey)) {  // the rows are in results.csv (issue 33)
    if (top.String(kRowsFileKey) != "results.csv") {
      top.Fail(kRowsFileKey, "expected \"results.csv\", got " + JsonValueText(top.Get(kRowsFileKey)));
    }
    t.rows_in_csv = true;
    return t;
  }
  const json& rows = top.Get("rows");
  if (!rows.is_array()) top.Fail("rows", "expected an array, got " + JsonValueText(rows));
  for (size_t i = 0; i < rows.size(); ++i) {
    const FieldReader r(rows[i], file, "rows[" + std::to_string(i) + "]");
    SweepRow row;
    row.point = static_cast<size_t>(r.Integer("point", 0, static_cast<int>(t.total_points) - 1));
    if (!t.shard.Contains(row.point))
      r.Fail("point", "point " + std::to_string(row.point) + " is not in shard " + t.shard.Text());
    if (i > 0 && row.point <= t.rows.back().point) r.Fail("point", "rows must be in ascending point order");
    for (const std::string& f : t.fields) row.values.push_back(r.Get(f));
    for (const SweepMetric& m : t.metrics) {
      row.metrics.push_back(MetricFromJson(r, m.name, m.kind));
      const std::string problem = MetricValueProblem(m, row.metrics.back());
      if (!problem.empty()) r.Fail(m.name, problem);
    }
    const std::string problem = MetricRowProblem(t.metrics, row.metrics);
    if (!problem.empty()) {
      throw InputError(file + ": rows[" + std::to_string(i) + "] (point " + std::to_string(row.point) +
                       "): " + problem);
    }
    t.rows.push_back(std::move(row));
  }
  CheckGridValuesConsistent(t, file);
  return t;
}

void WriteSweepTable(const SweepTable& table, const std::string& dir) {
  WriteFileAtomicallyWith(dir + "/results.csv", [&table](std::ostream& out) { WriteSweepTableCsv(table, out); });
  WriteFileAtomicallyWith(dir + "/results.json", [&table](std::ostream& out) { WriteSweepTableJson(table, out); });
}

SweepTable ReadSweepTable(const std::string& dir) {
  const std::string file = dir + "/results.json";
  return SweepTableFromJson(ReadJsonFile(file), file);
}

namespace {

// Two result tables merge only as parts of one study: the same study id, space, swept fields and
// metric columns; otherwise an error naming both parts and what differs.
void RequirePartsOfOneStudy(const SweepTable& p, const SweepTable& first, const std::string& p_name,
                            const std::string& first_name) {
  const auto differs = [&](const std::string& what) {
    throw InputError("merge: " + p_name + " and " + first_name + " are not parts of the same study (" + what +
                     " differs)");
  };
  if (p.study_id != first.study_id) differs("study id " + p.study_id + " vs " + first.study_id);
  if (p.kind != first.kind || p.shape != first.shape || p.total_points != first.total_points) differs("space");
  if (p.fields != first.fields) differs("swept fields");
  if (p.metrics.size() != first.metrics.size()) differs("metric columns");
  for (size_t m = 0; m < p.metrics.size(); ++m) {
    if (p.metrics[m].name != first.metrics[m].name || p.metrics[m].kind != first.metrics[m].kind) {
      differs("metric columns");
    }
  }
}

}  // namespace

SweepTable MergeSweepTables(const std::vector<SweepTable>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw InputError("merge: no result folders given");
  const SweepTable& first = parts[0];
  const auto name = [&](size_t i) { return i < names.size() ? names[i] : "part " + std::to_string(i); };
  std::vector<const SweepRow*> by_point(first.total_points, nullptr);
  std::vector<size_t> owner(first.total_points, 0);
  for (size_t i = 0; i < parts.size(); ++i) {
    const SweepTable& p = parts[i];
    RequirePartsOfOneStudy(p, first, name(i), name(0));
    for (const SweepRow& row : p.rows) {
      if (by_point[row.point] != nullptr) {
        throw InputError("merge: point " + std::to_string(row.point) + " is in both " + name(owner[row.point]) +
                         " (shard " + parts[owner[row.point]].shard.Text() + ") and " + name(i) + " (shard " +
                         p.shard.Text() + ")");
      }
      by_point[row.point] = &row;
      owner[row.point] = i;
    }
  }
  std::vector<size_t> missing;
  for (size_t k = 0; k < by_point.size(); ++k) {
    if (by_point[k] == nullptr) missing.push_back(k);
  }
  if (!missing.empty()) {
    std::string message = "merge: " + std::to_string(missing.size()) + " of " + std::to_string(first.total_points) +
                          " points are missing (first: point " + std::to_string(missing[0]) + ")";
    // Name the missing shards when every part is a shard of one M.
    bool same_m = true;
    for (const SweepTable& p : parts) same_m = same_m && p.shard.count == first.shard.count;
    if (same_m && first.shard.count > 1) {
      std::set<int> given;
      for (const SweepTable& p : parts) given.insert(p.shard.index);
      std::vector<std::string> absent;
      for (int k = 0; k < first.shard.count; ++k) {
        if (!given.count(k)) absent.push_back(std::to_string(k) + "/" + std::to_string(first.shard.count));
      }
      if (!absent.empty()) message += "; shards not given: " + JoinNames(absent);
    }
    throw InputError(message);
  }
  SweepTable merged = first;
  merged.shard = SweepShard{};
  merged.rows.clear();
  merged.rows.reserve(by_point.size());
  for (const SweepRow* row : by_point) merged.rows.push_back(*row);
  CheckGridValuesConsistent(merged, "merge of " + JoinNames(names));
  return merged;
}

SweepTable MergeSweepCsvParts(const std::vector<SweepTable>& parts, const std::vector<std::string>& dirs,
                              std::ostream& csv) {
  if (parts.empty()) throw InputError("merge: no result folders given");
  const SweepTable& first = parts[0];
  const auto name = [&](size_t i) { return i < dirs.size() ? dirs[i] : "part " + std::to_string(i); };
  const int m_count = first.shard.count;
  std::vector<int> by_shard(static_cast<size_t>(m_count), -1);
  for (size_t i = 0; i < parts.size(); ++i) {
    const SweepTable& p = parts[i];
    RequirePartsOfOneStudy(p, first, name(i), name(0));
    if (!p.rows_in_csv) {
      throw InputError("merge: " + name(i) + "/results.json lists its rows and " + name(0) +
                       "/results.json does not: run the shards with the same --json-rows");
    }
    if (p.shard.count != m_count) {
      throw InputError("merge: " + name(i) + " is shard " + p.shard.Text() + " and " + name(0) + " shard " +
                       first.shard.Text() + ": tables without JSON rows merge as the shards K/M of one M");
    }
    int& owner = by_shard[static_cast<size_t>(p.shard.index)];
    if (owner >= 0) {
      throw InputError("merge: shard " + p.shard.Text() + " is given twice (" + name(static_cast<size_t>(owner)) +
                       " and " + name(i) + ")");
    }
    owner = static_cast<int>(i);
  }
  std::vector<std::string> absent;
  for (int k = 0; k < m_count; ++k) {
    if (by_shard[static_cast<size_t>(k)] < 0) absent.push_back(std::to_string(k) + "/" + std::to_string(m_count));
  }
  if (!absent.empty()) {
    throw InputError("merge: some points are missing; shards not given: " + JoinNames(absent));
  }
  SweepTable merged = first;
  merged.shard = SweepShard{};
  merged.rows.clear();
  SweepTableStreamWriter header_writer(merged, &csv, nullptr);  // the header line
  std::string expected_header;
  for (size_t i = 0; i < merged.fields.size() + merged.metrics.size(); ++i) {
    if (i) expected_header += ',';
    expected_header +=
        CsvCell(i < merged.fields.size() ? merged.fields[i] : merged.metrics[i - merged.fields.size()].name);
  }
  struct Source {
    std::string file;
    std::ifstream in;
    size_t line = 1;
  };
  std::vector<Source> sources(static_cast<size_t>(m_count));
  for (int k = 0; k < m_count; ++k) {
    Source& source = sources[static_cast<size_t>(k)];
    source.file = name(static_cast<size_t>(by_shard[static_cast<size_t>(k)])) + "/results.csv";
    source.in.open(source.file, std::ios::binary);
    if (!source.in) throw InputError(source.file + ": cannot read file");
    std::string header;
    if (!std::getline(source.in, header) || header != expected_header) {
      throw InputError(source.file + ":1: expected the header " + expected_header);
    }
  }
  const size_t metric_count = merged.metrics.size();
  std::string line;
  std::vector<double> values(metric_count);
  for (size_t p = 0; p < merged.total_points; ++p) {
    Source& source = sources[p % static_cast<size_t>(m_count)];
    ++source.line;
    const std::string where = source.file + ":" + std::to_string(source.line);
    if (!std::getline(source.in, line)) {
      throw InputError(where + ": the table ends before point " + std::to_string(p) + " of " +
                       std::to_string(merged.total_points));
    }
    // The metrics are the last cells (numbers: never quoted).
    size_t end = line.size();
    for (size_t m = metric_count; m-- > 0;) {
      const size_t comma = line.rfind(',', end == 0 ? 0 : end - 1);
      const size_t begin = comma == std::string::npos ? 0 : comma + 1;
      const std::string cell = line.substr(begin, end - begin);
      const std::optional<double> x = ParseCsvNumber(cell);
      if (!x || (comma == std::string::npos && (m > 0 || !merged.fields.empty()))) {
        throw InputError(where + ": column " + merged.metrics[m].name + ": expected a number, got \"" + cell + "\"");
      }
      values[m] = *x;
      end = comma == std::string::npos ? 0 : comma;
    }
    const std::string problem = MetricRowProblem(merged.metrics, values);
    if (!problem.empty()) throw InputError(where + " (point " + std::to_string(p) + "): " + problem);
    line += '\n';
    csv << line;
  }
  for (Source& source : sources) {
    if (std::getline(source.in, line)) {
      throw InputError(source.file + ":" + std::to_string(source.line + 1) + ": more rows than the shard's points");
    }
  }
  return merged;
}

}  // namespace famvr
