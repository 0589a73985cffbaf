#include "core/switching_rule.h"

#include <algorithm>
#include <cmath>

namespace famvr {

namespace {
/// Slack on t - t_last >= t_d for sample times k Ts computed in floating point [s].
constexpr double kDwellSlackS = 1e-9;
}  // namespace

int HysteresisState(double desired_force_n, double max_unit_force_n, int units, int previous_state, double hysteresis) {
  const int n_up = RecruitmentState(desired_force_n, max_unit_force_n, units);  // X1 (E23)
  if (n_up >= previous_state) return n_up;                                      // X3
  // X2: the band (1 - h) F_max per MU; F_max > 0 here (otherwise n_up = N >= n_prev).
  const double ratio = std::ceil(desired_force_n / ((1.0 - hysteresis) * max_unit_force_n));
  return std::min(previous_state, static_cast<int>(std::clamp(ratio, 1.0, static_cast<double>(units))));
}

int HysteresisState(const BundleModel& bundle, double desired_force_n, const UnitCapacities& capacities,
                    int previous_state, double hysteresis) {
  const int n_up = bundle.StateForDemand(desired_force_n, capacities);  // X1 (X20)
  if (n_up >= previous_state) return n_up;                              // X3
  // X2: the band (1 - h) F_max,i per MU.
  return std::min(previous_state, bundle.StateForDemand(desired_force_n, capacities, 1.0 - hysteresis));
}

namespace {
/// Orderly in a state above X20's: the n-th MU's remainder F_des - sum_{i<n} F_max,i is
/// <= 0 inside the band; clamp it at 0, the model's P_th(eps) of that MU (section 12).
void ClampInBand(const BundleModel& bundle, double desired_force_n, double strain, const UnitCapacities& capacities,
                 BundleCommand& command) {
  if (bundle.spec.scheme != RecruitmentScheme::kOrderly || command.active_units == 0) return;
  // Modelled resistance (X28): the net solve already saturates the n-th MU at P = 0 (its -R_c).
  if (bundle.resistive) return;
  if (!(desired_force_n - bundle.CapacityOfFirst(command.supply_units, capacities) > 0.0)) {
    const double p_sys = bundle.spec.supply_pressure_pa;
    const double p_th = bundle.UnitModel(command.supply_units).ThresholdPressure(strain, p_sys);
    command.controlled_pressure_pa = std::isfinite(p_th) ? p_th : p_sys;
    command.reachable = true;
  }
}
}  // namespace

BundleCommand CommandBundleInBand(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                  const BundleCommand* previous) {
  BundleCommand command = CommandBundleInState(bundle, desired_force_n, strain, active_units, previous);
  ClampInBand(bundle, desired_force_n, strain, bundle.Capacities(strain), command);
  return command;
}

BundleCommand CommandBundleInBand(const Actuator& model, const BundleSpec& spec, double desired_force_n, double strain,
                                  int active_units, const BundleCommand* previous) {
  return CommandBundleInBand(BundleModel(model, spec), desired_force_n, strain, active_units, previous);
}

BundleCommand CommandBundleInBand(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                  const UnitCapacities& capacities, PressureWarmStart& warm_start) {
  BundleCommand command = CommandBundleInState(bundle, desired_force_n, strain, active_units, capacities, warm_start);
  ClampInBand(bundle, desired_force_n, strain, capacities, command);
  return command;
}

int BundleSwitching::SelectState(const BundleModel& bundle, double desired_force_n, const UnitCapacities& capacities,
                                 double t_s) const {
  int n = HysteresisState(bundle, desired_force_n, capacities, state_, rule_.hysteresis);
  // X4: a down-switch waits until t_d has passed since the last change.
  if (started_ && n > 0 && n < state_ && t_s - last_change_s_ + kDwellSlackS < rule_.min_dwell_s) n = state_;
  return n;
}

void BundleSwitching::Remember(const BundleCommand& command, double t_s) {
  if (started_ && command.active_units != state_) last_change_s_ = t_s;
  started_ = true;
  state_ = command.active_units;
}

BundleCommand BundleSwitching::Command(const BundleModel& bundle, double desired_force_n, double strain, double t_s,
                                       const BundleCommand* previous) {
  BundleCommand command;
  if (!rule_.active() || bundle.spec.scheme == RecruitmentScheme::kSemu || !(desired_force_n > 0.0)) {
    command = CommandBundle(bundle, desired_force_n, strain, previous);  // X20 / E23 (vents at F_des <= 0)
  } else {
    const UnitCapacities capacities = bundle.Capacities(strain);  // E22
    const int n = SelectState(bundle, desired_force_n, capacities, t_s);
    command = CommandBundleInBand(bundle, desired_force_n, strain, n, previous);
  }
  Remember(command, t_s);
  return command;
}

BundleCommand BundleSwitching::Command(const Actuator& model, const BundleSpec& spec, double desired_force_n,
                                       double strain, double t_s, const BundleCommand* previous) {
  return Command(BundleModel(model, spec), desired_force_n, strain, t_s, previous);
}

BundleCommand BundleSwitching::Command(const BundleModel& bundle, double desired_force_n, double strain, double t_s,
                                       PressureWarmStart& warm_start) {
  BundleCommand command;
  if (!rule_.active() || bundle.spec.scheme == RecruitmentScheme::kSemu || !(desired_force_n > 0.0)) {
    command = CommandBundle(bundle, desired_force_n, strain, warm_start);  // X20 / E23 (vents at F_des <= 0)
  } else {
    const UnitCapacities capacities = bundle.Capacities(strain);  // E22, once per sample
    const int n = SelectState(bundle, desired_force_n, capacities, t_s);
    command = CommandBundleInBand(bundle, desired_force_n, strain, n, capacities, warm_start);
  }
  Remember(command, t_s);
  return command;
}

}  // namespace famvr
