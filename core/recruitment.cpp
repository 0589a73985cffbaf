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

int RecruitmentState(double desired_force_n, double max_unit_force_n, int units) {
  if (!(max_unit_force_n > 0.0)) return units;
  const double ratio = std::ceil(desired_force_n / max_unit_force_n);
  return static_cast<int>(std::clamp(ratio, 1.0, static_cast<double>(units)));
}

namespace {

/// E24 / E25 in state n (SEMU: E20 with N) with F_max = F_c(P_sys, eps) (E22) at
/// this strain given; p_guess_pa < 0: no warm start. The one implementation behind
/// every CommandBundle form.
BundleCommand CommandInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                             double max_unit_force_n, double p_guess_pa, int* iterations) {
  const BundleSpec& spec = bundle.spec;
  BundleCommand command;
  command.supply_pressure_pa = spec.supply_pressure_pa;
  if (!(desired_force_n > 0.0)) return command;  // vent every MU

  const double p_sys = spec.supply_pressure_pa;
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units : std::clamp(active_units, 1, spec.units);
  command.active_units = n;

  PressureSolution solution;
  switch (spec.scheme) {
    case RecruitmentScheme::kSemu:   // E20: N F_c(P) = F_des
    case RecruitmentScheme::kBatch:  // E24: n F_c(P) = F_des
      command.controlled_units = n;
      solution =
          SolvePressureBelowMaxForce(bundle.model, desired_force_n, strain, n, p_sys, max_unit_force_n, p_guess_pa);
      break;
    case RecruitmentScheme::kOrderly:  // E25: F_c(P) = F_des - (n-1) F_max
      command.controlled_units = 1;
      command.supply_units = n - 1;
      solution = SolvePressureBelowMaxForce(bundle.model, desired_force_n - (n - 1) * max_unit_force_n, strain, 1.0,
                                            p_sys, max_unit_force_n, p_guess_pa);
      break;
  }
  command.controlled_pressure_pa = solution.pressure_pa;
  command.reachable = solution.reachable;
  if (iterations != nullptr) *iterations = solution.iterations;
  return command;
}

int StateForDemand(const BundleModel& bundle, double desired_force_n, double max_unit_force_n) {
  const BundleSpec& spec = bundle.spec;
  return spec.scheme == RecruitmentScheme::kSemu ? spec.units
                                                 : RecruitmentState(desired_force_n, max_unit_force_n, spec.units);
}

double GuessFrom(const BundleCommand* previous, int n) {
  return previous != nullptr && previous->active_units == n ? previous->controlled_pressure_pa : -1.0;
}

}  // namespace

BundleCommand CommandBundle(const BundleModel& bundle, double desired_force_n, double strain,
                            PressureWarmStart& warm_start) {
  if (!(desired_force_n > 0.0)) {  // vent every MU
    warm_start.Record(0, false, 0.0);
    BundleCommand vented;
    vented.supply_pressure_pa = bundle.spec.supply_pressure_pa;
    return vented;
  }
  const double max_unit_force = bundle.MaxUnitForce(strain);  // E22, once per sample
  const int n = StateForDemand(bundle, desired_force_n, max_unit_force);
  int iterations = 0;
  const BundleCommand command =
      CommandInState(bundle, desired_force_n, strain, n, max_unit_force, warm_start.Guess(n), &iterations);
  warm_start.Record(n, iterations > 0, command.controlled_pressure_pa);
  return command;
}

BundleCommand CommandBundleInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                   double max_unit_force_n, PressureWarmStart& warm_start) {
  const BundleSpec& spec = bundle.spec;
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units : std::clamp(active_units, 1, spec.units);
  int iterations = 0;
  const BundleCommand command =
      CommandInState(bundle, desired_force_n, strain, n, max_unit_force_n, warm_start.Guess(n), &iterations);
  warm_start.Record(n, iterations > 0, command.controlled_pressure_pa);
  return command;
}

