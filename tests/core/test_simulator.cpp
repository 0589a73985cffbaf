// Closed-loop simulation (docs/model.md sections 5, 6, 7, 10): trajectory, PID,
// arm dynamics, energetics, switching statistics and the acceptance items of
// issue 4 (energy balance, convergence, SEMU identity, chatter, efficiency).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/energetics.h"
#include "core/pid_controller.h"
#include "core/simulator.h"
#include "core/static_hold.h"
#include "core/switching_stats.h"
#include "core/trajectory.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

SimulationConfig Fig10Config(RecruitmentScheme scheme, ModelScenario scenario, double c_SF) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.controller_model = SpecForScenario(scenario, c_SF);
  c.scheme = scheme;
  c.trajectory = LiftTrajectory{0.0, 42.0 * kDeg, 20.0};  // docs/model.md section 10, Figure 10
  return c;
}

// ---------------------------------------------------------------- trajectory

TEST(LiftTrajectory, HoldsCubicAndEnds) {
  const LiftTrajectory t{0.1, 0.5, 4.0, 0.5, 2.0};
  EXPECT_DOUBLE_EQ(t.total_time_s(), 6.5);
  EXPECT_DOUBLE_EQ(t.AngleRad(0.0), 0.1);
  EXPECT_DOUBLE_EQ(t.AngleRad(0.5), 0.1);
  EXPECT_DOUBLE_EQ(t.AngleRad(2.5), 0.3);  // s = 1/2: 3/4 - 1/4 = 1/2 of the way
  EXPECT_DOUBLE_EQ(t.AngleRad(4.5), 0.5);
  EXPECT_DOUBLE_EQ(t.AngleRad(6.5), 0.5);
  // s = 1/4: 3/16 - 2/64 = 5/32.
  EXPECT_NEAR(t.AngleRad(1.5), 0.1 + 0.4 * 5.0 / 32.0, 1e-15);
  // Rate: the analytic derivative matches a central difference; zero at the ends.
  for (double time : {0.7, 1.3, 2.5, 3.9, 4.4}) {
    const double h = 1e-6;
    EXPECT_NEAR(t.RateRadPerS(time), (t.AngleRad(time + h) - t.AngleRad(time - h)) / (2 * h), 1e-8);
  }
  EXPECT_EQ(t.RateRadPerS(0.5), 0.0);
  EXPECT_EQ(t.RateRadPerS(4.5), 0.0);
}

// ---------------------------------------------------------------- controller

TEST(PidController, MatchesE17ByHand) {
  const PidGains gains{1090.0, 648.0, 47.0};
  const double Ts = 1e-3;
  PidController pid(gains, Ts);
  const std::vector<double> errors{0.01, 0.02, -0.005, 0.0};
  double sum = 0.0;
  for (size_t k = 0; k < errors.size(); ++k) {
    sum += errors[k] * Ts;
    const double derivative = k == 0 ? 0.0 : (errors[k] - errors[k - 1]) / Ts;  // 0 at k = 0
    const double expected = 1090.0 * errors[k] + 648.0 * sum + 47.0 * derivative;
    EXPECT_NEAR(pid.Update(errors[k]), expected, 1e-9) << "k = " << k;
  }
  pid.Reset();
  EXPECT_NEAR(pid.Update(0.01), 1090.0 * 0.01 + 648.0 * 0.01 * Ts, 1e-12);
}

TEST(PidController, GravityCompensationHoldsTheArmStill) {
  // E18 against E3: U_g r balances tau_ext at any angle.
  const ArmParameters arm;
  const ArmPlant plant(arm, 0.16);
  for (double theta : {-0.6, 0.0, 0.3, 0.7}) {
    const double Ug = GravityCompensationForce(arm, theta);
    EXPECT_NEAR(plant.AngularAcceleration(theta, 0.0, plant.ActuatorTorque(Ug, 0.0)), 0.0, 1e-12);
  }
  // Table 3: (0.5 * 9.81 / 2 + 0.25 * 9.81) * 1 / 0.05 = 98.1 N at theta = 0.
  EXPECT_NEAR(GravityCompensationForce(arm, 0.0), 98.1, 1e-12);
  const BundleDemand d = SplitBundleForce(42.0, plant.Strains(0.2));
  EXPECT_EQ(d.force_plus_n, 42.0);
  EXPECT_EQ(d.force_minus_n, -42.0);
  EXPECT_NEAR(d.strains.plus, 0.05 * 0.2 / 0.16, 1e-15);  // E4
  EXPECT_NEAR(d.strains.minus, -0.05 * 0.2 / 0.16, 1e-15);
}

