#pragma once
// The result table of a sweep (issue 6): one row per point, the swept fields
// then the metrics, in the space's order. Written as DIR/results.csv and
// DIR/results.json (atomically), read back by `famvr merge`, which joins the
// tables of shards into the table of a single run, byte for byte.

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/sweep/sweep_space.h"

namespace famvr {

/// How a metric is printed in results.json (the CSV prints every metric as a number; booleans as 0 / 1).
enum class SweepMetricKind { kReal, kInteger, kBoolean };

struct SweepMetric {
  std::string name;  ///< column name with its unit, e.g. "IAE_rad_s"
  SweepMetricKind kind = SweepMetricKind::kReal;
};

/// Shard K of M: the points K, K + M, K + 2M, ... of the space (0 <= K < M).
struct SweepShard {
  int index = 0;
  int count = 1;
  bool Contains(size_t point) const { return point % static_cast<size_t>(count) == static_cast<size_t>(index); }
  std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Empty when `x` is a value a sweep can produce for metric `m` (NaN: not defined;
/// an integer metric: a whole number >= 0; a boolean: 0 or 1), else the reason.
/// merge and --resume check every row they read with it (issue 13).
std::string MetricValueProblem(const SweepMetric& m, double x);

/// The one check of a result row that a sweep did not compute here (--resume's partial rows,
/// merge's tables; issue 29): every metric by MetricValueProblem, then what the metrics imply of
/// each other where their columns are present: efficiency = W_out_J / E_in_J (E5) to rounding,
/// NaN exactly when E_in_J <= 0 (unchecked when W_out_J is nan); E_in_J finite; IAE_rad_s, max_abs_error_deg,
/// simulated_time_s and the air masses >= 0. Empty when the row is one a run can produce, else "column NAME: reason".
std::string MetricRowProblem(const std::vector<SweepMetric>& metrics, const std::vector<double>& values);

/// Parses "K/M" (integers, M >= 1, 0 <= K < M); throws InputError naming `flag` and the text.
SweepShard ParseSweepShard(const std::string& text, const std::string& flag = "--shard");

struct SweepRow {
  size_t point = 0;                    ///< index in the space's order
  std::vector<nlohmann::json> values;  ///< swept values, aligned with SweepTable::fields
  std::vector<double> metrics;         ///< aligned with SweepTable::metrics; NaN is written nan / null
};

struct SweepTable {
  std::string study_id;    ///< StudyIdentity of the resolved study (shards of one study share it)
  std::string study_file;  ///< provenance only (not compared by merge)
  SweepSpaceKind kind = SweepSpaceKind::kGrid;
  std::vector<size_t> shape;  ///< the space's shape
  size_t total_points = 0;    ///< points of the whole space
  SweepShard shard;           ///< which points this table holds ({0, 1}: all of them)
  std::vector<std::string> fields;
  std::vector<SweepMetric> metrics;
  std::vector<SweepRow> rows;  ///< ascending point index
  /// The command's record (studies/io/provenance.h); null: none. Not compared by merge, and the
  /// only part of results.json that differs between threads, ranks, resumes and shards.
  nlohmann::json provenance;
  /// Read from a results.json without rows ("rows_file"): the rows are in the folder's results.csv.
  bool rows_in_csv = false;
};

/// "fnv1a64:<16 hex digits>" of the compact dump of the resolved study (nlohmann
/// sorts object keys and prints doubles round-trip, so equal studies give equal text).
std::string StudyIdentity(const nlohmann::json& resolved_study);

/// CSV: header `fields..., metrics...`, one line per row; numbers by FormatNumber.
std::string SweepTableCsv(const SweepTable& table);
/// The same, streamed row by row to `out`.
void WriteSweepTableCsv(const SweepTable& table, std::ostream& out);
/// results.json as one tree (its dump(1) plus a newline is the file).
nlohmann::json SweepTableJson(const SweepTable& table);
/// The file text of SweepTableJson(table).dump(1) + "\n", byte for byte, streamed
/// row by row to `out`: only one row's tree exists at a time, so writing the table
/// of a 10^6-point sweep needs no more memory than one row (issue 12).
void WriteSweepTableJson(const SweepTable& table, std::ostream& out);
/// results.csv and results.json written row by row, in the table's order, while a sweep runs
/// (issue 33: no table in memory). The table's rows are not used; the rows come through Row.
/// Without `json_rows` results.json holds the summary and provenance only, and
/// "rows_file": "results.csv" in place of "rows" (results.csv is the table). The files equal
/// WriteSweepTableCsv / WriteSweepTableJson of the whole table byte for byte.
class SweepTableStreamWriter {
 public:
  /// `csv`, `json`: the streams (either may be null: not written).
  SweepTableStreamWriter(const SweepTable& head, std::ostream* csv, std::ostream* json, bool json_rows = true);
  void Row(size_t point, const std::vector<nlohmann::json>& values, const double* metrics);
  /// Ends results.json (its rows array and the keys after it).
  void Finish();

 private:
  const SweepTable& head_;
  std::ostream* csv_;
  std::ostream* json_;
  bool json_rows_;
  std::string json_head_;
  size_t rows_at_ = 0;  ///< where the head's empty rows array is
  size_t rows_ = 0;
  std::string line_;
};

/// The name of the field of results.json that replaces "rows" when the rows are only in results.csv.
inline constexpr const char* kRowsFileKey = "rows_file";

/// Reads results.json back; `file` names it in messages.
SweepTable SweepTableFromJson(const nlohmann::json& j, const std::string& file);

/// DIR/results.csv and DIR/results.json, each streamed to its temporary and moved into place atomically.
void WriteSweepTable(const SweepTable& table, const std::string& dir);
/// Reads DIR/results.json.
SweepTable ReadSweepTable(const std::string& dir);

/// Joins the tables of the shards (or any disjoint parts) of one study into the
/// table of a single run. Throws InputError, naming the folders in `names`, when
/// the tables come from different studies or spaces, or a point is missing or duplicated.
SweepTable MergeSweepTables(const std::vector<SweepTable>& parts, const std::vector<std::string>& names);

/// The merge of shards whose results.json holds no rows (issue 33): `parts` are the tables read
/// from `dirs` (rows_in_csv), every shard K/M of one M given once; their results.csv are read
/// line by line, round robin (point p is in shard p mod M), each row checked (MetricRowProblem)
/// and written to `csv`. Returns the merged table's head (no rows). Throws InputError as
/// MergeSweepTables, naming the folder and line of a bad row. Memory does not grow with the points.
SweepTable MergeSweepCsvParts(const std::vector<SweepTable>& parts, const std::vector<std::string>& dirs,
                              std::ostream& csv);

std::string SweepSpaceKindName(SweepSpaceKind kind);

}  // namespace famvr
