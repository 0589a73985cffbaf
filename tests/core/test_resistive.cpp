// Resistive forces of compressed MUs in a fixed-end bundle (docs/model.md section 17, X25-X29):
// the net force against an independent implementation (tests/data/resistive_reference.json,
// copied from the shared reference), its continuity and monotonicity, the recruitment X27 and
// the net pressure solves X28 (continuous output when modelled, a jump up of R_c(0, eps) when
// ignored), the bundle's free strain per state, virtual work and the closed-loop lifts.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/energetics.h"
#include "core/recruitment.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::kSupplyPressurePa;
using testing::LatexActuator;

constexpr double kDeg = std::numbers::pi / 180.0;

nlohmann::json ReferenceFile() {
  const std::string path = std::string(FAMVR_SOURCE_DIR) + "/tests/data/resistive_reference.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}
const nlohmann::json& Reference() {
  static const nlohmann::json reference = ReferenceFile();
  return reference;
}

ResistiveParameters ReferenceParameters() {
  const nlohmann::json& r = Reference().at("resistive");
  return {r.at("k0_N").get<double>(), r.at("k1_N_per_Pa").get<double>(), r.at("delta_c").get<double>(),
          r.at("kc_N").get<double>()};
}

/// MODEL.md section 17's EXAMPLE parameters (data/latex_fam_fixed_end.json).
ResistiveParameters ExampleParameters() { return {200.0, 2e-4, 0.04, 50.0}; }

Actuator FixedEnd(const ResistiveParameters& r) { return LatexActuator().WithResistance(r); }

TEST(NetForce, MatchesIndependentReferenceGrid) {
  const Actuator actuator = FixedEnd(ReferenceParameters());
  const nlohmann::json& grid = Reference().at("net_force");
  ASSERT_EQ(grid.size(), 25u);
  int compressed = 0;
  for (const nlohmann::json& row : grid) {
    const double p = row.at("pressure_Pa").get<double>(), eps = row.at("strain").get<double>();
    const double expected = row.at("force_N").get<double>();
    const double force = actuator.Force(p, eps);
    EXPECT_NEAR(force, expected, 1e-9 * std::max(1.0, std::abs(expected))) << "P=" << p << " eps=" << eps;
    // The closed-form Newton form gives the same force.
    double slope = 0.0;
    EXPECT_NEAR(actuator.ForceAndPressureDerivative(p, eps, &slope), expected,
                1e-9 * std::max(1.0, std::abs(expected)));
    compressed += expected < 0.0;
  }
  EXPECT_GE(compressed, 8);  // the grid exercises both branches of X26
}

TEST(NetForce, HandComputedExampleVentedAt015) {
  // R(0, 0.15) = k0 delta_c + k_c (0.15 - delta_c) = 200 * 0.04 + 50 * 0.11 = 13.5 N (MODEL.md section 17).
  EXPECT_NEAR(FixedEnd(ExampleParameters()).Force(0.0, 0.15), -13.5, 1e-12);
  // Stretched and vented: E15 at P = 0, no resistance.
  EXPECT_EQ(FixedEnd(ExampleParameters()).Force(0.0, -0.05), 0.0);
}

TEST(NetForce, WithoutBlockIsTheStudyModel) {
  const Actuator study = LatexActuator();
  const Actuator stripped = FixedEnd(ExampleParameters()).WithoutResistance();
  for (double p : {0.0, 1e5, 3e5, 6e5}) {
    for (double eps = -0.1; eps <= 0.4; eps += 0.01) {
      EXPECT_EQ(stripped.Force(p, eps), study.Force(p, eps));
      EXPECT_GE(study.Force(p, eps), 0.0);  // E26: never negative without a block
    }
  }
}

TEST(NetForce, ContinuousAtFreeStrainAndAtCollapse) {
  const Actuator actuator = FixedEnd(ExampleParameters());
  const double h = 1e-9;
  for (double p : {0.0, 5e4, 2e5, 4e5, 6e5}) {
    const double eps_f = p > 0.0 ? actuator.FreeStrain(p) : 0.0;
    // delta = 0: E15 -> 0 from the active side, -R -> 0 from the compressed side.
    EXPECT_NEAR(actuator.Force(p, eps_f - h), actuator.Force(p, eps_f + h), 1e-5) << p;
    // delta = delta_c: both linear pieces meet.
    const double at = eps_f + ExampleParameters().delta_c;
    EXPECT_NEAR(actuator.Force(p, at - h), actuator.Force(p, at + h), 1e-5) << p;
    // and the slopes differ there (k(P) before, k_c after): the kink is where X26 puts it.
    const double before = (actuator.Force(p, at - 1e-4) - actuator.Force(p, at - 2e-4)) / 1e-4;
    const double after = (actuator.Force(p, at + 2e-4) - actuator.Force(p, at + 1e-4)) / 1e-4;
    EXPECT_NEAR(-before, 200.0 + 2e-4 * p, 1e-6 * (200.0 + 2e-4 * p)) << p;
    EXPECT_NEAR(-after, 50.0, 1e-6) << p;
  }
}

TEST(NetForce, PressureDerivativeClosedFormEqualsAutodiff) {
  const Actuator actuator = FixedEnd(ExampleParameters());
  for (double p = 1e3; p <= 6e5; p += 37e3) {
    for (double eps = 0.0; eps <= 0.4; eps += 0.023) {
      double closed = 0.0, jet = 0.0;
      actuator.ForceAndPressureDerivative(p, eps, &closed);
      actuator.ForceWithPressureDerivative(p, eps, &jet);
      EXPECT_NEAR(closed, jet, 1e-9 * std::max(1e-6, std::abs(jet))) << p << " " << eps;
    }
  }
}

TEST(NetForce, MonotoneCheckFindsTheFlatFitBeyondTheFreeStrain) {
  // Past eps_fit(P_sys) and past collapse, dR/dP = k1 delta_c - k_c eps_fit'(P) > 0 where the fit
  // flattens near 600 kPa: the net force falls with P there, and the check reports it.
  const Actuator actuator = FixedEnd(ExampleParameters());
  const double eps_fit_sys = actuator.FreeStrain(kSupplyPressurePa);
  EXPECT_FALSE(NetForceMonotoneViolation(actuator, kSupplyPressurePa, -0.05, eps_fit_sys));
  const auto violation = NetForceMonotoneViolation(actuator, kSupplyPressurePa, -0.05, 0.34);
  ASSERT_TRUE(violation);
  EXPECT_GT(violation->strain, eps_fit_sys);
  EXPECT_LT(actuator.Force(violation->pressure_pa, violation->strain),
            actuator.Force(violation->pressure_pa - violation->step_pa, violation->strain));
  // A strongly growing k1 breaks it inside the working range too.
  const Actuator stiff = FixedEnd({200.0, 5e-2, 0.04, 50.0});
  EXPECT_TRUE(NetForceMonotoneViolation(stiff, kSupplyPressurePa, -0.05, eps_fit_sys));
  EXPECT_FALSE(NetForceMonotoneViolation(LatexActuator(), kSupplyPressurePa, -0.05, 0.34));
}

TEST(NetForce, IncreasingInPressureForExample) {
  // X28 relies on F(P, eps) increasing in P over [0, P_sys] (continuous through the free strain)
  // at the strains where a MU can pull, eps < eps_fit(P_sys) = 0.2555.
  const Actuator actuator = FixedEnd(ExampleParameters());
  const double eps_max = actuator.FreeStrain(kSupplyPressurePa);
  for (double eps = -0.05; eps < eps_max; eps += 0.005) {
    double previous = actuator.Force(0.0, eps);
    for (double p = 2e3; p <= kSupplyPressurePa; p += 2e3) {
      const double force = actuator.Force(p, eps);
      EXPECT_GE(force, previous - 1e-12) << "P=" << p << " eps=" << eps;
      previous = force;
    }
  }
}

BundleModel Model(const Actuator& truth, RecruitmentScheme scheme, bool modelled) {
  ControllerModelSpec spec;
  spec.model_resistance = modelled;
  return BundleModel(BuildControllerModel(truth, spec), BundleSpec{scheme, 3, kSupplyPressurePa});
}

double Output(const BundleUnits& truth, const BundleCommand& command, double strain) {
  return BundleForce(truth, command, strain);
}

TEST(Recruitment, ModelledResistanceGivesContinuousTransitions) {
  const Actuator truth = FixedEnd(ExampleParameters());
  const BundleUnits units(truth, 3);
  const double eps = 0.15;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleModel model = Model(truth, scheme, true);
    for (int k = 1; k < 3; ++k) {
      const TransitionCommands t = CommandsAtTransition(model, eps, k);
      const double before = Output(units, t.before, eps), after = Output(units, t.after, eps);
      // Corrected model = truth: the output equals the control signal on both sides (X27, X28).
      EXPECT_NEAR(before, t.control_signal_n, 1e-6) << SchemeName(scheme) << k;
      EXPECT_NEAR(after, t.control_signal_n, 1e-6) << SchemeName(scheme) << k;
      // C_k = k F_max - (3 - k) R(0, eps)
      EXPECT_NEAR(t.control_signal_n, k * truth.Force(kSupplyPressurePa, eps) - (3 - k) * 13.5, 1e-9);
      if (scheme == RecruitmentScheme::kOrderly) {
        EXPECT_EQ(t.after.controlled_pressure_pa, 0.0);
      }
    }
    // Just above and below the signal, CommandBundle itself gives the same outputs.
    const double c1 = model.NetCapacityOfFirst(1, model.Capacities(eps));
    EXPECT_NEAR(Output(units, CommandBundle(model, c1 * (1 - 1e-9), eps), eps),
                Output(units, CommandBundle(model, c1 * (1 + 1e-9), eps), eps), 1e-5);
  }
}

