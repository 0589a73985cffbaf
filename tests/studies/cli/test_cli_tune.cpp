// famvr tune and famvr tune-csf on the command line: output files, their
// consistency, null values, and invalid studies (exit 2, file and field named).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/cli_runner.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::ReadWholeFile;
using testing::RunFamvr;

std::string TempPath(const std::string& name) { return testing::UniqueTempPath("famvr_tune_", name); }

std::string WriteStudy(const std::string& name, const nlohmann::json& study) {
  const std::string path = TempPath(name + ".json");
  std::ofstream(path) << study.dump(2);
  return path;
}

nlohmann::json TuneStudy() {
  nlohmann::json s = testing::ShortUnderEpsLiftStudy();
  s["tune"] = {{"variables",
                {{{"name", "KD"}, {"lower", 10}, {"upper", 150}, {"start", 47}},
                 {{"name", "c_SF"}, {"lower", 1.0}, {"upper", 1.3}}}},
               {"algorithm", "LN_SBPLX"},
               {"max_evaluations", 16},
               {"training", {{"grid", {{{"field", "scheme"}, {"values", {"batch", "orderly"}}}}}}},
               {"test",
                {{"points",
                  {{{"trajectory.duration_s", 3}, {"trajectory.theta_end_deg", 42}},
                   {{"trajectory.duration_s", 2}, {"trajectory.theta_end_deg", 35}}}}}}};
  return s;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(CliTune, WritesTuneJsonAndHistory) {
  const std::string study = WriteStudy("ok", TuneStudy());
  const std::string out = TempPath("out");
  const auto r = RunFamvr("tune --study '" + study + "' --out '" + out + "' --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("tune: LN_SBPLX"), std::string::npos) << r.err;  // the summary line
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(out + "/tune.json"));
  EXPECT_EQ(j["algorithm"], "LN_SBPLX");
  ASSERT_EQ(j["variables"].size(), 2u);
  EXPECT_EQ(j["variables"][0]["name"], "KD");
  EXPECT_EQ(j["variables"][0]["lower"], 10);
  EXPECT_EQ(j["variables"][1]["upper"], 1.3);
  EXPECT_EQ(j["start"]["point"]["c_SF"], 1.0);  // the study's own value
  EXPECT_EQ(j["start"]["point"]["KD"], 47);
  // J(start) = IAE_weight + energy_weight + penalty * (chattering training trajectories) / M.
  EXPECT_NEAR(j["start"]["objective"].get<double>(),
              2.0 + 10.0 * j["start"]["training"]["chatter_count"].get<int>() / 2.0, 1e-12);
  EXPECT_LE(j["evaluations"].get<int>(), 16);
  EXPECT_FALSE(j["stop_reason"].get<std::string>().empty());
  EXPECT_EQ(j["validation"]["trajectories"], 2);
  // The validation of start and best, recomputed by `famvr simulate` of the two
  // test trajectories with the start's and the best point's KD and c_SF.
  for (const char* which : {"start", "best"}) {
    SCOPED_TRACE(which);
    const nlohmann::json& v = j["validation"][which];
    nlohmann::json study = TuneStudy();
    study.erase("tune");
    study["controller"]["KD"] = j[which]["point"]["KD"];
    study["controller"]["c_SF"] = j[which]["point"]["c_SF"];
    study["runs"] = {{{"name", "test0"}, {"trajectory", {{"duration_s", 3}, {"theta_end_deg", 42}}}},
                     {{"name", "test1"}, {"trajectory", {{"duration_s", 2}, {"theta_end_deg", 35}}}}};
    const std::string sim_out = TempPath(std::string("validate_") + which);
    const auto sim = RunFamvr("simulate --study '" + WriteStudy(std::string("validate_") + which, study) + "' --out '" +
                              sim_out + "' --every 1000");
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const nlohmann::json runs = nlohmann::json::parse(ReadWholeFile(sim_out + "/summary.json"))["runs"];
    ASSERT_EQ(runs.size(), 2u);
    double iae = 0.0, efficiency = 0.0, energy = 0.0;
    int chatter = 0;
    for (const auto& run : runs) {
      iae += run["IAE_rad_s"].get<double>() / 2;
      efficiency += run["efficiency"].get<double>() / 2;
      energy += run["E_in_J"].get<double>() / 2;
      chatter += run["chatter"].get<bool>();
    }
    EXPECT_NEAR(v["mean_IAE_rad_s"].get<double>(), iae, 1e-12 * iae);
    EXPECT_NEAR(v["mean_efficiency"].get<double>(), efficiency, 1e-12);
    EXPECT_NEAR(v["mean_E_in_J"].get<double>(), energy, 1e-12 * energy);
    EXPECT_EQ(v["chatter_count"].get<int>(), chatter);
  }
  // The under_eps start chatters on the test set; c_SF > 1 is how the tuner can remove it.
  EXPECT_GT(j["validation"]["start"]["chatter_count"].get<int>(), 0);
  // history.csv: one row per evaluation; its smallest objective is the best one.
  const std::vector<std::string> lines = Lines(ReadWholeFile(out + "/history.csv"));
  ASSERT_EQ(static_cast<int>(lines.size()), j["evaluations"].get<int>() + 1);
  EXPECT_EQ(lines[0], "evaluation,phase,KD,c_SF,objective,mean_IAE_rad_s,mean_E_in_J,mean_efficiency,chatter_count");
  double smallest = INFINITY;
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> cells;
    std::istringstream row(lines[i]);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << lines[i];
    smallest = std::min(smallest, std::stod(cells[4]));
  }
  EXPECT_EQ(smallest, j["best"]["objective"].get<double>());
}

