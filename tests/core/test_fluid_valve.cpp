// Compressible air and valve dynamics (docs/model.md section 13, X5-X10):
// closed forms of the valve flow, mass conservation, limits towards ideal valves,
// the energy of X7 recomputed independently from a trace, and step convergence.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/fluid_valve.h"
#include "core/simulator.h"
#include "tests/support/fluid_lift.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The shared lift (-10 -> 40 deg in 2 s): tests/support/fluid_lift.h.
constexpr auto LiftConfig = testing::FluidLiftConfig;

double Relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

TEST(Iso6358Flow, ClosedFormsOfX9) {
  const double C = 4e-9, b = 0.3, p_u = 700e3;
  const double choked = C * kAirReferenceDensityKg_per_m3 * p_u;
  EXPECT_DOUBLE_EQ(Iso6358MassFlowKg_per_s(p_u, 0.1 * p_u, C, b), choked);
  EXPECT_DOUBLE_EQ(Iso6358MassFlowKg_per_s(p_u, b * p_u, C, b), choked);  // continuous at b_c
  EXPECT_NEAR(Iso6358MassFlowKg_per_s(p_u, (b + 1e-9) * p_u, C, b), choked, 1e-9 * choked);
  EXPECT_EQ(Iso6358MassFlowKg_per_s(p_u, p_u, C, b), 0.0);  // no pressure difference, no flow
  // Subsonic: halfway between b_c and 1 the ellipse gives sqrt(1 - 1/4).
  EXPECT_NEAR(Iso6358MassFlowKg_per_s(p_u, (b + 0.5 * (1 - b)) * p_u, C, b), choked * std::sqrt(0.75), 1e-15);
  // Reverse pressure difference: the function is one-directional.
  EXPECT_EQ(Iso6358MassFlowKg_per_s(p_u, 2 * p_u, C, b), 0.0);
}

TEST(Iso6358Flow, MuValveDrivesThePressureTowardsTheCommandAndClosesInTheBand) {
  FluidValveParameters v;
  v.fluid = FluidModel::kAir;
  v.valve = ValveModel::kIso6358;
  const double p_sys = 600e3;
  EXPECT_GT(Iso6358MuInflowKg_per_s(v, p_sys, 300e3, 100e3), 0.0);  // fills
  EXPECT_LT(Iso6358MuInflowKg_per_s(v, p_sys, 100e3, 300e3), 0.0);  // vents
  EXPECT_EQ(Iso6358MuInflowKg_per_s(v, p_sys, 200e3, 200e3), 0.0);  // at the command
  // Inside the band the flow scales with |P_cmd - P| / dP_band.
  const double full = Iso6358MuInflowKg_per_s(v, p_sys, 300e3, 200e3);
  const double half_band = Iso6358MuInflowKg_per_s(v, p_sys, 200e3 + 0.5 * v.dP_band_Pa, 200e3);
  const double at_200 =
      Iso6358MassFlowKg_per_s(p_sys + kAtmosphericPressurePa, 200e3 + kAtmosphericPressurePa, v.C_m3_per_s_Pa, v.b_c);
  EXPECT_NEAR(half_band, 0.5 * at_200, 1e-15);
  EXPECT_GT(full, half_band);
  // A vented MU below the atmosphere takes air back in.
  EXPECT_GT(Iso6358MuInflowKg_per_s(v, p_sys, 0.0, -1e3), 0.0);
}

TEST(AirEnergetics, ExergyOfX6) {
  // e_s = R T ln((P_sys + P_atm) / P_atm): 600 kPa gauge -> ln(7.0215...) R T.
  const double e_s = SupplyAirExergyJ_per_kg(600e3);
  EXPECT_NEAR(e_s, 287.05 * 293.15 * std::log(701325.0 / 101325.0), 1e-9);
  EXPECT_NEAR(AirMassKg(0.0, 1e-3), 101325.0 * 1e-3 / (287.05 * 293.15), 1e-18);
}