TEST(Recruitment, IgnoredResistanceJumpsUpByVentedResistance) {
  const Actuator truth = FixedEnd(ExampleParameters());
  const BundleUnits units(truth, 3);
  const double eps = 0.15;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleModel model = Model(truth, scheme, false);
    EXPECT_FALSE(model.resistive);
    for (int k = 1; k < 3; ++k) {
      const TransitionCommands t = CommandsAtTransition(model, eps, k);
      const double jump = Output(units, t.after, eps) - Output(units, t.before, eps);
      EXPECT_NEAR(jump, 13.5, 1e-6) << SchemeName(scheme) << " " << k;  // R_c(0, 0.15) of the example
    }
  }
}

TEST(Recruitment, NetSolveSaturatesAtBothEnds) {
  const Actuator truth = FixedEnd(ExampleParameters());
  const BundleModel model = Model(truth, RecruitmentScheme::kBatch, true);
  const double eps = 0.2;
  // A tiny demand with two MUs vented: the one active MU is asked for F_des + 2 R(0), solved on the net force.
  const BundleCommand small = CommandBundle(model, 1.0, eps);
  EXPECT_EQ(small.active_units, 1);
  EXPECT_NEAR(Output(BundleUnits(truth, 3), small, eps), 1.0, 1e-7);
  // More than the full bundle: P_sys, unreachable.
  const BundleCommand big = CommandBundle(model, 1e4, eps);
  EXPECT_EQ(big.active_units, 3);
  EXPECT_EQ(big.controlled_pressure_pa, kSupplyPressurePa);
  EXPECT_FALSE(big.reachable);
  // Orderly in state 2 asked for the transition signal: MU 2 at P = 0 (saturated low).
  const BundleModel orderly = Model(truth, RecruitmentScheme::kOrderly, true);
  const double c1 = orderly.NetCapacityOfFirst(1, orderly.Capacities(eps));
  const BundleCommand low = CommandBundleInState(orderly, c1 - 1.0, eps, 2);
  EXPECT_EQ(low.controlled_pressure_pa, 0.0);
}

