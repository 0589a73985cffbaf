#include "core/recruitment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace famvr {

std::string_view SchemeName(RecruitmentScheme scheme) {
  switch (scheme) {
    case RecruitmentScheme::kSemu:
      return "semu";
    case RecruitmentScheme::kBatch:
      return "batch";
    case RecruitmentScheme::kOrderly:
      return "orderly";
  }
  return "unknown";
}

std::optional<RecruitmentScheme> ParseScheme(std::string_view name) {
  if (name == "semu") return RecruitmentScheme::kSemu;
  if (name == "batch") return RecruitmentScheme::kBatch;
  if (name == "orderly") return RecruitmentScheme::kOrderly;
  return std::nullopt;
}

BundleModel::BundleModel(const Actuator& controller_model, const BundleSpec& bundle_spec)
    : BundleModel(BundleUnits(controller_model, bundle_spec.units), bundle_spec) {}

BundleModel::BundleModel(const BundleUnits& controller_units, const BundleSpec& bundle_spec)
    : units(controller_units), spec(bundle_spec) {
  if (units.empty()) throw std::invalid_argument("a bundle needs at least one MU");
  spec.units = units.units();
  for (int g = 0; g < units.group_count(); ++g) {
    at_supply[g] = units.group(g).actuator.AtPressure(spec.supply_pressure_pa);
    at_zero[g] = units.group(g).actuator.AtPressure(0.0);
    resistive = resistive || units.group(g).actuator.resistive();
  }
}

UnitCapacities BundleModel::Capacities(double strain) const {
  UnitCapacities capacities;
  if (resistive) {  // X27: the net F_c,g(P_sys, eps) and F_c,g(0, eps) = -R_c,g(0, eps)
    for (int g = 0; g < units.group_count(); ++g) {
      capacities.max_unit_force_n[g] = MaxUnitForce(g, strain);
      capacities.vented_unit_force_n[g] = units.group(g).actuator.Force(at_zero[g], strain);
    }
    return capacities;
  }
  if (units.group_count() == 1) {
    capacities.max_unit_force_n[0] = MaxUnitForce(0, strain);  // E22
    return capacities;
  }
  for (int g = 0; g < units.group_count(); ++g) capacities.max_unit_force_n[g] = MaxUnitForce(g, strain);  // E22
  return capacities;
}

double BundleModel::VentedForceAfter(int n, const UnitCapacities& capacities) const {
  if (!resistive) return 0.0;
  double total = 0.0;
  for (int g = 0; g < units.group_count(); ++g) {
    const int begin = std::max(units.GroupStart(g), n);
    const int after = units.GroupStart(g) + units.group(g).count - begin;  // MUs i > n of group g
    if (after > 0) total += after * capacities.vented_unit_force_n[g];
  }
  return total;
}

double BundleModel::CapacityOfFirst(int m, const UnitCapacities& capacities, double scale) const {
  double total = 0.0;
  for (int g = 0; g < units.group_count(); ++g) {
    const int in_group = std::min(units.group(g).count, m - units.GroupStart(g));
    if (in_group <= 0) break;
    total += in_group * scale * capacities.max_unit_force_n[g];
  }
  return total;
}

int BundleModel::StateForDemand(double desired_force_n, const UnitCapacities& capacities, double scale) const {
  if (resistive) {  // X27: the smallest n >= 1 with C_n(eps) >= F_des; N if none
    for (int n = 1; n < spec.units; ++n) {
      if (NetCapacityOfFirst(n, capacities, scale) >= desired_force_n) return n;
    }
    return spec.units;
  }
  // One group: E23 itself (the walk below gives the same n).
  if (units.group_count() == 1)
    return RecruitmentState(desired_force_n, scale * capacities.max_unit_force_n[0], spec.units);
  double remaining = desired_force_n;
  for (int g = 0; g < units.group_count(); ++g) {
    const double f = scale * capacities.max_unit_force_n[g];
    if (!(f > 0.0)) continue;  // a MU buckled at P_sys adds no capacity
    const int count = units.group(g).count;
    const double needed = std::ceil(remaining / f);  // MUs of this group still needed
    if (needed <= count) return units.GroupStart(g) + static_cast<int>(std::max(needed, 1.0));
    remaining -= count * f;
    if (!(remaining > 0.0)) return units.GroupStart(g) + count;
  }
  return spec.units;  // X20: N if even the full bundle falls short (E23: also F_max <= 0)
}

