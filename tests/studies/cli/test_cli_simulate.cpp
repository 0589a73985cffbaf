// `famvr simulate`: CSV and summary.json outputs, overrides, warnings and exit code 2 on bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadCsv;
using testing::ReadWholeFile;
using testing::RunFamvr;

std::string TempPath(const std::string& name) { return testing::UniqueTempPath("famvr_sim_", name); }

/// A study file in a temp folder, referring to the project data files.
std::string WriteStudy(const std::string& name, const std::string& body) {
  const std::string path = TempPath(name + ".json");
  std::ofstream(path) << body;
  return path;
}

const std::string kData = std::string(FAMVR_SOURCE_DIR) + "/data/";

std::string StudyBody(const std::string& scheme, const std::string& controller, const std::string& trajectory) {
  return R"({"actuator": ")" + kData + R"(latex_fam.json", "arm": ")" + kData + R"(arm.json", "scheme": )" + scheme +
         R"(, "controller": )" + controller + R"(, "trajectory": )" + trajectory + "}";
}

TEST(CliSimulate, WritesCsvAndSummaryConsistently) {
  const std::string out = TempPath("out1");
  const auto r = RunFamvr("simulate --study studies-data/fig10.json --out '" + out +
                          "' --run batch_under_eps --duration-s 4 --hold-after-s 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(ReadWholeFile(out + "/summary.json"));
  ASSERT_EQ(summary["runs"].size(), 1u);
  const json& run = summary["runs"][0];
  for (const char* field : {"name", "scheme", "efficiency", "W_out_J", "E_in_J", "IAE_rad_s", "max_abs_error_deg",
                            "switches", "reversals", "chatter", "transitions", "steps", "wall_s"}) {
    EXPECT_TRUE(run.contains(field)) << field;
  }
  EXPECT_EQ(run["name"], "batch_under_eps");
  EXPECT_EQ(run["scheme"], "batch");
  EXPECT_EQ(run["steps"], 5000);  // (0.5 + 4 + 0.5) s / 1 ms
  const auto rows = ReadCsv(out + "/batch_under_eps.csv");
  const std::vector<std::string> header{"t_s",          "theta_des_deg", "theta_deg",     "F_tot_N",
                                        "n_plus",       "n_minus",       "P_plus_1_kPa",  "P_plus_2_kPa",
                                        "P_plus_3_kPa", "P_minus_1_kPa", "P_minus_2_kPa", "P_minus_3_kPa"};
  ASSERT_EQ(rows.at(0), header);
  ASSERT_EQ(rows.size(), 5001u);  // every sample
  // The transitions of summary.json are exactly the changes of n in the CSV.
  std::vector<json> from_csv;
  for (size_t i = 2; i < rows.size(); ++i) {
    for (int b = 0; b < 2; ++b) {
      const int before = std::stoi(rows[i - 1][4 + b]), after = std::stoi(rows[i][4 + b]);
      if (before != after) {
        from_csv.push_back(
            {{"bundle", b == 0 ? "plus" : "minus"}, {"t_s", std::stod(rows[i][0])}, {"from", before}, {"to", after}});
      }
    }
  }
  ASSERT_EQ(from_csv.size(), run["transitions"].size());
  for (size_t i = 0; i < from_csv.size(); ++i) {
    EXPECT_EQ(from_csv[i]["bundle"], run["transitions"][i]["bundle"]);
    EXPECT_EQ(from_csv[i]["from"], run["transitions"][i]["from"]);
    EXPECT_EQ(from_csv[i]["to"], run["transitions"][i]["to"]);
    EXPECT_DOUBLE_EQ(from_csv[i]["t_s"].get<double>(), run["transitions"][i]["t_s"].get<double>());
  }
  EXPECT_EQ(run["switches"]["plus"].get<int>() + run["switches"]["minus"].get<int>(),
            static_cast<int>(from_csv.size()));
  // Pressures in kPa within [0, 600]; the first row holds theta_start = 0 with one MU.
  EXPECT_EQ(rows[1][2], "0");
  EXPECT_EQ(rows[1][4], "1");
  for (size_t i = 1; i < rows.size(); i += 97) {
    for (int c = 6; c < 12; ++c) {
      const double p = std::stod(rows[i][c]);
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, 600.0 + 1e-9);
    }
  }
  // One line per run on stderr; no temporary files left.
  EXPECT_NE(r.err.find("batch_under_eps: batch, efficiency"), std::string::npos) << r.err;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(CliSimulate, EveryKthSampleAndOverrides) {
  const std::string out = TempPath("out2");
  const auto r = RunFamvr("simulate --study studies-data/fig10.json --out '" + out +
                          "' --every 10 --scheme semu --c-sf 1.3 --scenario over_F --duration-s 1 --ts-s 0.002 "
                          "--substeps 2 --theta-end-deg 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(ReadWholeFile(out + "/summary.json"));
  ASSERT_EQ(summary["runs"].size(), 6u);
  for (const json& run : summary["runs"]) {
    EXPECT_EQ(run["scheme"], "semu");
    EXPECT_EQ(run["controller"]["c_SF"], 1.3);
    EXPECT_EQ(run["controller"]["s_F"], 1.1);
    EXPECT_EQ(run["Ts_s"], 0.002);
    EXPECT_EQ(run["substeps"], 2);
    EXPECT_EQ(run["steps"], 1750);  // 3.5 s / 2 ms
    const auto rows = ReadCsv(out + "/" + run["name"].get<std::string>() + ".csv");
    EXPECT_EQ(rows.size(), 176u);  // samples 0, 10, ..., 1740 and the header
    EXPECT_EQ(rows[2][0], "0.02");
    EXPECT_EQ(rows.back()[1], "20");
  }
}

TEST(CliSimulate, WarnsWhenTheBundleCannotHoldTheArm) {
  const std::string out = TempPath("out3");
  const auto r = RunFamvr("simulate --study studies-data/fig10.json --out '" + out +
                          "' --run batch_corrected --theta-end-deg 46 --duration-s 1 --hold-after-s 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(
      r.err.find("famvr: warning: run batch_corrected: the plus bundle cannot hold the arm statically at theta = 4"),
      std::string::npos)
      << r.err;
  const auto ok =
      RunFamvr("simulate --study studies-data/fig10.json --out '" + out + "' --run batch_corrected --duration-s 1");
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << ok.err;
}

TEST(CliSimulate, BadStudiesExitWithCode2) {
  const std::string traj = R"({"theta_start_deg": 0, "theta_end_deg": 10, "duration_s": 1})";
  struct Case {
    std::string name, body, fragment;
  };
  const std::vector<Case> cases{
      {"scheme", StudyBody("\"lazy\"", "{}", traj), "unknown scheme \"lazy\""},
      {"key", StudyBody("\"batch\"", R"({"gain": 3})", traj), "controller.gain"},
      {"top_key",
       StudyBody("\"batch\"", "{}", traj).substr(0, 1) + R"("colour": 1, )" +
           StudyBody("\"batch\"", "{}", traj).substr(1),
       "\"colour\""},
      {"duration", StudyBody("\"batch\"", "{}", R"({"theta_start_deg": 0, "theta_end_deg": 10, "duration_s": -2})"),
       "trajectory.duration_s"},
      {"ts", StudyBody("\"batch\"", R"({"Ts_s": 0})", traj), "controller.Ts_s"},
      {"substeps", StudyBody("\"batch\"", R"({"substeps": 0})", traj), "controller.substeps"},
      {"missing_file", R"({"actuator": "no_such_actuator.json", "scheme": "batch", "trajectory": )" + traj + "}",
       "no_such_actuator.json"},
      {"not_json", "{ oops", "invalid JSON"},
      // The fluid and valve fields (docs/model.md section 13, X5-X10).
      {"fluid",
       StudyBody("\"batch\"", "{}", traj).substr(0, 1) + R"("fluid": "water", )" +
           StudyBody("\"batch\"", "{}", traj).substr(1),
       "unknown fluid \"water\""},
      {"valve_model",
       StudyBody("\"batch\"", "{}", traj).substr(0, 1) + R"("valve": {"model": "ball"}, )" +
           StudyBody("\"batch\"", "{}", traj).substr(1),
       "valve.model"},
      {"valve_tau",
       StudyBody("\"batch\"", "{}", traj).substr(0, 1) + R"("valve": {"model": "first_order", "tau_s": 0}, )" +
           StudyBody("\"batch\"", "{}", traj).substr(1),
       "valve.tau_s"},
      {"valve_bc",
       StudyBody("\"batch\"", "{}", traj).substr(0, 1) +
           R"("fluid": "air", "valve": {"model": "iso6358", "b_c": 1}, )" +
           StudyBody("\"batch\"", "{}", traj).substr(1),
       "valve.b_c"},
      {"iso6358_liquid",
       StudyBody("\"batch\"", "{}", traj).substr(0, 1) + R"("valve": {"model": "iso6358"}, )" +
           StudyBody("\"batch\"", "{}", traj).substr(1),
       "needs \"fluid\": \"air\""},
  };
  for (const Case& c : cases) {
    const std::string study = WriteStudy("bad_" + c.name, c.body);
    const std::string out = TempPath("bad_out_" + c.name);
    const auto r = RunFamvr("simulate --study '" + study + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("famvr: error: ", 0), 0u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out + "/summary.json")) << c.name;
  }
  EXPECT_EQ(RunFamvr("simulate --study no_such_study.json --out " + TempPath("x")).exit_code, 2);
  const auto unknown_run = RunFamvr("simulate --study studies-data/fig10.json --out " + TempPath("y") + " --run nope");
  EXPECT_EQ(unknown_run.exit_code, 2);
  EXPECT_NE(unknown_run.err.find("batch_csf"), std::string::npos) << unknown_run.err;  // lists the runs
  EXPECT_EQ(RunFamvr("simulate --study studies-data/fig10.json --out " + TempPath("z") + " --ts-s -1").exit_code, 2);
  EXPECT_EQ(RunFamvr("simulate --study studies-data/fig10.json --out " + TempPath("z") + " --every 0").exit_code, 2);
  EXPECT_EQ(RunFamvr("simulate --study studies-data/fig10.json --out " + TempPath("z") + " --scheme lazy").exit_code,
            2);
  const auto bad_c = RunFamvr("simulate --study studies-data/fig10.json --out " + TempPath("z") +
                              " --fluid air --valve iso6358 --valve-c -1e-8");
  EXPECT_EQ(bad_c.exit_code, 2);
  EXPECT_NE(bad_c.err.find("valve.C_m3_per_s_Pa"), std::string::npos) << bad_c.err;
}

TEST(CliSimulate, HelpListsTheFlags) {
  const auto r = RunFamvr("simulate --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--study", "--out", "--every", "--run", "--scheme", "--c-sf", "--scenario", "--duration-s",
                           "--ts-s", "--substeps"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace famvr
