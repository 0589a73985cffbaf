// Compressible air and valve dynamics (docs/model.md section 13, X5-X10):
// closed forms of the valve flow, mass conservation, limits towards ideal valves,
// the energy of X7 recomputed independently from a trace, and step convergence.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/fluid_valve.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// A lift across the first recruitment transition and back down (so MUs are
/// filled, switched and vented): -10 -> 40 deg in 2 s, held, corrected controller.
SimulationConfig LiftConfig(RecruitmentScheme scheme, FluidModel fluid, ValveModel valve) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
  c.scheme = scheme;
  c.trajectory = LiftTrajectory{-10.0 * kDeg, 40.0 * kDeg, 2.0, 0.3, 0.7};
  c.fluid_valve.fluid = fluid;
  c.fluid_valve.valve = valve;
  return c;
}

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
