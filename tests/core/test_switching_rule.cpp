// Anti-chatter switching rules (docs/model.md section 12, X1-X4): the hysteresis
// state selection against its closed form, the falling switch point k (1 - h) F_max,
// orderly's clamp inside the band, the dwell timing, and in closed loop: h = t_d = 0
// is E23 bit for bit, the under_eps lift 0 -> 36 deg chatters at h = 0 and not with
// a band, and inside the band the state never drops.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/controller_model.h"
#include "core/recruitment.h"
#include "core/simulator.h"
#include "core/switching_rule.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStrain = 0.15;

Actuator UnderEpsModel() {
  return BuildControllerModel(testing::LatexActuator(), SpecForScenario(ModelScenario::kUnderEps, 1.0));
}

void ExpectSameCommand(const BundleCommand& a, const BundleCommand& b) {
  EXPECT_EQ(a.active_units, b.active_units);
  EXPECT_EQ(a.controlled_units, b.controlled_units);
  EXPECT_EQ(a.supply_units, b.supply_units);
  EXPECT_EQ(a.controlled_pressure_pa, b.controlled_pressure_pa);  // bit for bit
  EXPECT_EQ(a.supply_pressure_pa, b.supply_pressure_pa);
  EXPECT_EQ(a.reachable, b.reachable);
}

// ---------------------------------------------------------------- X1-X3 closed form

TEST(HysteresisState, ZeroBandIsE23ForEveryPreviousState) {
  const double f_max = 123.4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> force(1e-3, 4.0 * f_max);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const double f = force(rng);
    for (int previous = 0; previous <= 3; ++previous) {
      EXPECT_EQ(HysteresisState(f, f_max, 3, previous, 0.0), RecruitmentState(f, f_max, 3)) << f << " " << previous;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8000);
}

TEST(HysteresisState, FallingSwitchAtExactlyKTimesOneMinusHTimesFmax) {
  const double f_max = 250.0;
  for (double h : {0.05, 0.1, 0.25, 0.5}) {
    for (int k = 1; k <= 2; ++k) {
      const double c = k * (1.0 - h) * f_max;  // X2's switch point for k+1 -> k
      // One ulp above: the band still holds state k+1; one ulp below: k.
      EXPECT_EQ(HysteresisState(std::nextafter(c, 1e9), f_max, 3, k + 1, h), k + 1) << "h " << h << " k " << k;
      EXPECT_EQ(HysteresisState(std::nextafter(c, 0.0), f_max, 3, k + 1, h), k) << "h " << h << " k " << k;
      // The rising switch k -> k+1 stays at k F_max (X1 = E23), whatever h.
      EXPECT_EQ(HysteresisState(std::nextafter(k * f_max, 0.0), f_max, 3, k, h), k);
      EXPECT_EQ(HysteresisState(std::nextafter(k * f_max, 1e9), f_max, 3, k, h), k + 1);
    }
    // From state 3 a demand that asks for state 1 by the band drops straight to 1 (X2 is a min).
    EXPECT_EQ(HysteresisState(0.5 * (1.0 - h) * f_max, f_max, 3, 3, h), 1);
  }
}

TEST(HysteresisState, InsideTheBandTheStateNeverDrops) {
  const double f_max = 100.0, h = 0.2;
  std::mt19937 rng(11);
  for (int n = 2; n <= 3; ++n) {
    // Band of state n: (n-1)(1-h) F_max < F_des <= n F_max.
    std::uniform_real_distribution<double> band(std::nextafter((n - 1) * (1.0 - h) * f_max, 1e9), n * f_max);
    int state = n;
    for (int i = 0; i < 5000; ++i) {
      state = HysteresisState(band(rng), f_max, 3, state, h);
      ASSERT_EQ(state, n);
    }
  }
}

TEST(HysteresisState, NoForceAtSupplyPressureRecruitsEverything) {
  // F_max <= 0 (at or beyond the model's free strain): n = N, E23, for every band.
  for (double h : {0.0, 0.3, 0.9}) {
    for (int previous = 0; previous <= 3; ++previous) {
      EXPECT_EQ(HysteresisState(10.0, 0.0, 3, previous, h), 3);
      EXPECT_EQ(HysteresisState(10.0, -1.0, 3, previous, h), 3);
    }
  }
}

// ---------------------------------------------------------------- commands