BundleCommand CommandBundle(const Actuator& model, const BundleSpec& spec, double desired_force_n, double strain,
                            const BundleCommand* previous) {
  if (!(desired_force_n > 0.0)) {  // vent every MU
    BundleCommand vented;
    vented.supply_pressure_pa = spec.supply_pressure_pa;
    return vented;
  }
  const BundleModel bundle(model, spec);
  const double max_unit_force = bundle.MaxUnitForce(strain);  // E22
  const int n = StateForDemand(bundle, desired_force_n, max_unit_force);
  return CommandInState(bundle, desired_force_n, strain, n, max_unit_force, GuessFrom(previous, n), nullptr);
}

BundleCommand CommandBundleInState(const Actuator& model, const BundleSpec& spec, double desired_force_n, double strain,
                                   int active_units, const BundleCommand* previous) {
  const BundleModel bundle(model, spec);
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units : std::clamp(active_units, 1, spec.units);
  return CommandInState(bundle, desired_force_n, strain, n, bundle.MaxUnitForce(strain), GuessFrom(previous, n),
                        nullptr);
}

TransitionCommands CommandsAtTransition(const Actuator& model, const BundleSpec& spec, double strain, int from_state) {
  if (spec.scheme == RecruitmentScheme::kSemu) throw std::invalid_argument("SEMU has no recruitment transitions");
  if (from_state < 1 || from_state >= spec.units) {
    throw std::invalid_argument("transition from state " + std::to_string(from_state) + " of a bundle of " +
                                std::to_string(spec.units) + " MUs");
  }
  const double p_sys = spec.supply_pressure_pa;
  const double max_unit_force = model.MaxForce(p_sys, strain);  // E22
  if (!(max_unit_force > 0.0)) throw std::invalid_argument("F_max <= 0: no recruitment transition");
  const int k = from_state;
  TransitionCommands t;
  t.from_state = k;
  t.to_state = k + 1;
  t.control_signal_n = k * max_unit_force;

  // Before: state k at F_des = k F_max, the controlled pressure reaches P_sys.
  t.before.active_units = k;
  t.before.supply_pressure_pa = p_sys;
  t.before.controlled_pressure_pa = p_sys;
  t.before.controlled_units = spec.scheme == RecruitmentScheme::kBatch ? k : 1;
  t.before.supply_units = spec.scheme == RecruitmentScheme::kBatch ? 0 : k - 1;

  if (spec.scheme == RecruitmentScheme::kBatch) {
    // After: (k+1) F_c(P) = k F_max, P > P_th (the force is positive), a continuous inverse.
    t.after = CommandBundleInState(model, spec, t.control_signal_n, strain, k + 1);
  } else {
    // After: F_c(P) = F_des - k F_max -> 0+, so P -> P_th(eps) of the controller model.
    t.after.active_units = k + 1;
    t.after.supply_pressure_pa = p_sys;
    t.after.supply_units = k;
    t.after.controlled_units = 1;
    t.after.controlled_pressure_pa = model.ThresholdPressure(strain, p_sys);
  }
  return t;
}

BundleForceTerms MakeBundleForceTerms(const Actuator& actuator, const BundleCommand& command) {
  return MakeBundleForceTerms(actuator, command, actuator.AtPressure(command.supply_pressure_pa));
}

BundleForceTerms MakeBundleForceTerms(const Actuator& actuator, const BundleCommand& command,
                                      const PressureTerms<double>& at_supply) {
  BundleForceTerms terms;
  terms.controlled_units = command.controlled_units;
  terms.supply_units = command.supply_units;
  if (command.controlled_units > 0) {
    terms.controlled = command.controlled_pressure_pa == at_supply.pressure_pa
                           ? at_supply
                           : actuator.AtPressure(command.controlled_pressure_pa);
  }
  if (command.supply_units > 0) terms.supply = at_supply;
  return terms;
}

}  // namespace famvr