namespace {

/// X21 / X22 in state n (SEMU: X23 with N), E24 / E25 / E20 for identical MUs, with the
/// capacities F_max,i (E22) at this strain given; p_guess_pa < 0: no warm start. The one
/// implementation behind every CommandBundle form.
BundleCommand CommandInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                             const UnitCapacities& capacities, double p_guess_pa, int* iterations) {
  const BundleSpec& spec = bundle.spec;
  BundleCommand command;
  command.supply_pressure_pa = spec.supply_pressure_pa;
  if (!(desired_force_n > 0.0)) return command;  // vent every MU

  const double p_sys = spec.supply_pressure_pa;
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units : std::clamp(active_units, 1, spec.units);
  command.active_units = n;

  PressureSolution solution;
  switch (spec.scheme) {
    case RecruitmentScheme::kSemu:   // X23 / E20: sum_i F_c,i(P) = F_des (N F_c(P))
    case RecruitmentScheme::kBatch:  // X21 / E24: sum_{i<=n} F_c,i(P) = F_des (n F_c(P))
      command.controlled_units = n;
      // X28 batch: sum_{i<=n} F_c,i(P) = F_des + sum_{i>n} R_c,i(0) (no vented MUs for SEMU)
      solution = SolvePressureForForceSum(bundle.units, n, desired_force_n - bundle.VentedForceAfter(n, capacities),
                                          strain, p_sys, capacities, p_guess_pa);
      break;
    case RecruitmentScheme::kOrderly: {  // X22 / E25: F_c,n(P) = F_des - sum_{i<n} F_max,i
      command.controlled_units = 1;
      command.supply_units = n - 1;
      const int g = bundle.units.GroupOfUnit(n - 1);
      // X28 orderly: the vented MUs' modelled resistance added (0 unless modelled)
      const double remainder =
          desired_force_n - bundle.VentedForceAfter(n, capacities) - bundle.CapacityOfFirst(n - 1, capacities);
      solution = SolvePressureBelowMaxForce(bundle.units.group(g).actuator, remainder, strain, 1.0, p_sys,
                                            capacities.max_unit_force_n[g], p_guess_pa);
      break;
    }
  }
  command.controlled_pressure_pa = solution.pressure_pa;
  command.reachable = solution.reachable;
  if (iterations != nullptr) *iterations = solution.iterations;
  return command;
}

int StateForDemand(const BundleModel& bundle, double desired_force_n, const UnitCapacities& capacities) {
  return bundle.spec.scheme == RecruitmentScheme::kSemu ? bundle.spec.units
                                                        : bundle.StateForDemand(desired_force_n, capacities);
}

double GuessFrom(const BundleCommand* previous, int n) {
  return previous != nullptr && previous->active_units == n ? previous->controlled_pressure_pa : -1.0;
}

BundleCommand Vented(const BundleSpec& spec) {
  BundleCommand vented;
  vented.supply_pressure_pa = spec.supply_pressure_pa;
  return vented;
}

}  // namespace

BundleCommand CommandBundle(const BundleModel& bundle, double desired_force_n, double strain,
                            PressureWarmStart& warm_start) {
  if (!(desired_force_n > 0.0)) {  // vent every MU
    warm_start.Record(0, false, 0.0);
    return Vented(bundle.spec);
  }
  const UnitCapacities capacities = bundle.Capacities(strain);  // E22, once per sample
  const int n = StateForDemand(bundle, desired_force_n, capacities);
  int iterations = 0;
  const BundleCommand command =
      CommandInState(bundle, desired_force_n, strain, n, capacities, warm_start.Guess(n), &iterations);
  warm_start.Record(n, iterations > 0, command.controlled_pressure_pa);
  return command;
}