TEST(BundleSwitching, DefaultsAreCommandBundleBitForBit) {
  const Actuator model = UnderEpsModel();
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    const BundleSpec spec{scheme, 3, 600e3};
    BundleSwitching rule;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> force(-50.0, 500.0), strain(-0.05, 0.2);
    BundleCommand previous_rule, previous_plain;
    for (int i = 0; i < 3000; ++i) {
      const double f = force(rng), eps = strain(rng);
      const BundleCommand a = rule.Command(model, spec, f, eps, i * 1e-3, &previous_rule);
      const BundleCommand b = CommandBundle(model, spec, f, eps, &previous_plain);
      ExpectSameCommand(a, b);
      previous_rule = a;
      previous_plain = b;
    }
  }
}

TEST(BundleSwitching, SimulationPathGivesTheStudiesCommands) {
  // The simulator's form (BundleModel's cached terms at P_sys, extrapolated warm start)
  // against the studies' form (terms rebuilt, start from the previous command) over a
  // demand that rises and falls through every state, with a band and a dwell: the same
  // states, and the pressures to the solver's tolerance (1e-10 relative in P).
  const Actuator model = UnderEpsModel();
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    const BundleSpec spec{scheme, 3, 600e3};
    const BundleModel bundle(model, spec);
    const double f_max = model.MaxForce(spec.supply_pressure_pa, kStrain);
    BundleSwitching studies(SwitchingRule{0.2, 0.05}), simulation(SwitchingRule{0.2, 0.05});
    PressureWarmStart warm;
    BundleCommand previous;
    int changes = 0, in_band = 0, solved = 0;
    for (int k = 0; k < 4000; ++k) {
      const double t = 1e-3 * k;
      const double f = f_max * (1.4 + 1.7 * std::sin(2.0 * std::numbers::pi * t / 1.3));  // -0.3 .. 3.1 F_max
      const double eps = kStrain + 0.02 * std::sin(2.0 * std::numbers::pi * t / 0.9);
      const BundleCommand a = studies.Command(model, spec, f, eps, t, &previous);
      const BundleCommand b = simulation.Command(bundle, f, eps, t, warm);
      ASSERT_EQ(a.active_units, b.active_units) << SchemeName(scheme) << " t " << t;
      EXPECT_EQ(a.controlled_units, b.controlled_units);
      EXPECT_EQ(a.supply_units, b.supply_units);
      EXPECT_EQ(a.reachable, b.reachable);
      EXPECT_NEAR(b.controlled_pressure_pa, a.controlled_pressure_pa, 1e-9 * a.controlled_pressure_pa)
          << SchemeName(scheme) << " t " << t;
      changes += k > 0 && a.active_units != previous.active_units;
      in_band += f > 0.0 && a.active_units > RecruitmentState(f, model.MaxForce(spec.supply_pressure_pa, eps), 3);
      solved += a.controlled_pressure_pa > 0.0 && a.controlled_pressure_pa < spec.supply_pressure_pa;
      previous = a;
    }
    EXPECT_GT(solved, 1000) << SchemeName(scheme);
    if (scheme != RecruitmentScheme::kSemu) {
      EXPECT_GT(changes, 10) << SchemeName(scheme);
      EXPECT_GT(in_band, 100) << SchemeName(scheme);
    }
  }
}

