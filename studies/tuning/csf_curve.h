#pragma once
// The required chatter safety factor versus the controller's free-strain error
// (issue 7, `famvr tune-csf`): for each s_eps of a list, the smallest c_SF in
// [c_SF_lower, c_SF_upper] for which no trajectory of a set chatters (docs/model.md
// section 10: 4 or more reversals within 0.1 s).
//
// The controller's free-strain fit is eps_fit_c = s_eps c_SF eps_fit (section 7).
// Method: bisection on c_SF, assuming chatter is monotone in c_SF over the range
// (if the set is chatter-free at c, it is at every larger c up to c_SF_upper);
// the bisection keeps lo chattering and hi chatter-free and stops when
// hi - lo <= tolerance, so the reported c_SF = hi is a verified chatter-free value
// at most `tolerance` above the threshold (under the assumption). The s_eps
// values are bisected in lockstep: each round simulates every (s_eps, member)
// pair in one parallel SimulateAll.
//
//   CsfCurveOptions options = ParseCsfStudy(resolved_study, "studies-data/tune_csf.json");
//   const CsfCurveSummary curve = ComputeCsfCurve(options);
//   std::cerr << curve.BriefReport() << "\n";

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/tuning/trajectory_set.h"

namespace famvr {

// The same bisection gives the design curve of the anti-chatter switching rules
// (docs/model.md section 12): with "variable": "hysteresis" (or "min_dwell_s") the
// bisected field is controller.hysteresis h (X1-X3) or controller.min_dwell_s t_d
// (X4), between "lower" and "upper", with c_SF as the study sets it; the fields
// named c_SF below then hold the values of that variable.

/// The variables tune-csf can bisect: "c_SF", "hysteresis", "min_dwell_s".
const std::vector<std::string>& CsfCurveVariables();

struct CsfCurveOptions {
  std::string where;                      ///< the study file, for messages
  std::vector<double> s_eps;              ///< controller free-strain scales, in the study's order
  std::string variable = "c_SF";          ///< the bisected variable (CsfCurveVariables)
  std::string field = "controller.c_SF";  ///< its study field
  double c_SF_lower = 1.0;                ///< range of the variable (c_SF_lower / lower in the study)
  double c_SF_upper = 1.5;                ///< (c_SF_upper / upper)
  double tolerance = 1e-3;                ///< bisection stops at hi - lo <= tolerance
  TrajectorySet set;                      ///< trajectories that must not chatter
  int threads = 0;                        ///< SimulateAll threads (0: all)
  bool progress = true;
  bool progress_terminal = false;
};

struct CsfPoint {
  double s_eps = 1.0;
  /// False when even c_SF_upper chatters on some member: required_c_SF is NaN then.
  bool chatter_free_in_range = false;
  double required_c_SF = 0.0;     ///< smallest chatter-free c_SF found (hi of the bisection)
  double chattering_below = 0.0;  ///< largest c_SF seen chattering (lo; NaN if c_SF_lower is chatter-free)
  SetMetrics at_required;         ///< set means at required_c_SF (at c_SF_upper when none is chatter-free)
  int evaluations = 0;            ///< c_SF values simulated for this s_eps
};

struct CsfCurveSummary {
  std::string variable = "c_SF";  ///< the bisected variable
  std::vector<CsfPoint> points;   ///< one per s_eps, in the study's order
  int rounds = 0;                 ///< parallel rounds (2 ends + bisection steps)
  long simulations = 0;
  double wall_s = 0.0;
  /// "tune-csf: 5 s_eps values, required c_SF 1.25 .. 1, 0 without one in range, 1200 simulations in 9 s"
  std::string BriefReport() const;
};

/// Builds the options from a resolved study with a "tune_csf" object (schema in
/// README.md, `famvr tune-csf`); InputError naming `file` and the field.
CsfCurveOptions ParseCsfStudy(const nlohmann::json& resolved_study, const std::string& file);

CsfCurveSummary ComputeCsfCurve(const CsfCurveOptions& options);

}  // namespace famvr
