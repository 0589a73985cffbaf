#pragma once
// DIR/results.partial.csv: the rows of a running sweep, appended (and flushed)
// as points finish, in completion order, each with its point index, so a
// killed run resumes where it stopped (`famvr sweep --resume`).
//
//   # famvr sweep partial results; study fnv1a64:...; shard 0/1; 1200 points
//   point,efficiency,IAE_rad_s,...
//   17,0.2514,0.0123,...

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "studies/sweep/sweep_results.h"

namespace famvr {

/// The two header lines (with their newlines) that identify the run a partial file belongs to.
std::string PartialResultsHeader(const std::string& study_id, const SweepShard& shard, size_t total_points,
                                 const std::vector<SweepMetric>& metrics);

/// One row: "point,metric,...\n" (metrics by FormatNumber, so they read back bit for bit).
std::string PartialResultsRow(size_t point, const std::vector<double>& metrics);

/// Reads the finished points of a partial file written with `header`. A torn
/// last line (no final newline, as a kill can leave) is dropped and cut off the
/// file, so appending continues on a clean line. A file with a different header
/// (another study, shard or metric set), a malformed complete line, a point
/// outside the shard or a point listed twice throws InputError naming the file and line.
/// With `metrics` (the run's metric columns), every row is also checked by MetricRowProblem
/// (sweep_results.h: efficiency = W_out / E_in, ranges, whole counts), a row a run cannot have
/// written refused with the file and line.
std::map<size_t, std::vector<double>> ReadPartialResults(const std::string& path, const std::string& header,
                                                         const SweepShard& shard, size_t total_points,
                                                         size_t metric_count,
                                                         const std::vector<SweepMetric>* metrics = nullptr);

/// Appends rows to a partial file with one write(2) per call (a row or a batch of whole rows),
/// so each row reaches the file whole; the sweep driver batches at most 20 ms of rows.
class PartialResultsWriter {
 public:
  /// `fresh`: truncate and write `header`; otherwise append to the existing file.
  PartialResultsWriter(const std::string& path, const std::string& header, bool fresh);
  ~PartialResultsWriter();
  PartialResultsWriter(const PartialResultsWriter&) = delete;
  PartialResultsWriter& operator=(const PartialResultsWriter&) = delete;

  /// Not thread-safe: call from one thread at a time (the driver holds a critical section).
  void Append(const std::string& row);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace famvr
