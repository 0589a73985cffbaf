// Static transition risk (docs/model.md section 15, X19): the fast classification agrees with a
// direct count through the transition-map code (studies/maps, an independent evaluation of the
// one-sided limits); a noise-free fit has no jump up at c_SF >= 1.01; the jump's median, 95th
// percentile and thresholded probability on a hand-checked case; the Wilson and Clopper-Pearson
// bounds' closed forms; the Boost bisections agree with the core threshold pressure.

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

TEST(ClopperPearson, ClosedFormsAndExactCoverage) {
  // k = 0: P(K = 0 | p) = (1 - p)^n = a at the bound: 1 - a^(1/n) (one-sided, a = 0.05).
  for (long n : {1L, 10L, 14L, 200L}) {
    EXPECT_NEAR(ClopperPearsonUpper(0, n), 1.0 - std::pow(0.05, 1.0 / static_cast<double>(n)), 1e-12) << n;
  }
  EXPECT_EQ(ClopperPearsonUpper(5, 5), 1.0);
  // k = 2 of n = 10: at the bound p_U the binomial CDF P(K <= 2) is exactly a (summed by hand here).
  const double pu = ClopperPearsonUpper(2, 10);
  const double q = 1.0 - pu;
  const double cdf = std::pow(q, 10) + 10 * pu * std::pow(q, 9) + 45 * pu * pu * std::pow(q, 8);
  EXPECT_NEAR(cdf, 0.05, 1e-10);
  // The one-sided 95 % bound lies below the two-sided 95 % one (1 - 0.025^(1/n) at k = 0) and, at k = 0,
  // below Wilson's z^2 / (n + z^2) for n >= 4.
  EXPECT_LT(ClopperPearsonUpper(0, 200), 1.0 - std::pow(0.025, 1.0 / 200));
  EXPECT_LT(ClopperPearsonUpper(0, 200), WilsonInterval(0, 200).high);
}

TEST(TransitionRisk, SortedQuantileInterpolatesLinearly) {
  const std::vector<double> v = {-1.0, 0.0, 2.0, 5.0, 10.0};
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.95), 5.0 + 0.8 * (10.0 - 5.0));  // position 0.95 x 4 = 3.8
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.0), -1.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 1.0), 10.0);
  EXPECT_TRUE(std::isnan(SortedQuantile({}, 0.5)));
}

TEST(TransitionRisk, JumpSizeQuantilesAndThresholdOnAHandCheckedCase) {
  // Orderly 1 -> 2 at eps = 0.15 with c_SF = 0.95: the controller under-estimates the free strain,
  // so its threshold P_th,M is above the plant's and the new MU starts at T(P_th,M, eps) > 0 (E25):
  // the jump is T(P_th,M) exactly. Plants with F_fit scaled by s scale that force by s (E15 is linear
  // in kappa_F): jumps s J0 for s = 0.9, 1, 1.2.
  const Actuator nominal = testing::LatexActuator();
  const double eps = 0.15, p_sys = 600e3, c_SF = 0.95;
  const Actuator model(nominal.geometry(), nominal.blocked_force_fit(), nominal.free_strain_fit().Scaled(c_SF));
  const double p_th_model = model.ThresholdPressure(eps, p_sys);  // core's own root finder
  const double j0 = nominal.Force(p_th_model, eps);
  ASSERT_GT(j0, 1.0);
  std::vector<Actuator> draws;
  for (double s : {1.2, 0.9, 1.0}) {
    draws.emplace_back(nominal.geometry(), nominal.blocked_force_fit().Scaled(s), nominal.free_strain_fit());
  }
  TransitionRiskOptions options;
  options.strains = {eps};
  options.c_SF = {c_SF};
  options.units = 2;
  options.min_jump_n = 1.05 * j0;  // only the s = 1.2 plant's jump is above
  const std::vector<TransitionRiskRow> rows = ComputeTransitionRisk(nominal, draws, options);
  ASSERT_EQ(rows.size(), 2u);  // batch, orderly
  const TransitionRiskRow& orderly = rows[1];
  ASSERT_EQ(orderly.scheme, RecruitmentScheme::kOrderly);
  EXPECT_EQ(orderly.jump_up, 3);
  EXPECT_NEAR(orderly.jump_median_n, j0, 1e-6 * j0);
  EXPECT_NEAR(orderly.jump_p95_n, (1.0 + 0.9 * 0.2) * j0, 1e-6 * j0);  // sorted 0.9, 1, 1.2: position 1.9
  EXPECT_EQ(orderly.jump_up_above, 1);
  EXPECT_DOUBLE_EQ(orderly.min_jump_n, 1.05 * j0);
  // The default threshold: 1 % of the state's F_max, 1 x M(P_sys, eps).
  options.min_jump_n = std::nan("");
  const TransitionRiskRow d = ComputeTransitionRisk(nominal, draws, options)[1];
  EXPECT_DOUBLE_EQ(d.min_jump_n, 0.01 * model.MaxForce(p_sys, eps));
  EXPECT_DOUBLE_EQ(d.state_max_force_n, model.MaxForce(p_sys, eps));
  long expected_above = 0;
  for (double s : {0.9, 1.0, 1.2}) expected_above += s * j0 > d.min_jump_n;
  EXPECT_EQ(d.jump_up_above, expected_above);
  // State k = 2 of three MUs: the state's F_max is 2 M(P_sys, eps) (the control signal at 2 -> 3).
  options.units = 3;
  const std::vector<TransitionRiskRow> three = ComputeTransitionRisk(nominal, draws, options);
  ASSERT_EQ(three.size(), 4u);  // batch 1, 2; orderly 1, 2
  EXPECT_EQ(three[3].from_state, 2);
  EXPECT_DOUBLE_EQ(three[3].min_jump_n, 0.01 * 2.0 * model.MaxForce(p_sys, eps));
  EXPECT_NEAR(three[3].jump_median_n, j0, 1e-6 * j0);  // orderly: the new MU's T(P_th,M) again
}

TEST(TransitionRisk, BoostBisectionsAgreeWithTheCoreThresholdPressure) {
  const Actuator a = testing::LatexActuator();
  for (double eps : {0.0, 0.05, 0.15, 0.25}) {
    const double boost = ThresholdPressureByBisection(a, eps, 600e3);
    EXPECT_NEAR(boost, a.ThresholdPressure(eps, 600e3), 1e-6) << eps;
    EXPECT_GT(a.FreeStrain(boost), eps);  // the upper end of the bracket: just above the threshold
  }
  EXPECT_TRUE(std::isinf(ThresholdPressureByBisection(a, 0.9, 600e3)));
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