// Drawn - vented = change of the air in the MUs, for every air model and scheme.
TEST(AirMass, IsConservedForEveryValveModelAndScheme) {
  int checked = 0;
  for (ValveModel valve : {ValveModel::kIdeal, ValveModel::kFirstOrder, ValveModel::kIso6358}) {
    for (RecruitmentScheme scheme :
         {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
      const SimulationResult r = Simulate(LiftConfig(scheme, FluidModel::kAir, valve));
      ASSERT_TRUE(std::isfinite(r.air_mass_drawn_kg));
      ASSERT_GT(r.air_mass_drawn_kg, 0.0);
      const double balance = r.air_mass_drawn_kg - r.air_mass_vented_kg - r.air_mass_change_kg;
      EXPECT_LE(std::abs(balance), 1e-9 * r.air_mass_drawn_kg)
          << ValveName(valve) << " " << SchemeName(scheme) << ": drawn " << r.air_mass_drawn_kg << " vented "
          << r.air_mass_vented_kg << " change " << r.air_mass_change_kg;
      EXPECT_NEAR(r.E_in_J, SupplyAirExergyJ_per_kg(600e3) * r.air_mass_drawn_kg, 1e-12 * r.E_in_J);  // X7
      // Commands and MU pressures lie in [0, P_sys] (a vented MU slightly below ambient at most),
      // so no tracking error can exceed P_sys.
      EXPECT_LE(r.pressure_error_max_Pa, 600e3 + kAtmosphericPressurePa)
          << ValveName(valve) << " " << SchemeName(scheme);
      EXPECT_LE(r.pressure_error_rms_Pa, r.pressure_error_max_Pa);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
}

// The study's model is the incompressible fluid with ideal valves; asking for it
// explicitly takes the original integration, so nothing can differ.
TEST(FluidValve, StudyModelIsTheDefault) {
  const FluidValveParameters defaults;
  EXPECT_TRUE(defaults.StudyModel());
  EXPECT_EQ(defaults.fluid, FluidModel::kIncompressible);
  EXPECT_EQ(defaults.valve, ValveModel::kIdeal);
  const SimulationResult r =
      Simulate(LiftConfig(RecruitmentScheme::kBatch, FluidModel::kIncompressible, ValveModel::kIdeal));
  EXPECT_TRUE(std::isnan(r.air_mass_drawn_kg));
  EXPECT_EQ(r.pressure_error_max_Pa, 0.0);
}

// First-order valves with tau_v -> 0 converge to ideal valves, for both fluids;
// the differences shrink with tau_v (the table printed is the one in the note).
TEST(FirstOrderValve, ConvergesToIdealValvesAsTauGoesToZero) {
  for (FluidModel fluid : {FluidModel::kIncompressible, FluidModel::kAir}) {
    const SimulationResult ideal = Simulate(LiftConfig(RecruitmentScheme::kOrderly, fluid, ValveModel::kIdeal));
    double previous_eta = INFINITY, previous_iae = INFINITY, first_eta = 0.0, first_iae = 0.0;
    for (double tau : {1e-2, 1e-3, 1e-4, 1e-5}) {
      SimulationConfig c = LiftConfig(RecruitmentScheme::kOrderly, fluid, ValveModel::kFirstOrder);
      c.fluid_valve.tau_s = tau;
      const SimulationResult r = Simulate(c);
      const double d_eta = Relative(r.efficiency, ideal.efficiency);
      const double d_iae = Relative(r.IAE_rad_s, ideal.IAE_rad_s);
      std::printf("%s tau_v = %g s: |d eta|/eta = %.3g, |d IAE|/IAE = %.3g, substeps %d\n",
                  std::string(FluidName(fluid)).c_str(), tau, d_eta, d_iae, r.max_substeps_per_sample);
      if (tau == 1e-2) {
        first_eta = d_eta;
        first_iae = d_iae;
      }
      previous_eta = d_eta;
      previous_iae = d_iae;
    }
    // The IAE difference falls with tau_v; both end small.
    EXPECT_LT(previous_iae, 0.01 * first_iae);
    EXPECT_LT(previous_eta, 0.2 * first_eta);
    EXPECT_LT(previous_eta, 1e-3);
    EXPECT_LT(previous_iae, 1e-3);
  }
}

// Issue 29: with the incompressible fluid E_in of the first-order valve tends to E6's of the
// ideal valve (it was 6.8 % off where a pulling MU passed the braid's limit: the valve path's
// dV/dt was 0 there, the ideal path's E8). Figure 10's lift 0 -> 42 deg stretches the vented -
// bundle past eps_e, so both paths cross the empty region; the E_in error shrinks with tau_v.
TEST(FirstOrderValve, IncompressibleEnergyInTendsToTheIdealValvesAsTauGoesToZero) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    SimulationConfig c = LiftConfig(scheme, FluidModel::kIncompressible, ValveModel::kIdeal);
    c.trajectory = LiftTrajectory{0.0, 42.0 * kDeg, 1.0, 0.2, 0.3};
    const SimulationResult ideal = Simulate(c);
    c.fluid_valve.valve = ValveModel::kFirstOrder;
    std::vector<double> errors;
    for (double tau : {1e-3, 1e-4, 1e-5}) {
      c.fluid_valve.tau_s = tau;
      errors.push_back(Relative(Simulate(c).E_in_J, ideal.E_in_J));
    }
    std::printf("%s: E_in relative error at tau 1e-3, 1e-4, 1e-5 s: %.3g %.3g %.3g\n",
                std::string(SchemeName(scheme)).c_str(), errors[0], errors[1], errors[2]);
    EXPECT_LT(errors[1], 0.3 * errors[0]) << SchemeName(scheme);
    EXPECT_LT(errors[2], 0.3 * errors[1]) << SchemeName(scheme);
    EXPECT_LT(errors[2], 1e-4) << SchemeName(scheme);
  }
}

// An ISO 6358 valve of very large conductance behaves like an ideal valve.
TEST(Iso6358Valve, VeryLargeConductanceApproachesIdealValves) {
  const SimulationResult ideal = Simulate(LiftConfig(RecruitmentScheme::kBatch, FluidModel::kAir, ValveModel::kIdeal));
  SimulationConfig c = LiftConfig(RecruitmentScheme::kBatch, FluidModel::kAir, ValveModel::kIso6358);
  c.fluid_valve.C_m3_per_s_Pa = 4e-8;  // 10 times a small solenoid valve
  const SimulationResult r = Simulate(c);
  EXPECT_LT(Relative(r.efficiency, ideal.efficiency), 0.02);
  EXPECT_LT(Relative(r.IAE_rad_s, ideal.IAE_rad_s), 0.05);
  EXPECT_LT(Relative(r.air_mass_drawn_kg, ideal.air_mass_drawn_kg), 0.02);
}

/// Records the commanded pressures and the angle of every sample.
class PressureTrace : public TraceSink {
 public:
  void Record(const TraceSample& s) override { samples.push_back(s); }
  std::vector<TraceSample> samples;
};

// Air with ideal valves: E_in = e_s * the air drawn, the air recomputed here from
// the recorded pressures and the volumes E7 at the recorded angles (a pressure
// step draws dP V / RT; a held MU draws (P + P_atm) dV / RT while V grows).
TEST(AirEnergetics, EnergyInEqualsExergyTimesAirDrawnFromTheTrace) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const SimulationConfig c = LiftConfig(scheme, FluidModel::kAir, ValveModel::kIdeal);
    PressureTrace trace;
    const SimulationResult r = Simulate(c, &trace);
    ASSERT_GT(trace.samples.size(), 1000u);
    const ActuatorGeometry g = c.truth.geometry();
    const double RT = 287.05 * 293.15, p_atm = 101325.0;
    const auto volume = [&g](double strain) { return g.Volume(strain); };
    const double r_over_l0 = c.arm.r_pulley_m / g.l0_m;
    double drawn = 0.0;
    std::vector<double> previous(2 * c.arm.units_per_bundle, 0.0);
    for (std::size_t k = 0; k < trace.samples.size(); ++k) {
      const TraceSample& s = trace.samples[k];
      const double theta_next = k + 1 < trace.samples.size() ? trace.samples[k + 1].theta_rad : r.final_state.theta_rad;
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? 1.0 : -1.0;
        const double v0 = volume(sign * r_over_l0 * s.theta_rad), v1 = volume(sign * r_over_l0 * theta_next);
        for (int i = 0; i < c.arm.units_per_bundle; ++i) {
          const double p = side == 0 ? s.P_plus_pa[i] : s.P_minus_pa[i];
          const int u = side * c.arm.units_per_bundle + i;
          if (p > previous[u]) drawn += (p - previous[u]) * v0 / RT;
          if (p > 0.0 && v1 > v0) drawn += (p + p_atm) * (v1 - v0) / RT;
          previous[u] = p;
        }
      }
    }
    EXPECT_LT(Relative(r.air_mass_drawn_kg, drawn), 2e-3) << SchemeName(scheme);
    EXPECT_LT(Relative(r.E_in_J, SupplyAirExergyJ_per_kg(c.arm.P_sys_Pa) * drawn), 2e-3) << SchemeName(scheme);
  }
}

