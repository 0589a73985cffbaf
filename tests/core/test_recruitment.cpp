// Recruitment schemes E20, E22-E25 and bundle forces E27, E28; controller
// models of docs/model.md section 7.

#include "core/recruitment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/controller_model.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::kSupplyPressurePa;
using testing::LatexActuator;

TEST(RecruitmentState, E23) {
  EXPECT_EQ(RecruitmentState(10.0, 100.0, 3), 1);
  EXPECT_EQ(RecruitmentState(100.0, 100.0, 3), 1);
  EXPECT_EQ(RecruitmentState(100.1, 100.0, 3), 2);
  EXPECT_EQ(RecruitmentState(250.0, 100.0, 3), 3);
  EXPECT_EQ(RecruitmentState(1000.0, 100.0, 3), 3);
  EXPECT_EQ(RecruitmentState(1e-9, 100.0, 3), 1);
  EXPECT_EQ(RecruitmentState(10.0, 0.0, 3), 3);  // F_max <= 0: all units
}

// RecruitmentState counts comparisons instead of taking a ceil (issue 12): the same n as E23
// written out, clamp(ceil(F_des / F_max), 1, N), at the recruitment thresholds themselves
// (F_des / F_max an integer), one ulp either side of them, between them and beyond N.
TEST(RecruitmentState, EqualsTheCeilOfE23AtAndAroundEveryThreshold) {
  const auto e23 = [](double desired, double max_unit, int units) {
    return static_cast<int>(std::clamp(std::ceil(desired / max_unit), 1.0, static_cast<double>(units)));
  };
  int cases = 0;
  for (const double max_unit : {100.0, 371.0, 0.1, 1e-7, 3.0e5}) {
    for (int units = 1; units <= kMaxUnitsPerBundle; ++units) {
      for (int k = 0; k <= units + 2; ++k) {
        const double threshold = k * max_unit;
        for (const double desired : {threshold, std::nextafter(threshold, 0.0), std::nextafter(threshold, 1e300),
                                     threshold + 0.5 * max_unit, threshold + 0.999 * max_unit}) {
          if (!(desired > 0.0)) continue;
          ASSERT_EQ(RecruitmentState(desired, max_unit, units), e23(desired, max_unit, units))
              << "F_des " << desired << " F_max " << max_unit << " N " << units;
          ++cases;
        }
      }
    }
  }
  EXPECT_GT(cases, 1000);
  EXPECT_EQ(RecruitmentState(1e300, 1e-300, 3), 3);  // F_des / F_max = inf: N
}

class Schemes : public ::testing::TestWithParam<RecruitmentScheme> {};

TEST_P(Schemes, MatchedModelDeliversTheDesiredForce) {
  const Actuator actuator = LatexActuator();
  const BundleSpec spec{GetParam(), 3, kSupplyPressurePa};
  for (double eps : {-0.05, 0.0, 0.1, 0.15, 0.2}) {
    const double full = 3 * actuator.MaxForce(kSupplyPressurePa, eps);
    for (double fraction = 0.01; fraction < 1.0; fraction += 0.03) {
      const double desired = fraction * full;
      const BundleCommand command = CommandBundle(actuator, spec, desired, eps);
      ASSERT_TRUE(command.reachable);
      EXPECT_NEAR(BundleForce(actuator, command, eps), desired, 1e-9 * desired) << eps << " " << fraction;
    }
  }
}

