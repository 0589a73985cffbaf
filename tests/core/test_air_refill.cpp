// Air with ideal valves (docs/model.md section 13, X5-X7): raising the pressure of an MU costs
// air even when its volume does not change, so batch, which lowers every MU at a recruitment and
// raises them again at the derecruitment, pays for re-filling what it vented; orderly, which keeps
// n - 1 MUs at P_sys, lowers and re-fills nothing at its transitions (issue 29).
//
// Measured, not assumed: the energy E_in charged over the one sample of each transition is the
// difference of two runs ending just before and just after that sample (the runs are the same up
// to their end), and is hand-computed from the traced pressures and the volumes E7:
//   dE = e_s / (R T) * ( sum_i max(0, P_i,k - P_i,k-1) V_i(eps_k)                 (pressure steps)
//                      + sum_connected (P_i,k + P_atm) max(0, V_i(eps_k+1) - V_i(eps_k)) )  (flow)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/fluid_valve.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRT = 287.05 * 293.15;  // J/kg (R and T of docs/model.md section 13)
constexpr double kAtm = 101325.0;

/// Every traced sample.
class PressureTrace : public TraceSink {
 public:
  void Record(const TraceSample& s) override { samples.push_back(s); }
  std::vector<TraceSample> samples;
};

/// 0 -> 42 deg in 0.8 s and a 0.5 s hold: the + bundle recruits 1 -> 2 -> 3 during the lift and
/// derecruits 3 -> 2 while it brakes (measured with both schemes).
SimulationConfig Lift(RecruitmentScheme scheme, double hold_after_s) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
  c.scheme = scheme;
  c.trajectory = LiftTrajectory{0.0, 42.0 * kDeg, 0.8, 0.2, hold_after_s};
  c.fluid_valve.fluid = FluidModel::kAir;
  c.fluid_valve.valve = ValveModel::kIdeal;
  return c;
}

/// E_in of the same lift stopped after `samples` samples (its hold cut at mid-sample).
double EnergyInAfter(RecruitmentScheme scheme, long samples, double Ts) {
  const double lift_s = 0.2 + 0.8;
  return Simulate(Lift(scheme, (samples - 0.5) * Ts - lift_s)).E_in_J;
}

struct TransitionAir {
  int from = 0, to = 0;
  double charged_J = 0.0;   ///< E_in of the sample, from two runs
  double steps_J = 0.0;     ///< e_s * pressure rises * V / RT, by hand
  double flow_J = 0.0;      ///< e_s * connected inflow (P + P_atm) dV / RT, by hand
  double lowered_kg = 0.0;  ///< air let out by pressure drops of MUs that stay connected
};

std::vector<TransitionAir> AirAtTransitions(RecruitmentScheme scheme) {
  const SimulationConfig c = Lift(scheme, 0.5);
  PressureTrace trace;
  const SimulationResult r = Simulate(c, &trace);
  const ActuatorGeometry g = c.truth.geometry();
  const double floor = ActuatorGeometry::kEmptyVolumeFraction * g.Volume(0.0);  // section 4's empty MU
  const auto volume = [&](double strain) { return std::max(g.Volume(strain), floor); };
  const double r_over_l0 = c.arm.r_pulley_m / g.l0_m;
  const double e_s = SupplyAirExergyJ_per_kg(c.arm.P_sys_Pa);
  const int n_units = c.arm.units_per_bundle;
  std::vector<TransitionAir> found;
  for (std::size_t k = 1; k + 1 < trace.samples.size(); ++k) {
    const TraceSample &before = trace.samples[k - 1], &s = trace.samples[k], &next = trace.samples[k + 1];
    if (s.n_plus == before.n_plus) continue;
    TransitionAir t{before.n_plus, s.n_plus};
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      const double v0 = volume(sign * r_over_l0 * s.theta_rad), v1 = volume(sign * r_over_l0 * next.theta_rad);
      for (int i = 0; i < n_units; ++i) {
        const double p0 = side == 0 ? before.P_plus_pa[i] : before.P_minus_pa[i];
        const double p = side == 0 ? s.P_plus_pa[i] : s.P_minus_pa[i];
        t.steps_J += e_s * std::max(0.0, p - p0) * v0 / kRT;
        if (p > 0.0) t.flow_J += e_s * (p + kAtm) * std::max(0.0, v1 - v0) / kRT;
        if (p > 0.0 && p < p0) t.lowered_kg += (p0 - p) * v0 / kRT;
      }
    }
    t.charged_J = EnergyInAfter(scheme, static_cast<long>(k) + 1, c.Ts_s) - EnergyInAfter(scheme, k, c.Ts_s);
    found.push_back(t);
  }
  EXPECT_GT(r.E_in_J, 0.0);
  return found;
}

TEST(AirRefill, BatchPaysForReFillingWhatItVentedAndOrderlyDoesNot) {
  const std::vector<TransitionAir> batch = AirAtTransitions(RecruitmentScheme::kBatch);
  const std::vector<TransitionAir> orderly = AirAtTransitions(RecruitmentScheme::kOrderly);
  // The same transitions in both (recruit, recruit, derecruit).
  ASSERT_EQ(batch.size(), 3u);
  ASSERT_EQ(orderly.size(), 3u);
  for (const auto* scheme : {&batch, &orderly}) {
    EXPECT_EQ((*scheme)[0].from, 1);
    EXPECT_EQ((*scheme)[1].to, 3);
    EXPECT_EQ((*scheme)[2].from, 3);
    EXPECT_EQ((*scheme)[2].to, 2);
    // Every transition's E_in is exactly what its pressure steps and inflow draw (X5-X7).
    for (const TransitionAir& t : *scheme) {
      EXPECT_NEAR(t.charged_J, t.steps_J + t.flow_J, 1e-6 * (t.steps_J + t.flow_J) + 1e-9) << t.from << " -> " << t.to;
    }
  }
  // Recruiting, batch lowers the MUs it had (their air is vented) and fills one more; orderly
  // keeps its n - 1 MUs at P_sys and only fills the new one.
  for (int j : {0, 1}) {
    EXPECT_GT(batch[j].lowered_kg, 5e-5) << j;  // measured 7.6e-5 and 1.2e-4 kg
    EXPECT_EQ(orderly[j].lowered_kg, 0.0) << j;
    EXPECT_GT(orderly[j].steps_J, 10.0) << j;  // the new MU's fill to P_th and beyond
  }
  // Derecruiting, batch raises its remaining MUs back (about 455 -> 600 kPa at the volume of
  // eps ~ 0.2): it pays again for the air it vented; orderly raises no MU and pays nothing but
  // the inflow of its held MUs.
  const TransitionAir &b = batch[2], &o = orderly[2];
  EXPECT_GT(b.steps_J, 10.0);  // measured 20.1 J
  EXPECT_GT(b.steps_J, 0.9 * b.charged_J);
  EXPECT_EQ(o.steps_J, 0.0);
  EXPECT_LT(o.charged_J, 0.02 * b.charged_J);
}

}  // namespace
}  // namespace famvr