TEST(BundleSwitching, OrderlyInsideTheBandClampsAtTheModelThreshold) {
  const Actuator model = UnderEpsModel();
  const BundleSpec spec{RecruitmentScheme::kOrderly, 3, 600e3};
  const double f_max = model.MaxForce(600e3, kStrain);
  const double h = 0.3;
  BundleSwitching rule(SwitchingRule{h, 0.0});
  rule.Command(model, spec, 2.5 * f_max, kStrain, 0.0, nullptr);  // state 3
  ASSERT_EQ(rule.state(), 3);
  // 2 (1 - h) F_max < F_des < 2 F_max: state 3 held, the remainder F_des - 2 F_max < 0.
  for (double fraction : {0.75, 0.85, 0.95}) {
    const double f_des = 2.0 * fraction * f_max;
    const BundleCommand c = rule.Command(model, spec, f_des, kStrain, 1e-3, nullptr);
    EXPECT_EQ(c.active_units, 3);
    EXPECT_EQ(c.supply_units, 2);
    EXPECT_EQ(c.controlled_units, 1);
    EXPECT_EQ(c.controlled_pressure_pa, model.ThresholdPressure(kStrain, 600e3));
    // The controller's own model produces (n-1) F_max: it over-produces by (n-1) F_max - F_des.
    EXPECT_NEAR(BundleForce(model, c, kStrain) - f_des, 2.0 * f_max - f_des, 1e-9 * f_max);
  }
  // Batch in the band: 3 MUs at 3 F_c(P) = F_des (E24), the model meets the demand exactly.
  const BundleSpec batch{RecruitmentScheme::kBatch, 3, 600e3};
  BundleSwitching batch_rule(SwitchingRule{h, 0.0});
  batch_rule.Command(model, batch, 2.5 * f_max, kStrain, 0.0, nullptr);
  const BundleCommand c = batch_rule.Command(model, batch, 1.6 * f_max, kStrain, 1e-3, nullptr);
  EXPECT_EQ(c.active_units, 3);
  EXPECT_NEAR(BundleForce(model, c, kStrain), 1.6 * f_max, 1e-8 * f_max);
}

TEST(BundleSwitching, DwellPostponesDownSwitchesOnlyToExactlyTdAfterTheLastChange) {
  const Actuator model = UnderEpsModel();
  const double f_max = model.MaxForce(600e3, kStrain);
  const double Ts = 1e-3, t_d = 0.05;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleSpec spec{scheme, 3, 600e3};
    BundleSwitching rule(SwitchingRule{0.0, t_d});
    // k = 0: state 1 (initial, not a change); k = 10: up to 3 at once (never delayed).
    std::vector<int> states;
    for (long k = 0; k <= 200; ++k) {
      double f = 0.5 * f_max;
      if (k >= 10) f = 2.5 * f_max;              // asks for 3
      if (k >= 20) f = 1.5 * f_max;              // asks for 2: down, postponed to k = 10 + 50
      if (k >= 70) f = 0.5 * f_max;              // asks for 1: down, postponed to k = 60 + 50
      if (k == 130) f = 2.5 * f_max;             // up at once, within the dwell of the change at k = 110
      if (k >= 131 && k < 140) f = 0.5 * f_max;  // down again: waits until k = 130 + 50
      if (k >= 140) f = -1.0;                    // venting at once, inside the dwell
      if (k >= 150) f = 2.5 * f_max;             // up from vented at once
      if (k >= 151) f = 0.5 * f_max;             // down: waits until k = 150 + 50
      states.push_back(rule.Command(model, spec, f, kStrain, static_cast<double>(k) * Ts, nullptr).active_units);
    }
    EXPECT_EQ(states[0], 1);
    EXPECT_EQ(states[9], 1);
    EXPECT_EQ(states[10], 3);  // up-switch not delayed
    EXPECT_EQ(states[59], 3);  // 49 samples after the change: still held
    EXPECT_EQ(states[60], 2);  // exactly t_d after the change at k = 10
    EXPECT_EQ(states[109], 2);
    EXPECT_EQ(states[110], 1);  // t_d after the change at k = 60
    EXPECT_EQ(states[130], 3);  // up-switch inside the dwell: at once
    EXPECT_EQ(states[139], 3);
    EXPECT_EQ(states[140], 0);  // venting inside the dwell: at once
    EXPECT_EQ(states[150], 3);  // up from vented: at once
    EXPECT_EQ(states[199], 3);
    EXPECT_EQ(states[200], 1);  // t_d after the change at k = 150
    // Without the dwell every down-switch happens at the demand's sample.
    BundleSwitching plain(SwitchingRule{});
    EXPECT_EQ(plain.Command(model, spec, 2.5 * f_max, kStrain, 0.0, nullptr).active_units, 3);
    EXPECT_EQ(plain.Command(model, spec, 0.5 * f_max, kStrain, Ts, nullptr).active_units, 1);
  }
}

// ---------------------------------------------------------------- closed loop

struct StateTrace : TraceSink {
  std::vector<TraceSample> samples;
  void Record(const TraceSample& s) override { samples.push_back(s); }
};

SimulationConfig UnderEpsLift36(RecruitmentScheme scheme, SwitchingRule rule) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.controller_model = SpecForScenario(ModelScenario::kUnderEps, 1.0);  // without c_SF
  c.scheme = scheme;
  c.trajectory = LiftTrajectory{0.0, 36.0 * kDeg, 20.0};
  c.switching = rule;
  return c;
}

