// famvr tune / tune-csf engines (issue 7): the tuner's code path on a known
// optimum, real tuning against independently recomputed objectives, the c_SF
// curve against docs/model.md section 7 (the controller model depends on s_eps c_SF
// only) and direct simulations, and invalid studies.

#include "studies/tuning/tuning.h"
#include "tests/support/test_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "base/input_error.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/tuning/csf_curve.h"

namespace famvr {
namespace {

const std::string kFile = std::string(FAMVR_SOURCE_DIR) + "/studies/test_tuning.json";

nlohmann::json GainsTuneObject() {
  return {{"variables",
           {{{"name", "KP"}, {"lower", 500}, {"upper", 3000}, {"start", 1090}},
            {{"name", "c_SF"}, {"lower", 1.0}, {"upper", 1.3}, {"start", 1.0}}}},
          {"objective", {{"IAE_weight", 1.0}, {"energy_weight", 1.0}, {"chatter_penalty", 10.0}}},
          {"algorithm", "LN_BOBYQA"},
          {"max_evaluations", 30},
          {"training", {{"points", {{{"scheme", "batch"}}, {{"scheme", "orderly"}}}}}},
          {"test", {{"points", {{{"scheme", "batch"}, {"trajectory.duration_s", 3}}}}}}};
}

TuneOptions Parse(const nlohmann::json& tune) {
  nlohmann::json study = testing::ShortUnderEpsLiftStudy();
  study["tune"] = tune;
  TuneOptions o = ParseTuneStudy(ResolveStudyReferences(study, kFile), kFile);
  o.progress = false;
  o.threads = 2;
  return o;
}

/// Expects an InputError whose message names the file and contains every fragment.
void ExpectInputError(const nlohmann::json& tune, const std::vector<std::string>& fragments) {
  try {
    Parse(tune);
    ADD_FAILURE() << "no error for " << tune.dump();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(kFile), std::string::npos) << message;
    for (const std::string& f : fragments) EXPECT_NE(message.find(f), std::string::npos) << f << " in: " << message;
  }
}

TEST(Tuning, FindsTheKnownOptimumThroughTheTunerPath) {
  // Synthetic set metrics with a known optimum, through parsing, start-point
  // normalization, penalty, MinimizeBounded and validation: IAE is a shifted
  // quadratic in (KP, c_SF), E_in grows linearly with KP, chatter below c_SF = 1.05.
  const auto evaluate = [](const std::vector<double>& x, bool) {
    SetMetrics m;
    m.trajectories = 4;
    const double kp = x[0], c = x[1];
    m.mean_IAE_rad_s = 1.0 + 1e-6 * (kp - 1800.0) * (kp - 1800.0) + 50.0 * (c - 1.12) * (c - 1.12);
    m.mean_E_in_J = 10.0 + 1e-3 * kp;
    m.mean_efficiency = 0.3;
    m.chatter_count = c < 1.05 ? 3 : 0;
    return m;
  };
  for (const char* algorithm : {"LN_BOBYQA", "GN_DIRECT_L"}) {
    nlohmann::json tune = GainsTuneObject();
    tune["algorithm"] = algorithm;
    tune["max_evaluations"] = 600;
    tune["starts"] = 2;
    tune["x_tolerance_relative"] = 1e-9;
    tune["f_tolerance_relative"] = 1e-12;
    tune["objective"]["energy_weight"] = 0.5;
    const TuneOptions o = Parse(tune);
    const TuneSummary s = TuneWithEvaluator(o, evaluate);
    // Start: IAE0 = 1 + 1e-6 710^2 + 50 0.12^2, E0 = 11.09; J = IAE/IAE0 + 0.5 E/E0 + 10 chatter/4.
    // dJ/dKP = 2e-6 (KP - 1800) / IAE0 + 0.5e-3 / E0 = 0  ->  KP* = 1800 - 0.25e3 IAE0 / E0; c* = 1.12.
    const double iae0 = 1.0 + 1e-6 * 710.0 * 710.0 + 50.0 * 0.12 * 0.12, e0 = 10.0 + 1.09;
    const double kp_star = 1800.0 - 250.0 * iae0 / e0;
    EXPECT_NEAR(s.start.objective, 1.0 + 0.5 + 10.0 * 3 / 4, 1e-12) << algorithm;
    EXPECT_NEAR(s.best.x[0], kp_star, 0.5) << algorithm;
    EXPECT_NEAR(s.best.x[1], 1.12, 1e-4) << algorithm;
    const double j_star =
        (1.0 + 1e-6 * (kp_star - 1800) * (kp_star - 1800)) / iae0 + 0.5 * (10.0 + 1e-3 * kp_star) / e0;
    EXPECT_NEAR(s.best.objective, j_star, 1e-8) << algorithm;
    EXPECT_EQ(static_cast<int>(s.history.size()), s.evaluations) << algorithm;
    EXPECT_LE(s.evaluations, 600) << algorithm;
    EXPECT_EQ(s.best_test.chatter_count, 0) << algorithm;
    EXPECT_EQ(s.start_test.chatter_count, 3) << algorithm;
    EXPECT_FALSE(s.history.front().phase.empty());
  }
}

TEST(Tuning, TunedObjectiveIsBelowTheStartOnTheTrainingSetRecomputedIndependently) {
  const TuneOptions o = Parse(GainsTuneObject());
  const TuneSummary s = Tune(o);

  // Recompute both objectives from direct simulations of the training members.
  nlohmann::json base = ResolveStudyReferences(testing::ShortUnderEpsLiftStudy(), kFile);
  const auto direct = [&](double kp, double c_sf) {
    std::vector<SimulationResult> results;
    for (const char* scheme : {"batch", "orderly"}) {
      nlohmann::json member = base;
      member["scheme"] = scheme;
      member["controller"]["KP"] = kp;
      member["controller"]["c_SF"] = c_sf;
      results.push_back(Simulate(ParseSimulationConfig(member, "direct")));
    }
    return results;
  };
  const std::vector<SimulationResult> at_start = direct(1090, 1.0), at_best = direct(s.best.x[0], s.best.x[1]);
  ASSERT_TRUE(at_start[0].chatter || at_start[1].chatter) << "the start must chatter for this test to mean something";
  const double iae0 = (at_start[0].IAE_rad_s + at_start[1].IAE_rad_s) / 2;
  const double e0 = (at_start[0].E_in_J + at_start[1].E_in_J) / 2;
  const double chatter0 = (at_start[0].chatter + at_start[1].chatter) / 2.0;
  const double j_start = 1.0 + 1.0 + 10.0 * chatter0;
  const double j_best = (at_best[0].IAE_rad_s + at_best[1].IAE_rad_s) / 2 / iae0 +
                        (at_best[0].E_in_J + at_best[1].E_in_J) / 2 / e0 +
                        10.0 * (at_best[0].chatter + at_best[1].chatter) / 2.0;
  EXPECT_NEAR(s.start.objective, j_start, 1e-12);
  EXPECT_NEAR(s.best.objective, j_best, 1e-12 * j_best);
  EXPECT_LT(s.best.objective, j_start - 1.0);  // the tuner removed the chatter (a penalty of >= 5)
  EXPECT_FALSE(at_best[0].chatter || at_best[1].chatter);
  EXPECT_GT(s.best.x[1], 1.0);  // by raising c_SF
  // The best point is the minimum of the history, and the history counts every evaluation.
  ASSERT_EQ(static_cast<int>(s.history.size()), s.evaluations);
  for (const TuneEvaluation& e : s.history) EXPECT_GE(e.objective, s.best.objective);
  EXPECT_EQ(s.best_test.trajectories, 1);
}

CsfCurveOptions CsfOptions(const std::vector<double>& s_eps, double lower, double upper, double tolerance) {
  nlohmann::json study = testing::ShortUnderEpsLiftStudy();
  study["controller"] = {{"scenario", "corrected"}};
  study["tune_csf"] = {{"s_eps", s_eps},
                       {"c_SF_lower", lower},
                       {"c_SF_upper", upper},
                       {"tolerance", tolerance},
                       {"trajectories",
                        {{"points",
                          {{{"scheme", "batch"}, {"trajectory.duration_s", 2}},
                           {{"scheme", "orderly"}, {"trajectory.duration_s", 5}}}}}}};
  CsfCurveOptions o = ParseCsfStudy(ResolveStudyReferences(study, kFile), kFile);
  o.progress = false;
  o.threads = 2;
  return o;
}

bool SetChatters(const CsfCurveOptions& o, double s_eps, double c_sf) {
  for (const SimulationConfig& c : SetConfigs(o.set, {"controller.s_eps", "controller.c_SF"}, {s_eps, c_sf})) {
    if (Simulate(c).chatter) return true;
  }
  return false;
}

TEST(CsfCurve, NonIncreasingInSepsAndOneSufficesAtSepsOne) {
  const double tolerance = 0.004;
  const CsfCurveOptions o = CsfOptions({0.95, 0.85, 0.9, 1.0}, 1.0, 1.4, tolerance);
  const CsfCurveSummary curve = ComputeCsfCurve(o);
  ASSERT_EQ(curve.points.size(), 4u);
  std::vector<CsfPoint> sorted = curve.points;
  std::sort(sorted.begin(), sorted.end(), [](const CsfPoint& a, const CsfPoint& b) { return a.s_eps < b.s_eps; });
  for (const CsfPoint& p : sorted) ASSERT_TRUE(p.chatter_free_in_range) << p.s_eps;
  for (size_t i = 1; i < sorted.size(); ++i) {
    EXPECT_LE(sorted[i].required_c_SF, sorted[i - 1].required_c_SF + tolerance) << sorted[i].s_eps;
  }
  EXPECT_EQ(sorted.back().s_eps, 1.0);
  EXPECT_EQ(sorted.back().required_c_SF, 1.0);
  EXPECT_EQ(sorted.back().evaluations, 2);                   // both ends only
  EXPECT_GT(sorted.front().required_c_SF, 1.0 + tolerance);  // s_eps = 0.85 needs a safety factor
  // Section 7: the controller's free-strain fit is s_eps c_SF eps_fit, so the
  // threshold product k is the same for every s_eps: s c(s) in (k, k + s tol].
  double lo = 1e9, hi = -1e9;
  for (const CsfPoint& p : sorted) {
    if (p.s_eps == 1.0) continue;  // clipped at the bottom of the range
    lo = std::min(lo, p.s_eps * p.required_c_SF);
    hi = std::max(hi, p.s_eps * p.required_c_SF);
  }
  EXPECT_LE(hi - lo, tolerance) << lo << " .. " << hi;
  // The bracket by direct simulation: chatter-free at the answer, chattering below it.
  for (const CsfPoint& p : sorted) {
    EXPECT_FALSE(SetChatters(o, p.s_eps, p.required_c_SF)) << p.s_eps;
    if (p.s_eps < 1.0) {
      EXPECT_TRUE(SetChatters(o, p.s_eps, p.chattering_below)) << p.s_eps;
      EXPECT_LE(p.required_c_SF - p.chattering_below, tolerance) << p.s_eps;
      EXPECT_EQ(p.at_required.chatter_count, 0);
    }
  }
}

// Resistive forces (docs/model.md section 17, issue 30): tune and tune-csf on a fixed-end bundle of
// data/latex_fam_fixed_end.json (MODEL.md's example parameters).
nlohmann::json FixedEnd(nlohmann::json study, const std::string& resistance) {
  study["actuator"] = "../data/latex_fam_fixed_end.json";
  study["controller"]["resistance"] = resistance;
  return study;
}

TEST(CsfCurve, FixedEndNeedsNoSafetyWhenTheResistanceIsModelledAndSomeWhenIgnored) {
  // The modelled resistance (X27, X28) with the exact fits is no model error: c_SF = 1 suffices
  // (the Figure 10 acceptance). Ignored, every up-transition jumps up by R_c(0, eps) (section 9):
  // a model error that only a safety factor > 1 absorbs, bracketed by direct simulation.
  const double tolerance = 0.004;
  std::map<std::string, CsfCurveOptions> options;
  std::map<std::string, CsfPoint> at_one;
  for (const std::string resistance : {"modelled", "ignored"}) {
    nlohmann::json study = FixedEnd(testing::ShortUnderEpsLiftStudy(), resistance);
    study["controller"]["scenario"] = "corrected";
    study["tune_csf"] = {{"s_eps", {1.0}},
                         {"c_SF_lower", 1.0},
                         {"c_SF_upper", 1.4},
                         {"tolerance", tolerance},
                         {"trajectories",
                          {{"points",
                            {{{"scheme", "batch"}, {"trajectory.duration_s", 2}},
                             {{"scheme", "orderly"}, {"trajectory.duration_s", 5}}}}}}};
    CsfCurveOptions o = ParseCsfStudy(ResolveStudyReferences(study, kFile), kFile);
    o.progress = false;
    o.threads = 2;
    const CsfCurveSummary curve = ComputeCsfCurve(o);
    ASSERT_EQ(curve.points.size(), 1u);
    ASSERT_TRUE(curve.points[0].chatter_free_in_range) << resistance;
    at_one[resistance] = curve.points[0];
    options[resistance] = o;
  }
  EXPECT_EQ(at_one["modelled"].required_c_SF, 1.0);
  const CsfPoint& ignored = at_one["ignored"];
  EXPECT_GT(ignored.required_c_SF, 1.0 + tolerance);
  EXPECT_FALSE(SetChatters(options["ignored"], 1.0, ignored.required_c_SF));
  EXPECT_TRUE(SetChatters(options["ignored"], 1.0, ignored.chattering_below));
  EXPECT_TRUE(SetChatters(options["ignored"], 1.0, 1.0));
  EXPECT_FALSE(SetChatters(options["modelled"], 1.0, 1.0));
}

TEST(Tuning, FixedEndModelledResistanceTunesOnTheResistivePlant) {
  // The tuner's objective is that of the fixed-end plant: recomputed from direct simulations of the
  // training members with the resistive bundle (and not equal to the tendon bundle's, whose vented
  // MUs do not resist), and the best point is below the start.
  nlohmann::json study = FixedEnd(testing::ShortUnderEpsLiftStudy(), "modelled");
  study["tune"] = GainsTuneObject();
  study["tune"]["max_evaluations"] = 12;  // cheap: the point is the plant, not the optimum
  TuneOptions o = ParseTuneStudy(ResolveStudyReferences(study, kFile), kFile);
  o.progress = false;
  o.threads = 2;
  const TuneSummary s = Tune(o);
  nlohmann::json base = ResolveStudyReferences(FixedEnd(testing::ShortUnderEpsLiftStudy(), "modelled"), kFile);
  const auto direct = [&](double kp, double c_sf, bool tendon) {
    SetMetrics m;
    std::vector<SimulationResult> results;
    for (const char* scheme : {"batch", "orderly"}) {
      nlohmann::json member = base;
      member["scheme"] = scheme;
      member["controller"]["KP"] = kp;
      member["controller"]["c_SF"] = c_sf;
      if (tendon) member["bundle"] = {{"mounting", "tendon"}};
      results.push_back(Simulate(ParseSimulationConfig(member, "direct")));
    }
    return SummarizeSet(results);
  };
  const SetMetrics start = direct(1090, 1.0, false), best = direct(s.best.x[0], s.best.x[1], false);
  const SetMetrics tendon = direct(1090, 1.0, true);
  const double j_start = 1.0 + 1.0 + 10.0 * start.chatter_count / 2.0;
  const double j_best = best.mean_IAE_rad_s / start.mean_IAE_rad_s + best.mean_E_in_J / start.mean_E_in_J +
                        10.0 * best.chatter_count / 2.0;
  EXPECT_NEAR(s.start.objective, j_start, 1e-12);
  EXPECT_NEAR(s.best.objective, j_best, 1e-12 * j_best);
  EXPECT_LT(s.best.objective, s.start.objective);
  EXPECT_DOUBLE_EQ(s.start.training.mean_E_in_J, start.mean_E_in_J);
  EXPECT_GT(s.start.training.mean_E_in_J, tendon.mean_E_in_J);  // the active MUs also push the vented ones
}

TEST(CsfCurve, RangeThatAlwaysChattersGivesNoValue) {
  const CsfCurveOptions o = CsfOptions({0.8}, 1.0, 1.05, 0.01);
  const CsfCurveSummary curve = ComputeCsfCurve(o);
  ASSERT_EQ(curve.points.size(), 1u);
  EXPECT_FALSE(curve.points[0].chatter_free_in_range);
  EXPECT_TRUE(std::isnan(curve.points[0].required_c_SF));
  EXPECT_GT(curve.points[0].at_required.chatter_count, 0);
  EXPECT_TRUE(SetChatters(o, 0.8, 1.05));
}

TEST(Tuning, InvalidStudiesNameTheFileAndTheField) {
  nlohmann::json t = GainsTuneObject();
  t["variables"][0]["lower"] = 3000;
  t["variables"][0]["upper"] = 500;
  ExpectInputError(t, {"tune.variables[0].upper", "reversed"});

  t = GainsTuneObject();
  t["variables"][1]["start"] = 1.5;
  ExpectInputError(t, {"tune.variables[1].start", "outside the bounds"});

  t = GainsTuneObject();
  t["variables"][1].erase("start");  // the study's c_SF = 1 is inside [1, 1.3]: no error
  EXPECT_EQ(Parse(t).variables[1].start, 1.0);
  t["variables"][1]["lower"] = 1.1;
  ExpectInputError(t, {"tune.variables[1].start", "study's own value"});

  t = GainsTuneObject();
  t["variables"][0]["name"] = "KQ";
  ExpectInputError(t, {"tune.variables[0].name", "unknown variable \"KQ\"", "KP, KI, KD, c_SF"});

  t = GainsTuneObject();
  t["variables"][1]["name"] = "KP";
  ExpectInputError(t, {"tune.variables[1].name", "twice"});

  t = GainsTuneObject();
  t["algorithm"] = "LN_BOBYQAX";
  ExpectInputError(t, {"tune.algorithm", "unknown NLopt algorithm \"LN_BOBYQAX\""});

  t = GainsTuneObject();
  t["algorithm"] = "LD_LBFGS";
  ExpectInputError(t, {"tune.algorithm", "gradients"});

  t = GainsTuneObject();
  t["algorithm"] = "GN_DIRECT_L";
  t["local_algorithm"] = "GN_CRS2_LM";
  ExpectInputError(t, {"tune.local_algorithm", "global"});

  t = GainsTuneObject();
  t["training"] = {{"points", nlohmann::json::array()}};
  ExpectInputError(t, {"tune.training.points", "at least one point"});

  t = GainsTuneObject();
  t["training"] = {{"grid", nlohmann::json::array()}};
  ExpectInputError(t, {"tune.training.grid", "at least one dimension"});

  t = GainsTuneObject();
  t.erase("training");
  ExpectInputError(t, {"tune.training", "missing"});

  t = GainsTuneObject();
  t["test"] = {{"points", {{{"controller.c_SF", 1.2}}}}};
  ExpectInputError(t, {"tune.test", "controller.c_SF", "tuned"});

  t = GainsTuneObject();
  t["training"] = {{"points", {{{"trajectory.duration_s", -1}}}}};
  ExpectInputError(t, {"tune.training.points[0]", "duration_s"});

  t = GainsTuneObject();
  t["variables"][0]["lower"] = -10;
  ExpectInputError(t, {"tune.variables[0].lower", ">= 0"});

  t = GainsTuneObject();
  t["objective"] = {{"IAE_weight", 0}, {"energy_weight", 0}};
  ExpectInputError(t, {"tune.objective", "nothing to minimize"});

  t = GainsTuneObject();
  t["colour"] = 1;
  ExpectInputError(t, {"tune", "colour"});
}

TEST(CsfCurve, InvalidStudiesNameTheFileAndTheField) {
  const auto expect = [](const std::function<void(nlohmann::json&)>& edit, const std::string& fragment) {
    nlohmann::json study = testing::ShortUnderEpsLiftStudy();
    study["tune_csf"] = {{"s_eps", {0.9, 1.0}},
                         {"c_SF_lower", 1.0},
                         {"c_SF_upper", 1.3},
                         {"trajectories", {{"points", {{{"scheme", "batch"}}}}}}};
    edit(study);
    try {
      ParseCsfStudy(ResolveStudyReferences(study, kFile), kFile);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(kFile), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect([](nlohmann::json& s) { s["tune_csf"]["c_SF_upper"] = 0.9; }, "tune_csf.c_SF_upper");
  expect([](nlohmann::json& s) { s["tune_csf"]["s_eps"] = nlohmann::json::array(); }, "tune_csf.s_eps");
  expect([](nlohmann::json& s) { s["tune_csf"]["s_eps"] = {0.9, -1.0}; }, "tune_csf.s_eps");
  expect([](nlohmann::json& s) { s["tune_csf"]["tolerance"] = 0.5; }, "tune_csf.tolerance");
  expect(
      [](nlohmann::json& s) {
        s["tune_csf"]["trajectories"] = {{"points", nlohmann::json::array()}};
      },
      "tune_csf.trajectories.points");
  expect(
      [](nlohmann::json& s) {
        s["tune_csf"]["trajectories"] = {{"points", {{{"controller.s_eps", 0.9}}}}};
      },
      "controller.s_eps");
  expect([](nlohmann::json& s) { s["controller"]["scenario"] = "uncorrected"; }, "uncorrected");
  expect([](nlohmann::json& s) { s.erase("tune_csf"); }, "tune_csf");
}

}  // namespace
}  // namespace famvr
