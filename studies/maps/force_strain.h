#pragma once
// The force-strain space of a bundle (docs/model.md section 9, Figures 8 and 9): over a
// strain grid from 0 to eps_fit(P_sys), the interval of true output forces each
// recruitment state produces, and the gaps (jump up: forces no state produces, chatter),
// overlaps (jump down) and dwells between consecutive states. Built from the exact
// one-sided limits of AnalyzeTransitions (state n spans (lim after (n-1)->n, n F(P_sys)]).

#include <vector>

#include "core/actuator.h"
#include "core/bundle_units.h"
#include "core/controller_model.h"
#include "core/recruitment.h"

namespace famvr {

struct ForceStrainOptions {
  int units = 3;
  double supply_pressure_pa = 600e3;
  double c_SF = 1.0;
  int strain_points = 61;  ///< eps from 0 to eps_fit(P_sys) of the plant, both included
  double relative_tolerance = 1e-6;
  /// Listed MUs (docs/model.md section 16); when listed, `units` and the actuator are not used and
  /// the strain grid ends at the largest eps_fit(P_sys) of the MUs.
  BundleList bundle;
  std::vector<ModelScenario> scenarios = {ModelScenario::kCorrected, ModelScenario::kUncorrected,
                                          ModelScenario::kOverBoth, ModelScenario::kUnderBoth};
  /// The controller's "resistance" (section 17): modelled (X27, X28) or ignored (E23-E25).
  bool model_resistance = true;
};

/// Output forces of recruitment state n at one strain.
struct StateForceInterval {
  int state = 0;
  bool produced = false;         ///< false when E23 never selects n (controller F_max <= 0)
  double lowest_force_n = 0.0;   ///< infimum: the limit right after entering the state
  double highest_force_n = 0.0;  ///< n F(P_sys, eps): the state's end (or saturation for N)
};

/// Between states n and n+1: gap = max(0, jump), overlap = max(0, -jump), dwell width.
struct StateBoundary {
  int from_state = 0;
  int to_state = 0;
  double gap_n = 0.0;
  double overlap_n = 0.0;
  double dwell_width_n = 0.0;
};

struct ForceStrainPoint {
  double strain = 0.0;
  std::vector<StateForceInterval> states;  ///< n = 1 .. N
  std::vector<StateBoundary> boundaries;   ///< n -> n+1, n = 1 .. N-1 (empty when no transition)
};

struct ForceStrainCurve {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  ModelScenario scenario = ModelScenario::kCorrected;
  std::vector<ForceStrainPoint> points;
  double max_gap_n = 0.0;
  double max_overlap_n = 0.0;
  double max_dwell_width_n = 0.0;
  /// The bundle's free strain in state n = 1 .. N (docs/model.md section 17): where the plant's
  /// state-end force C_n (n MUs at P_sys, the others vented, X25) is 0; with R = 0 every
  /// state's is the MUs' eps_fit(P_sys) (the largest among listed MUs' active ones).
  std::vector<double> state_free_strain;
};

/// The strain in [0, 1) where sum_{i<=n} F_i(P_sys, eps) + sum_{i>n} F_i(0, eps) of the
/// plant MUs `truth` (recruitment order) falls to 0 (bisection to 1e-12; section 17).
double BundleFreeStrain(const BundleUnits& truth, int n, double supply_pressure_pa);

/// {batch, orderly} x options.scenarios, batch first.
std::vector<ForceStrainCurve> ComputeForceStrainSpace(const Actuator& truth, const ForceStrainOptions& options);

/// One strain of one scheme and controller model.
ForceStrainPoint ForceStrainAt(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double strain,
                               double relative_tolerance);
/// The same for listed MUs: state n ends at sum_{i<=n} F_i(P_sys, eps).
ForceStrainPoint ForceStrainAt(const BundleUnits& truth, const BundleModel& model, double strain,
                               double relative_tolerance);

}  // namespace famvr