/// The strain where C_n(eps) = 0 (bisection on [0, eps_fit(P_sys)]).
double FreeStrainOfState(const BundleModel& model, int n) {
  double lo = 0.0, hi = model.UnitModel(0).FreeStrain(kSupplyPressurePa);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (model.NetCapacityOfFirst(n, model.Capacities(mid)) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Recruitment, BundleFreeStrainFallsWithFewerActiveUnits) {
  const Actuator truth = FixedEnd(ExampleParameters());
  const BundleModel model = Model(truth, RecruitmentScheme::kBatch, true);
  const double eps3 = FreeStrainOfState(model, 3), eps2 = FreeStrainOfState(model, 2),
               eps1 = FreeStrainOfState(model, 1);
  EXPECT_NEAR(eps3, truth.FreeStrain(kSupplyPressurePa), 1e-12);  // no vented MU: the MU's own
  EXPECT_LT(eps2, eps3);
  EXPECT_LT(eps1, eps2);
  // State 1 at its free strain: one MU at P_sys balances two vented MUs' resistance.
  EXPECT_NEAR(truth.Force(kSupplyPressurePa, eps1), -2.0 * truth.Force(0.0, eps1), 1e-8);
}

TEST(VirtualWork, ResistanceDoesWorkOnTheBundleNotOnTheFluid) {
  // One MU at P_sys and two vented, the bundle contracting from 0 to 0.25 (< eps_fit(P_sys)):
  // E_in (E6) is the same with and without the block; the mechanical work l0 integral F d eps
  // falls by the work of the two vented MUs' resistance, l0 * 2 * integral_0^0.25 R(0, eps) d eps.
  const Actuator with = FixedEnd(ExampleParameters());
  const Actuator without = LatexActuator();
  BundleCommand command;
  command.active_units = 1;
  command.controlled_units = 1;
  command.controlled_pressure_pa = kSupplyPressurePa;
  command.supply_pressure_pa = kSupplyPressurePa;
  const BundleUnits units_with(with, 3), units_without(without, 3);
  const BundleTruth truth_with(units_with, kSupplyPressurePa), truth_without(units_without, kSupplyPressurePa);
  BundleForceTerms terms_with, terms_without;
  SetBundleForceTerms(truth_with, command, terms_with);
  SetBundleForceTerms(truth_without, command, terms_without);
  const BundleVolumes volumes_with(units_with), volumes_without(units_without);
  const double l0 = with.geometry().l0_m;
  const int steps = 30000;
  const double d = 0.25 / steps;
  double work_with = 0.0, work_without = 0.0, e_in_with = 0.0, e_in_without = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double eps = (i + 0.5) * d;  // midpoint rule
    work_with += BundleForce(units_with, terms_with, eps) * l0 * d;
    work_without += BundleForce(units_without, terms_without, eps) * l0 * d;
    e_in_with += BundleSupplyPowerW(volumes_with, kSupplyPressurePa, terms_with, eps, 1.0) * d;
    e_in_without += BundleSupplyPowerW(volumes_without, kSupplyPressurePa, terms_without, eps, 1.0) * d;
  }
  EXPECT_EQ(e_in_with, e_in_without);
  // integral_0^0.25 R(0, e) de = k0 dc^2 / 2 + (k0 dc) (0.25 - dc) + kc (0.25 - dc)^2 / 2
  const double dc = 0.04, rest = 0.25 - dc;
  const double resistance_work = 200.0 * dc * dc / 2 + 200.0 * dc * rest + 50.0 * rest * rest / 2;
  EXPECT_NEAR(work_without - work_with, l0 * 2.0 * resistance_work, 1e-6);
  EXPECT_LT(work_with, work_without);
}

