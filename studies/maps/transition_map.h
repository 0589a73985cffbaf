#pragma once
// Recruitment transitions of batch and orderly bundles under modeling error
// (docs/model.md section 9): the input/output map at a fixed strain, the exact one-sided
// limits of the output force at each transition, and their classification
// (none / jump up / jump down / dwell), which the transition map (Table 2) collects
// over {batch, orderly} x the eight controller-model scenarios of section 7.

#include <string>
#include <string_view>
#include <vector>

#include "core/actuator.h"
#include "core/bundle_units.h"
#include "core/controller_model.h"
#include "core/recruitment.h"

namespace famvr {

enum class DiscontinuityType { kNone, kJump, kDwell, kMixed };
enum class JumpDirection { kNone, kIncrease, kDecrease, kMixed };

std::string_view DiscontinuityTypeName(DiscontinuityType type);  ///< "none", "jump", "dwell", "mixed"
std::string_view JumpDirectionName(JumpDirection direction);     ///< "none", "increase", "decrease", "mixed"

/// Physical effect on the plant (docs/model.md section 9): none -> "Smooth transition"; jump
/// decrease -> "Jerk downward, efficiency reduction"; jump increase -> "Jerk upwards,
/// potential for chatter"; dwell -> "Dwell at constant position".
std::string_view TransitionEffect(DiscontinuityType type, JumpDirection direction);

/// The output force of the bundle on the true actuator for a control signal F_tot:
/// the controller model's command (E22-E25) applied to the plant (E27, E28).
double OutputForce(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double control_signal_n,
                   double strain);
/// The same for a bundle of listed MUs (docs/model.md section 16): `truth` and `model` in
/// the same recruitment order.
double OutputForce(const BundleUnits& truth, const BundleModel& model, double control_signal_n, double strain);

/// One recruitment transition k -> k+1 with the exact one-sided limits of the output force.
struct MapTransition {
  int from_state = 0;
  int to_state = 0;
  double control_signal_n = 0.0;  ///< k F_max of the controller model
  double force_before_n = 0.0;    ///< lim F_out as F_tot -> k F_max from below
  double force_after_n = 0.0;     ///< lim F_out as F_tot -> k F_max from above
  double jump_n = 0.0;            ///< force_after - force_before
  /// Width [N of control signal] of the interval right after the transition on which the
  /// output stays constant (the new MU(s) commanded below the plant's threshold P_th); 0 if none.
  double dwell_width_n = 0.0;
  double pressure_after_pa = 0.0;                     ///< controlled pressure right after the transition
  DiscontinuityType type = DiscontinuityType::kNone;  ///< jump, dwell, mixed (both) or none
  JumpDirection direction = JumpDirection::kNone;
};

/// The branches of the static map with hysteresis (docs/model.md section 12): rising
/// (E23, transitions k -> k+1 at k F_max) and falling (X2, k+1 -> k at k (1 - h) F_max).
enum class MapBranch { kRising, kFalling };
std::string_view MapBranchName(MapBranch branch);  ///< "rising", "falling"

struct TransitionAnalysis {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  MapBranch branch = MapBranch::kRising;
  double hysteresis = 0.0;  ///< h of the falling branch (0 on the rising branch)
  double strain = 0.0;
  double controller_unit_force_n = 0.0;  ///< F_max = F_c(P_sys, eps)  (E22)
  double true_unit_force_n = 0.0;        ///< F(P_sys, eps) of the plant
  double full_bundle_force_n = 0.0;      ///< N F(P_sys, eps) of the plant, the jump scale
  /// sum_{i<=n} F_i(P_sys, eps) of the plant, n = 1 .. N: where state n ends (n F for identical MUs)
  std::vector<double> state_end_force_n;
  double onset_force_n = 0.0;                         ///< lim F_out as F_tot -> 0+ (state 1, lowest output)
  std::vector<MapTransition> transitions;             ///< k = 1 .. N-1 (none when F_max <= 0)
  DiscontinuityType type = DiscontinuityType::kNone;  ///< combined over the transitions
  JumpDirection direction = JumpDirection::kNone;
  std::string effect;
};

/// The row's type, direction and effect from a.transitions (Table 2): the distinct non-"none"
/// types (one -> it, several -> "mixed"), directions likewise over the jumps, the effects of
/// every transition joined.
void CombineTransitions(TransitionAnalysis& a);

/// Classifies the transitions of batch or orderly recruitment at one strain. A jump is
/// |jump| > relative_tolerance * full-bundle force; the limits come from CommandsAtTransition.
/// Row classification: the distinct non-"none" transition types (one -> it, several -> mixed);
/// direction likewise over the jumps.
TransitionAnalysis AnalyzeTransitions(const Actuator& truth, const Actuator& model, const BundleSpec& spec,
                                      double strain, double relative_tolerance = 1e-6);
/// The same for listed MUs (section 16): transition k -> k+1 at C_k = sum_{i<=k} F_max,i
/// (X20), the limits from CommandsAtTransition; a dwell while the newly controlled MUs are
/// commanded below their true thresholds (batch: the lowest threshold of the n MUs). Every
/// MU's controller capacity must be positive for transitions (otherwise none are listed).
TransitionAnalysis AnalyzeTransitions(const BundleUnits& truth, const BundleModel& model, double strain,
                                      double relative_tolerance = 1e-6);

/// The falling branch with hysteresis h (X2): transitions k+1 -> k (k = N-1 .. 1) at the
/// control signal k (1 - h) F_max, with exact one-sided limits: before = state k+1 as the
/// signal falls to it (CommandBundleInBand, orderly's newest MU clamped at P_th), after =
/// state k just below it. Classified by the rules of section 9 with jump = after - before;
/// dwell: the output stays constant on an interval of positive width right below the
/// transition (the MU(s) still controlled commanded below the plant's threshold, or orderly's
/// remainder clamped). At h = 0 each falling transition mirrors the rising one (jump -> -jump).
/// onset_force_n is the rising branch's. Requires 0 <= h < 1.
TransitionAnalysis AnalyzeFallingTransitions(const Actuator& truth, const Actuator& model, const BundleSpec& spec,
                                             double strain, double hysteresis, double relative_tolerance = 1e-6);
/// The same for listed MUs: k+1 -> k at (1 - h) C_k (X2 with the capacities of X20).
TransitionAnalysis AnalyzeFallingTransitions(const BundleUnits& truth, const BundleModel& model, double strain,
                                             double hysteresis, double relative_tolerance = 1e-6);

/// The output force on the falling branch (X2 with the state coming down from N):
/// n = min(N, max(1, ceil(F / ((1 - h) F_max)))), the command by CommandBundleInBand.
double FallingOutputForce(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double control_signal_n,
                          double strain, double hysteresis, int* state = nullptr);
double FallingOutputForce(const BundleUnits& truth, const BundleModel& model, double control_signal_n, double strain,
                          double hysteresis, int* state = nullptr);

/// The MUs a map analyses: `bundle`'s list when it lists MUs, else `units` identical MUs of
/// `truth`; with the controller's models of `spec`, both in the list's recruitment order.
OrderedBundle MapBundle(const Actuator& truth, int units, const BundleList& bundle, const ControllerModelSpec& spec,
                        double supply_pressure_pa);

/// Inputs of the transition map (Table 2).
struct TransitionMapOptions {
  double strain = 0.15;
  int units = 3;
  double supply_pressure_pa = 600e3;
  double c_SF = 1.0;
  double hysteresis = 0.0;  ///< h > 0 adds the falling branch (X2) after each rising row
  double relative_tolerance = 1e-6;
  BundleList bundle;  ///< listed MUs (section 16); when listed, `units` and the actuator argument are not used
  /// The controller's "resistance" (section 17): modelled (X27, X28) or ignored (E23-E25).
  bool model_resistance = true;
};

struct TransitionMapRow {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  ModelScenario scenario = ModelScenario::kCorrected;
  TransitionAnalysis analysis;  ///< analysis.branch says which branch
};

/// {batch, orderly} x kAllScenarios: 16 rows, batch first (with h > 0, 32: each rising row
/// followed by its falling row).
std::vector<TransitionMapRow> ComputeTransitionMap(const Actuator& truth, const TransitionMapOptions& options);

/// Classification over a grid of fit errors s_eps x s_F (controller model built from the
/// corrected model with these scales and c_SF).
struct ModelErrorPoint {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  double s_eps = 1.0;
  double s_F = 1.0;
  TransitionAnalysis analysis;
};

std::vector<ModelErrorPoint> ComputeModelErrorGrid(const Actuator& truth, const TransitionMapOptions& options,
                                                   double scale_min, double scale_max, int points_per_axis);

}  // namespace famvr
