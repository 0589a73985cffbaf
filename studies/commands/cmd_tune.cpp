// famvr tune: PID gains and c_SF minimizing the weighted, start-normalized sum
// of IAE and fluid energy (E6) over a training set, with a chatter penalty
// (studies/tuning/tuning.h); DIR/tune.json and DIR/history.csv.

#include <cmath>
#include <iostream>
#include <memory>

#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/common/progress.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sweep/sweep_driver.h"
#include "studies/tuning/tuning.h"

namespace famvr::commands {

namespace {

nlohmann::ordered_json MetricsJson(const SetMetrics& m) {
  return {{"trajectories", m.trajectories},
          {"mean_IAE_rad_s", NumberOrNull(m.mean_IAE_rad_s)},
          {"mean_E_in_J", NumberOrNull(m.mean_E_in_J)},
          {"mean_efficiency", NumberOrNull(m.mean_efficiency)},
          {"chatter_count", m.chatter_count}};
}

nlohmann::ordered_json EvaluationJson(const TuneSummary& s, const TuneEvaluation& e) {
  nlohmann::ordered_json point = nlohmann::ordered_json::object();
  for (size_t i = 0; i < s.variables.size(); ++i) point[s.variables[i].name] = e.x[i];
  return {{"point", point}, {"objective", e.objective}, {"training", MetricsJson(e.training)}};
}

/// The variables of the best point that lie on a bound of their range (within 1e-6 of the range's
/// width): [{"name", "bound": "lower"|"upper", "value"}].
nlohmann::ordered_json BestOnBoundJson(const TuneSummary& s) {
  nlohmann::ordered_json on_bound = nlohmann::ordered_json::array();
  for (size_t i = 0; i < s.variables.size(); ++i) {
    const TuneVariable& v = s.variables[i];
    const double x = s.best.x[i], tolerance = 1e-6 * (v.upper - v.lower);
    if (x <= v.lower + tolerance || x >= v.upper - tolerance) {
      on_bound.push_back({{"name", v.name}, {"bound", x <= v.lower + tolerance ? "lower" : "upper"}, {"value", x}});
    }
  }
  return on_bound;
}

std::string HistoryCsv(const TuneSummary& s) {
  std::string text = "evaluation,phase";
  for (const TuneVariable& v : s.variables) text += "," + v.name;
  text += ",objective,mean_IAE_rad_s,mean_E_in_J,mean_efficiency,chatter_count\n";
  for (size_t k = 0; k < s.history.size(); ++k) {
    const TuneEvaluation& e = s.history[k];
    text += std::to_string(k + 1) + "," + e.phase;
    for (double x : e.x) (text += ',') += FiniteNumberText(x);
    for (double x : {e.objective, e.training.mean_IAE_rad_s, e.training.mean_E_in_J, e.training.mean_efficiency}) {
      (text += ',') += FiniteNumberText(x);
    }
    ((text += ',') += std::to_string(e.training.chatter_count)) += '\n';
  }
  return text;
}

}  // namespace

nlohmann::json RunTune(const TuneCommandOptions& c, OutputFolder& folder) {
  // Under MPI every rank runs the same optimization in lockstep (SimulateAll
  // across ranks); rank 0 alone reports and writes (issue 9).
  const bool root = MpiSession::is_root();
  std::ostream& log = RootLog();
  const nlohmann::json study =
      c.resolved_study ? *c.resolved_study : ResolveStudyReferences(ReadJsonFile(c.study_file), c.study_file);
  TuneOptions options = ParseTuneStudy(study, c.study_file);
  options.threads = c.threads > 0 ? c.threads : DefaultSweepThreads();
  options.progress_terminal = ProgressReporter::StderrIsTerminal();
  options.progress = root;
  if (root && !folder.in_memory()) EnsureDirectory(c.out_dir);
  log << "famvr: tune: " << options.variables.size() << " variables, " << options.training.size() << " training and "
      << options.test.size() << " test trajectories, " << options.minimizer.algorithm << ", at most "
      << options.minimizer.max_evaluations << " evaluations on " << options.threads << " threads\n";
  const TuneSummary s = Tune(options);

  nlohmann::ordered_json variables = nlohmann::ordered_json::array();
  for (const TuneVariable& v : s.variables) {
    variables.push_back(
        {{"name", v.name}, {"field", v.field}, {"lower", v.lower}, {"upper", v.upper}, {"start", v.start}});
  }
  const MinimizerOptions& m = options.minimizer;
  nlohmann::ordered_json out = {
      {"study", c.study_file},
      {"provenance", Provenance({{"study", study}}, {{"--study", ProvenanceJsonFile(c.study_file, study)}})},
      {"algorithm", s.algorithm},
      {"local_algorithm", m.local_algorithm},
      {"starts", m.starts},
      {"seed", m.seed},
      {"max_evaluations", m.max_evaluations},
      {"x_tolerance_relative", m.x_tolerance_relative},
      {"f_tolerance_relative", m.f_tolerance_relative},
      {"objective_definition",
       {{"formula",
         "IAE_weight * mean_IAE / mean_IAE(start) + energy_weight * mean_E_in / mean_E_in(start) + chatter_penalty * "
         "chattering / trajectories (training set)"},
        {"IAE_weight", s.weights.IAE_weight},
        {"energy_weight", s.weights.energy_weight},
        {"chatter_penalty", s.weights.chatter_penalty}}},
      {"variables", variables},
      {"start", EvaluationJson(s, s.start)},
      {"best", EvaluationJson(s, s.best)},
      {"best_on_bound", BestOnBoundJson(s)},
      {"evaluations", s.evaluations},
      {"simulations", s.simulations},
      {"stop_reason", s.stop_reason},
      {"validation",
       {{"trajectories", s.best_test.trajectories},
        {"start", MetricsJson(s.start_test)},
        {"best", MetricsJson(s.best_test)}}},
      {"training_trajectories", options.training.size()},
      {"threads", options.threads},
      {"ranks", MpiSession::size()},
      {"wall_s", s.wall_s},
      {"history", "history.csv"}};
  if (root) folder.Write("history.csv", HistoryCsv(s));
  if (root) folder.Write("tune.json", out.dump(2) + "\n");
  for (const auto& b : out["best_on_bound"]) {
    log << "famvr: warning: tune: the best point lies on the " << b["bound"].get<std::string>() << " bound of "
        << b["name"].get<std::string>() << " (" << b["name"].get<std::string>() << " = " << b["value"].dump()
        << "): the optimum may lie beyond it; widen that bound and tune again\n";
  }
  log << "famvr: " << s.BriefReport() << "\n";
  log << "famvr: tune: wrote " << c.out_dir << "/tune.json and " << c.out_dir << "/history.csv\n";
  return out;
}

const Command<TuneCommandOptions>& TuneCommand() {
  using O = TuneCommandOptions;
  static const Command<O> command{
      {.name = "tune",
       .python = "tune",
       .description =
           "Tune PID gains, c_SF and the switching rules (any of KP, KI, KD, c_SF, hysteresis, min_dwell_s) with "
           "NLopt: minimize the weighted sum of IAE and fluid\n"
           "energy over the study's training trajectories, each normalized by its start-point value, plus a chatter\n"
           "penalty; validate start and best on the test trajectories. Writes DIR/tune.json and DIR/history.csv."},
      {
          StudyRow<O>(&O::study_file, &O::resolved_study, true,
                      "tuning study file (JSON with a \"tune\" object; see README)"),
          OutRow<O>(&O::out_dir, "output folder (created)"),
          ThreadsRow<O>(&O::threads),
      }};
  return command;
}

CommandEntry TuneEntry() {
  return MakeEntry<TuneCommandOptions>(TuneCommand(), [](const TuneCommandOptions& o, const RunContext& c) {
    return RunInFolder(o.out_dir, c, false, [&](OutputFolder& f) { return RunTune(o, f); });
  });
}

}  // namespace famvr::commands