TEST(CliTune, TuneCsfWritesTheCurveWithNullWhenTheRangeChatters) {
  nlohmann::json s = testing::ShortUnderEpsLiftStudy();
  s["controller"] = {{"scenario", "corrected"}};
  s["tune_csf"] = {{"s_eps", {0.8, 1.0}},
                   {"c_SF_lower", 1.0},
                   {"c_SF_upper", 1.1},  // too low for s_eps = 0.8 (about 1.24 needed)
                   {"tolerance", 0.01},
                   {"trajectories", {{"points", {{{"scheme", "batch"}}, {{"scheme", "orderly"}}}}}}};
  const std::string out = TempPath("csf");
  const auto r = RunFamvr("tune-csf --study '" + WriteStudy("csf", s) + "' --out '" + out + "' --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("still chatter"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(out + "/csf_curve.json"));
  ASSERT_EQ(j["curve"].size(), 2u);
  EXPECT_TRUE(j["curve"][0]["required_c_SF"].is_null());
  EXPECT_FALSE(j["curve"][0]["chatter_free_in_range"].get<bool>());
  EXPECT_GT(j["curve"][0]["at_c_SF_upper"]["chattering_trajectories"].get<int>(), 0);
  EXPECT_EQ(j["curve"][1]["required_c_SF"], 1.0);
  EXPECT_GT(j["curve"][1]["mean_efficiency"].get<double>(), 0.0);
  EXPECT_GT(j["curve"][1]["mean_IAE_rad_s"].get<double>(), 0.0);
  const std::vector<std::string> lines = Lines(ReadWholeFile(out + "/csf_curve.csv"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "s_eps,required_c_SF,chatter_free_in_range,mean_efficiency,mean_IAE_rad_s,mean_E_in_J,"
            "chattering_trajectories,evaluations");
  EXPECT_EQ(lines[1].rfind("0.8,nan,0,nan,nan,nan,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("1,1,1,", 0), 0u) << lines[2];
  // Bit-identical for any thread count.
  const std::string out1 = TempPath("csf1");
  ASSERT_EQ(RunFamvr("tune-csf --study '" + TempPath("csf.json") + "' --out '" + out1 + "' --threads 1").exit_code, 0);
  EXPECT_EQ(ReadWholeFile(out1 + "/csf_curve.csv"), ReadWholeFile(out + "/csf_curve.csv"));
}

TEST(CliTune, InvalidStudiesExitTwoNamingFileAndField) {
  struct Case {
    std::string name;
    std::function<void(nlohmann::json&)> edit;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"reversed", [](nlohmann::json& s) { s["tune"]["variables"][0]["upper"] = 5; }, "tune.variables[0].upper"},
      {"outside", [](nlohmann::json& s) { s["tune"]["variables"][0]["start"] = 200; }, "tune.variables[0].start"},
      {"unknown_var", [](nlohmann::json& s) { s["tune"]["variables"][0]["name"] = "Kd"; }, "tune.variables[0].name"},
      {"unknown_alg", [](nlohmann::json& s) { s["tune"]["algorithm"] = "LN_FOO"; }, "tune.algorithm"},
      {"empty_training",
       [](nlohmann::json& s) {
         s["tune"]["training"] = {{"points", nlohmann::json::array()}};
       },
       "tune.training.points"},
  };
  for (const Case& c : cases) {
    nlohmann::json s = TuneStudy();
    c.edit(s);
    const std::string study = WriteStudy(c.name, s);
    const auto r = RunFamvr("tune --study '" + study + "' --out '" + TempPath("bad") + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("famvr: error: ", 0), 0u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(study), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("\"" + c.field + "\""), std::string::npos) << c.name << ": " << r.err;
  }
  nlohmann::json csf = testing::ShortUnderEpsLiftStudy();
  csf["tune_csf"] = {{"s_eps", {0.9}},
                     {"c_SF_lower", 1.2},
                     {"c_SF_upper", 1.1},
                     {"trajectories", {{"points", {{{"scheme", "batch"}}}}}}};
  const std::string study = WriteStudy("csf_bad", csf);
  const auto r = RunFamvr("tune-csf --study '" + study + "' --out '" + TempPath("bad") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("\"tune_csf.c_SF_upper\""), std::string::npos) << r.err;
  // A study for one command is not a study for the other.
  const auto wrong = RunFamvr("tune --study '" + study + "' --out '" + TempPath("bad") + "'");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("tune_csf"), std::string::npos) << wrong.err;
}

TEST(CliTune, HelpDescribesBothCommands) {
  const auto tune = RunFamvr("tune --help");
  EXPECT_EQ(tune.exit_code, 0);
  EXPECT_NE(tune.out.find("--study"), std::string::npos);
  EXPECT_NE(tune.out.find("--threads"), std::string::npos);
  const auto csf = RunFamvr("tune-csf --help");
  EXPECT_EQ(csf.exit_code, 0);
  EXPECT_NE(csf.out.find("c_SF"), std::string::npos);
}

}  // namespace
}  // namespace famvr