// ---------------------------------------------------------------- plant and energetics

TEST(ArmPlant, Table3InertiaAndEnergyRate) {
  const ArmParameters arm;
  const ArmPlant plant(arm, 0.16);
  EXPECT_NEAR(plant.inertia_kg_m2(), 0.5 / 3.0 + 0.25 + 0.5 * 0.01 * 0.0025, 1e-15);
  EXPECT_NEAR(plant.rotational_damping_N_m_s(), 5.0 * 0.0025, 1e-15);
  // dE_mech/dt = (tau_act - c omega) omega along E1 (the energy balance behind W_out, E9/E10).
  const double theta = 0.3, omega = 0.8, torque = 4.0;
  const double alpha = plant.AngularAcceleration(theta, omega, torque);
  const double h = 1e-6;
  const double rate = (plant.MechanicalEnergyJ({theta + h * omega, omega + h * alpha}) -
                       plant.MechanicalEnergyJ({theta - h * omega, omega - h * alpha})) /
                      (2 * h);
  EXPECT_NEAR(rate, MechanicalPowerW(torque, plant.rotational_damping_N_m_s(), omega), 1e-6);
}

TEST(Energetics, SupplyPowerCountsInflowOfConnectedUnits) {
  const ActuatorGeometry g;
  const FamVolumeRate volume(g);
  const double dVdeps = g.VolumeStrainDerivative(0.1);
  EXPECT_GT(dVdeps, 0.0);
  // The cached E8 equals the geometry's, and the central difference of E7.
  for (double eps : {-0.05, 0.0, 0.1, 0.3}) {
    EXPECT_NEAR(volume.VolumeStrainDerivative(eps), g.VolumeStrainDerivative(eps), 1e-18);
    EXPECT_NEAR(volume.VolumeStrainDerivative(eps), (g.Volume(eps + 1e-6) - g.Volume(eps - 1e-6)) / 2e-6, 1e-12);
  }
  EXPECT_NEAR(SupplyPowerW(volume, 600e3, 2.0, 0.1, 0.5), 600e3 * 2.0 * dVdeps * 0.5, 1e-12);
  EXPECT_EQ(SupplyPowerW(volume, 600e3, 2.0, 0.1, -0.5), 0.0);  // outflow costs nothing
  EXPECT_EQ(SupplyPowerW(volume, 600e3, 0.0, 0.1, 0.5), 0.0);   // vented units cost nothing
  // P dV = F_ideal l0 deps (E8 vs E11): the supply power of one unit at P_sys with
  // the ideal model equals the ideal force times the contraction rate.
  EXPECT_NEAR(SupplyPowerW(volume, 600e3, 1.0, 0.1, 0.5), IdealForce(g, 600e3, 0.1) * g.l0_m * 0.5, 1e-9);
  EXPECT_TRUE(std::isnan(Efficiency(1.0, 0.0)));
  EXPECT_DOUBLE_EQ(Efficiency(1.0, 4.0), 0.25);
}

// ---------------------------------------------------------------- switching statistics

TEST(SwitchCounter, CountsChangesAndReversals) {
  SwitchCounter c;
  EXPECT_FALSE(c.Observe(0.0, 1));  // the initial state is not a change
  EXPECT_FALSE(c.Observe(0.001, 1));
  EXPECT_TRUE(c.Observe(0.002, 2));
  EXPECT_TRUE(c.Observe(0.003, 3));
  EXPECT_EQ(c.switches(), 2);
  EXPECT_EQ(c.reversals(), 0);
  EXPECT_TRUE(c.Observe(0.004, 2));  // down after up: reversal
  EXPECT_TRUE(c.Observe(0.005, 1));  // same direction: not a reversal
  EXPECT_EQ(c.reversals(), 1);
  EXPECT_EQ(c.max_state(), 3);
  EXPECT_FALSE(c.chatter());
}