SimulationConfig LiftConfig(RecruitmentScheme scheme, const Actuator& truth, bool modelled, double start_deg,
                            double end_deg, double duration_s) {
  SimulationConfig config;
  config.truth = truth;
  config.scheme = scheme;
  config.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.0);
  config.controller_model.model_resistance = modelled;
  config.trajectory = LiftTrajectory{start_deg * kDeg, end_deg * kDeg, duration_s, 0.5, 2.0};
  return config;
}

TEST(ClosedLoop, ReferenceLiftsWithResistance) {
  // The independent implementation's lifts 5 -> 38 deg in 8 s (corrected, c_SF 1, the reference's
  // parameters): efficiency, E_in, W_out and IAE within 1e-3 relative, the + bundle's switch count
  // and first transitions on the same sample.
  const Actuator truth = FixedEnd(ReferenceParameters());
  for (const nlohmann::json& lift : Reference().at("lifts")) {
    const auto scheme = ParseScheme(lift.at("scheme").get<std::string>());
    ASSERT_TRUE(scheme);
    const bool modelled = lift.at("resistance").get<std::string>() == "modelled";
    SimulationConfig config = LiftConfig(*scheme, truth, modelled, lift.at("theta_start_deg").get<double>(),
                                         lift.at("theta_end_deg").get<double>(), lift.at("duration_s").get<double>());
    config.trajectory.hold_before_s = lift.at("hold_before_s").get<double>();
    config.trajectory.hold_after_s = lift.at("hold_after_s").get<double>();
    const SimulationResult r = Simulate(config);
    const std::string name = lift.at("scheme").get<std::string>() + "/" + lift.at("resistance").get<std::string>();
    for (const auto& [key, value] : {std::pair{"efficiency", r.efficiency},
                                     {"E_in_J", r.E_in_J},
                                     {"W_out_J", r.W_out_J},
                                     {"IAE_rad_s", r.IAE_rad_s}}) {
      const double expected = lift.at(key).get<double>();
      EXPECT_NEAR(value, expected, 1e-3 * std::abs(expected)) << name << " " << key;
    }
    EXPECT_EQ(r.switches_plus, lift.at("switches_plus").get<int>()) << name;
    const nlohmann::json& first = lift.at("first_transitions");
    for (std::size_t i = 0; i < first.size(); ++i) {
      // Transitions in order of time; the first ones of the + bundle.
      int seen = 0;
      for (const Transition& t : r.transitions) {
        if (t.bundle != BundleSide::kPlus) continue;
        if (seen++ != static_cast<int>(i)) continue;
        EXPECT_NEAR(t.t_s, first[i][0].get<double>(), 1e-9) << name << " #" << i;
        EXPECT_EQ(t.to, first[i][1].get<int>()) << name << " #" << i;
        break;
      }
    }
    EXPECT_GT(r.max_bulge_mm, 0.0) << name;
  }
}

