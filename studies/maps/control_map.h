#pragma once
// Input/output control maps (docs/model.md section 9, Figures 6 and 7): the true output
// force of a batch or orderly bundle versus the control signal F_tot at a fixed strain,
// for the eight controller-model scenarios of section 7.

#include <vector>

#include "core/actuator.h"
#include "core/controller_model.h"
#include "core/recruitment.h"
#include "studies/maps/transition_map.h"

namespace famvr {

struct ControlMapOptions {
  double strain = 0.15;
  int units = 3;
  double supply_pressure_pa = 600e3;
  double c_SF = 1.0;
  double hysteresis = 0.0;     ///< h > 0 adds the falling branch (X2) after each rising curve
  int points = 2001;           ///< samples of F_tot, evenly spaced, both ends included
  double range_factor = 1.05;  ///< F_tot from 0 to range_factor x the controller model's N F_max
  double relative_tolerance = 1e-6;
  BundleList bundle;  ///< listed MUs (docs/model.md section 16); when listed, `units` and the actuator are not used
  /// The controller's "resistance" (section 17): modelled (X27, X28) or ignored (E23-E25).
  bool model_resistance = true;
};

struct ControlMapCurve {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  MapBranch branch = MapBranch::kRising;  ///< rising: E23; falling: X2 with the options' h
  ModelScenario scenario = ModelScenario::kCorrected;
  double controller_full_bundle_force_n = 0.0;  ///< sum_i F_c,i(P_sys, eps) (N F_c for identical MUs)
  std::vector<double> control_signal_n;         ///< F_tot
  std::vector<double> output_force_n;           ///< plant force for the commanded pressures
  std::vector<int> state;                       ///< recruitment state n (E23 rising, X2 falling)
  TransitionAnalysis transitions;               ///< exact one-sided limits at the transitions
};

/// {batch, orderly} x kAllScenarios, batch first; with h > 0 each rising curve is followed
/// by its falling branch (the same signal grid; the state coming down from N, section 12).
std::vector<ControlMapCurve> ComputeControlMap(const Actuator& truth, const ControlMapOptions& options);

}  // namespace famvr
