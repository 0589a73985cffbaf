#pragma once
// Static transition risk (docs/model.md section 15, X19): for each draw of the plant's fit (X11)
// and the controller's nominal model (nominal fit x c_SF, section 7), each recruitment
// transition k -> k+1 of batch and orderly recruitment is classified by the rules of section 9
// as a jump up, a jump down, a dwell or none; over the draws these are probabilities. A jump
// up is the chatter risk.
//
// This is its own evaluation of the exact one-sided limits (it does not call the transition
// map, studies/maps, which the tests use as the independent reference). With M the model and
// T the drawn plant at strain eps, F_max = M(P_sys, eps) (E22), at F_tot = k F_max:
//   batch   before: k MUs at P_sys;  after: k+1 MUs at P_a with (k+1) M(P_a) = k F_max   (E24)
//   orderly before: k MUs at P_sys;  after: k at P_sys and one at P_th,M(eps)+          (E25)
// jump = T_after - T_before (E27, E28), counted when |jump| > 1e-6 max(N T(P_sys), N F_max);
// dwell: the new MU(s) are commanded below the plant's threshold P_th,T, width
// min(n_c M(P_th,T) + n_s F_max, (k+1) F_max) - k F_max > the same tolerance.
// Outcome precedence (a batch transition whose new state is fully buckled is a jump down and a
// dwell): jump up, jump down, dwell, none.
//
// The size of the jump (X19, revised): per row the median and the 95th percentile of the signed
// jump T_after - T_before [N] over the draws (linear interpolation between order statistics,
// numpy's default), and P(jump up > threshold) with the threshold in N (--min-jump-N; default
// 1 % of the state's F_max, the controller model's force of the k MUs of state k at P_sys,
// k M(P_sys, eps) = the control signal at the transition; docs/decisions.md).
//
// Root finding (issue 28): the thresholds and P_a are found by boost::math::tools::bisect on the
// sign of the predicate (every halving to the last representable midpoint, as the hand-written
// loop it replaced: identical results).
//
// The model side (F_max, P_a, P_th,M) depends only on the nominal fit, strain and c_SF and is
// computed once per (strain, c_SF, transition); a draw costs a few force evaluations.

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/actuator.h"
#include "core/recruitment.h"

namespace famvr {

enum class TransitionOutcome { kNone = 0, kJumpUp = 1, kJumpDown = 2, kDwell = 3 };
std::string_view TransitionOutcomeName(TransitionOutcome outcome);  ///< "none", "jump_up", "jump_down", "dwell"

/// One transition k -> k+1 of one scheme at one strain for one controller model.
class TransitionClassifier {
 public:
  /// `model` is the controller's actuator (nominal fit with its scales and c_SF); batch or orderly.
  TransitionClassifier(const Actuator& model, const BundleSpec& spec, double strain, int from_state,
                       double relative_tolerance = 1e-6);

  /// False when the model's F_max <= 0 (E23 gives n = N for every signal: no transition).
  bool exists() const { return exists_; }
  TransitionOutcome Classify(const Actuator& truth) const;
  /// The signed jump T_after - T_before [N] at this transition for the plant `truth` (0 when no transition).
  double Jump(const Actuator& truth) const;
  /// The control signal at the transition, k F_max [N]: the state's F_max (X19's default threshold is 1 % of it).
  double state_max_force_n() const { return k_ * f_max_; }

  double controller_unit_force_n() const { return f_max_; }
  double pressure_after_pa() const { return pressure_after_; }

 private:
  Actuator model_;
  BundleSpec spec_;
  double strain_;
  int k_;
  double relative_tolerance_;
  bool exists_ = false;
  double f_max_ = 0.0;           // M(P_sys, eps)
  double pressure_after_ = 0.0;  // batch P_a, orderly P_th,M
  int controlled_after_ = 0;     // batch k+1, orderly 1
  int supply_after_ = 0;         // batch 0, orderly k
};

/// Smallest P in [0, p_max] with eps_fit(P) > strain, by bisection (+inf if none; 0 for strain < 0).
double ThresholdPressureByBisection(const Actuator& actuator, double strain, double p_max_pa);

/// Percentile q in [0, 1] of sorted values, linear interpolation (numpy "linear"); NaN when empty.
double SortedQuantile(const std::vector<double>& sorted, double q);

/// X19's default jump threshold: this fraction of the state's F_max (k M(P_sys, eps)).
inline constexpr double kDefaultMinJumpFraction = 0.01;

struct TransitionRiskOptions {
  std::vector<double> strains;
  std::vector<double> c_SF = {1.0};
  int units = 3;
  double supply_pressure_pa = 600e3;
  double relative_tolerance = 1e-6;
  /// X19's jump threshold [N] for p_jump_up_above; <= 0 or NaN: 1 % of each row's state F_max.
  double min_jump_n = std::numeric_limits<double>::quiet_NaN();
  int threads = 0;  ///< 0: all
};

struct TransitionRiskRow {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  int from_state = 1;
  double strain = 0.0;
  double c_SF = 1.0;
  long draws = 0;
  long jump_up = 0, jump_down = 0, dwell = 0, none = 0;
  bool exists = true;              ///< false: the model has no transition here (F_max <= 0), counted as none
  double state_max_force_n = 0.0;  ///< k M(P_sys, eps)
  double min_jump_n = 0.0;         ///< the threshold of jump_up_above [N]
  long jump_up_above = 0;          ///< draws whose jump is > min_jump_n (X19)
  double jump_median_n = 0.0;      ///< median of the signed jump over the draws [N]
  double jump_p95_n = 0.0;         ///< its 95th percentile [N]
};

/// Rows ordered c_SF (slowest), scheme (batch, orderly), transition k, strain (fastest).
/// Counts are integers, identical for any thread count.
std::vector<TransitionRiskRow> ComputeTransitionRisk(const Actuator& nominal, const std::vector<Actuator>& draws,
                                                     const TransitionRiskOptions& options);

}  // namespace famvr