TEST_P(Schemes, VentsForNonPositiveForceAndSaturatesBeyondFullBundle) {
  const Actuator actuator = LatexActuator();
  const BundleSpec spec{GetParam(), 3, kSupplyPressurePa};
  const BundleCommand vented = CommandBundle(actuator, spec, -5.0, 0.1);
  EXPECT_EQ(vented.active_units, 0);
  EXPECT_EQ(vented.ConnectedUnits(), 0);
  EXPECT_EQ(BundleForce(actuator, vented, 0.1), 0.0);
  const BundleCommand saturated = CommandBundle(actuator, spec, 1e4, 0.1);
  EXPECT_FALSE(saturated.reachable);
  EXPECT_EQ(saturated.active_units, 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(saturated.UnitPressure(i), kSupplyPressurePa);
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, Schemes,
                         ::testing::Values(RecruitmentScheme::kSemu, RecruitmentScheme::kBatch,
                                           RecruitmentScheme::kOrderly),
                         [](const auto& info) { return std::string(SchemeName(info.param)); });

TEST(Recruitment, OrderlyAndBatchUnitPressures) {
  const Actuator actuator = LatexActuator();
  const double eps = 0.15;
  const double f_max = actuator.MaxForce(kSupplyPressurePa, eps);
  const double desired = 1.5 * f_max;  // state 2

  const BundleCommand orderly =
      CommandBundle(actuator, {RecruitmentScheme::kOrderly, 3, kSupplyPressurePa}, desired, eps);
  EXPECT_EQ(orderly.active_units, 2);
  EXPECT_EQ(orderly.UnitPressure(0), kSupplyPressurePa);
  EXPECT_GT(orderly.UnitPressure(1), 0.0);
  EXPECT_LT(orderly.UnitPressure(1), kSupplyPressurePa);
  EXPECT_EQ(orderly.UnitPressure(2), 0.0);
  EXPECT_NEAR(actuator.Force(orderly.UnitPressure(1), eps), 0.5 * f_max, 1e-9 * f_max);  // E25

  const BundleCommand batch = CommandBundle(actuator, {RecruitmentScheme::kBatch, 3, kSupplyPressurePa}, desired, eps);
  EXPECT_EQ(batch.active_units, 2);
  EXPECT_EQ(batch.UnitPressure(0), batch.UnitPressure(1));
  EXPECT_EQ(batch.UnitPressure(2), 0.0);
  EXPECT_NEAR(actuator.Force(batch.UnitPressure(0), eps), 0.75 * f_max, 1e-9 * f_max);  // E24

  const BundleCommand semu = CommandBundle(actuator, {RecruitmentScheme::kSemu, 3, kSupplyPressurePa}, desired, eps);
  EXPECT_EQ(semu.active_units, 3);
  EXPECT_EQ(semu.ConnectedUnits(), 3);
  EXPECT_NEAR(3 * actuator.Force(semu.UnitPressure(0), eps), desired, 1e-9 * desired);  // E20
}

TEST(Recruitment, WarmStartGivesTheSameAnswer) {
  const Actuator actuator = LatexActuator();
  const BundleSpec spec{RecruitmentScheme::kBatch, 3, kSupplyPressurePa};
  const BundleCommand cold = CommandBundle(actuator, spec, 150.0, 0.12);
  BundleCommand previous = cold;
  previous.controlled_pressure_pa *= 1.05;
  const BundleCommand warm = CommandBundle(actuator, spec, 150.0, 0.12, &previous);
  EXPECT_NEAR(warm.controlled_pressure_pa, cold.controlled_pressure_pa, 1e-9 * cold.controlled_pressure_pa);
}

TEST(Recruitment, ExtrapolatedWarmStartGivesTheSameAnswer) {
  // The simulation step's CommandBundle (P_sys terms cached, warm start extrapolated
  // from the last two samples) agrees with the cold solve of the studies' CommandBundle,
  // for every scheme along a smoothly varying demand with state changes in between.
  const Actuator actuator = LatexActuator();
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    const BundleSpec spec{scheme, 3, kSupplyPressurePa};
    const BundleModel bundle(actuator, spec);
    PressureWarmStart warm;
    int solved = 0;
    for (int k = 0; k < 400; ++k) {
      const double eps = 0.12 + 0.03 * std::sin(0.01 * k);
      const double desired = 20.0 + 2.0 * k;  // 20 ... 818 N: from 1 to 3 MUs and saturation
      const BundleCommand cold = CommandBundle(actuator, spec, desired, eps);
      const BundleCommand fast = CommandBundle(bundle, desired, eps, warm);
      EXPECT_EQ(fast.active_units, cold.active_units) << k;
      EXPECT_EQ(fast.supply_units, cold.supply_units) << k;
      EXPECT_EQ(fast.reachable, cold.reachable) << k;
      EXPECT_NEAR(fast.controlled_pressure_pa, cold.controlled_pressure_pa, 1e-9 * cold.controlled_pressure_pa) << k;
      solved += fast.reachable && fast.controlled_pressure_pa < kSupplyPressurePa;
    }
    EXPECT_GT(solved, 100) << SchemeName(scheme);
  }
}

TEST(Recruitment, WarmStartExtrapolatesTheLastTwoSolvedPressures) {
  PressureWarmStart warm;
  EXPECT_EQ(warm.Guess(2), -1.0);  // nothing solved yet
  warm.Record(2, true, 300e3);
  EXPECT_EQ(warm.Guess(2), 300e3);
  EXPECT_EQ(warm.Guess(1), -1.0);  // another state
  warm.Record(2, true, 310e3);
  EXPECT_EQ(warm.Guess(2), 320e3);  // 2 P_{k-1} - P_{k-2}
  warm.Record(2, false, 600e3);     // saturated: restart
  EXPECT_EQ(warm.Guess(2), -1.0);
  warm.Record(3, true, 200e3);
  EXPECT_EQ(warm.Guess(3), 200e3);
}

TEST(ControllerModel, ScenarioScales) {
  const Actuator truth = LatexActuator();
  const double p = 300e3;
  EXPECT_EQ(ParseScenario("over_eps"), ModelScenario::kOverEps);
  EXPECT_FALSE(ParseScenario("sideways").has_value());
  for (ModelScenario scenario : kAllScenarios) {
    EXPECT_EQ(ParseScenario(ScenarioKey(scenario)), scenario);
    const ControllerModelSpec spec = SpecForScenario(scenario, 1.1);
    const Actuator model = BuildControllerModel(truth, spec);
    if (spec.uncorrected) {
      EXPECT_NEAR(model.KappaF(p) / spec.s_F, 1.0, 1e-12);
      continue;
    }
    EXPECT_NEAR(model.BlockedForce(p), spec.s_F * truth.BlockedForce(p), 1e-9);
    EXPECT_NEAR(model.FreeStrain(p), spec.s_eps * 1.1 * truth.FreeStrain(p), 1e-12);
  }
  const ControllerModelSpec under_eps = SpecForScenario(ModelScenario::kUnderEps);
  EXPECT_EQ(under_eps.s_eps, 0.9);
  EXPECT_EQ(under_eps.s_F, 1.0);
}

}  // namespace
}  // namespace famvr
