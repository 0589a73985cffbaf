#include "core/pressure_inversion.h"

#include <cmath>

#include "core/root_finding.h"

namespace famvr {

PressureSolution SolvePressureForForce(const Actuator& actuator, double force_n, double strain, double units,
                                       double p_sys_pa, double p_guess_pa) {
  if (!std::isfinite(force_n) || !std::isfinite(strain) || !(units > 0.0)) {
    PressureSolution solution;
    solution.reachable = false;
    return solution;
  }
  if (force_n <= 0.0) return PressureSolution{};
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
  RootOptions options;
  options.x_relative_tolerance = 1e-10;
  options.f_absolute_tolerance = 1e-13 * target;
  const RootResult root = SafeguardedNewton(
      [&](double p, double* dfdp) { return actuator.ForceAndPressureDerivative(p, strain, dfdp) - target; }, 0.0,
      p_sys_pa, p_guess_pa, options);
  solution.pressure_pa = root.x;
  solution.iterations = root.iterations;
  return solution;
}

}  // namespace famvr
