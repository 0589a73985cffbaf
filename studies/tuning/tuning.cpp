#include "studies/tuning/tuning.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "base/input_error.h"
#include "studies/common/progress.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

namespace {

/// The study's own value of a tunable field (the default start point).
double StudyValue(const SimulationConfig& config, const std::string& name) {
  if (name == "KP") return config.gains.KP_N_per_rad;
  if (name == "KI") return config.gains.KI_N_per_rad_s;
  if (name == "KD") return config.gains.KD_N_s_per_rad;
  if (name == "hysteresis") return config.switching.hysteresis;
  if (name == "min_dwell_s") return config.switching.min_dwell_s;
  return config.controller_model.c_SF;
}

std::string Percent(double from, double to) {
  std::ostringstream s;
  s.precision(3);
  s << (to - from) / std::abs(from) * 100.0 << " %";
  return s.str();
}

std::vector<TuneVariable> ParseVariables(const FieldReader& tune, const SimulationConfig& base) {
  const nlohmann::json& list = tune.Get("variables");
  if (!list.is_array() || list.empty()) {
    tune.Fail("variables",
              "expected a non-empty array of {\"name\", \"lower\", \"upper\", \"start\"}, got " + JsonValueText(list));
  }
  std::string known;
  for (const auto& [name, field] : TunableVariables()) known += (known.empty() ? "" : ", ") + name;
  std::vector<TuneVariable> variables;
  for (size_t i = 0; i < list.size(); ++i) {
    const FieldReader v(list[i], tune.file(), tune.FieldPath("variables") + "[" + std::to_string(i) + "]");
    v.RejectUnknownKeys({"name", "lower", "upper", "start"});
    TuneVariable var;
    var.name = v.String("name");
    for (const auto& [name, field] : TunableVariables()) {
      if (name == var.name) var.field = field;
    }
    if (var.field.empty()) v.Fail("name", "unknown variable \"" + var.name + "\" (known: " + known + ")");
    for (const TuneVariable& other : variables) {
      if (other.name == var.name) v.Fail("name", "variable \"" + var.name + "\" is listed twice");
    }
    const NumericRange& range = var.name == "c_SF" ? ranges::kModelScale : ranges::kGain;
    var.lower = v.NumberIn("lower", range);
    var.upper = v.NumberIn("upper", range);
    if (var.name == "c_SF") {
      if (!(var.lower > 0.0)) v.Fail("lower", "c_SF must be > 0, got " + JsonValueText(v.Get("lower")));
    } else if (var.name == "hysteresis") {  // X2: 0 <= h < 1
      if (!(var.lower >= 0.0)) v.Fail("lower", "hysteresis must be >= 0, got " + JsonValueText(v.Get("lower")));
      if (!(var.upper < 1.0)) v.Fail("upper", "hysteresis must be < 1, got " + JsonValueText(v.Get("upper")));
    } else if (var.name == "min_dwell_s") {  // X4: t_d >= 0
      if (!(var.lower >= 0.0)) v.Fail("lower", "min_dwell_s must be >= 0, got " + JsonValueText(v.Get("lower")));
    } else if (!(var.lower >= 0.0)) {
      v.Fail("lower", "a gain must be >= 0, got " + JsonValueText(v.Get("lower")));
    }
    if (!(var.lower < var.upper)) {
      v.Fail("upper", "must be above lower = " + JsonValueText(v.Get("lower")) + " (bounds reversed or empty), got " +
                          JsonValueText(v.Get("upper")));
    }
    var.start = v.Has("start") ? v.Number("start") : StudyValue(base, var.name);
    if (!(var.start >= var.lower && var.start <= var.upper)) {
      std::ostringstream m;
      m << (v.Has("start") ? "" : "(the study's own value) ") << var.start << " is outside the bounds [" << var.lower
        << ", " << var.upper << "]";
      v.Fail("start", m.str());
    }
    variables.push_back(var);
  }
  return variables;
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& TunableVariables() {
  static const std::vector<std::pair<std::string, std::string>> kVariables = {
      {"KP", "controller.KP"},
      {"KI", "controller.KI"},
      {"KD", "controller.KD"},
      {"c_SF", "controller.c_SF"},
      {"hysteresis", "controller.hysteresis"},
      {"min_dwell_s", "controller.min_dwell_s"}};
  return kVariables;
}

double TuneObjective(const SetMetrics& at_x, const SetMetrics& at_start, const TuneObjectiveWeights& w) {
  double j = 0.0;
  if (w.IAE_weight > 0.0) j += w.IAE_weight * at_x.mean_IAE_rad_s / at_start.mean_IAE_rad_s;
  if (w.energy_weight > 0.0) j += w.energy_weight * at_x.mean_E_in_J / at_start.mean_E_in_J;
  if (at_x.trajectories > 0) j += w.chatter_penalty * at_x.chatter_count / static_cast<double>(at_x.trajectories);
  return j;
}

TuneOptions ParseTuneStudy(const nlohmann::json& resolved_study, const std::string& file) {
  const FieldReader top(resolved_study, file);
  if (top.Has("runs")) top.Fail("runs", "a tuning study has no runs (list its trajectories in tune.training)");
  if (!top.Has("tune") && top.Has("tune_csf")) {
    top.Fail("tune_csf", "this is a study for famvr tune-csf; famvr tune needs a \"tune\" object");
  }
  if (!top.Has("tune")) top.Fail("tune", "missing: a tuning study needs a \"tune\" object");
  const FieldReader tune = top.Object("tune");
  tune.RejectUnknownKeys({"description", "variables", "objective", "algorithm", "local_algorithm", "starts", "seed",
                          "max_evaluations", "x_tolerance_relative", "f_tolerance_relative", "global_fraction",
                          "training", "test"});
  nlohmann::json study = resolved_study;
  study.erase("tune");
  const SimulationConfig base = ParseSimulationConfig(study, file);

  TuneOptions o;
  o.where = file;
  o.variables = ParseVariables(tune, base);

  if (tune.Has("objective")) {
    const FieldReader w = tune.Object("objective");
    w.RejectUnknownKeys({"IAE_weight", "energy_weight", "chatter_penalty"});
    if (w.Has("IAE_weight")) o.objective.IAE_weight = w.NumberIn("IAE_weight", ranges::kObjectiveWeight);
    if (w.Has("energy_weight")) o.objective.energy_weight = w.NumberIn("energy_weight", ranges::kObjectiveWeight);
    if (w.Has("chatter_penalty")) o.objective.chatter_penalty = w.NumberIn("chatter_penalty", ranges::kObjectiveWeight);
    if (!(o.objective.IAE_weight > 0.0 || o.objective.energy_weight > 0.0)) {
      w.Fail("IAE_weight", "IAE_weight and energy_weight are both 0: nothing to minimize");
    }
  }

  MinimizerOptions& m = o.minimizer;
  if (tune.Has("algorithm")) m.algorithm = tune.String("algorithm");
  m.local_algorithm = tune.Has("local_algorithm")      ? tune.String("local_algorithm")
                      : IsGlobalAlgorithm(m.algorithm) ? "LN_BOBYQA"
                                                       : m.algorithm;
  for (const char* key : {"algorithm", "local_algorithm"}) {
    const std::string& name = std::string(key) == "algorithm" ? m.algorithm : m.local_algorithm;
    if (!IsKnownAlgorithm(name)) {
      tune.Fail(key, "unknown NLopt algorithm \"" + name +
                         "\" (derivative-free ones, without the NLOPT_ prefix: LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, "
                         "LN_COBYLA, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH, ...)");
    }
    if (!IsDerivativeFreeAlgorithm(name)) {
      tune.Fail(key, "NLopt algorithm \"" + name + "\" needs gradients; use a derivative-free one (LN_*, GN_*)");
    }
  }
  if (IsGlobalAlgorithm(m.local_algorithm)) {
    tune.Fail("local_algorithm",
              "\"" + m.local_algorithm + "\" is a global method; the polish needs a local one (LN_*)");
  }
  if (tune.Has("starts")) m.starts = tune.Integer("starts", 1, 1000);
  if (tune.Has("seed")) m.seed = static_cast<std::uint64_t>(tune.Integer("seed", 0, std::numeric_limits<int>::max()));
  if (tune.Has("max_evaluations")) m.max_evaluations = tune.Integer("max_evaluations", 1, 1000000);
  if (tune.Has("x_tolerance_relative")) m.x_tolerance_relative = tune.NonNegativeNumber("x_tolerance_relative");
  if (tune.Has("f_tolerance_relative")) m.f_tolerance_relative = tune.NonNegativeNumber("f_tolerance_relative");
  if (tune.Has("global_fraction")) m.global_fraction = tune.NumberInRange("global_fraction", 0.0, 1.0);
  for (const TuneVariable& v : o.variables) {
    m.lower.push_back(v.lower);
    m.upper.push_back(v.upper);
    m.start.push_back(v.start);
  }

  std::vector<std::string> reserved;
  for (const TuneVariable& v : o.variables) reserved.push_back(v.field);
  if (!tune.Has("training"))
    tune.Fail("training", "missing: the trajectories of the objective (a grid, lhs or points space)");
  if (!tune.Has("test")) tune.Fail("test", "missing: the trajectories of the validation (a grid, lhs or points space)");
  o.training = ParseTrajectorySet(tune.Get("training"), study, file, tune.FieldPath("training"), reserved);
  o.test = ParseTrajectorySet(tune.Get("test"), study, file, tune.FieldPath("test"), reserved);
  return o;
}

SetMetrics EvaluateTuneSet(const TuneOptions& options, const std::vector<double>& x, bool training) {
  std::vector<std::string> fields;
  std::vector<nlohmann::json> values;
  for (size_t i = 0; i < options.variables.size(); ++i) {
    fields.push_back(options.variables[i].field);
    values.emplace_back(x.at(i));
  }
  const TrajectorySet& set = training ? options.training : options.test;
  return SummarizeSet(SimulateAll(SetConfigs(set, fields, values), options.threads, /*across_ranks=*/true));
}

TuneSummary TuneWithEvaluator(const TuneOptions& options, const TuneSetEvaluator& evaluate) {
  const auto started = std::chrono::steady_clock::now();
  TuneSummary summary;
  summary.variables = options.variables;
  summary.weights = options.objective;

  ProgressReporter progress(
      static_cast<size_t>(options.minimizer.max_evaluations) + 1,
      {.label = "tune", .unit = "evaluations", .terminal = options.progress_terminal, .enabled = options.progress},
      std::cerr);

  // The start point first: it normalizes the objective.
  std::map<std::vector<double>, SetMetrics> cache;
  const auto training_metrics = [&](const std::vector<double>& x) {
    const auto it = cache.find(x);
    if (it != cache.end()) return it->second;
    const SetMetrics metrics = evaluate(x, true);
    summary.simulations += metrics.trajectories;
    cache.emplace(x, metrics);
    return metrics;
  };
  const SetMetrics at_start = training_metrics(options.minimizer.start);
  progress.Advance();
  if (options.objective.IAE_weight > 0.0 && !(at_start.mean_IAE_rad_s > 0.0)) {
    throw InputError(options.where + ": field \"tune.objective.IAE_weight\": the mean IAE at the start point is " +
                     std::to_string(at_start.mean_IAE_rad_s) + ", so the IAE term cannot be normalized");
  }
  if (options.objective.energy_weight > 0.0 && !(at_start.mean_E_in_J > 0.0)) {
    throw InputError(options.where + ": field \"tune.objective.energy_weight\": the mean E_in at the start point is " +
                     std::to_string(at_start.mean_E_in_J) + " J, so the energy term cannot be normalized");
  }
  summary.start = {options.minimizer.start, TuneObjective(at_start, at_start, options.objective), at_start,
                   "start point"};

  const auto objective = [&](const std::vector<double>& x) {
    const SetMetrics metrics = training_metrics(x);
    const double j = TuneObjective(metrics, at_start, options.objective);
    summary.history.push_back({x, j, metrics, ""});
    progress.Advance();
    return j;
  };
  MinimizerSummary result;
  try {
    result = MinimizeBounded(objective, options.minimizer);
  } catch (const std::invalid_argument& e) {
    throw InputError(options.where + ": field \"tune\": " + e.what());
  }
  progress.Finish();
  for (size_t i = 0; i < summary.history.size() && i < result.history.size(); ++i) {
    summary.history[i].phase = result.history[i].phase;
  }
  summary.algorithm = result.algorithm;
  summary.evaluations = result.evaluations;
  summary.stop_reason = result.stop_reason;
  summary.best = summary.start;
  for (const TuneEvaluation& e : summary.history) {
    if (e.objective < summary.best.objective) summary.best = e;
  }

  summary.start_test = evaluate(summary.start.x, false);
  summary.best_test = evaluate(summary.best.x, false);
  summary.simulations += summary.start_test.trajectories + summary.best_test.trajectories;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

TuneSummary Tune(const TuneOptions& options) {
  return TuneWithEvaluator(options, [&options](const std::vector<double>& x, bool training) {
    return EvaluateTuneSet(options, x, training);
  });
}

std::string TuneSummary::BriefReport() const {
  std::ostringstream s;
  s << "tune: " << algorithm << ", objective " << start.objective << " -> " << best.objective << " ("
    << Percent(start.objective, best.objective) << ") after " << evaluations << " evaluations (" << stop_reason << "), "
    << simulations << " simulations in " << wall_s << " s; best";
  for (size_t i = 0; i < variables.size(); ++i) s << (i ? ", " : " ") << variables[i].name << " = " << best.x[i];
  s << "; test set: mean IAE " << start_test.mean_IAE_rad_s << " -> " << best_test.mean_IAE_rad_s
    << " rad s, mean efficiency " << start_test.mean_efficiency << " -> " << best_test.mean_efficiency << ", chatter "
    << start_test.chatter_count << " -> " << best_test.chatter_count << " of " << best_test.trajectories;
  return s.str();
}

}  // namespace famvr
