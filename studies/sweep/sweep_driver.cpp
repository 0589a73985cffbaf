#include "studies/sweep/sweep_driver.h"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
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

  // Points of this shard, in the space's order.
  std::vector<size_t> points;
  for (size_t p = static_cast<size_t>(options.shard.index); p < total; p += static_cast<size_t>(options.shard.count)) {
    points.push_back(p);
  }
  std::vector<std::vector<double>> metrics(points.size());
  std::vector<char> finished(points.size(), 0);

  // Rank 0 owns the files: it reads the partial results of an interrupted run
  // and tells every rank which slots are still to do.
  bool partial_exists = false;
  size_t resumed = 0;
  std::vector<size_t> pending;  // slots
  MpiSession::OnRoot([&] {
    if (options.in_memory) {
      for (size_t s = 0; s < points.size(); ++s) pending.push_back(s);
      return;
    }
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
    if (partial_exists) {
      // Every row checked (issue 13, 29): an edited row is not trusted; the file and line name it.
      const auto done = ReadPartialResults(partial_path, header, options.shard, total, metric_count, &options.metrics);
      for (auto& [point, values] : done) {
        const size_t slot =
            (point - static_cast<size_t>(options.shard.index)) / static_cast<size_t>(options.shard.count);
        metrics[slot] = values;
        finished[slot] = 1;
        ++resumed;
      }
    }
    for (size_t s = 0; s < points.size(); ++s) {
      if (!finished[s]) pending.push_back(s);
    }
  });
  pending = MpiSession::BroadcastIndices(pending);

  SweepResult result;
  result.threads = options.threads > 0 ? options.threads : DefaultSweepThreads();
  result.ranks = MpiSession::size();
  result.shard_points = points.size();
  result.resumed_points = resumed;

  if (!pending.empty()) {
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

    // Any rank, any thread: one point's metrics.
    const auto evaluate = [&](size_t k, double* out) {
      const size_t point = points[pending[k]];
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
    std::string write_error;
    const auto on_item = [&](size_t k, const double* values) {
      const size_t slot = pending[k];
      metrics[slot].assign(values, values + metric_count);
      if (!write_error.empty()) return;
      try {
        if (writer) writer->Append(PartialResultsRow(points[slot], metrics[slot]));
      } catch (const std::exception& e) {
        write_error = e.what();
        return;
      }
      finished[slot] = 1;
      progress->Advance();
    };

    WorkQueueOptions queue;
    queue.items = pending.size();
    queue.values_per_item = metric_count;
    queue.threads = result.threads;
    const auto start = std::chrono::steady_clock::now();
    const WorkQueueOutcome outcome = RunWorkQueue(queue, evaluate, on_item);
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (progress) progress->Finish();
    if (outcome.failed) {
      const size_t point = points[pending[outcome.failed_item]];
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
    });
    result.evaluated_points = pending.size();
    size_t steps_index = metric_count;
    for (size_t m = 0; m < metric_count; ++m) {
      if (options.metrics[m].name == options.steps_metric) steps_index = m;
    }
    if (root && steps_index < metric_count) {
      for (size_t slot : pending) result.steps += metrics[slot][steps_index];
    }
  }

  MpiSession::OnRoot([&] {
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
    table.rows.reserve(points.size());
    for (size_t s = 0; s < points.size(); ++s) {
      table.rows.push_back({points[s], space.points[points[s]], std::move(metrics[s])});
    }
    if (options.in_memory) return;
    WriteSweepTable(table, options.out_dir);
    std::error_code ec;
    std::filesystem::remove(partial_path, ec);
  });
  return result;
}

}  // namespace famvr
