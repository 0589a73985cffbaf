// The stiff valve integrator (core/valve_integrator.h, issue 33): the analytic slope of X9
// against finite differences, the SDIRK against a closed form, the limits (tau -> 0 is the
// ideal valve, mass balance, fourth order of the arm with air), and the closed loop against
// the converged previous integrator (tests/data/valve_reference.csv, made by
// bench/valve_reference from commit c0ae118's RK4 with its step halved until converged).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "core/valve_integrator.h"
#include "tests/support/fluid_lift.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double Relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

FluidValveParameters Iso(double C, double b_c) {
  FluidValveParameters v;
  v.fluid = FluidModel::kAir;
  v.valve = ValveModel::kIso6358;
  v.C_m3_per_s_Pa = C;
  v.b_c = b_c;
  return v;
}

// dq/dP of X9 with the band, against central differences, on every branch: filling choked and
// subsonic, inside and outside the band, venting choked and subsonic, back through the vent.
TEST(Iso6358Slope, IsTheDerivativeOfTheFlowOnEveryBranch) {
  const double p_sys = 600e3;
  struct Point {
    double b_c, p_cmd, p;
  };
  int checked = 0;
  for (const Point& x :
       {Point{0.3, 300e3, 50e3}, Point{0.3, 300e3, 250e3}, Point{0.3, 300e3, 299e3}, Point{0.3, 50e3, 48.5e3},
        Point{0.9, 300e3, 100e3}, Point{0.3, 0.0, 300e3}, Point{0.3, 0.0, 30e3}, Point{0.3, 0.0, 1e3},
        Point{0.3, 100e3, 101.5e3}, Point{0.3, 0.0, -1.5e3}, Point{0.1, 0.0, 50e3}}) {
    const FluidValveParameters v = Iso(4e-9, x.b_c);
    const FlowAndSlope q = Iso6358MuInflowAndSlope(v, p_sys, x.p_cmd, x.p);
    EXPECT_EQ(q.flow_kg_per_s, Iso6358MuInflowKg_per_s(v, p_sys, x.p_cmd, x.p));
    const double d = 1e-2;  // Pa; every point is > 100 Pa from a kink
    const double numeric =
        (Iso6358MuInflowKg_per_s(v, p_sys, x.p_cmd, x.p + d) - Iso6358MuInflowKg_per_s(v, p_sys, x.p_cmd, x.p - d)) /
        (2.0 * d);
    EXPECT_NEAR(q.slope_kg_per_s_Pa, numeric, 1e-6 * std::abs(numeric) + 1e-22)
        << "b_c " << x.b_c << " P_cmd " << x.p_cmd << " P " << x.p;
    EXPECT_LE(q.slope_kg_per_s_Pa, 0.0);  // more pressure: slower filling, faster venting
    ++checked;
  }
  EXPECT_EQ(checked, 11);
}

// Inside the band with choked flow the valve is linear: dm/dt = Q_c (P_cmd - P) / dP_band with
// P = m R T / V - P_atm, so at constant V the error decays as exp(-lambda t), lambda = Q_c R T /
// (V dP_band). The adaptive SDIRK meets it to its tolerance, for lambda h from 0.1 to 1e4
// (L-stable: no overshoot of the command at any step).
TEST(ValveSdirk, MeetsTheClosedFormOfTheLinearBandForEveryStiffness) {
  const double p_sys = 600e3, p_cmd = 50e3, p0 = 48.5e3, volume = 2e-5;
  for (double C : {1e-10, 1e-8, 1e-6, 1e-4}) {
    const FluidValveParameters v = Iso(C, 0.3);
    const double q_c = C * kAirReferenceDensityKg_per_m3 * (p_sys + kAtmosphericPressurePa);
    const double lambda = q_c * kAirRT_J_per_kg / (volume * v.dP_band_Pa);
    const double h = 1e-3;
    double step = h;
    const ValveInterval r = IntegrateIso6358(
        v, p_sys, p_cmd, AirMassKg(p0, volume), 0.0, h, h, [&](double) { return volume; }, &step);
    ASSERT_FALSE(r.failed);
    const double p_exact = p_cmd - (p_cmd - p0) * std::exp(-lambda * h);
    const double p = r.mass_kg * kAirRT_J_per_kg / volume - kAtmosphericPressurePa;
    // Each step's local error is at most the tolerance times the MU's air mass (about 1.5 Pa here).
    const double tolerance_pa = kValveRelativeTolerance * (p_cmd + kAtmosphericPressurePa);
    EXPECT_NEAR(p, p_exact, 5.0 * tolerance_pa) << "C " << C << " lambda h " << lambda * h << " steps " << r.steps;
    EXPECT_LE(p, p_cmd + tolerance_pa);
    // All of the air came from the supply, none was vented.
    EXPECT_NEAR(r.supply_kg - r.vented_kg, r.mass_kg - AirMassKg(p0, volume), 1e-12 * r.mass_kg);
    EXPECT_LE(r.vented_kg, kValveRelativeTolerance * r.mass_kg);  // an overshoot within the tolerance only
  }
}

