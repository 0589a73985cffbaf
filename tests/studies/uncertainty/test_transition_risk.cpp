// Static transition risk (docs/model.md section 15, X19): the fast classification agrees with a
// direct count through the transition-map code (studies/maps, an independent evaluation of the
// one-sided limits); a noise-free fit has no jump up at c_SF >= 1.01.

#include "studies/uncertainty/transition_risk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fitting/actuator_fit.h"
#include "fitting/characterization_csv.h"
#include "fitting/synthetic_characterization.h"
#include "studies/maps/transition_map.h"
#include "studies/sampling/fit_distribution.h"
#include "studies/sampling/wilson_interval.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

ActuatorData LatexData() {
  ActuatorData d;
  d.name = "latex";
  d.actuator = testing::LatexActuator();
  d.pressure_max_pa = 700e3;
  return d;
}

FitDistribution FitOf(const CharacterizationData& data) {
  const FitSummary fit = FitCharacterization(data, FitOptions{});
  return FitDistribution::FromCurves(data.source, LatexData(), fit.blocked_force->curve, fit.blocked_force->covariance,
                                     fit.free_strain->curve, fit.free_strain->covariance);
}

TransitionOutcome FromTransitionMap(const MapTransition& t) {
  if (t.direction == JumpDirection::kIncrease) return TransitionOutcome::kJumpUp;
  if (t.direction == JumpDirection::kDecrease) return TransitionOutcome::kJumpDown;
  if (t.dwell_width_n > 0.0) return TransitionOutcome::kDwell;
  return TransitionOutcome::kNone;
}

TEST(WilsonInterval, ClosedForms) {
  // k = 0: upper bound z^2 / (n + z^2).
  const ProportionInterval zero = WilsonInterval(0, 100);
  EXPECT_NEAR(zero.low, 0.0, 1e-15);
  EXPECT_NEAR(zero.high, kWilsonZ95 * kWilsonZ95 / (100 + kWilsonZ95 * kWilsonZ95), 1e-15);
  // k = n / 2: symmetric about 1/2 with half width z sqrt(1/(4n) + z^2/(4n^2)) / (1 + z^2/n).
  const ProportionInterval half = WilsonInterval(50, 100);
  EXPECT_NEAR(half.low + half.high, 1.0, 1e-15);
  const double z2 = kWilsonZ95 * kWilsonZ95;
  EXPECT_NEAR(half.high - 0.5, kWilsonZ95 * std::sqrt(0.25 / 100 + z2 / 40000) / (1 + z2 / 100), 1e-15);
}

TEST(TransitionRisk, AgreesWithADirectCountThroughTheTransitionMap) {
  const CharacterizationData data =
      ReadCharacterizationCsv(std::string(FAMVR_SOURCE_DIR) + "/data/latex_characterization.csv");
  const FitDistribution fit = FitOf(data);
  const long n = 1500;
  const std::vector<Actuator> draws = fit.DrawMany(20240611, n, 2, nullptr);
  TransitionRiskOptions options;
  options.strains = {0.02, 0.08, 0.15, 0.22};
  options.c_SF = {0.98, 1.0, 1.01, 1.03};
  const std::vector<TransitionRiskRow> rows = ComputeTransitionRisk(fit.nominal().actuator, draws, options);
  ASSERT_EQ(rows.size(), options.c_SF.size() * 2 * 2 * options.strains.size());
  int uncertain_rows = 0;  // rows where the draws disagree (0 < p < 1): the comparison is not trivial there
  for (const TransitionRiskRow& row : rows) {
    const Actuator model = BuildControllerModel(fit.nominal().actuator, ControllerModelSpec{false, 1.0, 1.0, row.c_SF});
    const BundleSpec spec{row.scheme, 3, 600e3};
    long up = 0, down = 0, dwell = 0, none = 0;
    for (const Actuator& truth : draws) {
      const TransitionAnalysis a = AnalyzeTransitions(truth, model, spec, row.strain);
      ASSERT_EQ(a.transitions.size(), 2u) << "strain " << row.strain;
      switch (FromTransitionMap(a.transitions[row.from_state - 1])) {
        case TransitionOutcome::kJumpUp:
          ++up;
          break;
        case TransitionOutcome::kJumpDown:
          ++down;
          break;
        case TransitionOutcome::kDwell:
          ++dwell;
          break;
        case TransitionOutcome::kNone:
          ++none;
          break;
      }
    }
    EXPECT_EQ(up + down + dwell + none, n);
    EXPECT_EQ(row.jump_up + row.jump_down + row.dwell + row.none, n);
    const std::string where = std::string(SchemeName(row.scheme)) + " " + std::to_string(row.from_state) + " strain " +
                              std::to_string(row.strain) + " c_SF " + std::to_string(row.c_SF);
    // The direct count lies in the Wilson interval of the static estimate (X17) ...
    const ProportionInterval p = WilsonInterval(row.jump_up, n);
    EXPECT_GE(static_cast<double>(up) / n, p.low) << where;
    EXPECT_LE(static_cast<double>(up) / n, p.high) << where;
    // ... and the classifications agree draw for draw up to borderline cases.
    EXPECT_LE(std::abs(up - row.jump_up), 2) << where;
    EXPECT_LE(std::abs(down - row.jump_down), 2) << where;
    EXPECT_LE(std::abs(dwell - row.dwell), 2) << where;
    if (row.jump_up > 0 && row.jump_up < n) ++uncertain_rows;
  }
  EXPECT_GE(uncertain_rows, 4);
}

TEST(TransitionRisk, NoiseFreeFitHasNoJumpUpFromCsf101) {
  SyntheticOptions synthetic;
  synthetic.force_sigma_n = 0.0;
  synthetic.strain_sigma = 0.0;
  synthetic.repeats = 1;
  CharacterizationData data = SynthesizeCharacterization(testing::LatexActuator(), synthetic);
  data.source = "noise-free";
  const FitDistribution fit = FitOf(data);
  // The covariance is negligible: the draws' free strain within 1e-9 of the truth.
  const std::vector<Actuator> draws = fit.DrawMany(5, 500, 2, nullptr);
  for (const Actuator& a : draws) EXPECT_NEAR(a.FreeStrain(400e3), testing::LatexActuator().FreeStrain(400e3), 1e-9);
  TransitionRiskOptions options;
  for (int i = 0; i <= 40; ++i) options.strains.push_back(0.30 * i / 40);
  options.c_SF = {1.01, 1.02, 1.05, 1.1, 1.2, 1.5};
  for (const TransitionRiskRow& row : ComputeTransitionRisk(fit.nominal().actuator, draws, options)) {
    EXPECT_EQ(row.jump_up, 0) << SchemeName(row.scheme) << " strain " << row.strain << " c_SF " << row.c_SF;
  }
  // Below 1 the controller under-estimates the free strain: jump up (the check can fail).
  options.c_SF = {0.99};
  long up = 0;
  for (const TransitionRiskRow& row : ComputeTransitionRisk(fit.nominal().actuator, draws, options)) up += row.jump_up;
  EXPECT_GT(up, 0);
}

}  // namespace
}  // namespace famvr
