// famvr sweep: the closed-loop simulator over a parameter space (issue 6;
// docs/model.md sections 5-7, 10), in parallel, resumable and shardable.

#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "base/input_error.h"
#include "core/static_hold.h"
#include "core/units.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/common/progress.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sweep/simulation_sweep.h"

namespace famvr::commands {

SweepResult RunSweepCommand(const SweepCommandOptions& o) {
  const SimulationSweepStudy study =
      o.study ? ParseSimulationSweepStudy(ResolveStudyReferences(*o.study, o.study_file), o.study_file)
              : LoadSimulationSweepStudy(o.study_file);
  if (o.resume && o.out_dir.empty())
    throw InputError("sweep: --resume needs --out (the folder of the interrupted run)");
  SweepOptions options;
  options.out_dir = o.out_dir;
  options.in_memory = o.out_dir.empty();
  options.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
  options.resume = o.resume;
  options.shard = ParseSweepShard(o.shard);
  options.keep_rows = o.keep_rows;
  if (o.json_rows == "auto") {
    options.json_rows = SweepJsonRows::kAuto;
  } else if (o.json_rows == "yes") {
    options.json_rows = SweepJsonRows::kYes;
  } else if (o.json_rows == "no") {
    options.json_rows = SweepJsonRows::kNo;
  } else {
    throw InputError("sweep: --json-rows " + o.json_rows + ": expected auto, yes or no");
  }
  options.progress_terminal = ProgressReporter::StderrIsTerminal();
  options.provenance =
      Provenance({{"study", study.resolved}}, {{"--study", ProvenanceJsonFile(o.study_file, study.resolved)}});

  // One pass over the shard validates every point before any is simulated (keeping
  // no configuration) and finds the points whose trajectory the arm cannot hold
  // statically at P_sys (the lift is still simulated; the bundle saturates): one
  // warning for the whole sweep.
  size_t shard_points = 0;
  size_t short_points = 0;
  std::string first_short;
  // The setters change only the controller, the scheme and the trajectory (point_setters.h), so
  // the check depends on the lift's ends alone: remembered per pair of ends (a bounded memo).
  const bool ends_only = study.builder && study.builder->uses_setters();
  std::map<std::pair<double, double>, std::optional<StaticHoldShortfall>> hold_by_ends;
  CheckShardConfigs(study, options.shard, [&](size_t point, const SimulationConfig& config) {
    ++shard_points;
    std::optional<StaticHoldShortfall> shortfall;
    const std::pair<double, double> ends{config.trajectory.theta_start_rad, config.trajectory.theta_end_rad};
    const auto known = ends_only ? hold_by_ends.find(ends) : hold_by_ends.end();
    if (known != hold_by_ends.end()) {
      shortfall = known->second;
    } else {
      shortfall = FindStaticHoldShortfall(config);
      if (ends_only) {
        if (hold_by_ends.size() >= 4096) hold_by_ends.clear();
        hold_by_ends.emplace(ends, shortfall);
      }
    }
    if (!shortfall) return;
    if (short_points++ == 0) {
      first_short = "point " + std::to_string(point) + " (" +
                    SweepPointText(study.space.fields, study.space.points[point]) + ") needs " +
                    FormatNumber(shortfall->required_force_n) +
                    " N at theta = " + FormatNumber(shortfall->theta_rad * kRadToDeg) + " deg, the bundle gives " +
                    FormatNumber(shortfall->available_force_n) + " N";
    }
  });
  const bool root = MpiSession::is_root() && o.progress;  // rank 0 alone talks (issue 9)
  if (root && short_points > 0) {
    std::cerr << "famvr: warning: " << short_points << " of " << shard_points
              << " points cannot hold the arm statically at P_sys; first: " << first_short << "\n";
  }

  if (root) {
    std::cerr << "famvr: sweep: " << study.file << ": " << shard_points << " points"
              << (options.shard.count > 1
                      ? " (shard " + options.shard.Text() + " of " + std::to_string(study.space.size()) + ")"
                      : std::string())
              << " on " << (MpiSession::distributed() ? std::to_string(MpiSession::size()) + " ranks x " : "")
              << options.threads << " thread" << (options.threads == 1 ? "" : "s") << " -> "
              << (options.in_memory ? std::string("memory") : o.out_dir) << "\n";
  }
  options.progress = root;
  const SweepResult result = RunCheckedSimulationSweep(study, options);
  if (root) {
    std::cerr << "famvr: " << result.BriefReport() << "\n";
    if (!options.in_memory) {
      std::cerr << "famvr: sweep: wrote " << o.out_dir << "/results.csv and " << o.out_dir << "/results.json\n";
    }
  }
  return result;
}

const Command<SweepCommandOptions>& SweepCommand() {
  using O = SweepCommandOptions;
  static const Command<O> command{
      {.name = "sweep",
       .python = "sweep",
       .description =
           "Closed-loop simulations (docs/model.md sections 5-7, 10) over a parameter space: a simulation study plus\n"
           "\"space\" (grid, lhs or points over dotted fields such as trajectory.duration_s, scheme, "
           "controller.c_SF).\n"
           "Writes DIR/results.csv (one row per point, in the space's order; bit-identical for any thread count) and\n"
           "DIR/results.json (summary, provenance and, for small sweeps, the rows), both streamed; rows are appended\n"
           "to DIR/results.partial.csv as points finish (--resume continues)."},
      {
          StudyRow(&O::study_file, &O::study, false, "sweep study file (JSON): a simulation study plus \"space\""),
          OutRow(&O::out_dir, "output folder (created)"),
          ThreadsRow(&O::threads, "OpenMP threads"),
          {{.flag = "--resume", .python = "resume", .help = "continue an interrupted run from DIR/results.partial.csv"},
           &O::resume},
          {{.flag = "--shard",
            .python = "shard",
            .help = "evaluate only points K, K+M, K+2M, ... (0 <= K < M), for job arrays; join with famvr merge"},
           &O::shard},
          {{.flag = "--json-rows",
            .python = "json_rows",
            .help = "list the rows in DIR/results.json too: auto (shards of at most 10000 points), yes or no; "
                    "DIR/results.csv is the table"},
           &O::json_rows},
      }};
  return command;
}

/// The sweep's table in memory, the columns of results.csv: the space's fields (JSON values), the metrics.
Table SweepMemoryTable(const SweepResult& r) {
  const SweepTable& t = r.table;
  Table table{.name = "results"};
  for (size_t f = 0; f < t.fields.size(); ++f) {
    Column c{.name = t.fields[f], .kind = "value"};
    for (const SweepRow& row : t.rows) c.values.push_back(row.values[f]);
    table.columns.push_back(std::move(c));
  }
  for (size_t m = 0; m < t.metrics.size(); ++m) {
    Column c{.name = t.metrics[m].name,
             .kind = t.metrics[m].kind == SweepMetricKind::kReal      ? "real"
                     : t.metrics[m].kind == SweepMetricKind::kInteger ? "integer"
                                                                      : "boolean"};
    c.numbers.reserve(t.rows.size());
    for (const SweepRow& row : t.rows) c.numbers.push_back(row.metrics[m]);
    table.columns.push_back(std::move(c));
  }
  return table;
}

CommandEntry SweepEntry() {
  return MakeEntry<SweepCommandOptions>(SweepCommand(), [](SweepCommandOptions& o, const RunContext& context) {
    o.progress = context.progress;
    o.keep_rows = context.in_memory;  // the CLI streams the rows to the files only (issue 33)
    const SweepResult r = RunSweepCommand(o);
    CommandRun run{.summary = {{"study_id", r.table.study_id},
                               {"total_points", r.table.total_points},
                               {"wall_s", r.wall_s},
                               {"threads", r.threads},
                               {"evaluated_points", r.evaluated_points},
                               {"resumed_points", r.resumed_points},
                               {"report", r.BriefReport()}},
                   .print = false};
    if (context.in_memory) run.tables.push_back(SweepMemoryTable(r));
    return run;
  });
}

}  // namespace famvr::commands