// The shared lift (-10 -> 40 deg in 2 s): tests/support/fluid_lift.h.
constexpr auto LiftConfig = testing::FluidLiftConfig;

// tau_v -> 0: the first-order valve is the ideal one. At tau = 1e-9 s (refused before issue 33)
// the exponential is 0 after the first stage: E_in, eta and IAE of the ideal valve within 1e-5
// for both fluids and both schemes.
TEST(StiffValves, AFirstOrderValveOfVanishingTauIsTheIdealValve) {
  for (FluidModel fluid : {FluidModel::kIncompressible, FluidModel::kAir}) {
    for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
      const SimulationResult ideal = Simulate(LiftConfig(scheme, fluid, ValveModel::kIdeal));
      SimulationConfig c = LiftConfig(scheme, fluid, ValveModel::kFirstOrder);
      c.fluid_valve.tau_s = 1e-9;
      const SimulationResult r = Simulate(c);
      EXPECT_LT(Relative(r.E_in_J, ideal.E_in_J), 1e-5) << FluidName(fluid) << " " << SchemeName(scheme);
      EXPECT_LT(Relative(r.efficiency, ideal.efficiency), 1e-5) << FluidName(fluid) << " " << SchemeName(scheme);
      // (the first stage's weight of the previous pressure is 6 tau / h: IAE moves by 1.8e-5)
      EXPECT_LT(Relative(r.IAE_rad_s, ideal.IAE_rad_s), 5e-5) << FluidName(fluid) << " " << SchemeName(scheme);
      if (fluid == FluidModel::kAir) {
        EXPECT_LT(Relative(r.air_mass_drawn_kg, ideal.air_mass_drawn_kg), 1e-5) << SchemeName(scheme);
      }
    }
  }
}

// phys29's second order with air: the arm angle now converges at fourth order with air too
// (hold at -10 deg, Ts 10 ms, tau 50 ms; ratios on halving near 16 as for the incompressible fluid).
TEST(StiffValves, TheArmIsFourthOrderWithAirAndTheFirstOrderValve) {
  for (FluidModel fluid : {FluidModel::kIncompressible, FluidModel::kAir}) {
    SimulationConfig c = LiftConfig(RecruitmentScheme::kOrderly, fluid, ValveModel::kFirstOrder);
    c.trajectory = LiftTrajectory{-10.0 * kDeg, -10.0 * kDeg, 0.3, 0.0, 0.0};
    c.Ts_s = 0.01;
    c.fluid_valve.tau_s = 0.05;
    const auto theta = [&c](int substeps) {
      SimulationConfig d = c;
      d.substeps = substeps;
      return Simulate(d).final_state.theta_rad;
    };
    const double reference = theta(64), coarse = theta(2), fine = theta(4);
    const double ratio = std::abs(coarse - reference) / std::abs(fine - reference);
    EXPECT_GT(ratio, 10.0) << FluidName(fluid);
    EXPECT_LT(ratio, 24.0) << FluidName(fluid);
  }
}

SimulationConfig ShortLift(RecruitmentScheme scheme, FluidModel fluid, ValveModel valve) {
  SimulationConfig c = LiftConfig(scheme, fluid, valve);
  c.trajectory = LiftTrajectory{-15.0 * kDeg, 15.0 * kDeg, 0.3, 0.2, 0.3};
  return c;
}

