#pragma once
// Anti-chatter switching rules of a bundle (docs/model.md section 12, X1-X4): a
// hysteresis band on de-recruitment and a minimum dwell time between state changes.
// Both are controller state per bundle (the previous state n_prev and the time of the
// last change); with their defaults (h = 0, t_d = 0) the controller is E23 exactly and
// BundleSwitching::Command is CommandBundle.

#include <limits>

#include "core/actuator.h"
#include "core/recruitment.h"

namespace famvr {

/// The two rules' parameters (controller fields "hysteresis" and "min_dwell_s").
struct SwitchingRule {
  double hysteresis = 0.0;   ///< h in [0, 1): band on de-recruitment as a fraction of F_max (X2)
  double min_dwell_s = 0.0;  ///< t_d >= 0: a down-switch waits this long after the last change (X4)
  bool active() const { return hysteresis > 0.0 || min_dwell_s > 0.0; }
};

/// The hysteresis state selection (X1-X3) for F_des > 0:
///   n_up   = E23(F_des)                                                    (X1)
///   n_down = min(n_prev, max(1, ceil(F_des / ((1 - h) F_max))))            (X2)
///   n      = n_up if n_up >= n_prev, else n_down                           (X3)
/// F_max <= 0 gives n = N (E23). With h = 0 this is E23 for every n_prev.
int HysteresisState(double desired_force_n, double max_unit_force_n, int units, int previous_state, double hysteresis);
/// X1-X3 for a bundle of listed MUs (section 16): n_up = X20, n_down = X20 with every
/// capacity scaled by (1 - h), capped at n_prev. For one group it is HysteresisState.
int HysteresisState(const BundleModel& bundle, double desired_force_n, const UnitCapacities& capacities,
                    int previous_state, double hysteresis);

/// CommandBundleInState (E24, E25) for a state n that may lie above E23's (inside the
/// hysteresis band or held by the dwell): orderly's n-th MU gets the remainder
/// F_des - (n-1) F_max clamped at 0, i.e. the controller model's threshold pressure
/// P_th(eps) (section 12); batch is E24 unchanged. For n = E23(F_des) this is
/// CommandBundleInState exactly (the remainder is then positive).
/// For listed MUs (section 16) the remainder is F_des - sum_{i<n} F_max,i and the threshold MU n's.
BundleCommand CommandBundleInBand(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                  const BundleCommand* previous = nullptr);
BundleCommand CommandBundleInBand(const Actuator& controller_model, const BundleSpec& spec, double desired_force_n,
                                  double strain, int active_units, const BundleCommand* previous = nullptr);

/// CommandBundleInBand of the simulation step: the controller model's terms at P_sys
/// cached (BundleModel), the capacities F_max,i = F_c,i(P_sys, eps) (E22) given, the
/// pressure solve warm-started from `warm_start` (updated with this sample's outcome).
BundleCommand CommandBundleInBand(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                  const UnitCapacities& capacities, PressureWarmStart& warm_start);

/// The switching rule's state of one bundle and the command it gives each sample.
/// Fixed size: a step never allocates.
class BundleSwitching {
 public:
  explicit BundleSwitching(SwitchingRule rule = {}) : rule_(rule) {}

  /// The command for the sample at t_s (called once per sample, in time order).
  /// - rule inactive or SEMU: CommandBundle (E20, E22-E25), bit for bit;
  /// - F_des <= 0: vent at once (n = 0);
  /// - otherwise n from X1-X3; a down-switch (0 < n < n_prev) is postponed, n = n_prev,
  ///   until t_s - t_last_change >= t_d (X4); up-switches are never postponed.
  ///   In a state above E23's, batch keeps n MUs at n F_c(P) = F_des (E24) and orderly
  ///   n-1 MUs at P_sys and the n-th at the remainder clamped at 0, i.e. at the
  ///   controller model's threshold pressure P_th(eps) (E25 with the clamp of section 12).
  /// The state at the first sample is the initial state, not a change (section 10), so the
  /// first down-switch is not postponed.
  BundleCommand Command(const BundleModel& bundle, double desired_force_n, double strain, double t_s,
                        const BundleCommand* previous);
  /// The same for N = spec.units identical MUs of `controller_model`.
  BundleCommand Command(const Actuator& controller_model, const BundleSpec& spec, double desired_force_n, double strain,
                        double t_s, const BundleCommand* previous);
  /// The same command for the simulation step: E22 once per sample from the bundle's
  /// cached terms at P_sys, every pressure solve warm-started from `warm_start` (the
  /// extrapolated start of the bundle's previous samples), which it updates.
  BundleCommand Command(const BundleModel& bundle, double desired_force_n, double strain, double t_s,
                        PressureWarmStart& warm_start);

  const SwitchingRule& rule() const { return rule_; }
  int state() const { return state_; }                     ///< n of the last command
  double last_change_s() const { return last_change_s_; }  ///< -infinity before the first change

 private:
  /// n from X1-X3, held by X4 (F_des > 0, rule active, batch or orderly).
  int SelectState(const BundleModel& bundle, double desired_force_n, const UnitCapacities& capacities,
                  double t_s) const;
  /// Records the state of the sample's command (and the time of a change).
  void Remember(const BundleCommand& command, double t_s);

  SwitchingRule rule_;
  bool started_ = false;
  int state_ = 0;
  double last_change_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace famvr