TEST(SwitchCounter, ChatterIsFourReversalsWithinAnyTenthOfASecond) {
  // 1 2 1 2 1 2: 5 changes, 4 reversals at samples 2..5 (k Ts, Ts = 1 ms).
  {
    SwitchCounter c;
    const int states[] = {1, 2, 1, 2, 1, 2};
    for (int k = 0; k < 6; ++k) c.Observe(k * 1e-3, states[k]);
    EXPECT_EQ(c.reversals(), 4);
    EXPECT_TRUE(c.chatter());
  }
  {  // three reversals only
    SwitchCounter c;
    const int states[] = {1, 2, 1, 2, 1};
    for (int k = 0; k < 5; ++k) c.Observe(k * 1e-3, states[k]);
    EXPECT_EQ(c.reversals(), 3);
    EXPECT_FALSE(c.chatter());
  }
  // Four reversals spread: first to fourth exactly 0.1 s apart (closed window) is chatter,
  // 0.101 s apart is not; many such reversals, none four within 0.1 s, is not.
  for (const auto& [spacing, expected] : {std::pair{100, true}, std::pair{101, false}}) {
    // reversals at 2, 2 + s/3, 2 + 2s/3 and 2 + s ms
    SwitchCounter d;
    d.Observe(0.0, 1);
    d.Observe(1e-3, 2);  // first change, no reversal
    const long times[] = {2, 2 + spacing / 3, 2 + 2 * spacing / 3, 2 + spacing};
    int state = 2;
    for (long t : times) {
      state = 3 - state;
      d.Observe(static_cast<double>(t) * 1e-3, state);
    }
    EXPECT_EQ(d.reversals(), 4);
    EXPECT_EQ(d.chatter(), expected) << "spacing " << spacing << " ms";
  }
  {
    SwitchCounter c;
    c.Observe(0.0, 1);
    int state = 1;
    for (int r = 0; r < 50; ++r) {
      state = 3 - state;
      c.Observe(0.04 * r, state);  // a reversal every 40 ms: 3 per 0.1 s window at most
    }
    EXPECT_EQ(c.reversals(), 49);
    EXPECT_FALSE(c.chatter());
  }
}

TEST(SwitchingStats, ListsTransitionsInOrder) {
  SwitchingStats s;
  s.Observe(0.0, 1, 0);
  s.Observe(0.1, 2, 0);
  s.Observe(0.2, 2, 1);
  ASSERT_EQ(s.transitions.size(), 2u);
  EXPECT_EQ(s.transitions[0].bundle, BundleSide::kPlus);
  EXPECT_EQ(s.transitions[0].from, 1);
  EXPECT_EQ(s.transitions[0].to, 2);
  EXPECT_EQ(s.transitions[1].bundle, BundleSide::kMinus);
  EXPECT_DOUBLE_EQ(s.transitions[1].t_s, 0.2);
}

// ---------------------------------------------------------------- simulation

class RecordingTrace : public TraceSink {
 public:
  void Record(const TraceSample& s) override { samples.push_back(s); }
  std::vector<TraceSample> samples;
};

