// Air and valve models (docs/model.md section 13, X5-X10) for a bundle of unequal motor
// units (section 16): each MU fills through its own volume (E7) and pulls with its own
// force. Checked against an independent recomputation of the air drawn from a trace,
// against the study's integration in the limit of fast valves, and by mass conservation.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// The example smaller-radius Latex FAM of data/latex_fam_small.json: r0 4.5 mm, the
/// blocked-force fit scaled by the area ratio, the same l0, alpha0 and free-strain fit.
Actuator SmallLatexActuator() {
  ActuatorGeometry g;
  g.r0_m = 0.0045;
  const std::array<double, 3> force{0.0, 3.4536363e-4, -5.8054436e-11};
  const std::array<double, 4> strain{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19};
  return Actuator(g, FitCurve::Polynomial(force), FitCurve::Polynomial(strain));
}

/// One small MU then two default Latex MUs in both bundles, on a lift that recruits
/// (-10 -> 40 deg in 2 s, held) and comes to rest.
SimulationConfig TwoSizeLift(RecruitmentScheme scheme, FluidModel fluid, ValveModel valve) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
  c.scheme = scheme;
  c.trajectory = LiftTrajectory{-10.0 * kDeg, 40.0 * kDeg, 2.0, 0.3, 0.7};
  c.bundle_plus.units.Add(SmallLatexActuator(), 1);
  c.bundle_plus.units.Add(testing::LatexActuator(), 2);
  c.bundle_minus = c.bundle_plus;
  c.fluid_valve.fluid = fluid;
  c.fluid_valve.valve = valve;
  return c;
}

double Relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

class Trace : public TraceSink {
 public:
  void Record(const TraceSample& s) override { samples.push_back(s); }
  std::vector<TraceSample> samples;
};

// Air, ideal valves: the air drawn recomputed from the recorded pressures and each MU's
// own volume E7 at the recorded angles (a pressure step draws dP V / RT; a held MU draws
// (P + P_atm) dV / RT while V grows). With one volume for every MU the two differ by far
// more than the tolerance: the small MU holds half the air of a large one.
TEST(UnequalAir, AirDrawnFollowsEachMusOwnVolume) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const SimulationConfig c = TwoSizeLift(scheme, FluidModel::kAir, ValveModel::kIdeal);
    Trace trace;
    const SimulationResult r = Simulate(c, &trace);
    ASSERT_GT(trace.samples.size(), 1000u);
    const ActuatorGeometry small = SmallLatexActuator().geometry(), large = testing::LatexActuator().geometry();
    const double RT = 287.05 * 293.15, p_atm = 101325.0;
    const double r_over_l0 = c.arm.r_pulley_m / large.l0_m;
    double drawn = 0.0, drawn_one_volume = 0.0;
    std::vector<double> previous(6, 0.0);
    for (std::size_t k = 0; k < trace.samples.size(); ++k) {
      const TraceSample& s = trace.samples[k];
      ASSERT_EQ(s.units, 3);
      const double theta_next = k + 1 < trace.samples.size() ? trace.samples[k + 1].theta_rad : r.final_state.theta_rad;
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? 1.0 : -1.0;
        const double e0 = sign * r_over_l0 * s.theta_rad, e1 = sign * r_over_l0 * theta_next;
        for (int i = 0; i < 3; ++i) {
          const ActuatorGeometry& g = i == 0 ? small : large;  // recruitment order: the small MU first
          const double v0 = g.Volume(e0), v1 = g.Volume(e1);
          const double w0 = large.Volume(e0), w1 = large.Volume(e1);
          const double p = side == 0 ? s.P_plus_pa[i] : s.P_minus_pa[i];
          const int u = side * 3 + i;
          if (p > previous[u]) {
            drawn += (p - previous[u]) * v0 / RT;
            drawn_one_volume += (p - previous[u]) * w0 / RT;
          }
          if (p > 0.0 && v1 > v0) drawn += (p + p_atm) * (v1 - v0) / RT;
          if (p > 0.0 && w1 > w0) drawn_one_volume += (p + p_atm) * (w1 - w0) / RT;
          previous[u] = p;
        }
      }
    }
    EXPECT_LT(Relative(r.air_mass_drawn_kg, drawn), 2e-3) << SchemeName(scheme);
    EXPECT_GT(Relative(drawn_one_volume, drawn), 0.05) << SchemeName(scheme);  // the check can tell them apart
    EXPECT_LT(Relative(r.E_in_J, SupplyAirExergyJ_per_kg(c.arm.P_sys_Pa) * drawn), 2e-3) << SchemeName(scheme);
  }
}