BundleCommand CommandBundle(const BundleModel& bundle, double desired_force_n, double strain,
                            const BundleCommand* previous) {
  if (!(desired_force_n > 0.0)) return Vented(bundle.spec);     // vent every MU
  const UnitCapacities capacities = bundle.Capacities(strain);  // E22
  const int n = StateForDemand(bundle, desired_force_n, capacities);
  return CommandInState(bundle, desired_force_n, strain, n, capacities, GuessFrom(previous, n), nullptr);
}

BundleCommand CommandBundleInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                   const UnitCapacities& capacities, PressureWarmStart& warm_start) {
  const BundleSpec& spec = bundle.spec;
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units : std::clamp(active_units, 1, spec.units);
  int iterations = 0;
  const BundleCommand command =
      CommandInState(bundle, desired_force_n, strain, n, capacities, warm_start.Guess(n), &iterations);
  warm_start.Record(n, iterations > 0, command.controlled_pressure_pa);
  return command;
}

BundleCommand CommandBundle(const Actuator& model, const BundleSpec& spec, double desired_force_n, double strain,
                            const BundleCommand* previous) {
  if (!(desired_force_n > 0.0)) return Vented(spec);  // vent every MU
  return CommandBundle(BundleModel(model, spec), desired_force_n, strain, previous);
}

BundleCommand CommandBundleInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                   const BundleCommand* previous) {
  const BundleSpec& spec = bundle.spec;
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units : std::clamp(active_units, 1, spec.units);
  return CommandInState(bundle, desired_force_n, strain, n, bundle.Capacities(strain), GuessFrom(previous, n), nullptr);
}

BundleCommand CommandBundleInState(const Actuator& model, const BundleSpec& spec, double desired_force_n, double strain,
                                   int active_units, const BundleCommand* previous) {
  return CommandBundleInState(BundleModel(model, spec), desired_force_n, strain, active_units, previous);
}

TransitionCommands CommandsAtTransition(const BundleModel& bundle, double strain, int from_state) {
  const BundleSpec& spec = bundle.spec;
  if (spec.scheme == RecruitmentScheme::kSemu) throw std::invalid_argument("SEMU has no recruitment transitions");
  if (from_state < 1 || from_state >= spec.units) {
    throw std::invalid_argument("transition from state " + std::to_string(from_state) + " of a bundle of " +
                                std::to_string(spec.units) + " MUs");
  }
  const double p_sys = spec.supply_pressure_pa;
  const UnitCapacities capacities = bundle.Capacities(strain);  // E22
  for (int g = 0; g < bundle.units.group_count(); ++g) {
    if (!(capacities.max_unit_force_n[g] > 0.0)) throw std::invalid_argument("F_max <= 0: no recruitment transition");
  }
  const int k = from_state;
  TransitionCommands t;
  t.from_state = k;
  t.to_state = k + 1;
  t.control_signal_n = bundle.NetCapacityOfFirst(k, capacities);  // C_k (k F_max; X27 with resistance)

  // Before: state k at F_des = C_k, the controlled pressure reaches P_sys.
  t.before.active_units = k;
  t.before.supply_pressure_pa = p_sys;
  t.before.controlled_pressure_pa = p_sys;
  t.before.controlled_units = spec.scheme == RecruitmentScheme::kBatch ? k : 1;
  t.before.supply_units = spec.scheme == RecruitmentScheme::kBatch ? 0 : k - 1;

  if (bundle.resistive) {
    // X28: after, the state k+1 solve at F_des = C_k on the net forces (continuous in F_des;
    // orderly's MU k+1 starts from F_c,k+1(P) = F_c,k+1(0): P = 0).
    t.after = CommandInState(bundle, t.control_signal_n, strain, k + 1, capacities, -1.0, nullptr);
  } else if (spec.scheme == RecruitmentScheme::kBatch) {
    // After: sum_{i<=k+1} F_c,i(P) = C_k, P above the thresholds (the force is positive).
    t.after = CommandInState(bundle, t.control_signal_n, strain, k + 1, capacities, -1.0, nullptr);
  } else {
    // After: F_c,k+1(P) = F_des - C_k -> 0+, so P -> P_th(eps) of MU k+1's controller model.
    t.after.active_units = k + 1;
    t.after.supply_pressure_pa = p_sys;
    t.after.supply_units = k;
    t.after.controlled_units = 1;
    t.after.controlled_pressure_pa = bundle.UnitModel(k).ThresholdPressure(strain, p_sys);
  }
  return t;
}

