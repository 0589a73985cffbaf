#pragma once
// Inversion of the force model for a pressure (docs/model.md section 6, used by E20,
// E24 and E25).

#include "core/actuator.h"
#include "core/bundle_units.h"

namespace famvr {

struct PressureSolution {
  double pressure_pa = 0.0;  ///< commanded pressure, in [0, P_sys]
  bool reachable = true;     ///< false when even P_sys cannot give the force
  int iterations = 0;        ///< root-finder iterations (0: closed-form answer)
};

/// The smallest P in [P_th(eps), P_sys] with units * F(P, eps) = force_n, for the
/// model `actuator` (E26 included). Returns P = 0 for force_n <= 0 and P = P_sys
/// (reachable = false) when units * F(P_sys, eps) < force_n, including a FAM
/// buckled at every pressure; a non-finite request gives P = 0, unreachable.
/// p_guess_pa (e.g. the previous sample's pressure) warm-starts the solve.
/// Solved to 1e-10 relative in P by safeguarded Newton (core/root_finding.h) with
/// the closed-form dF/dP (Actuator::ForceAndPressureDerivative).
PressureSolution SolvePressureForForce(const Actuator& actuator, double force_n, double strain, double units,
                                       double p_sys_pa, double p_guess_pa = -1.0);

/// The same with F(P_sys, eps) of one unit given: the caller's F_max of E22 at this
/// strain, so it is not evaluated twice (the recruitment step has it already).
PressureSolution SolvePressureBelowMaxForce(const Actuator& actuator, double force_n, double strain, double units,
                                            double p_sys_pa, double unit_max_force_n, double p_guess_pa = -1.0);

/// X21, X23: the smallest P in [0, P_sys] with sum_{i<=n} F_i(P, eps) = force_n over the first
/// n = active_units MUs of `units` (each group with its own model, E26 included), given
/// each group's F_g(P_sys, eps) in `capacities`. The sum is -F below the lowest threshold and
/// non-decreasing above it, so its one root is the smallest P giving the force; P = P_sys
/// (reachable = false) when sum_{i<=n} F_i(P_sys, eps) < force_n. When the n MUs are of one group (N
/// identical MUs) this is SolvePressureBelowMaxForce(actuator, force_n, strain, n, ...)
/// exactly; otherwise safeguarded Newton on the sum to 1e-10 relative in P.
PressureSolution SolvePressureForForceSum(const BundleUnits& units, int active_units, double force_n, double strain,
                                          double p_sys_pa, const UnitCapacities& capacities, double p_guess_pa = -1.0);

/// Warm start of a bundle's pressure solve from its previous samples in the same
/// recruitment state n: the pressure varies smoothly from sample to sample, so the
/// linear extrapolation 2 P_{k-1} - P_{k-2} of the last two solved pressures starts
/// Newton about as close as one Newton step from P_{k-1} would (one evaluation
/// fewer); with one solved pressure, that pressure; otherwise no guess (-1).
/// A sample that was not solved (vented, saturated at P_sys, another n) restarts it.
class PressureWarmStart {
 public:
  /// Starting pressure for a solve in state n, or -1 (SolvePressureForForce's default guess).
  double Guess(int state) const {
    if (state != state_ || count_ == 0) return -1.0;
    return count_ == 1 ? last_pa_ : 2.0 * last_pa_ - before_pa_;
  }
  /// The outcome of this sample's command: state n and, when Newton solved it, the pressure.
  void Record(int state, bool solved, double pressure_pa) {
    if (!solved || state != state_) {
      state_ = state;
      count_ = 0;
    }
    if (!solved) return;
    before_pa_ = last_pa_;
    last_pa_ = pressure_pa;
    if (count_ < 2) ++count_;
  }

 private:
  int state_ = -1;
  int count_ = 0;  // solved pressures held (0, 1 or 2)
  double last_pa_ = 0.0;
  double before_pa_ = 0.0;
};

}  // namespace famvr