TEST(Simulate, TracesEverySampleFromTheInitialState) {
  SimulationConfig c = Fig10Config(RecruitmentScheme::kBatch, ModelScenario::kCorrected, 1.0);
  c.trajectory = LiftTrajectory{0.1, 0.3, 1.0, 0.2, 0.3};
  RecordingTrace trace;
  const SimulationResult r = Simulate(c, &trace);
  EXPECT_EQ(r.steps, 1500);  // 1.5 s / 1 ms
  ASSERT_EQ(trace.samples.size(), 1500u);
  EXPECT_EQ(trace.samples[0].t_s, 0.0);
  EXPECT_EQ(trace.samples[0].theta_rad, 0.1);
  EXPECT_EQ(trace.samples[0].omega_rad_per_s, 0.0);
  EXPECT_NEAR(trace.samples[1499].t_s, 1.499, 1e-12);
  // The first command: gravity compensation only (e_0 = 0), one MU of the + bundle.
  const ArmParameters arm;
  EXPECT_NEAR(trace.samples[0].F_tot_n, GravityCompensationForce(arm, 0.1), 1e-12);
  EXPECT_EQ(trace.samples[0].n_plus, 1);
  EXPECT_EQ(trace.samples[0].n_minus, 0);
  // The corrected controller holds the start angle: the true force equals U_g.
  const Actuator truth = testing::LatexActuator();
  EXPECT_NEAR(truth.Force(trace.samples[0].P_plus_pa[0], 0.05 * 0.1 / 0.16), GravityCompensationForce(arm, 0.1), 1e-6);
  EXPECT_NEAR(r.final_state.theta_rad, 0.3, 0.01);  // a fast lift, still settling
}

// Acceptance: energy balance. W_out (E9, E10, integrated with the ODE) equals the
// change of I theta'^2/2 + potential energy to 0.5 %.
TEST(Simulate, EnergyBalanceOnASlowLift) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    const SimulationResult r = Simulate(Fig10Config(scheme, ModelScenario::kCorrected, 1.0));
    const double change = r.mechanical_energy_change_J;
    // Potential energy of 42 deg: (0.25 + 0.25) 9.81 sin(42 deg).
    EXPECT_NEAR(change, 0.5 * 9.81 * std::sin(42.0 * kDeg), 0.01);
    const double error = std::abs(r.W_out_J - change) / change;
    EXPECT_LT(error, 0.005) << SchemeName(scheme);
    // The corrected controller tracks the slow lift closely.
    EXPECT_NEAR(r.final_state.theta_rad, 42.0 * kDeg, 0.01 * kDeg);
    EXPECT_LT(r.max_abs_error_deg, 0.05);
    std::printf("energy balance %s: W_out %.6f J, dE %.6f J, error %.2e %%\n", std::string(SchemeName(scheme)).c_str(),
                r.W_out_J, change, 100 * error);
    // The fluid supplies more than the arm receives.
    EXPECT_GT(r.efficiency, 0.0);
    EXPECT_LT(r.efficiency, 1.0);
  }
}

// Acceptance: halving Ts and the RK4 step changes efficiency and IAE by < 1 % on the Figure 10 runs.
TEST(Simulate, ConvergesWhenHalvingTheSampleTime) {
  struct Run {
    RecruitmentScheme scheme;
    ModelScenario scenario;
    double c_SF;
  };
  const Run runs[] = {{RecruitmentScheme::kBatch, ModelScenario::kCorrected, 1.1},
                      {RecruitmentScheme::kOrderly, ModelScenario::kCorrected, 1.1},
                      {RecruitmentScheme::kBatch, ModelScenario::kUnderEps, 1.0},
                      {RecruitmentScheme::kOrderly, ModelScenario::kUnderEps, 1.0},
                      {RecruitmentScheme::kBatch, ModelScenario::kCorrected, 1.0},
                      {RecruitmentScheme::kOrderly, ModelScenario::kCorrected, 1.0}};
  for (const Run& run : runs) {
    SimulationConfig c = Fig10Config(run.scheme, run.scenario, run.c_SF);
    const SimulationResult coarse = Simulate(c);
    c.Ts_s /= 2;
    const SimulationResult fine = Simulate(c);
    EXPECT_EQ(fine.steps, 2 * coarse.steps);
    const double d_eta = std::abs(fine.efficiency - coarse.efficiency) / std::abs(fine.efficiency);
    const double d_iae = std::abs(fine.IAE_rad_s - coarse.IAE_rad_s) / fine.IAE_rad_s;
    const std::string name = std::string(SchemeName(run.scheme)) + " " + std::string(ScenarioKey(run.scenario)) +
                             " c_SF " + std::to_string(run.c_SF);
    EXPECT_LT(d_eta, 0.01) << name;
    EXPECT_LT(d_iae, 0.01) << name;
    std::printf("convergence %s: eta %.6f -> %.6f (%.3f %%), IAE %.6g -> %.6g (%.3f %%)\n", name.c_str(),
                coarse.efficiency, fine.efficiency, 100 * d_eta, coarse.IAE_rad_s, fine.IAE_rad_s, 100 * d_iae);
  }
}