TransitionCommands CommandsAtTransition(const Actuator& model, const BundleSpec& spec, double strain, int from_state) {
  return CommandsAtTransition(BundleModel(model, spec), strain, from_state);
}

BundleTruth::BundleTruth(const BundleUnits& true_units, double supply_pressure_pa) : units(true_units) {
  for (int g = 0; g < units.group_count(); ++g) {
    at_supply[g] = units.group(g).actuator.AtPressure(supply_pressure_pa);
    at_zero[g] = units.group(g).actuator.AtPressure(0.0);
  }
}

void SetBundleForceTerms(const BundleTruth& truth, const BundleCommand& command, BundleForceTerms& terms) {
  if (truth.units.group_count() == 1) {  // N identical MUs: the MUs of the command as they are
    terms.group_count = 1;
    BundleForceTerms::Group& t = terms.groups[0];
    const PressureTerms<double>& at_supply = truth.at_supply[0];
    t.controlled_units = command.controlled_units;
    t.supply_units = command.supply_units;
    t.connected_units = command.ConnectedUnits();
    if (command.controlled_units > 0) {
      t.controlled = command.controlled_pressure_pa == at_supply.pressure_pa
                         ? at_supply
                         : truth.units.group(0).actuator.AtPressure(command.controlled_pressure_pa);
    }
    if (command.supply_units > 0) t.supply = at_supply;
    // X25: the vented MUs of a resistive (fixed-end) group push back with -R(0, eps).
    t.vented_units = truth.units.group(0).actuator.resistive()
                         ? truth.units.group(0).count - command.controlled_units - command.supply_units
                         : 0;
    if (t.vented_units > 0.0) t.vented = truth.at_zero[0];
    return;
  }
  const int supply_end = command.supply_units;
  const int controlled_end = command.supply_units + command.controlled_units;
  const bool controlled_connected = command.controlled_pressure_pa > 0.0;
  terms.group_count = truth.units.group_count();
  for (int g = 0; g < terms.group_count; ++g) {
    const int begin = truth.units.GroupStart(g);
    const int end = begin + truth.units.group(g).count;
    const int supply = std::max(0, std::min(supply_end, end) - begin);
    const int controlled = std::max(0, std::min(controlled_end, end) - std::max(supply_end, begin));
    BundleForceTerms::Group& t = terms.groups[g];
    t.controlled_units = controlled;
    t.supply_units = supply;
    t.connected_units = supply + (controlled_connected ? controlled : 0);
    const PressureTerms<double>& at_supply = truth.at_supply[g];
    if (controlled > 0) {
      t.controlled = command.controlled_pressure_pa == at_supply.pressure_pa
                         ? at_supply
                         : truth.units.group(g).actuator.AtPressure(command.controlled_pressure_pa);
    }
    if (supply > 0) t.supply = at_supply;
    t.vented_units = truth.units.group(g).actuator.resistive() ? end - begin - supply - controlled : 0;  // X25
    if (t.vented_units > 0.0) t.vented = truth.at_zero[g];
  }
}

double BundleForce(const BundleUnits& truth, const BundleCommand& command, double strain) {
  BundleForceTerms terms;
  SetBundleForceTerms(BundleTruth(truth, command.supply_pressure_pa), command, terms);
  return BundleForce(truth, terms, strain);
}

double BundleForce(const Actuator& actuator, const BundleCommand& command, double strain) {
  const int used = std::max(1, command.supply_units + command.controlled_units);
  return BundleForce(BundleUnits(actuator, std::min(used, kMaxUnitsPerBundle)), command, strain);
}

}  // namespace famvr
