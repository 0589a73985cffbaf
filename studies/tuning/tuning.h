#pragma once
// Tuning of the PID gains and the chatter safety factor (issue 7, docs/model.md
// section 11 use 3): minimize a weighted sum of tracking error (IAE) and fluid
// energy (E6) over a training set of trajectories, with a chatter penalty,
// through MinimizeBounded (studies/tuning/nlopt_minimizer.h); then validate the start
// and the best point on a separate test set.
//
// Options -> Summary, Ceres style:
//   const TuneOptions options = ParseTuneStudy(resolved_study, "studies-data/tune_gains.json");
//   const TuneSummary summary = Tune(options);
//   std::cerr << summary.BriefReport() << "\n";
//
// Objective at a point x of the decision variables (training set of M trajectories):
//
//   J(x) = w_IAE * mean_IAE(x) / mean_IAE(x0) + w_E * mean_E_in(x) / mean_E_in(x0)
//        + chatter_penalty * chattering(x) / M
//
// x0 the start point, so J(x0) = w_IAE + w_E + chatter_penalty * chattering(x0) / M.
// Chatter (4 or more reversals within 0.1 s, docs/model.md section 10) is a penalty,
// not a constraint (docs/decisions.md): the chatter indicator is discontinuous and
// derivative-free methods handle a penalized objective robustly.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/tuning/nlopt_minimizer.h"
#include "studies/tuning/trajectory_set.h"

namespace famvr {

/// A decision variable: one of KP [N/rad], KI [N/(rad s)], KD [N s/rad], c_SF [-], hysteresis h [-]
/// and min_dwell_s t_d [s] (docs/model.md, X1-X4).
struct TuneVariable {
  std::string name;   ///< "KP", "KI", "KD", "c_SF", "hysteresis" or "min_dwell_s"
  std::string field;  ///< the study field it sets, e.g. "controller.KP"
  double lower = 0.0;
  double upper = 0.0;
  double start = 0.0;
};

/// The names a tuning study may use, in this order, and their study fields.
const std::vector<std::pair<std::string, std::string>>& TunableVariables();

struct TuneObjectiveWeights {
  double IAE_weight = 1.0;        ///< w_IAE, on mean IAE / mean IAE at the start
  double energy_weight = 1.0;     ///< w_E, on mean E_in / mean E_in at the start
  double chatter_penalty = 10.0;  ///< added times the fraction of training trajectories that chatter
};

/// J(x) above, from the training metrics at x and at the start point x0.
double TuneObjective(const SetMetrics& at_x, const SetMetrics& at_start, const TuneObjectiveWeights& weights);

struct TuneOptions {
  std::string where;  ///< the study file, for messages
  std::vector<TuneVariable> variables;
  TuneObjectiveWeights objective;
  MinimizerOptions minimizer;  ///< algorithm, starts, seed, tolerances, budget (bounds and start from variables)
  TrajectorySet training;      ///< trajectories of the objective
  TrajectorySet test;          ///< other trajectories, for the validation of the start and the best point
  int threads = 0;             ///< SimulateAll threads (0: all)
  bool progress = true;        ///< progress lines on stderr
  bool progress_terminal = false;
};

/// One objective evaluation.
struct TuneEvaluation {
  std::vector<double> x;  ///< values of the variables, in TuneOptions::variables order
  double objective = 0.0;
  SetMetrics training;
  std::string phase;  ///< "start 1", "global", "polish", ...
};

struct TuneSummary {
  std::string algorithm;  ///< as run, e.g. "GN_DIRECT_L + LN_BOBYQA"
  std::vector<TuneVariable> variables;
  TuneObjectiveWeights weights;
  TuneEvaluation start;  ///< at the start point (phase "start point")
  TuneEvaluation best;
  int evaluations = 0;  ///< objective evaluations by the minimizer
  int simulations = 0;  ///< trajectories simulated (repeated points are not re-simulated)
  std::string stop_reason;
  SetMetrics start_test;  ///< validation on the test set
  SetMetrics best_test;
  std::vector<TuneEvaluation> history;  ///< every evaluation, in order
  double wall_s = 0.0;

  /// "tune: LN_BOBYQA, objective 2 -> 1.62 (-19 %) after 60 evaluations (maxeval_reached), KP=..., ..."
  std::string BriefReport() const;
};

/// Builds the options from a resolved study with a "tune" object (schema in
/// README.md, `famvr tune`). Every error is an InputError naming `file` and
/// the field (e.g. `tune.variables[1].lower`).
TuneOptions ParseTuneStudy(const nlohmann::json& resolved_study, const std::string& file);

/// Metrics of the training (`training` = true) or test set at a point x.
using TuneSetEvaluator = std::function<SetMetrics(const std::vector<double>& x, bool training)>;

/// The tuner with the simulations replaced by `evaluate` (tests use a known
/// function): start-point normalization, penalty, minimizer, validation. Tune()
/// calls it with the simulation evaluator.
TuneSummary TuneWithEvaluator(const TuneOptions& options, const TuneSetEvaluator& evaluate);

/// Simulates the set at x (training or test space of `options`), in parallel.
SetMetrics EvaluateTuneSet(const TuneOptions& options, const std::vector<double>& x, bool training);

/// Tunes with the simulator (EvaluateTuneSet).
TuneSummary Tune(const TuneOptions& options);

}  // namespace famvr
