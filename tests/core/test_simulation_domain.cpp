// The simulation guards itself (issue 13): a state outside the physical domain
// (|theta| >= 90 deg, a strain outside the actuator's range, a non-finite value)
// stops the run with SimulationDomainError naming the time; the study's own
// lifts stay inside. And the one reading of c_SF for the uncorrected controller
// (docs/model.md section 7): kappa_eps = 1 / c_SF.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/controller_model.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

SimulationConfig Lift(double end_deg, double duration_s) {
  SimulationConfig config;
  config.truth = testing::LatexActuator();
  config.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
  config.trajectory.theta_start_rad = 0.0;
  config.trajectory.theta_end_rad = end_deg * kDegToRad;
  config.trajectory.duration_s = duration_s;
  config.trajectory.hold_before_s = 0.1;
  config.trajectory.hold_after_s = 0.2;
  return config;
}

TEST(SimulationDomain, TheStudysLiftStaysInside) {
  // Figure 10's 0 -> 42 deg lift stretches the - bundle to eps = -0.23 (inside the range).
  const SimulationResult r = Simulate(Lift(42.0, 2.0));
  EXPECT_GT(r.steps, 0);
  EXPECT_TRUE(std::isfinite(r.efficiency));
  EXPECT_LT(std::abs(r.final_state.theta_rad), 0.5 * std::numbers::pi);
}

TEST(SimulationDomain, AnArmThatFallsStopsAtNinetyDegreesNamingTheTime) {
  // 50 kg at the tip needs about 490 N m; 3 MUs at 600 kPa give about 56 N m: the arm falls.
  SimulationConfig config = Lift(10.0, 1.0);
  config.arm.M_ext_kg = 50.0;
  try {
    Simulate(config);
    FAIL() << "the arm fell through -90 deg without an error";
  } catch (const SimulationDomainError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(">= 90 deg"), std::string::npos) << message;
    EXPECT_NE(message.find("t = "), std::string::npos) << message;
    // Free fall with the actuators' torque: it takes a few tenths of a second, never 0.
    EXPECT_GT(e.t_s(), 0.1);
    EXPECT_LT(e.t_s(), 1.3);
  }
}

TEST(SimulationDomain, NonFiniteGainsStopTheRunInsteadOfNanResults) {
  SimulationConfig config = Lift(20.0, 1.0);
  config.gains.KI_N_per_rad_s = 1e308;  // what a file can no longer give, checked at the core
  EXPECT_THROW(Simulate(config), SimulationDomainError);
  config = Lift(20.0, 1.0);
  config.controller_model.s_F = 1e308;
  EXPECT_THROW(Simulate(config), SimulationDomainError);
}

TEST(SimulationDomain, AStrainOutsideTheActuatorsRangeStopsTheRun) {
  // A pulley of 0.3 m on a 0.16 m FAM and a tip mass the bundles cannot hold (about
  // 1960 N m of gravity against at most about 1070 N m of the stretched + bundle at
  // eps = -0.5): the arm falls, and at -15.3 deg the + bundle reaches eps = -0.5,
  // long before -90 deg.
  SimulationConfig config = Lift(5.0, 1.0);
  config.arm.r_pulley_m = 0.3;
  config.arm.M_ext_kg = 200.0;
  try {
    Simulate(config);
    FAIL() << "no error for bundle strains beyond the actuator's range";
  } catch (const SimulationDomainError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the actuator's strain range"), std::string::npos) << e.what();
  }
}

TEST(CsfReading, UncorrectedControllerScalesTheIdealFreeStrain) {
  // docs/model.md section 7: for the uncorrected controller c_SF multiplies eps_ideal,
  // kappa_eps = 1 / c_SF, kappa_F = 1 at every pressure.
  const Actuator truth = testing::LatexActuator();
  const double eps_ideal = truth.geometry().ideal_free_strain();
  for (double c_SF : {1.0, 1.1, 1.25}) {
    const Actuator model = BuildControllerModel(truth, SpecForScenario(ModelScenario::kUncorrected, c_SF));
    for (double p : {50e3, 300e3, 600e3}) {
      EXPECT_NEAR(model.KappaEps(p), 1.0 / c_SF, 1e-12) << "c_SF " << c_SF << ", P " << p;
      EXPECT_NEAR(model.FreeStrain(p), c_SF * eps_ideal, 1e-12);
      EXPECT_NEAR(model.KappaF(p), 1.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace famvr
