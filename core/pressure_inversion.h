#pragma once
// Inversion of the force model for a pressure (docs/model.md section 6, used by E20,
// E24 and E25).

#include "core/actuator.h"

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
/// Solved to 1e-10 relative in P by safeguarded Newton (core/root_finding.h).
PressureSolution SolvePressureForForce(const Actuator& actuator, double force_n, double strain, double units,
                                       double p_sys_pa, double p_guess_pa = -1.0);

}  // namespace famvr