// RK4 between samples: more substeps at the same Ts (same controller) agree to the
// integrator's accuracy, so sample-and-hold plus RK4 is not the source of the results.
TEST(Simulate, SubstepsConvergeAtFixedSampleTime) {
  SimulationConfig c = Fig10Config(RecruitmentScheme::kBatch, ModelScenario::kCorrected, 1.1);
  c.trajectory.duration_s = 5.0;
  const SimulationResult one = Simulate(c);
  c.substeps = 16;
  const SimulationResult many = Simulate(c);
  EXPECT_NEAR(one.final_state.theta_rad, many.final_state.theta_rad, 1e-9);
  EXPECT_NEAR(one.W_out_J, many.W_out_J, 1e-7 * std::abs(many.W_out_J));
  EXPECT_NEAR(one.E_in_J, many.E_in_J, 1e-5 * many.E_in_J);
  EXPECT_NEAR(one.IAE_rad_s, many.IAE_rad_s, 1e-5 * many.IAE_rad_s);
}

// Acceptance: SEMU is batch with all N units always recruited. With a tip mass so
// heavy that the lift needs three units throughout, batch recruits n = N at every
// sample and must give the same pressures and trajectory as the SEMU.
TEST(Simulate, SemuIsBatchWithAllUnitsRecruited) {
  SimulationConfig c = Fig10Config(RecruitmentScheme::kBatch, ModelScenario::kCorrected, 1.0);
  c.arm.M_ext_kg = 4.0;  // U_g(0) = 834 N > 2 F_max(0) = 742 N
  c.trajectory = LiftTrajectory{0.0, 10.0 * kDeg, 5.0};
  ASSERT_FALSE(FindStaticHoldShortfall(c).has_value());
  RecordingTrace batch_trace, semu_trace;
  const SimulationResult batch = Simulate(c, &batch_trace);
  c.scheme = RecruitmentScheme::kSemu;
  const SimulationResult semu = Simulate(c, &semu_trace);
  ASSERT_EQ(batch_trace.samples.size(), semu_trace.samples.size());
  for (size_t k = 0; k < batch_trace.samples.size(); ++k) {
    const TraceSample& b = batch_trace.samples[k];
    const TraceSample& s = semu_trace.samples[k];
    ASSERT_EQ(b.n_plus, 3) << "batch must recruit all units at sample " << k;
    ASSERT_EQ(s.n_plus, 3);
    ASSERT_EQ(b.theta_rad, s.theta_rad) << "sample " << k;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(b.P_plus_pa[i], s.P_plus_pa[i]) << "sample " << k << " MU " << i;
      ASSERT_EQ(b.P_minus_pa[i], s.P_minus_pa[i]) << "sample " << k << " MU " << i;
    }
  }
  EXPECT_EQ(batch.E_in_J, semu.E_in_J);
  EXPECT_EQ(batch.W_out_J, semu.W_out_J);
  EXPECT_EQ(batch.IAE_rad_s, semu.IAE_rad_s);
  EXPECT_EQ(semu.switches_plus, 0);
}