// Incompressible fluid, first-order valves with a small tau_v: the MU pressures are states
// integrated by the fluid path (its own volumes and forces per MU); they converge to the
// study's integration (E6 per MU group, E27/E28 per group), an independent implementation.
TEST(UnequalValve, FastFirstOrderValvesConvergeToTheStudyIntegration) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    const SimulationResult study = Simulate(TwoSizeLift(scheme, FluidModel::kIncompressible, ValveModel::kIdeal));
    SimulationConfig c = TwoSizeLift(scheme, FluidModel::kIncompressible, ValveModel::kFirstOrder);
    c.fluid_valve.tau_s = 1e-5;
    const SimulationResult fast = Simulate(c);
    EXPECT_LT(Relative(fast.E_in_J, study.E_in_J), 2e-3) << SchemeName(scheme);
    EXPECT_LT(Relative(fast.W_out_J, study.W_out_J), 2e-3) << SchemeName(scheme);
    EXPECT_LT(Relative(fast.IAE_rad_s, study.IAE_rad_s), 2e-3) << SchemeName(scheme);
    EXPECT_GT(study.E_in_J, 0.0);
  }
}

TEST(UnequalAir, MassIsConservedWithValveDynamics) {
  for (ValveModel valve : {ValveModel::kFirstOrder, ValveModel::kIso6358}) {
    for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
      const SimulationResult r = Simulate(TwoSizeLift(scheme, FluidModel::kAir, valve));
      ASSERT_GT(r.air_mass_drawn_kg, 0.0);
      const double balance = r.air_mass_drawn_kg - r.air_mass_vented_kg - r.air_mass_change_kg;
      EXPECT_LE(std::abs(balance), 1e-9 * r.air_mass_drawn_kg) << ValveName(valve) << " " << SchemeName(scheme);
      EXPECT_LE(r.pressure_error_max_Pa, 600e3 + kAtmosphericPressurePa);
    }
  }
}

// N identical MUs listed as one group take the air path bit for bit.
TEST(UnequalAir, OneListedGroupIsTheUnlistedAirRunBitForBit) {
  SimulationConfig plain = TwoSizeLift(RecruitmentScheme::kOrderly, FluidModel::kAir, ValveModel::kIso6358);
  plain.bundle_plus = BundleList{};
  plain.bundle_minus = BundleList{};
  SimulationConfig listed = plain;
  listed.bundle_plus.units = BundleUnits(testing::LatexActuator(), 3);
  listed.bundle_minus = listed.bundle_plus;
  const SimulationResult a = Simulate(plain), b = Simulate(listed);
  EXPECT_EQ(a.E_in_J, b.E_in_J);
  EXPECT_EQ(a.W_out_J, b.W_out_J);
  EXPECT_EQ(a.IAE_rad_s, b.IAE_rad_s);
  EXPECT_EQ(a.air_mass_drawn_kg, b.air_mass_drawn_kg);
  EXPECT_EQ(a.pressure_error_rms_Pa, b.pressure_error_rms_Pa);
  EXPECT_GT(a.air_mass_drawn_kg, 0.0);
}

}  // namespace
}  // namespace famvr
