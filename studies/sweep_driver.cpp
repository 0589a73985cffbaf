#include "studies/sweep_driver.h"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>
#include <stdexcept>

#include "studies/io/atomic_file.h"
#include "studies/io/input_error.h"
#include "studies/progress.h"
#include "studies/sweep_partial.h"

namespace famvr {

namespace {

void ValidateOptions(const SweepOptions& o) {
  if (o.out_dir.empty()) throw InputError("sweep: an output folder is required (--out DIR)");
  if (!o.evaluate) throw std::logic_error("sweep: no evaluator");
  if (o.metrics.empty()) throw std::logic_error("sweep: no metrics");
  if (o.space.size() == 0) throw std::logic_error("sweep: empty space");
  if (o.shard.count < 1 || o.shard.index < 0 || o.shard.index >= o.shard.count) {
    throw InputError("sweep: invalid shard " + o.shard.Text());
  }
  if (o.threads < 0) throw InputError("sweep: --threads must be >= 1, got " + std::to_string(o.threads));
  std::set<std::string> names(o.space.fields.begin(), o.space.fields.end());
  names.insert("point");
  for (const SweepMetric& m : o.metrics) {
    if (!names.insert(m.name).second) {
      throw InputError("sweep: column \"" + m.name + "\" would appear twice (a swept field or metric of that name)");
    }
  }
}

}  // namespace

int DefaultSweepThreads() { return omp_get_max_threads(); }

std::string SweepPointText(const std::vector<std::string>& fields, const std::vector<nlohmann::json>& values) {
  std::string text;
  for (size_t j = 0; j < fields.size() && j < values.size(); ++j) {
    text += (j ? ", " : "") + fields[j] + "=" + SweepValueText(values[j]);
  }
  return text;
}

std::string SweepResult::BriefReport() const {
  char line[320];
  std::snprintf(line, sizeof line,
                "%s: %zu points (%zu evaluated, %zu resumed) on %d thread%s in %s: %.4g simulations/s, "
                "%.4g control steps/s (%.4g per thread)",
                "sweep", shard_points, evaluated_points, resumed_points, threads, threads == 1 ? "" : "s",
                ProgressReporter::DurationText(wall_s).c_str(), simulations_per_s(), steps_per_s(),
                threads > 0 ? steps_per_s() / threads : 0.0);
  return line;
}

SweepResult RunSweep(const SweepOptions& options) {
  ValidateOptions(options);
  const SweepSpace& space = options.space;
  const size_t total = space.size();
  const size_t metric_count = options.metrics.size();
  EnsureDirectory(options.out_dir);
  const std::string partial_path = options.out_dir + "/results.partial.csv";
  const std::string header = PartialResultsHeader(options.study_id, options.shard, total, options.metrics);

  // Points of this shard, in the space's order.
  std::vector<size_t> points;
  for (size_t p = static_cast<size_t>(options.shard.index); p < total; p += static_cast<size_t>(options.shard.count)) {
    points.push_back(p);
  }
  std::vector<std::vector<double>> metrics(points.size());
  std::vector<char> finished(points.size(), 0);

  const bool partial_exists = std::filesystem::exists(partial_path);
  if (partial_exists && !options.resume) {
    throw InputError(partial_path +
                     " exists (an interrupted run); pass --resume to continue it, or delete it to "
                     "start over");
  }
  size_t resumed = 0;
  if (partial_exists) {
    const auto done = ReadPartialResults(partial_path, header, options.shard, total, metric_count);
    for (auto& [point, values] : done) {
      const size_t slot = (point - static_cast<size_t>(options.shard.index)) / static_cast<size_t>(options.shard.count);
      metrics[slot] = values;
      finished[slot] = 1;
      ++resumed;
    }
  }
  std::vector<size_t> pending;  // slots
  for (size_t s = 0; s < points.size(); ++s) {
    if (!finished[s]) pending.push_back(s);
  }

  SweepResult result;
  result.threads = options.threads > 0 ? options.threads : DefaultSweepThreads();
  result.shard_points = points.size();
  result.resumed_points = resumed;

  if (!pending.empty()) {
    PartialResultsWriter writer(partial_path, header, /*fresh=*/!partial_exists);
    ProgressReporter::Options progress_options;
    progress_options.label = options.progress_label;
    progress_options.terminal = options.progress_terminal;
    progress_options.enabled = options.progress;
    ProgressReporter progress(pending.size(), progress_options,
                              options.progress_out ? *options.progress_out : std::cerr);

    std::atomic<bool> stop{false};
    std::vector<std::string> errors(pending.size());
    std::vector<char> input_error(pending.size(), 0);
    const auto start = std::chrono::steady_clock::now();
    const long n = static_cast<long>(pending.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(result.threads)
    for (long k = 0; k < n; ++k) {
      if (stop.load(std::memory_order_relaxed)) continue;
      const size_t slot = pending[k];
      const size_t point = points[slot];
      try {
        std::vector<double> values = options.evaluate(point, space.points[point]);
        if (values.size() != metric_count) {
          throw std::logic_error("evaluator returned " + std::to_string(values.size()) + " metrics, expected " +
                                 std::to_string(metric_count));
        }
        for (double& x : values) {
          if (!std::isfinite(x)) x = std::numeric_limits<double>::quiet_NaN();  // one spelling: nan / null
        }
        const std::string row = PartialResultsRow(point, values);
        metrics[slot] = std::move(values);
        std::string write_error;
#pragma omp critical(famvr_sweep_partial_file)
        {
          try {
            writer.Append(row);
          } catch (const std::exception& e) {
            write_error = e.what();
          }
        }
        if (!write_error.empty()) throw InputError(write_error);
        finished[slot] = 1;
        progress.Advance();
      } catch (const InputError& e) {
        errors[k] = e.what();
        input_error[k] = 1;
        stop.store(true, std::memory_order_relaxed);
      } catch (const std::exception& e) {
        errors[k] = e.what();
        stop.store(true, std::memory_order_relaxed);
      }
    }
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.Finish();
    for (long k = 0; k < n; ++k) {
      if (errors[k].empty()) continue;
      const size_t point = points[pending[k]];
      const std::string message = "point " + std::to_string(point) + " (" +
                                  SweepPointText(space.fields, space.points[point]) + "): " + errors[k] +
                                  "; finished points are kept in " + partial_path + " (rerun with --resume)";
      if (input_error[k]) throw InputError(message);
      throw std::runtime_error(message);
    }
    result.evaluated_points = pending.size();
    size_t steps_index = metric_count;
    for (size_t m = 0; m < metric_count; ++m) {
      if (options.metrics[m].name == options.steps_metric) steps_index = m;
    }
    if (steps_index < metric_count) {
      for (size_t slot : pending) result.steps += metrics[slot][steps_index];
    }
  }

  SweepTable& table = result.table;
  table.study_id = options.study_id;
  table.study_file = options.study_file;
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
  WriteSweepTable(table, options.out_dir);
  std::error_code ec;
  std::filesystem::remove(partial_path, ec);
  return result;
}

}  // namespace famvr