// Drawn - vented = change of the MUs' air with the SDIRK of the iso6358 valve, C = 1e-9 and 1e-6.
TEST(StiffValves, AirMassBalancesAtTheValveExtremes) {
  for (double C : {1e-9, 1e-6}) {
    for (RecruitmentScheme scheme : {RecruitmentScheme::kOrderly}) {
      SimulationConfig c = ShortLift(scheme, FluidModel::kAir, ValveModel::kIso6358);
      c.fluid_valve.integrator = FluidValveParameters::Integrator::kStiff;  // the opt-in SDIRK
      c.fluid_valve.C_m3_per_s_Pa = C;
      const SimulationResult r = Simulate(c);
      const double balance = r.air_mass_drawn_kg - r.air_mass_vented_kg - r.air_mass_change_kg;
      EXPECT_LE(std::abs(balance), 1e-12 * r.air_mass_drawn_kg) << C << " " << SchemeName(scheme);
      EXPECT_GT(r.air_mass_drawn_kg, 0.0);
      std::printf("C %g %s: busiest sample %d internal steps\n", C, std::string(SchemeName(scheme)).c_str(),
                  r.max_substeps_per_sample);
    }
  }
}

// Against the converged previous integrator (tests/data/valve_reference.csv: the short lift of
// bench/valve_reference, -15 -> 15 deg in 0.3 s with holds of 0.2 s and 0.3 s, fig11_air's
// controller). Efficiency, IAE, E_in and air drawn within 1e-3 relative.
struct ReferenceRow {
  std::string name;
  double efficiency, iae, e_in, air;
};

std::vector<ReferenceRow> ReadReference() {
  std::ifstream in(std::string(FAMVR_SOURCE_DIR) + "/tests/data/valve_reference.csv");
  std::vector<ReferenceRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("case,", 0) == 0) continue;
    std::stringstream s(line);
    ReferenceRow r;
    std::string field;
    std::getline(s, r.name, ',');
    std::getline(s, field, ',');
    r.efficiency = std::stod(field);
    std::getline(s, field, ',');
    r.iae = std::stod(field);
    std::getline(s, field, ',');
    r.e_in = std::stod(field);
    std::getline(s, field, ',');
    r.air = field == "nan" ? NAN : std::stod(field);
    rows.push_back(r);
  }
  return rows;
}

TEST(StiffValves, MatchTheConvergedPreviousIntegratorAtTheValveExtremes) {
  struct Case {
    const char* name;
    RecruitmentScheme scheme;
    FluidModel fluid;
    ValveModel valve;
    double C, b_c, tau;
  };
  const auto B = RecruitmentScheme::kBatch;
  const auto air = FluidModel::kAir;
  const auto iso = ValveModel::kIso6358, fo = ValveModel::kFirstOrder;
  const std::vector<ReferenceRow> rows = ReadReference();
  ASSERT_FALSE(rows.empty());
  int checked = 0;
  for (const Case& k :
       {Case{"iso_C1e-09_batch", B, air, iso, 1e-9, 0.3, 0}, Case{"iso_C4e-09_batch", B, air, iso, 4e-9, 0.3, 0},
        Case{"fo_tau1e-06_air_batch", B, air, fo, 0, 0, 1e-6}}) {
    const ReferenceRow* ref = nullptr;
    for (const ReferenceRow& r : rows) {
      if (r.name == k.name) ref = &r;
    }
    ASSERT_NE(ref, nullptr) << k.name;
    SimulationConfig c = ShortLift(k.scheme, k.fluid, k.valve);
    if (k.valve == iso) {
      c.fluid_valve.integrator = FluidValveParameters::Integrator::kStiff;  // the opt-in SDIRK
      c.fluid_valve.C_m3_per_s_Pa = k.C;
      c.fluid_valve.b_c = k.b_c;
    } else {
      c.fluid_valve.tau_s = k.tau;
    }
    const SimulationResult r = Simulate(c);
    EXPECT_LT(Relative(r.efficiency, ref->efficiency), 1e-3) << k.name << " " << r.efficiency;
    EXPECT_LT(Relative(r.IAE_rad_s, ref->iae), 1e-3) << k.name << " " << r.IAE_rad_s;
    EXPECT_LT(Relative(r.E_in_J, ref->e_in), 1e-3) << k.name << " " << r.E_in_J;
    if (k.fluid == air) {
      EXPECT_LT(Relative(r.air_mass_drawn_kg, ref->air), 1e-3) << k.name;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace famvr
