#pragma once
// The sweep driver (issue 6): evaluates a model at every point of a space in
// parallel (OpenMP, dynamic schedule), resumable and shardable.
//
// Options -> Result, Ceres style:
//   SweepOptions options;  options.space = ParseSweepSpace(...);  options.metrics = ...;
//   options.evaluate = [&](size_t point, const std::vector<nlohmann::json>& values) { ... };
//   options.out_dir = "out";  const SweepResult result = RunSweep(options);
//   std::cerr << result.BriefReport() << "\n";
//
// Determinism: each point is evaluated on its own and its metrics are stored by
// point index, so the files are bit-identical for any thread count, any resume
// history and any sharding (given an evaluator that is a pure function of the point).
//
// Files in out_dir: results.partial.csv while running (rows appended as points
// finish; see sweep_partial.h), and results.csv and results.json streamed to their
// temporaries in the space's order as windows of points finish (a bounded reorder
// buffer, SweepOptions::window_points), moved into place at the end, and the
// partial file removed. results.json lists the rows only for small shards
// (SweepOptions::json_rows); results.csv is the table.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "studies/sweep/sweep_results.h"
#include "studies/sweep/sweep_space.h"

namespace famvr {

/// Metrics of one point, aligned with SweepOptions::metrics. Must be safe to call
/// from several threads at once. Throwing InputError stops the sweep with that
/// message (naming the point); finished points stay in the partial file.
using SweepEvaluator = std::function<std::vector<double>(size_t point, const std::vector<nlohmann::json>& values)>;

/// Whether results.json lists the rows (results.csv always does): kAuto lists them for a shard
/// of at most kSweepJsonRowsAutoMaxPoints points (issue 33: results.json of 10^6 points was 375 MB).
enum class SweepJsonRows { kAuto, kYes, kNo };
inline constexpr size_t kSweepJsonRowsAutoMaxPoints = 10000;

struct SweepOptions {
  SweepSpace space;
  /// When set, the space used instead of `space`, not copied (a 10^6-point space the
  /// caller holds already); it must outlive RunSweep.
  const SweepSpace* space_view = nullptr;
  const SweepSpace& Space() const { return space_view != nullptr ? *space_view : space; }
  std::vector<SweepMetric> metrics;
  SweepEvaluator evaluate;
  std::string steps_metric = "steps";  ///< metric summed for the control-steps rate ("" for none)

  std::string out_dir;        ///< required, unless in_memory
  bool in_memory = false;     ///< no files at all (out_dir, resume unused): the table is only returned
  std::string study_id;       ///< StudyIdentity of the resolved study; ties partial files and shards to it
  std::string study_file;     ///< provenance, written to results.json
  nlohmann::json provenance;  ///< the command's record (studies/io/provenance.h), written to results.json
  int threads = 0;            ///< 0: OMP_NUM_THREADS or all cores (omp_get_max_threads())
  bool resume = false;        ///< continue from out_dir/results.partial.csv
  SweepShard shard;           ///< {0, 1}: every point
  /// The rows in SweepResult::table (in memory: always). Off, the rows go only to the files,
  /// streamed in the space's order, and memory does not grow with the points (issue 33).
  bool keep_rows = true;
  SweepJsonRows json_rows = SweepJsonRows::kAuto;  ///< the rows in results.json too
  /// Points evaluated at a time (any order inside, in order between windows): the bound of the
  /// reorder buffer that streams the rows in the space's order.
  size_t window_points = 4096;

  std::string progress_label = "sweep";
  bool progress = true;                  ///< progress lines (see studies/common/progress.h)
  bool progress_terminal = false;        ///< redraw in place (stderr is a terminal)
  std::ostream* progress_out = nullptr;  ///< nullptr: std::cerr
};

struct SweepResult {
  SweepTable table;             ///< the rows of this shard, in the space's order
  size_t shard_points = 0;      ///< points of this shard
  size_t resumed_points = 0;    ///< taken from the partial file
  size_t evaluated_points = 0;  ///< evaluated in this run
  int threads = 1;              ///< OpenMP threads per rank
  int ranks = 1;                ///< MPI ranks (1 without MPI)
  double wall_s = 0.0;          ///< evaluation wall time of this run
  double steps = 0.0;           ///< sum of the steps metric over the evaluated points

  double simulations_per_s() const { return wall_s > 0 ? evaluated_points / wall_s : 0.0; }
  double steps_per_s() const { return wall_s > 0 ? steps / wall_s : 0.0; }
  /// "sweep: 1200 points (1200 evaluated, 0 resumed) on 2 threads in 3.2 s: 375 simulations/s, 4.1e+06 control steps/s"
  std::string BriefReport() const;
};

/// Runs the sweep; under MPI (studies/distributed) every rank calls it, rank 0
/// serves the points as a dynamic queue (studies/distributed/work_queue.h) and alone reads and
/// writes the files, and every rank evaluates points with its threads. Throws InputError for bad options (no out_dir, a
/// partial file of another run, a partial file without --resume, an evaluator's InputError).
SweepResult RunSweep(const SweepOptions& options);

/// Test hook for failure handling (issue 9): when the environment variable
/// FAMVR_FAULT_INJECT_POINT holds a point index, evaluating that point throws,
/// as a solver failure would. -1 when unset.
long long FaultInjectionPoint();

/// The most threads any command uses (the --threads flags accept 1 to this).
inline constexpr int kMaxThreads = 4096;

/// omp_get_max_threads() (OMP_NUM_THREADS if set, otherwise the number of cores),
/// capped at kMaxThreads like the --threads flags; a larger OMP_NUM_THREADS is
/// lowered for the whole process (with a warning on stderr) so no parallel region
/// tries to start 100,000 threads.
int DefaultSweepThreads();

/// The point's swept fields as "field=value, ..." for messages.
std::string SweepPointText(const std::vector<std::string>& fields, const std::vector<nlohmann::json>& values);

}  // namespace famvr
