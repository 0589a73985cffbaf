#pragma once
// The anti-chatter comparison (issue 18, docs/model.md sections 7, 10, 12): for each
// controller free-strain error s_eps, each recruitment scheme and each rule (c_SF,
// hysteresis h, minimum dwell t_d, or a combination with other fields fixed), the
// rule's design value -- the smallest value for which no trajectory of the design set
// chatters, by the bisection of tune-csf (studies/tuning/csf_curve.h) -- and the
// evaluation set's chatter, reversals, IAE, efficiency and max error at that value,
// beside the baseline without any rule (c_SF = 1, h = 0, t_d = 0).
//
//   const AntiChatterOptions options = ParseAntiChatterStudy(resolved, "studies-data/anti_chatter.json");
//   const AntiChatterSummary summary = RunAntiChatter(options);

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/tuning/csf_curve.h"
#include "studies/tuning/trajectory_set.h"

namespace famvr {

/// One rule: the bisected variable and its range, with other controller fields fixed.
struct AntiChatterRule {
  std::string name;      ///< e.g. "hysteresis", "c_SF_1.05+hysteresis"
  std::string variable;  ///< "c_SF", "hysteresis" or "min_dwell_s" (CsfCurveVariables)
  double lower = 0.0, upper = 0.5, tolerance = 0.005;
  std::vector<std::string> fixed_fields;  ///< e.g. {"controller.c_SF"}
  std::vector<nlohmann::json> fixed_values;
};

struct AntiChatterOptions {
  std::string where;
  nlohmann::json study;  ///< resolved base study (no "anti_chatter")
  std::vector<double> s_eps;
  std::vector<std::string> schemes;  ///< "batch", "orderly"
  std::vector<AntiChatterRule> rules;
  nlohmann::json design_set;                   ///< space of the trajectories that must not chatter
  nlohmann::json evaluation_set;               ///< space of the trajectories reported
  std::vector<std::string> evaluation_labels;  ///< one per evaluation member
  int threads = 0;
  bool progress = true;
};

/// One trajectory of the evaluation set at one (s_eps, scheme, rule).
struct AntiChatterRow {
  double s_eps = 1.0;
  std::string scheme, rule, variable, label;
  double value = 0.0;  ///< the rule's design value (its upper bound when none is chatter-free)
  bool chatter_free_in_range = false;
  SimulationResult result;
};

struct AntiChatterSummary {
  std::vector<std::string> curve_keys;  ///< "scheme/rule", in order
  std::vector<CsfCurveSummary> curves;  ///< design curve per scheme x rule
  std::vector<AntiChatterRow> rows;     ///< baseline ("none") first per (s_eps, scheme), then the rules
  long simulations = 0;
  double wall_s = 0.0;
};

/// Parses a resolved study with an "anti_chatter" object (schema in README.md); InputError
/// naming the file and field.
AntiChatterOptions ParseAntiChatterStudy(const nlohmann::json& resolved_study, const std::string& file);

AntiChatterSummary RunAntiChatter(const AntiChatterOptions& options);

}  // namespace famvr
