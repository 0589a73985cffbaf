// famvr robust-csf, transition-risk and plan-characterization as a user runs them: outputs,
// bad input (exit 2 naming the field), the rejected-draws warning naming the fit; issue 29's
// probes: c_SF 11 and a strain beyond eps_fit(P_sys) in transition-risk, --draws 1e9 in all three
// (refused with a memory estimate), a covariance x 1e300, the simulation count after --resume, a
// listed bundle in robust-csf and with controller_actuator.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace famvr::testing {
namespace {

class UncertaintyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = UniqueTempPath("uq_cli_", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const nlohmann::json& j) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << j.dump(2);
    return path;
  }
  /// famvr fit of data/latex_characterization.csv into dir_/fit.json.
  std::string Fit() {
    const RunResult r = RunFamvr("fit --data data/latex_characterization.csv --actuator data/latex_fam.json --out '" +
                                 dir_ + "/fit.json'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir_ + "/fit.json";
  }
  nlohmann::json SmallStudy() {
    return {{"actuator", std::string(FAMVR_SOURCE_DIR) + "/data/latex_fam.json"},
            {"arm", std::string(FAMVR_SOURCE_DIR) + "/data/arm.json"},
            {"scheme", "batch"},
            {"controller", {{"scenario", "corrected"}, {"c_SF", 1.0}}},
            {"trajectory",
             {{"theta_start_deg", 0},
              {"theta_end_deg", 42},
              {"duration_s", 1},
              {"hold_before_s", 0.2},
              {"hold_after_s", 0.3}}},
            {"robust_csf",
             {{"draws", 10},
              {"seed", 3},
              {"c_SF", {{"from", 1.0}, {"to", 1.1}, {"count", 3}}},
              {"tolerance", 0.01},
              {"trajectories", {{"grid", {{{"field", "scheme"}, {"values", {"batch", "orderly"}}}}}}}}}};
  }
  std::string dir_;
};

TEST_F(UncertaintyCli, HelpForEveryCommand) {
  for (const char* c : {"robust-csf", "transition-risk", "plan-characterization"}) {
    const RunResult r = RunFamvr(std::string(c) + " --help");
    EXPECT_EQ(r.exit_code, 0) << c;
    EXPECT_NE(r.out.find("--out"), std::string::npos) << c;
  }
}