// An empty MU (eps <= eps_e, docs/model.md section 4) holds the floor volume and moves no fluid
// in the air and valve models; the volume is continuous at eps_e.
TEST(AirMass, AnEmptyMuHoldsItsFloorVolumeAndDrawsNothing) {
  const ActuatorGeometry g;
  const MuVolume mu(g);
  const double eps_e = g.EmptyStrain();
  EXPECT_NEAR(mu.Volume(eps_e + 1e-9), 0.01 * g.Volume(0.0), 1e-6 * g.Volume(0.0));
  for (double eps : {eps_e, -0.2, -0.3}) {
    EXPECT_EQ(mu.Volume(eps), mu.floor_m3) << eps;
    EXPECT_EQ(mu.Rate(eps, -1.0), 0.0) << eps;
    EXPECT_EQ(mu.Rate(eps, 1.0), 0.0) << eps;
  }
  // Above eps_e: E8 itself.
  const double eps = eps_e + 0.01;
  EXPECT_DOUBLE_EQ(mu.Rate(eps, 1.0), g.VolumeStrainDerivative(eps));
  EXPECT_DOUBLE_EQ(mu.Volume(eps), g.Volume(eps));
}

// A sealed MU compressed isothermally keeps (P + P_atm) V constant: the air-mass rate of X5
// differentiated is 0 along p_abs(t) = p_abs(0) V(0) / V(t); held at P, a growing MU draws the
// air at the ABSOLUTE pressure, (P + P_atm) dV/dt / RT (section 13).
TEST(AirMass, SealedMuCompressedIsothermallyKeepsPVConstant) {
  const double RT = 287.05 * 293.15, p_atm = 101325.0;
  const double v0 = 3.3e-6, p_abs0 = 400e3 + p_atm, rate = -0.4;  // V(t) = V0 (1 + rate t)
  for (double t : {0.0, 0.3, 1.0, 1.9}) {
    const double v = v0 * (1.0 + rate * t), dv = v0 * rate;
    const double p_abs = p_abs0 * v0 / v, dp = -p_abs0 * v0 * dv / (v * v);
    const double scale = p_abs * std::abs(dv) / RT;
    EXPECT_NEAR(AirMassRateKg_per_s(p_abs - p_atm, dp, v, dv), 0.0, 1e-12 * scale) << t;
    EXPECT_NEAR(AirMassRateKg_per_s(p_abs - p_atm, 0.0, v, -dv), p_abs * -dv / RT, 1e-12 * scale) << t;
  }
  // A pressure rise at constant volume: dP V / RT.
  EXPECT_NEAR(AirMassRateKg_per_s(0.0, 1e5, v0, 0.0), 1e5 * v0 / RT, 1e-18);
}