TEST(SwitchingClosedLoop, ZeroBandThroughTheRulePathIsE23) {
  // The X1-X4 code path (rule active through a dwell far below one sample) with h = 0
  // reproduces E23 exactly, chatter included.
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const SimulationResult e23 = Simulate(UnderEpsLift36(scheme, {}));
    const SimulationResult rule = Simulate(UnderEpsLift36(scheme, SwitchingRule{0.0, 1e-12}));
    ASSERT_TRUE(SwitchingRule({0.0, 1e-12}).active());
    // Both paths solve each pressure from the same extrapolated warm start with the same
    // cached terms (issue 12), so the results are the same bit for bit.
    EXPECT_EQ(e23.switches_plus, rule.switches_plus);
    EXPECT_EQ(e23.reversals_plus, rule.reversals_plus);
    EXPECT_EQ(e23.chatter, rule.chatter);
    ASSERT_EQ(e23.transitions.size(), rule.transitions.size());
    for (size_t i = 0; i < e23.transitions.size(); ++i) EXPECT_EQ(e23.transitions[i].t_s, rule.transitions[i].t_s);
    for (const auto& [a, b] : {std::pair{e23.efficiency, rule.efficiency}, std::pair{e23.IAE_rad_s, rule.IAE_rad_s},
                               std::pair{e23.E_in_J, rule.E_in_J}, std::pair{e23.W_out_J, rule.W_out_J}}) {
      EXPECT_EQ(a, b) << SchemeName(scheme);
    }
    EXPECT_GT(e23.switches_plus, 0);
  }
}

TEST(SwitchingClosedLoop, UnderEpsLift36ChattersWithoutABandAndNotWithOne) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const SimulationResult none = Simulate(UnderEpsLift36(scheme, {}));
    EXPECT_TRUE(none.chatter) << SchemeName(scheme);
    // The smallest chatter-free h on a grid of 0.01 (the design curve's method, by scan).
    double tuned = -1.0;
    for (int i = 1; i <= 50 && tuned < 0.0; ++i) {
      if (!Simulate(UnderEpsLift36(scheme, SwitchingRule{0.01 * i, 0.0})).chatter) tuned = 0.01 * i;
    }
    ASSERT_GT(tuned, 0.0) << SchemeName(scheme) << ": no h <= 0.5 removes the chatter";
    StateTrace trace;
    const SimulationResult banded = Simulate(UnderEpsLift36(scheme, SwitchingRule{tuned, 0.0}), &trace);
    EXPECT_FALSE(banded.chatter) << SchemeName(scheme) << " h " << tuned;
    EXPECT_LT(banded.reversals_plus, none.reversals_plus);
    // Inside the band the state never drops: every down-switch of the + bundle happens with
    // F_des below (n_new)(1 - h) F_max of the controller model at that sample's strain, and
    // a state above E23's is held only while F_des > (n - 1)(1 - h) F_max.
    const Actuator model = BuildControllerModel(testing::LatexActuator(), SpecForScenario(ModelScenario::kUnderEps));
    int drops = 0, held = 0;
    for (size_t k = 1; k < trace.samples.size(); ++k) {
      const TraceSample& s = trace.samples[k];
      const int prev = trace.samples[k - 1].n_plus;
      const double f_des = s.F_tot_n;
      const double eps = testing::kPulleyRadiusM * s.theta_rad / model.geometry().l0_m;  // E4, E21
      const double f_max = model.MaxForce(600e3, eps);
      if (!(f_des > 0.0) || !(f_max > 0.0)) continue;
      if (s.n_plus < prev) {
        ++drops;
        EXPECT_LE(f_des, (prev - 1) * (1.0 - tuned) * f_max * (1.0 + 1e-12)) << "t " << s.t_s;
      }
      if (s.n_plus == prev && prev > RecruitmentState(f_des, f_max, 3)) {
        ++held;
        EXPECT_GT(f_des, (prev - 1) * (1.0 - tuned) * f_max * (1.0 - 1e-12)) << "t " << s.t_s;
      }
    }
    EXPECT_GT(held, 0) << "the band never held a state: the test would pass vacuously";
    (void)drops;
  }
}

}  // namespace
}  // namespace famvr