TEST_F(UncertaintyCli, TransitionRiskWritesTheTableAndRejectsBadInput) {
  const std::string fit = Fit();
  const RunResult r = RunFamvr("transition-risk --fit '" + fit + "' --out '" + dir_ +
                               "/tr' --draws 300 --strain-points 5 --c-sf 1,1.1 --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = ReadCsv(dir_ + "/tr/transition_risk.csv");
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 2 * 5);  // header + c_SF x scheme x transition x strain
  const std::vector<std::string> header = {"scheme",
                                           "from",
                                           "to",
                                           "strain",
                                           "c_SF",
                                           "draws",
                                           "p_jump_up",
                                           "p_jump_down",
                                           "p_dwell",
                                           "p_none",
                                           "p_jump_up_low",
                                           "p_jump_up_high",
                                           "jump_median_N",
                                           "jump_p95_N",
                                           "min_jump_N",
                                           "p_jump_up_above",
                                           "p_jump_up_above_low",
                                           "p_jump_up_above_high"};
  EXPECT_EQ(rows[0], header);
  for (size_t i = 1; i < rows.size(); ++i) {
    const double sum = std::stod(rows[i][6]) + std::stod(rows[i][7]) + std::stod(rows[i][8]) + std::stod(rows[i][9]);
    EXPECT_NEAR(sum, 1.0, 1e-12) << i;
    EXPECT_EQ(rows[i][5], "300");
    // X19: a jump up above the threshold is a jump up; the median is not above the 95th percentile.
    EXPECT_LE(std::stod(rows[i][15]), std::stod(rows[i][6])) << i;
    EXPECT_LE(std::stod(rows[i][12]), std::stod(rows[i][13])) << i;
    EXPECT_GE(std::stod(rows[i][14]), 0.0) << i;
  }
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ + "/tr/transition_risk.json"));
  EXPECT_EQ(j["inputs"]["draws"], 300);
  // X11: the rejection's shift, the accepted draws' mean against the nominal at P_sys.
  EXPECT_TRUE(j["rejection_shift"].contains("F_fit_shift_N"));
  EXPECT_TRUE(j["rejection_shift"].contains("eps_fit_shift"));
  EXPECT_EQ(j["inputs"]["fit"], fit);
  // Provenance (issue 17): the build, the command line and the fit file's content hash.
  EXPECT_EQ(j["provenance"]["inputs"]["draws"], 300);
  EXPECT_EQ(j["provenance"]["command_line"][1], "transition-risk");
  EXPECT_EQ(j["provenance"]["files"]["--fit"]["fnv1a64"].get<std::string>().size(), 16u);

  // Bad input: exit 2 naming the field.
  RunResult bad = RunFamvr("transition-risk --fit '" + fit + "' --out '" + dir_ + "/x' --draws 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--draws"), std::string::npos) << bad.err;
  // Issue 29: c_SF outside (0, 10], a strain beyond eps_fit(P_sys), draws that cannot fit in memory.
  bad = RunFamvr("transition-risk --fit '" + fit + "' --out '" + dir_ + "/x' --c-sf 1,11");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--c-sf"), std::string::npos) << bad.err;
  bad = RunFamvr("transition-risk --fit '" + fit + "' --out '" + dir_ + "/x' --strain 0.6");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("eps_fit(P_sys)"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("0.6"), std::string::npos) << bad.err;
  bad = RunFamvr("transition-risk --fit '" + fit + "' --out '" + dir_ + "/x' --draws 1000000000");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("GB"), std::string::npos) << bad.err;
  bad = RunFamvr("transition-risk --fit '" + fit + "' --out '" + dir_ + "/x' --min-jump-N 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--min-jump-N"), std::string::npos) << bad.err;
  nlohmann::json huge = nlohmann::json::parse(ReadWholeFile(fit));
  for (auto& row : huge["blocked_force"]["covariance"]) {
    for (auto& x : row) x = x.get<double>() * 1e300;
  }
  bad = RunFamvr("transition-risk --fit '" + Write("huge.json", huge) + "' --out '" + dir_ + "/x'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("blocked_force.covariance"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("huge.json"), std::string::npos) << bad.err;
  nlohmann::json no_cov = nlohmann::json::parse(ReadWholeFile(fit));
  no_cov["free_strain"].erase("covariance");
  bad = RunFamvr("transition-risk --fit '" + Write("nocov.json", no_cov) + "' --out '" + dir_ + "/x'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("free_strain.covariance"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("nocov.json"), std::string::npos) << bad.err;
}

TEST_F(UncertaintyCli, MoreThanHalfRejectedIsAWarningNamingTheFit) {
  nlohmann::json fit = nlohmann::json::parse(ReadWholeFile(Fit()));
  // A free-strain covariance so wide that most draws turn down within 700 kPa.
  nlohmann::json& c = fit["free_strain"]["covariance"];
  for (size_t i = 0; i < c.size(); ++i) {
    for (size_t k = 0; k < c.size(); ++k) c[i][k] = c[i][k].get<double>() * 1e4;
  }
  const std::string wide = Write("wide_fit.json", fit);
  const RunResult r = RunFamvr("transition-risk --fit '" + wide + "' --out '" + dir_ + "/w' --draws 100 --strain 0.15");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wide_fit.json"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ + "/w/transition_risk.json"));
  EXPECT_GT(j["rejection_rate"].get<double>(), 0.5);
}

TEST_F(UncertaintyCli, RobustCsfWritesItsFilesAndRejectsBadInput) {
  const std::string fit = Fit();
  const std::string study = Write("study.json", SmallStudy());
  const RunResult r =
      RunFamvr("robust-csf --study '" + study + "' --fit '" + fit + "' --out '" + dir_ + "/rc' --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = ReadCsv(dir_ + "/rc/chatter_vs_csf.csv");
  ASSERT_GE(rows.size(), 4u);  // header + 3 grid values (+ the deterministic answer)
  // X17: the trials are the 10 draws; the 20 (draw, trajectory) pairs only for the record.
  const std::vector<std::string> first = {"c_SF",           "p_chatter",       "p_low", "p_high",       "p_upper_cp",
                                          "mean_IAE_rad_s", "mean_efficiency", "draws", "chatter_draws"};
  EXPECT_EQ(std::vector<std::string>(rows[0].begin(), rows[0].begin() + 9), first);
  EXPECT_EQ(rows[0][12], "pairs");
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][7], "10");
    EXPECT_EQ(rows[i][12], "20");
    EXPECT_LE(std::stol(rows[i][8]), 10);
  }
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ + "/rc/robust_csf.json"));
  EXPECT_TRUE(j.contains("robust_c_SF"));
  EXPECT_TRUE(j["deterministic"].contains("c_SF"));
  EXPECT_EQ(j["inputs"]["draws"], 10);
  EXPECT_EQ(j["provenance"]["command_line"][1], "robust-csf");
  EXPECT_TRUE(j["provenance"]["inputs"]["study"].contains("robust_csf"));
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/rc/runs/results.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/rc/runs/results.partial.csv"));
  // Interrupted (a failing point) and resumed on one thread: the same files as the run in one go.
  ::setenv("FAMVR_FAULT_INJECT_POINT", "37", 1);
  const RunResult failed =
      RunFamvr("robust-csf --study '" + study + "' --fit '" + fit + "' --out '" + dir_ + "/rc2' --threads 1");
  ::unsetenv("FAMVR_FAULT_INJECT_POINT");
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/rc2/runs/results.partial.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/rc2/robust_csf.json"));
  const RunResult resumed =
      RunFamvr("robust-csf --study '" + study + "' --fit '" + fit + "' --out '" + dir_ + "/rc2' --threads 1 --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadWholeFile(dir_ + "/rc/chatter_vs_csf.csv"), ReadWholeFile(dir_ + "/rc2/chatter_vs_csf.csv"));
  EXPECT_EQ(ReadWholeFile(dir_ + "/rc/runs/results.csv"), ReadWholeFile(dir_ + "/rc2/runs/results.csv"));
  // Every simulation counted after the resume (issue 29: 422 instead of 604), the resumed ones named.
  const nlohmann::json j2 = nlohmann::json::parse(ReadWholeFile(dir_ + "/rc2/robust_csf.json"));
  EXPECT_EQ(j2["simulations"], j["simulations"]);
  EXPECT_EQ(j["simulations_resumed"], 0);
  EXPECT_GE(j2["simulations_resumed"].get<long>(), 37);
  EXPECT_TRUE(j["rejection_shift"].contains("mean_F_fit_N"));

  const auto expect_bad = [&](nlohmann::json s, const std::string& field, const std::string& extra = "") {
    const RunResult b = RunFamvr("robust-csf --study '" + Write("bad.json", s) + "' --fit '" + fit + "' --out '" +
                                 dir_ + "/bad'" + extra);
    EXPECT_EQ(b.exit_code, 2) << field;
    EXPECT_NE(b.err.find(field), std::string::npos) << b.err;
  };
  nlohmann::json s = SmallStudy();
  s["robust_csf"]["alpha"] = 1.5;
  expect_bad(s, "robust_csf.alpha");
  s = SmallStudy();
  s["robust_csf"]["c_SF"] = {{"from", 1.1}, {"to", 1.1}, {"count", 3}};
  expect_bad(s, "robust_csf.c_SF.to");
  s = SmallStudy();
  s["robust_csf"]["c_SF"] = {{"values", nlohmann::json::array()}};
  expect_bad(s, "robust_csf.c_SF.values");
  s = SmallStudy();
  s["robust_csf"]["draws"] = 0;
  expect_bad(s, "robust_csf.draws");
  expect_bad(SmallStudy(), "--draws", " --draws 0");
  expect_bad(SmallStudy(), "--draws 1000000000", " --draws 1000000000");  // issue 29: bad_alloc before
  // A listed bundle would ignore the fit's draws (issue 28): refused naming the field.
  s = SmallStudy();
  s["bundle"] = {{"units", {{{"actuator", std::string(FAMVR_SOURCE_DIR) + "/data/latex_fam.json"}, {"count", 3}}}},
                 {"order", "listed"}};
  expect_bad(s, "bundle");
  nlohmann::json huge = nlohmann::json::parse(ReadWholeFile(fit));
  for (auto& row : huge["free_strain"]["covariance"]) {
    for (auto& x : row) x = x.get<double>() * 1e300;
  }
  const RunResult h =
      RunFamvr("robust-csf --study '" + study + "' --fit '" + Write("huge.json", huge) + "' --out '" + dir_ + "/bad'");
  EXPECT_EQ(h.exit_code, 2) << h.err;
  EXPECT_NE(h.err.find("free_strain.covariance"), std::string::npos) << h.err;
  expect_bad(SmallStudy(), "--alpha", " --alpha 0");
  nlohmann::json no_cov = nlohmann::json::parse(ReadWholeFile(fit));
  no_cov["blocked_force"].erase("covariance");
  const RunResult b = RunFamvr("robust-csf --study '" + study + "' --fit '" + Write("nocov.json", no_cov) +
                               "' --out '" + dir_ + "/bad'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("blocked_force.covariance"), std::string::npos) << b.err;
}

TEST_F(UncertaintyCli, PlanCharacterizationIsDeterministicUnderItsSeed) {
  const std::string args =
      "plan-characterization --points 6,14 --noise-scales 0.5,2 --draws 200 "
      "--c-sf-count 7 --seed 5 --threads 2 --out '";
  const RunResult a = RunFamvr(args + dir_ + "/p1'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const RunResult b = RunFamvr(args + dir_ + "/p2'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(ReadWholeFile(dir_ + "/p1/plan.csv"), ReadWholeFile(dir_ + "/p2/plan.csv"));
  EXPECT_EQ(ReadWholeFile(dir_ + "/p1/plan_risk.csv"), ReadWholeFile(dir_ + "/p2/plan_risk.csv"));
  EXPECT_EQ(ReadCsv(dir_ + "/p1/plan.csv").size(), 1u + 4);
  EXPECT_EQ(ReadCsv(dir_ + "/p1/plan_risk.csv").size(), 1u + 4 * 7);
  const RunResult bad = RunFamvr("plan-characterization --points 3 --out '" + dir_ + "/p3'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--points"), std::string::npos) << bad.err;
  // X24: the calibration table, one row per (points, noise); the t draws' degrees of freedom n - p.
  const auto calibration = ReadCsv(dir_ + "/p1/plan_calibration.csv");
  ASSERT_EQ(calibration.size(), 1u + 4);
  EXPECT_EQ(calibration[0][5], "calibration");
  const auto plan = ReadCsv(dir_ + "/p1/plan.csv");
  EXPECT_EQ(plan[0][14], "force_dof");
  EXPECT_EQ(plan[1][14], "4");  // 6 points, F_fit c1 P + c2 P^2
  EXPECT_EQ(plan[1][15], "3");  // the cubic eps_fit through the origin
  const RunResult big = RunFamvr("plan-characterization --draws 1000000000 --out '" + dir_ + "/p3'");
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.err.find("GB"), std::string::npos) << big.err;
  const RunResult bad_alpha = RunFamvr("plan-characterization --alpha 1 --out '" + dir_ + "/p3'");
  EXPECT_EQ(bad_alpha.exit_code, 2);
  EXPECT_NE(bad_alpha.err.find("--alpha"), std::string::npos) << bad_alpha.err;
}

}  // namespace
}  // namespace famvr::testing
