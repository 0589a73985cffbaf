#pragma once
// The closed-loop lift the fluid and valve suites share (docs/model.md section 13).

#include <numbers>

#include "core/fluid_valve.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr::testing {

/// A lift across the first recruitment transition and back down (so MUs are
/// filled, switched and vented): -10 -> 40 deg in 2 s, held, corrected controller.
inline SimulationConfig FluidLiftConfig(RecruitmentScheme scheme, FluidModel fluid, ValveModel valve) {
  constexpr double kDegree = std::numbers::pi / 180.0;
  SimulationConfig c;
  c.truth = LatexActuator();
  c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
  c.scheme = scheme;
  c.trajectory = LiftTrajectory{-10.0 * kDegree, 40.0 * kDegree, 2.0, 0.3, 0.7};
  c.fluid_valve.fluid = fluid;
  c.fluid_valve.valve = valve;
  return c;
}

}  // namespace famvr::testing
