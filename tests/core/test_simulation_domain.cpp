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
  // 50 kg at the tip needs about 490 N m; 3 MUs at 600 kPa on a 1 cm pulley give about 11 N m:
  // the arm falls. (On the 5 cm pulley the + bundle would reach the braid's limit at -25 deg
  // first, the test below.)
  SimulationConfig config = Lift(10.0, 1.0);
  config.arm.M_ext_kg = 50.0;
  config.arm.r_pulley_m = 0.01;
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

TEST(SimulationDomain, TheFluidPathHasTheSameGuard) {
  // Issue 29: air with a first-order valve of tau = 10 s cannot fill the + bundle within the
  // lift; the arm falls (it spun to 1320 deg and reported an efficiency when the fluid path
  // skipped the guard). Held 1 s before a 0.5 s lift: the arm falls through -90 deg.
  for (const FluidModel fluid : {FluidModel::kAir, FluidModel::kIncompressible}) {
    SimulationConfig config = Lift(30.0, 0.5);
    config.trajectory.hold_before_s = 1.0;
    config.trajectory.hold_after_s = 5.0;
    config.arm.r_pulley_m = 0.01;  // the bundles' strains stay inside the braid down to -90 deg
    config.fluid_valve.fluid = fluid;
    config.fluid_valve.valve = ValveModel::kFirstOrder;
    config.fluid_valve.tau_s = 10.0;
    try {
      Simulate(config);
      FAIL() << FluidName(fluid) << ": the arm fell through -90 deg on the fluid path without an error";
    } catch (const SimulationDomainError& e) {
      EXPECT_NE(std::string(e.what()).find(">= 90 deg"), std::string::npos) << e.what();
      EXPECT_GT(e.t_s(), 0.1);  // free fall from 0 deg takes a few tenths of a second
      EXPECT_LT(e.t_s(), 1.5) << FluidName(fluid);
    }
  }
}

TEST(SimulationDomain, AnEmptyPullingBundleHoldsNothingOnTheFluidPath) {
  // A lift from -35 deg: the + bundle holds the arm against gravity at eps = r theta / l0 =
  // -0.19, past the empty strain eps_e = -0.1389 (docs/model.md section 4). The study's model
  // continues E7, E8 and E15 there (the study's own lowerings pull the - bundle that far); in the
  // air and valve models an empty MU pulls nothing, so the arm falls through -90 deg.
  SimulationConfig study = Lift(0.0, 1.0);
  study.trajectory.theta_start_rad = -35.0 * kDegToRad;
  EXPECT_NO_THROW(Simulate(study));
  for (const FluidModel fluid : {FluidModel::kIncompressible, FluidModel::kAir}) {
    SimulationConfig config = study;
    config.fluid_valve.fluid = fluid;
    config.fluid_valve.valve = ValveModel::kFirstOrder;
    try {
      Simulate(config);
      FAIL() << "a pulling bundle stretched past its braid's limit ran";
    } catch (const SimulationDomainError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(">= 90 deg"), std::string::npos) << message;
    }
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
  // long before -90 deg; the pulling + bundle passes the braid's limit eps_e even earlier, at
  // -4.3 deg (docs/model.md section 4): either strain check stops the run.
  SimulationConfig config = Lift(5.0, 1.0);
  config.arm.r_pulley_m = 0.3;
  config.arm.M_ext_kg = 200.0;
  try {
    Simulate(config);
    FAIL() << "no error for bundle strains beyond the actuator's range";
  } catch (const SimulationDomainError& e) {
    const std::string message = e.what();
    EXPECT_TRUE(message.find("outside the actuator's strain range") != std::string::npos ||
                message.find("beyond the stretched braid's limit") != std::string::npos)
        << message;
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