// Acceptance: the Figure 10 lift chatters with the under_eps controller and c_SF = 1;
// with c_SF = 1.1 it does not, and the + bundle goes 1 -> 2 -> 3 exactly once each.
TEST(Simulate, UnderEpsChattersUnlessCsf) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const SimulationResult plain = Simulate(Fig10Config(scheme, ModelScenario::kUnderEps, 1.0));
    EXPECT_TRUE(plain.chatter) << SchemeName(scheme);
    EXPECT_GE(plain.reversals_plus, 4);
    const SimulationResult safe = Simulate(Fig10Config(scheme, ModelScenario::kUnderEps, 1.1));
    EXPECT_FALSE(safe.chatter) << SchemeName(scheme);
    EXPECT_EQ(safe.reversals_plus, 0);
    EXPECT_EQ(safe.switches_minus, 0);
    std::vector<std::pair<int, int>> plus;
    for (const Transition& t : safe.transitions) {
      if (t.bundle == BundleSide::kPlus) plus.emplace_back(t.from, t.to);
    }
    const std::vector<std::pair<int, int>> expected{{1, 2}, {2, 3}};
    EXPECT_EQ(plus, expected) << SchemeName(scheme);
    std::printf("chatter %s under_eps: c_SF 1: %s (%d reversals +), c_SF 1.1: %s, + transitions:",
                std::string(SchemeName(scheme)).c_str(), plain.chatter ? "yes" : "no", plain.reversals_plus,
                safe.chatter ? "yes" : "no");
    for (const Transition& t : safe.transitions) std::printf(" %d->%d at %.3f s", t.from, t.to, t.t_s);
    std::printf("\n");
  }
}

// Acceptance: on a slow lift that needs one unit, batch and orderly efficiency are at
// least 2.5 times the SEMU's (the SEMU fills N times the volume at low pressure).
TEST(Simulate, RecruitmentBeatsSemuOnAOneUnitLift) {
  SimulationConfig c = Fig10Config(RecruitmentScheme::kSemu, ModelScenario::kCorrected, 1.0);
  c.trajectory = LiftTrajectory{0.0, 25.0 * kDeg, 20.0};
  const SimulationResult semu = Simulate(c);
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    c.scheme = scheme;
    const SimulationResult r = Simulate(c);
    ASSERT_EQ(r.max_units_plus, 1) << "the lift must need one unit";
    const double ratio = r.efficiency / semu.efficiency;
    EXPECT_GE(ratio, 2.5) << SchemeName(scheme);
    // Same work, a third of the fluid: the ratio cannot exceed N = 3.
    EXPECT_LE(ratio, 3.0 * 1.001) << SchemeName(scheme);
    std::printf("one-unit lift: %s eta %.4f, semu eta %.4f, ratio %.5f\n", std::string(SchemeName(scheme)).c_str(),
                r.efficiency, semu.efficiency, ratio);
  }
}

TEST(Simulate, StaticHoldShortfallNamesTheFirstAngle) {
  SimulationConfig c = Fig10Config(RecruitmentScheme::kBatch, ModelScenario::kCorrected, 1.0);
  EXPECT_FALSE(FindStaticHoldShortfall(c).has_value());  // Figure 10 is holdable
  c.trajectory.theta_end_rad = 46.0 * kDeg;              // near the 46.84 deg no-load rotation
  const auto shortfall = FindStaticHoldShortfall(c);
  ASSERT_TRUE(shortfall.has_value());
  EXPECT_EQ(shortfall->bundle, BundleSide::kPlus);
  EXPECT_GT(shortfall->theta_rad, 42.0 * kDeg);
  EXPECT_LE(shortfall->theta_rad, 46.0 * kDeg);
  // Independent check at the reported angle and just before it (grid step 46/2000 deg).
  const Actuator truth = testing::LatexActuator();
  const auto need = [&](double theta) { return GravityCompensationForce(c.arm, theta); };
  const auto give = [&](double theta) { return 3.0 * truth.MaxForce(600e3, 0.05 * theta / 0.16); };
  EXPECT_GT(need(shortfall->theta_rad), give(shortfall->theta_rad));
  const double before = shortfall->theta_rad - 46.0 * kDeg / 2000;
  EXPECT_LE(need(before), give(before));
  // A tip mass the full bundle cannot lift at all fails at the start angle.
  c.trajectory = LiftTrajectory{-10.0 * kDeg, 10.0 * kDeg, 1.0};
  c.arm.M_ext_kg = 20.0;
  const auto heavy = FindStaticHoldShortfall(c);
  ASSERT_TRUE(heavy.has_value());
  EXPECT_DOUBLE_EQ(heavy->theta_rad, -10.0 * kDeg);
}

}  // namespace
}  // namespace famvr
