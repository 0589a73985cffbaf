// The robust c_SF (docs/model.md section 15, X17, X18) through the sweep engine: a noise-free fit
// gives a robust c_SF within one search step of 1; the chatter probability and the robust c_SF
// do not decrease as the data's noise grows; the quasi-static crossings of a lift are where the
// gravity load equals k F_max (E18, E22); the static safe c_SF of the lab plan does not
// decrease with the noise and is deterministic under the seed; X17 counts draws (a draw chatters
// when any trajectory does) on a hand table; X18 decides on the one-sided Clopper-Pearson upper
// bound (closed form 1 - 0.05^(1/n) at 0 of n), not the point estimate; X24's calibration on a
// known truth.

#include "studies/uncertainty/robust_csf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "core/pid_controller.h"
#include "fitting/actuator_fit.h"
#include "fitting/synthetic_characterization.h"
#include "studies/io/study_file.h"
#include "studies/uncertainty/characterization_plan.h"
#include "tests/support/cli_runner.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

ActuatorData LatexData() {
  ActuatorData d;
  d.name = "latex";
  d.actuator = testing::LatexActuator();
  d.pressure_max_pa = 600e3;  // used up to P_sys (the Latex eps_fit is nearly flat at 700 kPa)
  return d;
}

FitDistribution SyntheticFit(double noise_scale, std::uint64_t seed) {
  SyntheticOptions synthetic;
  synthetic.seed = seed;
  synthetic.repeats = 3;  // 42 points, as data/latex_characterization.csv
  synthetic.force_sigma_n = 2.0 * noise_scale;
  synthetic.strain_sigma = 0.002 * noise_scale;
  CharacterizationData data = SynthesizeCharacterization(testing::LatexActuator(), synthetic);
  data.source = "synthetic";
  const FitSummary fit = FitCharacterization(data, FitOptions{});
  return FitDistribution::FromCurves("synthetic", LatexData(), fit.blocked_force->curve, fit.blocked_force->covariance,
                                     fit.free_strain->curve, fit.free_strain->covariance);
}

/// Lifts 0 -> 42 deg (two transitions), batch and orderly, 2 s, short holds.
RobustCsfOptions SmallStudy(const std::string& out, std::vector<double> grid, long draws) {
  nlohmann::json study = {{"scheme", "batch"},
                          {"controller", {{"scenario", "corrected"}, {"c_SF", 1.0}}},
                          {"trajectory",
                           {{"theta_start_deg", 0},
                            {"theta_end_deg", 42},
                            {"duration_s", 2},
                            {"hold_before_s", 0.2},
                            {"hold_after_s", 0.3}}},
                          {"robust_csf",
                           {{"draws", draws},
                            {"seed", 4},
                            {"c_SF", {{"values", grid}}},
                            {"tolerance", 0.005},
                            {"trajectories", {{"grid", {{{"field", "scheme"}, {"values", {"batch", "orderly"}}}}}}}}}};
  RobustCsfOptions o = ParseRobustCsfStudy(ResolveStudyReferences(study, "test_study.json"), "test_study.json");
  o.out_dir = out;
  o.threads = 2;
  o.progress = false;
  return o;
}

class RobustCsfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::UniqueTempPath("robust_csf_", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST(RobustCsfCounting, ADrawChattersWhenAnyOfItsTrajectoriesDoes) {
  // 3 trajectories x 5 draws: draws 0 and 3 chatter on two trajectories, draw 4 on one, 1 and 2 never.
  const std::vector<std::vector<bool>> chatter = {
      {true, false, false, true, false}, {true, false, false, true, true}, {false, false, false, false, false}};
  const ChatterAtCsf p = ChatterOverDraws(1.1, chatter);
  EXPECT_EQ(p.draws, 5);
  EXPECT_EQ(p.chatter, 3);  // draws 0, 3, 4
  EXPECT_EQ(p.runs, 15);
  EXPECT_EQ(p.chatter_runs, 5);
  EXPECT_DOUBLE_EQ(p.p_chatter.p, 3.0 / 5.0);
  // The Wilson interval over the 5 draws, by hand (X17).
  const double z = kWilsonZ95, n = 5.0, ph = 0.6;
  const double center = (ph + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(ph * (1 - ph) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  EXPECT_NEAR(p.p_chatter.low, center - half, 1e-14);
  EXPECT_NEAR(p.p_chatter.high, center + half, 1e-14);
}

TEST(RobustCsfDecision, UsesTheClopperPearsonBoundNotThePointEstimate) {
  // No chatter at c_SF >= 1.05 with n draws: the point estimate 0 is <= any alpha, but the one-sided
  // 95 % Clopper-Pearson bound is 1 - 0.05^(1/n): 0.2589 for n = 10 (above alpha = 0.2: no robust
  // c_SF, issue 29), 0.1926 for n = 14 (below: robust 1.05). Wilson's z^2 / (n + z^2) = 0.2154 at
  // n = 14 would refuse, two-sided Clopper-Pearson 1 - 0.025^(1/14) = 0.2318 too.
  const auto points = [](long n) {
    std::vector<ChatterAtCsf> points;
    for (double c : {1.0, 1.05, 1.1}) {
      std::vector<std::vector<bool>> chatter(2, std::vector<bool>(static_cast<size_t>(n), false));
      if (c == 1.0) chatter[0][0] = true;
      points.push_back(ChatterOverDraws(c, chatter));
    }
    return points;
  };
  const std::vector<ChatterAtCsf> ten = points(10);
  EXPECT_NEAR(ten[1].p_upper_cp, 1.0 - std::pow(0.05, 0.1), 1e-12);
  EXPECT_TRUE(std::isnan(RobustCsfOf(ten, 0.2)));
  const std::vector<ChatterAtCsf> fourteen = points(14);
  EXPECT_NEAR(fourteen[1].p_upper_cp, 1.0 - std::pow(0.05, 1.0 / 14.0), 1e-12);
  EXPECT_EQ(RobustCsfOf(fourteen, 0.2), 1.05);
  // A failing larger grid value excludes the smaller ones; an added (not in-grid) value is skipped.
  std::vector<ChatterAtCsf> gap = fourteen;
  gap[2].p_upper_cp = 0.5;
  EXPECT_TRUE(std::isnan(RobustCsfOf(gap, 0.2)));
  gap[2].in_grid = false;
  EXPECT_EQ(RobustCsfOf(gap, 0.2), 1.05);
}

TEST_F(RobustCsfTest, NoiseFreeFitIsRobustWithinOneStepOfOne) {
  const std::vector<double> grid = {1.0, 1.02, 1.04, 1.06, 1.08, 1.1};
  const RobustCsfSummary s = ComputeRobustCsf(SyntheticFit(0.0, 1), SmallStudy(dir_, grid, 80));
  ASSERT_TRUE(s.found);
  EXPECT_LE(s.robust_c_SF, grid[1]);
  // 80 draws (the trials) and 160 runs at every c_SF; the Clopper-Pearson bound at the answer is <= alpha.
  for (const ChatterAtCsf& p : s.points) {
    EXPECT_EQ(p.draws, 80);
    EXPECT_EQ(p.runs, 160);
  }
  EXPECT_LE(s.At(s.robust_c_SF)->p_upper_cp, 0.05);
  // Every c_SF at or above the answer is chatter-free in every run.
  for (const ChatterAtCsf& p : s.points) {
    if (p.c_SF >= s.robust_c_SF) {
      EXPECT_EQ(p.chatter, 0) << p.c_SF;
    }
  }
  EXPECT_EQ(s.draw_stats.rejected, 0);
}

TEST_F(RobustCsfTest, ChatterAndRobustCsfDoNotDecreaseWithNoise) {
  const std::vector<double> grid = {1.0, 1.03, 1.06, 1.1};
  std::vector<RobustCsfSummary> runs;
  for (double noise : {1.0, 10.0}) {  // 0.002 and 0.02 free-strain noise
    runs.push_back(
        ComputeRobustCsf(SyntheticFit(noise, 77), SmallStudy(dir_ + "/n" + std::to_string(noise), grid, 40)));
  }
  const RobustCsfSummary& low = runs[0];
  const RobustCsfSummary& high = runs[1];
  for (double c : grid) {
    ASSERT_NE(low.At(c), nullptr);
    ASSERT_NE(high.At(c), nullptr);
    EXPECT_GE(high.At(c)->chatter, low.At(c)->chatter) << "c_SF " << c;
  }
  const double r_low = low.found ? low.robust_c_SF : INFINITY;
  const double r_high = high.found ? high.robust_c_SF : INFINITY;
  EXPECT_GE(r_high, r_low);
  // The noise matters: more chatter at 10x the noise.
  long more = 0;
  for (double c : grid) more += high.At(c)->chatter - low.At(c)->chatter;
  EXPECT_GT(more, 0);
}

TEST(QuasiStaticCrossings, TheLiftOfFigure10CrossesTwoTransitionsWhereGravityMeetsKFmax) {
  nlohmann::json study = testing::ShortUnderEpsLiftStudy();
  study["controller"]["scenario"] = "corrected";
  const SimulationConfig config = ParseSimulationConfig(ResolveStudyReferences(study, "s.json"), "s.json");
  const Actuator model = BuildControllerModel(config.truth, config.controller_model);
  const std::vector<LiftCrossing> crossings = QuasiStaticCrossings(config, model);
  ASSERT_EQ(crossings.size(), 2u);
  EXPECT_EQ(crossings[0].from_state, 1);
  EXPECT_EQ(crossings[1].from_state, 2);
  for (const LiftCrossing& x : crossings) {
    const double theta = x.theta_deg * M_PI / 180.0;
    EXPECT_NEAR(x.strain, 0.05 * theta / 0.16, 1e-12);  // E21
    EXPECT_NEAR(GravityCompensationForce(config.arm, theta), x.from_state * model.MaxForce(600e3, x.strain), 1e-6);
    EXPECT_GT(x.theta_deg, 0.0);
    EXPECT_LT(x.theta_deg, 42.0);
  }
  SimulationConfig semu = config;
  semu.scheme = RecruitmentScheme::kSemu;
  EXPECT_TRUE(QuasiStaticCrossings(semu, model).empty());
}

TEST(CharacterizationPlan, TrulySafeIsNoJumpUpOnTheTruthAtTheLiftsCrossings) {
  nlohmann::json lift_study = testing::ShortUnderEpsLiftStudy();  // 0 -> 42 deg, two transitions
  lift_study["controller"]["scenario"] = "corrected";
  const SimulationConfig lift = ParseSimulationConfig(ResolveStudyReferences(lift_study, "lift.json"), "lift.json");
  const Actuator truth = testing::LatexActuator();
  // The truth's own fit: c_SF >= 1.01 over-estimates the free strain (no jump up, section 9); 0.95
  // under-estimates it (the new MU starts above the plant's threshold: a jump up).
  EXPECT_TRUE(TrulySafe(truth, truth, 1.02, lift));
  EXPECT_FALSE(TrulySafe(truth, truth, 0.95, lift));
  // A fit whose eps_fit is 3 % low is unsafe at c_SF = 1 and safe at 1.06 (0.97 x 1.06 = 1.028 of the truth).
  const Actuator low(truth.geometry(), truth.blocked_force_fit(), truth.free_strain_fit().Scaled(0.97));
  EXPECT_FALSE(TrulySafe(truth, low, 1.0, lift));
  EXPECT_TRUE(TrulySafe(truth, low, 1.06, lift));
}

TEST(CharacterizationPlan, CalibrationCountsTrulySafeClaimsPerPointsAndNoise) {
  std::vector<PlanCell> cells(5);
  for (size_t i = 0; i < cells.size(); ++i) {
    cells[i].points = i < 3 ? 6 : 14;
    cells[i].noise_scale = 1.0;
  }
  cells[0].static_found = true, cells[0].truly_safe = true;
  cells[1].static_found = true, cells[1].truly_safe = false;
  cells[2].static_found = false;  // no claim
  cells[3].static_found = true, cells[3].truly_safe = true;
  cells[4].static_found = true, cells[4].truly_safe = true;
  const std::vector<PlanCalibration> k = CalibrationOf(cells, 0.05);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[0].replicates, 3);
  EXPECT_EQ(k[0].claims, 2);
  EXPECT_EQ(k[0].truly_safe, 1);
  EXPECT_DOUBLE_EQ(k[0].calibration.p, 0.5);
  EXPECT_TRUE(k[0].below_target);
  EXPECT_EQ(k[1].truly_safe, 2);
  EXPECT_FALSE(k[1].below_target);
  EXPECT_FALSE(k[1].significantly_below);
}

TEST(CharacterizationPlan, TDrawsAreCalibratedOnAKnownTruth) {
  // X24 on a known truth: 6 points per curve (nu = 6 - 2 and 6 - 3), noise x 2, 8 replicates.
  // With t draws the safe c_SF holds for the truth in (nearly) every replicate: calibration >= 1 - alpha
  // within its Wilson interval (the interval's upper bound is above 0.95).
  CharacterizationPlanOptions plan;
  plan.truth = LatexData();
  plan.points = {6};
  plan.noise_scales = {2.0};
  plan.replicates = 8;
  plan.draws = 300;
  plan.seed = 7;
  plan.c_SF_grid = {1.0, 1.02, 1.05, 1.1, 1.15, 1.2, 1.3, 1.4, 1.6};
  nlohmann::json lift = testing::ShortUnderEpsLiftStudy();
  lift["controller"]["scenario"] = "corrected";
  plan.lift = ParseSimulationConfig(ResolveStudyReferences(lift, "lift.json"), "lift.json");
  plan.progress = false;
  plan.threads = 2;
  const std::vector<PlanCell> cells = ComputeCharacterizationPlan(plan);
  ASSERT_EQ(cells.size(), 8u);
  long claims = 0;
  for (const PlanCell& c : cells) {
    if (!c.fit_valid) continue;
    EXPECT_EQ(c.force_dof, 6 - 2);  // F_fit c1 P + c2 P^2 through the origin
    EXPECT_EQ(c.strain_dof, 6 - 3);
    claims += c.static_found;
    // The truly-safe verdict is the classifier's on the truth at the safe c_SF.
  }
  const std::vector<PlanCalibration> k = CalibrationOf(cells, plan.alpha);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].claims, claims);
  ASSERT_GT(claims, 3);
  EXPECT_GE(k[0].calibration.high, 1.0 - plan.alpha);
  std::cout << "[ measured ] X24 calibration at 6 points, noise x 2: " << k[0].truly_safe << " of " << k[0].claims
            << " truly safe\n";
}