// X8 moves the MU pressures whatever the fluid, and the force follows the pressure (section
// 13): a first-order valve with air (mass states, P = m R T / V - P_atm) moves the arm as with
// the incompressible fluid (pressure states), to the integrators' truncation; only E_in differs.
TEST(FirstOrderValve, AirAndIncompressibleMoveTheArmAlike) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    SimulationConfig c = LiftConfig(scheme, FluidModel::kIncompressible, ValveModel::kFirstOrder);
    c.fluid_valve.tau_s = 2e-3;
    const SimulationResult liquid = Simulate(c);
    c.fluid_valve.fluid = FluidModel::kAir;
    const SimulationResult air = Simulate(c);
    EXPECT_LT(Relative(air.IAE_rad_s, liquid.IAE_rad_s), 1e-6) << SchemeName(scheme);
    EXPECT_LT(Relative(air.W_out_J, liquid.W_out_J), 1e-6) << SchemeName(scheme);
    // The RMS error integrates P from m R T / V on one path, P itself on the other: equal to the
    // truncation (1e-4 to 4e-4 measured); the gauge pressure in dm/dt moves IAE by 7.6 %.
    EXPECT_LT(Relative(air.pressure_error_rms_Pa, liquid.pressure_error_rms_Pa), 2e-3) << SchemeName(scheme);
    EXPECT_NEAR(air.final_state.theta_rad, liquid.final_state.theta_rad, 1e-7) << SchemeName(scheme);
    EXPECT_EQ(air.switches_plus, liquid.switches_plus) << SchemeName(scheme);
  }
}

