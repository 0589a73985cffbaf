#include "studies/sweep/sweep_driver.h"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "base/input_error.h"
#include "base/input_files.h"
#include "studies/common/progress.h"
#include "studies/distributed/mpi_session.h"
#include "studies/distributed/work_queue.h"
#include "studies/io/atomic_file.h"
#include "studies/sweep/sweep_partial.h"

namespace famvr {

namespace {

void ValidateOptions(const SweepOptions& o) {
  if (o.out_dir.empty() && !o.in_memory) throw InputError("sweep: an output folder is required (--out DIR)");
  if (!o.evaluate) throw std::logic_error("sweep: no evaluator");
  if (o.metrics.empty()) throw std::logic_error("sweep: no metrics");
  if (o.Space().size() == 0) throw std::logic_error("sweep: empty space");
  if (o.shard.count < 1 || o.shard.index < 0 || o.shard.index >= o.shard.count) {
    throw InputError("sweep: invalid shard " + o.shard.Text());
  }
  if (o.threads < 0) throw InputError("sweep: --threads must be >= 1, got " + std::to_string(o.threads));
  std::set<std::string> names(o.Space().fields.begin(), o.Space().fields.end());
  names.insert("point");
  for (const SweepMetric& m : o.metrics) {
    if (!names.insert(m.name).second) {
      throw InputError("sweep: column \"" + m.name + "\" would appear twice (a swept field or metric of that name)");
    }
  }
}

}  // namespace

int DefaultSweepThreads() {
  const int threads = omp_get_max_threads();
  if (threads <= kMaxThreads) return threads;
#pragma omp critical(famvr_default_threads)
  if (omp_get_max_threads() > kMaxThreads) {
    std::cerr << "famvr: warning: OMP_NUM_THREADS = " << threads << " is above the limit; using " << kMaxThreads
              << " threads\n";
    omp_set_num_threads(kMaxThreads);
  }
  return kMaxThreads;
}

long long FaultInjectionPoint() {
  const char* text = std::getenv("FAMVR_FAULT_INJECT_POINT");
  if (text == nullptr || *text == '\0') return -1;
  char* end = nullptr;
  const long long point = std::strtoll(text, &end, 10);
  return end != nullptr && *end == '\0' && point >= 0 ? point : -1;
}

std::string SweepPointText(const std::vector<std::string>& fields, const std::vector<nlohmann::json>& values) {
  std::string text;
  for (size_t j = 0; j < fields.size() && j < values.size(); ++j) {
    text += (j ? ", " : "") + fields[j] + "=" + SweepValueText(values[j]);
  }
  return text;
}

std::string SweepResult::BriefReport() const {
  const int workers = threads * ranks;
  const std::string where =
      ranks > 1 ? std::to_string(ranks) + " ranks x " + std::to_string(threads) + " thread" + (threads == 1 ? "" : "s")
                : std::to_string(threads) + " thread" + (threads == 1 ? "" : "s");
  char line[360];
  std::snprintf(line, sizeof line,
                "%s: %zu points (%zu evaluated, %zu resumed) on %s in %s: %.4g simulations/s, "
                "%.4g control steps/s (%.4g per thread)",
                "sweep", shard_points, evaluated_points, resumed_points, where.c_str(),
                ProgressReporter::DurationText(wall_s).c_str(), simulations_per_s(), steps_per_s(),
                workers > 0 ? steps_per_s() / workers : 0.0);
  return line;
}

SweepResult RunSweep(const SweepOptions& options) {
  ValidateOptions(options);
  const SweepSpace& space = options.Space();
  const size_t total = space.size();
  const size_t metric_count = options.metrics.size();
  const std::string partial_path = options.out_dir + "/results.partial.csv";
  const std::string header = PartialResultsHeader(options.study_id, options.shard, total, options.metrics);
  const bool root = MpiSession::is_root();

  // Slot s of this shard is point index + s count (the space's order).
  const size_t first = static_cast<size_t>(options.shard.index);
  const size_t stride = static_cast<size_t>(options.shard.count);
  const size_t slots = first < total ? (total - first + stride - 1) / stride : 0;
  const auto point_of = [&](size_t slot) { return first + slot * stride; };

  // Rank 0 owns the files: it reads the partial results of an interrupted run
  // and tells every rank which slots are still to do.
  bool partial_exists = false;
  std::map<size_t, std::vector<double>> resumed_rows;  // slot -> metrics (rank 0)
  std::vector<size_t> pending;                         // slots
  MpiSession::OnRoot([&] {
    if (!options.in_memory) {
      EnsureDirectory(options.out_dir);
      // The files this sweep writes, checked before any point is simulated (a points_file named
      // results.csv in --out is refused here, not after the run).
      for (const char* name : {"results.csv", "results.json"}) RequireNotAnInput(options.out_dir + "/" + name);
      partial_exists = std::filesystem::exists(partial_path);
      if (partial_exists && !options.resume) {
        throw InputError(partial_path +
                         " exists (an interrupted run); pass --resume to continue it, or delete it to "
                         "start over");
      }
    }
    if (partial_exists) {
      // Every row checked (issue 13, 29): an edited row is not trusted; the file and line name it.
      auto done = ReadPartialResults(partial_path, header, options.shard, total, metric_count, &options.metrics);
      for (auto& [point, values] : done) resumed_rows.emplace((point - first) / stride, std::move(values));
    }
    for (size_t s = 0; s < slots; ++s) {
      if (!resumed_rows.count(s)) pending.push_back(s);
    }
  });
  pending = MpiSession::BroadcastIndices(pending);

  SweepResult result;
  result.threads = options.threads > 0 ? options.threads : DefaultSweepThreads();
  result.ranks = MpiSession::size();
  result.shard_points = slots;
  result.resumed_points = resumed_rows.size();

  SweepTable& table = result.table;
  table.study_id = options.study_id;
  table.study_file = options.study_file;
  table.provenance = options.provenance;
  table.kind = space.kind;
  table.shape = space.shape;
  table.total_points = total;
  table.shard = options.shard;
  table.fields = space.fields;
  table.metrics = options.metrics;
  const bool keep_rows = options.keep_rows || options.in_memory;
  if (root && keep_rows) table.rows.reserve(slots);

  size_t steps_index = metric_count;
  for (size_t m = 0; m < metric_count; ++m) {
    if (options.metrics[m].name == options.steps_metric) steps_index = m;
  }

  // The rows of the shard in the space's order (rank 0): resumed rows and evaluated ones,
  // streamed to the result files; a window of evaluated rows waits here for its earlier points.
  SweepTableStreamWriter* files = nullptr;
  size_t next_slot = 0;
  const auto emit = [&](size_t slot, const double* values, bool evaluated) {
    const size_t point = point_of(slot);
    if (files != nullptr) files->Row(point, space.points[point], values);
    if (keep_rows)
      table.rows.push_back({point, space.points[point], std::vector<double>(values, values + metric_count)});
    if (evaluated && steps_index < metric_count) result.steps += values[steps_index];
  };
  const auto emit_resumed_before = [&](size_t end_slot) {
    for (auto it = resumed_rows.begin(); it != resumed_rows.end() && it->first < end_slot;) {
      emit(it->first, it->second.data(), false);
      next_slot = it->first + 1;
      it = resumed_rows.erase(it);
    }
  };

  const auto run = [&] {
    if (pending.empty()) return;
    std::optional<PartialResultsWriter> writer;
    std::optional<ProgressReporter> progress;
    if (root) {
      if (!options.in_memory) writer.emplace(partial_path, header, /*fresh=*/!partial_exists);
      ProgressReporter::Options progress_options;
      progress_options.label = options.progress_label;
      progress_options.terminal = options.progress_terminal;
      progress_options.enabled = options.progress;
      progress.emplace(pending.size(), progress_options, options.progress_out ? *options.progress_out : std::cerr);
    }
    const long long fault_point = FaultInjectionPoint();
    // The bounded reorder buffer: points are evaluated a window at a time (any order inside
    // it) and the window's rows leave in point order, so memory does not grow with the points.
    const size_t window = std::max<size_t>(options.window_points, 1);
    std::vector<double> window_values(std::min(window, pending.size()) * metric_count);
    std::string write_error;
    // Finished rows reach the partial file in batches of at most 64 KB or 20 ms (one write(2)
    // each: whole rows, as a kill leaves them), not a system call per point (issue 33).
    std::string partial_rows;
    auto last_flush = std::chrono::steady_clock::now();
    const auto flush_partial = [&] {
      if (partial_rows.empty() || !write_error.empty()) return;
      try {
        if (writer) writer->Append(partial_rows);
      } catch (const std::exception& e) {
        write_error = e.what();
      }
      partial_rows.clear();
      last_flush = std::chrono::steady_clock::now();
    };
    double wall_s = 0.0;
    for (size_t begin = 0; begin < pending.size(); begin += window) {
      const size_t count = std::min(window, pending.size() - begin);
      // Any rank, any thread: one point's metrics.
      const auto evaluate = [&](size_t k, double* out) {
        const size_t point = point_of(pending[begin + k]);
        if (fault_point >= 0 && static_cast<long long>(point) == fault_point) {
          throw std::runtime_error("injected failure (FAMVR_FAULT_INJECT_POINT=" + std::to_string(fault_point) + ")");
        }
        const std::vector<double> values = options.evaluate(point, space.points[point]);
        if (values.size() != metric_count) {
          throw std::logic_error("evaluator returned " + std::to_string(values.size()) + " metrics, expected " +
                                 std::to_string(metric_count));
        }
        for (size_t m = 0; m < metric_count; ++m) {
          out[m] = std::isfinite(values[m]) ? values[m] : std::numeric_limits<double>::quiet_NaN();  // nan / null
        }
      };
      // Rank 0, one call at a time: keep the row and append it to the partial file.
      const auto on_item = [&](size_t k, const double* values) {
        std::copy(values, values + metric_count, window_values.begin() + static_cast<long>(k * metric_count));
        if (!write_error.empty()) return;
        if (writer) {
          partial_rows +=
              PartialResultsRow(point_of(pending[begin + k]), std::vector<double>(values, values + metric_count));
          if (partial_rows.size() >= 65536 ||
              std::chrono::steady_clock::now() - last_flush > std::chrono::milliseconds(20)) {
            flush_partial();
          }
        }
        progress->Advance();
      };
      WorkQueueOptions queue;
      queue.items = count;
      queue.values_per_item = metric_count;
      queue.threads = result.threads;
      const auto start = std::chrono::steady_clock::now();
      const WorkQueueOutcome outcome = RunWorkQueue(queue, evaluate, on_item);
      wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      flush_partial();
      if (outcome.failed) {
        if (progress) progress->Finish();
        const size_t point = point_of(pending[begin + outcome.failed_item]);
        const std::string message =
            "point " + std::to_string(point) + " (" + SweepPointText(space.fields, space.points[point]) +
            "): " + outcome.message +
            (options.in_memory ? std::string()
                               : "; finished points are kept in " + partial_path + " (rerun with --resume)");
        if (outcome.input_error) throw InputError(message);
        throw std::runtime_error(message);
      }
      MpiSession::OnRoot([&] {
        if (!write_error.empty()) throw InputError(write_error);
        for (size_t k = 0; k < count; ++k) {
          const size_t slot = pending[begin + k];
          emit_resumed_before(slot);
          emit(slot, window_values.data() + k * metric_count, true);
          next_slot = slot + 1;
        }
      });
    }
    result.wall_s = wall_s;
    if (progress) progress->Finish();
    result.evaluated_points = pending.size();
  };

  const bool json_rows = options.json_rows == SweepJsonRows::kYes ||
                         (options.json_rows == SweepJsonRows::kAuto && slots <= kSweepJsonRowsAutoMaxPoints);
  const auto run_and_write = [&](std::ostream* csv, std::ostream* json) {
    std::optional<SweepTableStreamWriter> writer;
    if (root && (csv != nullptr || json != nullptr)) {
      writer.emplace(table, csv, json, json_rows);
      files = &*writer;
    }
    run();
    MpiSession::OnRoot([&] {
      emit_resumed_before(slots);
      if (writer) writer->Finish();
    });
    files = nullptr;
  };
  if (root && !options.in_memory) {
    WriteFileAtomicallyWith(options.out_dir + "/results.csv", [&](std::ostream& csv) {
      WriteFileAtomicallyWith(options.out_dir + "/results.json",
                              [&](std::ostream& json) { run_and_write(&csv, &json); });
    });
    std::error_code ec;
    std::filesystem::remove(partial_path, ec);
  } else {
    run_and_write(nullptr, nullptr);
  }
  (void)next_slot;
  return result;
}

}  // namespace famvr