TEST(CharacterizationPlan, RiskAndSafeCsfDoNotDecreaseWithNoise) {
  CharacterizationPlanOptions plan;
  plan.truth = LatexData();
  plan.points = {28};
  plan.noise_scales = {0.25, 0.5, 1.0, 2.0};
  plan.draws = 1000;
  plan.seed = 99;
  plan.c_SF_grid = {1.0, 1.01, 1.02, 1.03, 1.05, 1.07, 1.1, 1.15, 1.2, 1.3, 1.4, 1.5};
  nlohmann::json lift = testing::ShortUnderEpsLiftStudy();  // 0 -> 42 deg, two transitions
  lift["controller"]["scenario"] = "corrected";
  plan.lift = ParseSimulationConfig(ResolveStudyReferences(lift, "lift.json"), "lift.json");
  plan.progress = false;
  const std::vector<PlanCell> cells = ComputeCharacterizationPlan(plan);
  ASSERT_EQ(cells.size(), plan.noise_scales.size());
  for (const PlanCell& c : cells) ASSERT_TRUE(c.fit_valid) << c.noise_scale;
  for (size_t i = 1; i < cells.size(); ++i) {
    // Same data seed at every noise level (common random numbers).
    EXPECT_EQ(cells[i].data_seed, cells[0].data_seed);
    const double lo = cells[i - 1].static_found ? cells[i - 1].static_robust_c_SF : INFINITY;
    const double hi = cells[i].static_found ? cells[i].static_robust_c_SF : INFINITY;
    EXPECT_GE(hi, lo) << "noise " << cells[i].noise_scale;
    for (size_t c = 1; c < plan.c_SF_grid.size(); ++c) {  // above c_SF = 1 (at 1 it is ~1/2 at any noise)
      EXPECT_GE(cells[i].p_max_jump_up[c], cells[i - 1].p_max_jump_up[c])
          << "noise " << cells[i].noise_scale << " c_SF " << plan.c_SF_grid[c];
    }
  }
  // The noise matters: the safe c_SF at 2x the noise is above the one at 1/4.
  ASSERT_TRUE(cells.front().static_found);
  EXPECT_GT(cells.back().static_found ? cells.back().static_robust_c_SF : INFINITY, cells.front().static_robust_c_SF);
  // Deterministic under the seed.
  const std::vector<PlanCell> again = ComputeCharacterizationPlan(plan);
  for (size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(again[i].max_jump_up, cells[i].max_jump_up);
}

}  // namespace
}  // namespace famvr