// The air a first-order valve draws from the supply (X5, X8), recomputed from the trace: per
// sample and connected MU, the growth of its air mass (P + P_atm) V / RT between samples at the
// recorded actual pressures and angles (the inflow of a sample whose dm/dt keeps its sign).
TEST(FirstOrderValve, AirDrawnFromTheSupplyMatchesTheTracedMasses) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    SimulationConfig c = LiftConfig(scheme, FluidModel::kAir, ValveModel::kFirstOrder);
    c.fluid_valve.tau_s = 2e-3;
    PressureTrace trace;
    const SimulationResult r = Simulate(c, &trace);
    const ActuatorGeometry g = c.truth.geometry();
    const double r_over_l0 = c.arm.r_pulley_m / g.l0_m;
    const int n = c.arm.units_per_bundle;
    double drawn = 0.0;
    for (std::size_t k = 0; k + 1 < trace.samples.size(); ++k) {
      const TraceSample& s = trace.samples[k];
      const TraceSample& next = trace.samples[k + 1];
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? 1.0 : -1.0;
        for (int i = 0; i < n; ++i) {
          const double command = side == 0 ? s.P_plus_pa[i] : s.P_minus_pa[i];
          if (!(command > 0.0)) continue;  // vented: its air goes to the atmosphere
          const double p0 = side == 0 ? s.P_plus_actual_pa[i] : s.P_minus_actual_pa[i];
          const double p1 = side == 0 ? next.P_plus_actual_pa[i] : next.P_minus_actual_pa[i];
          const double m0 = AirMassKg(p0, g.Volume(sign * r_over_l0 * s.theta_rad));
          const double m1 = AirMassKg(p1, g.Volume(sign * r_over_l0 * next.theta_rad));
          drawn += std::max(m1 - m0, 0.0);
        }
      }
    }
    ASSERT_GT(drawn, 0.0);
    EXPECT_LT(Relative(r.air_mass_drawn_kg, drawn), 3e-3) << SchemeName(scheme);
    // And the balance: drawn - vented = the change of the MUs' air.
    EXPECT_NEAR(r.air_mass_drawn_kg - r.air_mass_vented_kg, r.air_mass_change_kg, 1e-12);
  }
}

// The RMS pressure error (over time and the 2N MUs) in closed form: over a sample the command
// is held, so X8 gives e(t) = e_k exp(-(t - t_k) / tau) and the integral of e^2 over the sample
// is e_k^2 tau / 2 (1 - exp(-2 Ts / tau)), e_k = P_cmd - P at t_k from the trace.
TEST(FirstOrderValve, PressureErrorRmsIsTheClosedFormOverTwoNMus) {
  SimulationConfig c = LiftConfig(RecruitmentScheme::kBatch, FluidModel::kIncompressible, ValveModel::kFirstOrder);
  const double tau = 4e-3;
  c.fluid_valve.tau_s = tau;
  PressureTrace trace;
  const SimulationResult r = Simulate(c, &trace);
  const int n = c.arm.units_per_bundle;
  const double decay = 0.5 * tau * (1.0 - std::exp(-2.0 * c.Ts_s / tau));
  double integral = 0.0, max_error = 0.0;
  for (const TraceSample& s : trace.samples) {
    for (int i = 0; i < n; ++i) {
      for (double e : {s.P_plus_pa[i] - s.P_plus_actual_pa[i], s.P_minus_pa[i] - s.P_minus_actual_pa[i]}) {
        integral += e * e * decay / (2.0 * n);
        max_error = std::max(max_error, std::abs(e));
      }
    }
  }
  const double rms = std::sqrt(integral / r.simulated_time_s);
  ASSERT_GT(rms, 1e3);
  EXPECT_LT(Relative(r.pressure_error_rms_Pa, rms), 2e-4);  // RK4's truncation: 3.3e-5 measured
  EXPECT_NEAR(r.pressure_error_max_Pa, max_error, 1e-9 * max_error);
}

