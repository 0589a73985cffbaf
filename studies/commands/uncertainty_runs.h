#pragma once
// The run functions of the uncertainty commands (issue 15): famvr robust-csf,
// transition-risk and plan-characterization, shared by their callbacks and famvr reproduce
// (as command_runs.h for the other study commands).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "studies/commands/command_common.h"
#include "studies/commands/output_folder.h"

namespace famvr::commands {

/// famvr robust-csf: DIR/robust_csf.json, DIR/chatter_vs_csf.csv, DIR/chatter_by_trajectory.csv, DIR/runs/.
struct RobustCsfCommandOptions {
  std::string study_file;
  std::optional<std::string> fit_file;  ///< overrides robust_csf.fit
  std::string out_dir;
  int threads = 0;
  bool resume = false;
  std::optional<long> draws;
  std::optional<double> alpha;
  std::optional<nlohmann::json> resolved_study;  ///< instead of reading study_file (reproduce --quick)
};
nlohmann::json RunRobustCsf(const RobustCsfCommandOptions& o, OutputFolder& folder);

/// famvr transition-risk: DIR/transition_risk.csv, DIR/transition_risk.json.
struct TransitionRiskCommandOptions {
  std::string fit_file;
  std::string out_dir;
  std::string actuator_file = DefaultActuatorFile();  ///< geometry and range when the fit file has none
  long draws = 2000;
  std::uint64_t seed = 1;
  std::vector<double> c_SF = {1.0};
  std::optional<double> strain;
  int strain_points = 50;
  int units = 3;
  double psys_kPa = 600.0;
  std::optional<double> min_jump_N;  ///< X19's jump threshold; default 1 % of the state's F_max (k M(P_sys, eps))
  int threads = 0;
};
nlohmann::json RunTransitionRisk(const TransitionRiskCommandOptions& o, OutputFolder& folder);

}  // namespace famvr::commands

namespace famvr::commands {

/// famvr plan-characterization: DIR/plan.csv (per cell), DIR/plan_risk.csv (per cell and c_SF), DIR/plan.json.
struct PlanCharacterizationCommandOptions {
  std::string out_dir;
  std::string actuator_file = DefaultActuatorFile();
  std::vector<int> points = {6, 10, 14, 28, 56};
  std::vector<double> noise_scales = {0.5, 1.0, 2.0};
  double force_sigma_n = 2.0;
  double strain_sigma = 0.002;
  int replicates = 1;
  std::uint64_t seed = 1;
  long draws = 1000;
  std::string draw_distribution = "t";  ///< X24: "t" (n - p degrees of freedom) or "normal" (X11)
  double c_SF_from = 1.0, c_SF_to = 1.3;
  int c_SF_count = 31;
  double alpha = 0.05;
  std::string arm_file = DefaultArmFile();
  double lift_deg = 42.0;  ///< reference lift 0 -> lift_deg (Figure 10)
  int force_order = 2, strain_order = 3;
  std::optional<std::string> study_file;  ///< robust-csf study for the closed loop per cell
  std::optional<long> closed_loop_draws;
  int threads = 0;
};
nlohmann::json RunPlanCharacterization(const PlanCharacterizationCommandOptions& o, OutputFolder& folder);

}  // namespace famvr::commands

#include <functional>

namespace famvr::commands {

/// famvr reproduce's parts for issue 15 (robust_csf, transition_risk, plan): each runs the
/// command's run function into its folder and returns the files it wrote and a summary.
struct UncertaintyPartOutput {
  std::vector<std::string> files;
  nlohmann::json summary;
};
struct UncertaintyPart {
  std::string name;
  std::string description;
  nlohmann::json settings;
  std::function<UncertaintyPartOutput(const std::string& dir)> run;
};
/// `fit_file` is the fit part's fit.json, `study` studies-data/robust_csf.json; --quick coarsens them.
std::vector<UncertaintyPart> MakeUncertaintyParts(const std::string& fit_file, const std::string& study, bool quick,
                                                  int threads);

}  // namespace famvr::commands
