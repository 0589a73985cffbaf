#include "core/pressure_inversion.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/root_finding.h"

namespace famvr {

namespace {
// A warm-started pressure solve (the previous samples' extrapolation) usually starts within 1e-5
// of the root: a Newton step of at most 1e-6 |P| leaves an error near 1e-12 |P|, far inside the
// 1e-10 tolerance, without a second evaluation of F and dF/dP (issue 12).
constexpr double kPressureNewtonAccept = 1e-6;

/// The options of both pressure solves: P to 1e-10 relative or |residual| <= `residual_tolerance_n`,
/// and the early stop after a small Newton step.
RootOptions PressureRootOptions(double residual_tolerance_n) {
  RootOptions options;
  options.x_relative_tolerance = 1e-10;
  options.f_absolute_tolerance = residual_tolerance_n;
  options.newton_step_accept_relative = kPressureNewtonAccept;
  return options;
}

/// X28: the P in [0, P_sys] with `units` F(P, eps) = force_n on the net force X25 (continuous,
/// from units F(0, eps) = -units R(0, eps) to units F(P_sys, eps)), saturated at both ends:
/// P = 0 when even the vented MUs give the force (or more), P = P_sys (reachable = false)
/// when P_sys does not reach it. `net_force` returns (force, dF/dP) of the sum at P.
template <typename NetForce>
PressureSolution SolveNetPressure(const NetForce& net_force, double force_n, double p_sys_pa, double max_force_n,
                                  double residual_scale_n, double p_guess_pa) {
  PressureSolution solution;
  double slope = 0.0;
  const double min_force_n = net_force(0.0, &slope);
  if (!(force_n > min_force_n)) return solution;  // saturated low: P = 0
  if (!(max_force_n > force_n)) {
    solution.pressure_pa = p_sys_pa;
    solution.reachable = max_force_n == force_n;
    return solution;
  }
  if (!(p_guess_pa > 0.0 && p_guess_pa < p_sys_pa)) {
    p_guess_pa = p_sys_pa * (force_n - min_force_n) / (max_force_n - min_force_n);  // roughly linear in P
  }
  const RootOptions options = PressureRootOptions(1e-13 * std::max(residual_scale_n, 1e-300));
  const RootResult root = SafeguardedNewton([&](double p, double* dfdp) { return net_force(p, dfdp) - force_n; }, 0.0,
                                            p_sys_pa, p_guess_pa, options);
  solution.pressure_pa = root.x;
  solution.iterations = root.iterations;
  return solution;
}
}  // namespace

PressureSolution SolvePressureForForce(const Actuator& actuator, double force_n, double strain, double units,
                                       double p_sys_pa, double p_guess_pa) {
  if (!std::isfinite(force_n) || !std::isfinite(strain) || !(units > 0.0)) {
    PressureSolution solution;
    solution.reachable = false;
    return solution;
  }
  if (force_n <= 0.0 && !actuator.resistive()) return PressureSolution{};
  return SolvePressureBelowMaxForce(actuator, force_n, strain, units, p_sys_pa, actuator.Force(p_sys_pa, strain),
                                    p_guess_pa);
}

PressureSolution SolvePressureBelowMaxForce(const Actuator& actuator, double force_n, double strain, double units,
                                            double p_sys_pa, double unit_max_force_n, double p_guess_pa) {
  PressureSolution solution;
  if (!std::isfinite(force_n) || !std::isfinite(strain) || !(units > 0.0)) {
    solution.reachable = false;
    return solution;
  }
  if (actuator.resistive()) {  // X28: the net force over [0, P_sys]
    const double target = force_n / units;
    return SolveNetPressure(
        [&](double p, double* dfdp) { return actuator.ForceAndPressureDerivative(p, strain, dfdp); }, target, p_sys_pa,
        unit_max_force_n, std::max(std::abs(target), std::abs(unit_max_force_n)), p_guess_pa);
  }
  if (force_n <= 0.0) return solution;
  const double max_force = units * unit_max_force_n;
  if (!(max_force > force_n)) {
    solution.pressure_pa = p_sys_pa;
    solution.reachable = max_force == force_n;
    return solution;
  }
  // g(P) = units F(P, eps) - F is -F < 0 on the buckled range [0, P_th] and
  // increases above it, so its one root is the smallest P giving the force.
  const double target = force_n / units;
  if (!(p_guess_pa > 0.0 && p_guess_pa < p_sys_pa)) {
    p_guess_pa = p_sys_pa * (force_n / max_force);  // force roughly linear in P
  }
  const RootOptions options = PressureRootOptions(1e-13 * target);
  const RootResult root = SafeguardedNewton(
      [&](double p, double* dfdp) { return actuator.ForceAndPressureDerivative(p, strain, dfdp) - target; }, 0.0,
      p_sys_pa, p_guess_pa, options);
  solution.pressure_pa = root.x;
  solution.iterations = root.iterations;
  return solution;
}

PressureSolution SolvePressureForForceSum(const BundleUnits& units, int active_units, double force_n, double strain,
                                          double p_sys_pa, const UnitCapacities& capacities, double p_guess_pa) {
  if (active_units <= units.group(0).count) {  // one group: n identical MUs
    return SolvePressureBelowMaxForce(units.group(0).actuator, force_n, strain, active_units, p_sys_pa,
                                      capacities.max_unit_force_n[0], p_guess_pa);
  }
  PressureSolution solution;
  if (!std::isfinite(force_n) || !std::isfinite(strain) || active_units < 1) {
    solution.reachable = false;
    return solution;
  }
  bool resistive = false;
  for (int g = 0; g < units.group_count(); ++g) resistive = resistive || units.group(g).actuator.resistive();
  if (!resistive && force_n <= 0.0) return solution;
  // MUs per group among the first n, and their force at P_sys.
  std::array<double, kMaxUnitsPerBundle> count{};
  int groups = 0;
  double max_force_n = 0.0;
  for (; groups < units.group_count() && units.GroupStart(groups) < active_units; ++groups) {
    count[groups] =
        std::min(units.GroupStart(groups) + units.group(groups).count, active_units) - units.GroupStart(groups);
    max_force_n += count[groups] * capacities.max_unit_force_n[groups];
  }
  const auto sum_force = [&](double p, double* dfdp) {
    double force = 0.0, slope = 0.0;
    for (int g = 0; g < groups; ++g) {
      double dg = 0.0;
      force += count[g] * units.group(g).actuator.ForceAndPressureDerivative(p, strain, &dg);
      slope += count[g] * dg;
    }
    *dfdp = slope;
    return force;
  };
  if (resistive) {  // X28 on the net forces over [0, P_sys]
    const double scale = std::max(std::abs(force_n), std::abs(max_force_n)) / active_units;
    return SolveNetPressure(sum_force, force_n, p_sys_pa, max_force_n, scale, p_guess_pa);
  }
  if (!(max_force_n > force_n)) {
    solution.pressure_pa = p_sys_pa;
    solution.reachable = max_force_n == force_n;
    return solution;
  }
  if (!(p_guess_pa > 0.0 && p_guess_pa < p_sys_pa)) p_guess_pa = p_sys_pa * (force_n / max_force_n);
  const RootOptions options = PressureRootOptions(1e-13 * force_n / active_units);
  const RootResult root = SafeguardedNewton([&](double p, double* dfdp) { return sum_force(p, dfdp) - force_n; }, 0.0,
                                            p_sys_pa, p_guess_pa, options);
  solution.pressure_pa = root.x;
  solution.iterations = root.iterations;
  return solution;
}

}  // namespace famvr