TEST(ClosedLoop, Figure10LiftModelledMakesTwoSwitchesIgnoredChatters) {
  // MODEL.md section 17 / issue 30 acceptance: 0 -> 42 deg in 20 s, corrected, c_SF 1, fixed end.
  const Actuator truth = FixedEnd(ExampleParameters());
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const SimulationResult study = Simulate(LiftConfig(scheme, LatexActuator(), true, 0.0, 42.0, 20.0));
    const SimulationResult modelled = Simulate(LiftConfig(scheme, truth, true, 0.0, 42.0, 20.0));
    const SimulationResult ignored = Simulate(LiftConfig(scheme, truth, false, 0.0, 42.0, 20.0));
    EXPECT_EQ(study.switches_plus, 2) << SchemeName(scheme);
    EXPECT_EQ(modelled.switches_plus, study.switches_plus) << SchemeName(scheme);
    EXPECT_FALSE(modelled.chatter) << SchemeName(scheme);
    EXPECT_TRUE(ignored.chatter) << SchemeName(scheme);
    EXPECT_EQ(study.max_bulge_mm, 0.0);
    // The - bundle is stretched (no bulge); the + bundle's vented MUs are compressed by r theta / l0.
    EXPECT_GT(modelled.max_bulge_mm, 0.0);
  }
}

}  // namespace
}  // namespace famvr