// RK4 on the fluid path is fourth order (issue 29: first-order weights moved eta by only 4e-4):
// with the controller's samples fixed, the error of the arm's angle and W_out against a fine
// reference falls about 16 times per halving of the RK4 step. A hold at -10 deg from rest with
// empty MUs: the arm sags until the valves fill; the pulling + bundle stays stretched (eps < 0:
// the extension rule, no buckling kink) and the - bundle vented (a kink of E26 in a sample would
// make the error second order). Incompressible: ratios 17, 16.6, 16 measured. (With air the
// angle converges at second order only, ratios 6, 4.7, 4: noted in the helper's note for the
// integrator's replacement.)
TEST(FluidValve, Rk4OfTheFluidPathIsFourthOrder) {
  SimulationConfig c = LiftConfig(RecruitmentScheme::kOrderly, FluidModel::kIncompressible, ValveModel::kFirstOrder);
  c.trajectory = LiftTrajectory{-10.0 * kDeg, -10.0 * kDeg, 0.3, 0.0, 0.0};
  c.Ts_s = 0.01;  // long samples: the RK4 steps, not the valve, set the step
  c.fluid_valve.tau_s = 0.05;
  // The previous integrator, kept as the converged reference (issue 33): its RK4 stays fourth order.
  c.fluid_valve.integrator = FluidValveParameters::Integrator::kRk4Substeps;
  const auto run = [&c](int substeps) {
    SimulationConfig d = c;
    d.substeps = substeps;
    return Simulate(d);
  };
  const SimulationResult reference = run(64);
  const SimulationResult coarse = run(2), fine = run(4);
  const double ratio_theta = std::abs(coarse.final_state.theta_rad - reference.final_state.theta_rad) /
                             std::abs(fine.final_state.theta_rad - reference.final_state.theta_rad);
  const double ratio_work = std::abs(coarse.W_out_J - reference.W_out_J) / std::abs(fine.W_out_J - reference.W_out_J);
  std::printf("RK4 error ratio on halving: theta %.2f (%.3g), W_out %.2f (%.3g)\n", ratio_theta,
              std::abs(coarse.final_state.theta_rad - reference.final_state.theta_rad), ratio_work,
              std::abs(coarse.W_out_J - reference.W_out_J));
  EXPECT_GT(ratio_theta, 10.0);
  EXPECT_LT(ratio_theta, 24.0);
  EXPECT_GT(ratio_work, 10.0);
  EXPECT_LT(ratio_work, 24.0);
}

// Halving Ts and the step changes eta and IAE by less than 1 % (docs/model.md section 13).
TEST(FluidValve, HalvingTheStepChangesEfficiencyAndIaeByLessThanOnePercent) {
  struct Case {
    FluidModel fluid;
    ValveModel valve;
  };
  int checked = 0;
  for (const Case& m :
       {Case{FluidModel::kIncompressible, ValveModel::kFirstOrder}, Case{FluidModel::kAir, ValveModel::kIdeal},
        Case{FluidModel::kAir, ValveModel::kFirstOrder}, Case{FluidModel::kAir, ValveModel::kIso6358}}) {
    for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
      SimulationConfig c = LiftConfig(scheme, m.fluid, m.valve);
      c.fluid_valve.tau_s = 2e-3;
      const SimulationResult coarse = Simulate(c);
      c.Ts_s *= 0.5;
      c.substeps *= 2;
      const SimulationResult fine = Simulate(c);
      EXPECT_LT(Relative(coarse.efficiency, fine.efficiency), 0.01) << FluidName(m.fluid) << " " << ValveName(m.valve);
      EXPECT_LT(Relative(coarse.IAE_rad_s, fine.IAE_rad_s), 0.01) << FluidName(m.fluid) << " " << ValveName(m.valve);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8);
}

// The substeps follow the stiffness: a faster valve or a smaller MU takes more steps.
TEST(FluidValve, SubstepsFollowTheStiffness) {
  FluidValveParameters v;
  v.valve = ValveModel::kFirstOrder;
  const ActuatorGeometry g;
  v.tau_s = 1e-3;
  EXPECT_EQ(FluidSubstepsFor(v, g, 600e3, 1e-3, 1, 0.0, 0.0), 2);
  v.tau_s = 1e-4;
  EXPECT_EQ(FluidSubstepsFor(v, g, 600e3, 1e-3, 1, 0.0, 0.0), 20);
  EXPECT_EQ(FluidSubstepsFor(v, g, 600e3, 1e-3, 40, 0.0, 0.0), 40);  // never fewer than asked
  v.fluid = FluidModel::kAir;
  v.valve = ValveModel::kIso6358;
  const int at_rest = FluidSubstepsFor(v, g, 600e3, 1e-3, 1, 0.0, 0.0);
  const int extended = FluidSubstepsFor(v, g, 600e3, 1e-3, 1, 0.05, -0.1);  // smaller MU volume at eps < 0
  EXPECT_GT(at_rest, 1);
  EXPECT_GT(extended, at_rest);
}

}  // namespace
}  // namespace famvr
