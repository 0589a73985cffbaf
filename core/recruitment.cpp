#include "core/recruitment.h"

#include <algorithm>
#include <cmath>

#include "core/pressure_inversion.h"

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

BundleCommand CommandBundle(const Actuator& model, const BundleSpec& spec, double desired_force_n, double strain,
                            const BundleCommand* previous) {
  BundleCommand command;
  command.supply_pressure_pa = spec.supply_pressure_pa;
  if (!(desired_force_n > 0.0)) return command;  // vent every MU

  const double p_sys = spec.supply_pressure_pa;
  const double max_unit_force = model.MaxForce(p_sys, strain);  // E22
  const int n = spec.scheme == RecruitmentScheme::kSemu ? spec.units
                                                        : RecruitmentState(desired_force_n, max_unit_force, spec.units);
  const double guess =
      previous != nullptr && previous->active_units == n ? previous->controlled_pressure_pa : -1.0;
  command.active_units = n;

  PressureSolution solution;
  switch (spec.scheme) {
    case RecruitmentScheme::kSemu:  // E20: N F_c(P) = F_des
    case RecruitmentScheme::kBatch:  // E24: n F_c(P) = F_des
      command.controlled_units = n;
      solution = SolvePressureForForce(model, desired_force_n, strain, n, p_sys, guess);
      break;
    case RecruitmentScheme::kOrderly:  // E25: F_c(P) = F_des - (n-1) F_max
      command.controlled_units = 1;
      command.supply_units = n - 1;
      solution = SolvePressureForForce(model, desired_force_n - (n - 1) * max_unit_force, strain, 1.0, p_sys, guess);
      break;
  }
  command.controlled_pressure_pa = solution.pressure_pa;
  command.reachable = solution.reachable;
  return command;
}

BundleForceTerms MakeBundleForceTerms(const Actuator& actuator, const BundleCommand& command) {
  BundleForceTerms terms;
  terms.controlled_units = command.controlled_units;
  terms.supply_units = command.supply_units;
  if (command.controlled_units > 0) terms.controlled = actuator.AtPressure(command.controlled_pressure_pa);
  if (command.supply_units > 0) terms.supply = actuator.AtPressure(command.supply_pressure_pa);
  return terms;
}

}  // namespace famvr
