// Provenance in every output (issue 17): the famvr version, the git commit of the build, the
// command line and the fully resolved inputs; `famvr rerun DIR` repeats a result from its own
// record and says whether it matches; `famvr tune` names a best point that lies on a bound.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadWholeFile;
using testing::RunFamvr;

std::string TempPath(const std::string& name) { return testing::UniqueTempPath("famvr_prov_", name); }

std::string GitHead() {
  const std::string file = TempPath("head.txt");
  const std::string command =
      std::string("git -C '") + FAMVR_SOURCE_DIR + "' rev-parse HEAD >'" + file + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0) return "unknown";
  std::string head = ReadWholeFile(file);
  std::remove(file.c_str());
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  return head;
}

/// A short lift with the project's default actuator and arm (no file references).
std::string WriteShortStudy(const std::string& name) {
  const std::string path = TempPath(name + ".json");
  std::ofstream(path) << R"({"scheme": "batch", "controller": {"scenario": "under_eps", "c_SF": 1.0},
    "trajectory": {"theta_start_deg": 0, "theta_end_deg": 42, "duration_s": 1, "hold_before_s": 0.1,
                   "hold_after_s": 0.2}})";
  return path;
}

TEST(Provenance, SimulateRecordsVersionCommitCommandLineAndResolvedInputs) {
  const std::string study = WriteShortStudy("sim");
  const std::string out = TempPath("sim_out");
  const auto r = RunFamvr("simulate --study '" + study + "' --out '" + out + "' --c-sf 1.07 --kp 900");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json p = json::parse(ReadWholeFile(out + "/summary.json"))["provenance"];
  EXPECT_FALSE(p["famvr_version"].get<std::string>().empty());
  EXPECT_EQ(p["git_commit"], GitHead());  // generated at build time: the commit that was compiled
  const auto line = p["command_line"].get<std::vector<std::string>>();
  ASSERT_GE(line.size(), 8u);
  EXPECT_EQ(line[1], "simulate");
  EXPECT_EQ(line.back(), "900");
  // The run after the overrides, with the actuator and the arm resolved inline.
  const json run = p["inputs"]["runs"].at(0);
  EXPECT_EQ(run["controller"]["c_SF"], 1.07);
  EXPECT_EQ(run["controller"]["KP"], 900.0);
  EXPECT_EQ(run["actuator"]["blocked_force"]["coefficients"][1], 6.877e-4);
  EXPECT_EQ(run["arm"]["M_ext_kg"], 0.25);
  EXPECT_EQ(p["files"]["--study"]["content"]["trajectory"]["duration_s"], 1);
  std::filesystem::remove_all(out);
  std::remove(study.c_str());
}

TEST(Provenance, RerunRepeatsASimulationAndDetectsAChangedResult) {
  const std::string study = WriteShortStudy("rerun");
  const std::string out = TempPath("rerun_out");
  ASSERT_EQ(RunFamvr("simulate --study '" + study + "' --out '" + out + "' --c-sf 1.1").exit_code, 0);
  // The study file changes after the run: the rerun uses the recorded study, so it still matches.
  std::ofstream(study) << "{\"scheme\": \"orderly\"}";
  const auto same = RunFamvr("rerun '" + out + "'");
  EXPECT_EQ(same.exit_code, 0) << same.err;
  const json verdict = json::parse(same.out);
  EXPECT_TRUE(verdict["matches"].get<bool>()) << same.out;
  EXPECT_EQ(verdict["compared"].size(), 2u) << same.out;  // rerun.csv and summary.json
  EXPECT_NE(same.err.find("matches"), std::string::npos) << same.err;

  // A result that was not produced by its record is reported, with the first difference.
  json summary = json::parse(ReadWholeFile(out + "/summary.json"));
  summary["runs"][0]["IAE_rad_s"] = summary["runs"][0]["IAE_rad_s"].get<double>() * 1.001;
  std::ofstream(out + "/summary.json") << summary.dump(2);
  const auto changed = RunFamvr("rerun '" + out + "'");
  EXPECT_EQ(changed.exit_code, 3) << changed.err;
  const json differs = json::parse(changed.out);
  EXPECT_FALSE(differs["matches"].get<bool>());
  EXPECT_EQ(differs["differing"][0]["first_difference"], "/runs/0/IAE_rad_s") << changed.out;
  std::filesystem::remove_all(out);
  std::remove(study.c_str());
}

TEST(Provenance, SweepTuneAndMapsRecordTheirInputs) {
  const std::string dir = TempPath("many");
  std::filesystem::create_directories(dir);
  const std::string sweep = dir + "/sweep.json";
  std::ofstream(sweep) << R"({"scheme": "batch", "controller": {"c_SF": 1.1},
    "trajectory": {"theta_start_deg": 0, "theta_end_deg": 30, "duration_s": 0.5, "hold_before_s": 0.1, "hold_after_s": 0.1},
    "space": {"points": [{"controller.c_SF": 1.1}, {"controller.c_SF": 1.2}]}})";
  ASSERT_EQ(RunFamvr("sweep --study '" + sweep + "' --out '" + dir + "/s' --threads 1").exit_code, 0);
  const json sp = json::parse(ReadWholeFile(dir + "/s/results.json"))["provenance"];
  EXPECT_EQ(sp["inputs"]["study"]["space"]["points"][1]["controller.c_SF"], 1.2);
  EXPECT_EQ(sp["inputs"]["study"]["arm"]["P_sys_Pa"], 600000);
  EXPECT_EQ(RunFamvr("rerun '" + dir + "/s'").exit_code, 0);

  ASSERT_EQ(RunFamvr("control-map --points 21 --out '" + dir + "/cm'").exit_code, 0);
  const json cp = json::parse(ReadWholeFile(dir + "/cm/control_map.json"))["provenance"];
  EXPECT_EQ(cp["inputs"]["points"], 21);
  EXPECT_EQ(cp["files"]["--actuator"]["content"]["l0_m"], 0.16);
  EXPECT_EQ(RunFamvr("rerun '" + dir + "/cm'").exit_code, 0);

  ASSERT_EQ(RunFamvr("fit --data data/latex_characterization.csv --out '" + dir + "/fit/FIT.json'").exit_code, 0);
  const json fp = json::parse(ReadWholeFile(dir + "/fit/FIT.json"))["provenance"];
  EXPECT_EQ(fp["files"]["--data"]["bytes"],
            std::filesystem::file_size(std::string(FAMVR_SOURCE_DIR) + "/data/latex_characterization.csv"));
  EXPECT_EQ(RunFamvr("rerun '" + dir + "/fit'").exit_code, 0);
  std::filesystem::remove_all(dir);
}

TEST(Provenance, TuneWarnsWhenTheBestPointLiesOnABound) {
  // KP confined to [100, 150], far below the gains that track well: the best KP is the upper bound.
  const std::string study = TempPath("bound.json");
  std::ofstream(study) << R"({"scheme": "batch", "controller": {"scenario": "corrected", "c_SF": 1.1},
    "trajectory": {"theta_start_deg": 0, "theta_end_deg": 30, "duration_s": 0.5, "hold_before_s": 0.1, "hold_after_s": 0.3},
    "tune": {"variables": [{"name": "KP", "lower": 100, "upper": 150, "start": 110}],
             "objective": {"IAE_weight": 1, "energy_weight": 0, "chatter_penalty": 0},
             "max_evaluations": 20, "starts": 1,
             "training": {"points": [{"trajectory.duration_s": 0.5}]},
             "test": {"points": [{"trajectory.duration_s": 0.6}]}}})";
  const std::string out = TempPath("bound_out");
  const auto r = RunFamvr("tune --study '" + study + "' --out '" + out + "' --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json t = json::parse(ReadWholeFile(out + "/tune.json"));
  const double best = t["best"]["point"]["KP"].get<double>();
  ASSERT_EQ(t["best_on_bound"].size(), 1u) << t.dump(2);
  EXPECT_EQ(t["best_on_bound"][0]["name"], "KP");
  EXPECT_EQ(t["best_on_bound"][0]["bound"], "upper");
  EXPECT_NEAR(best, 150.0, 1e-4);
  EXPECT_NE(r.err.find("warning: tune: the best point lies on the upper bound of KP"), std::string::npos) << r.err;
  std::filesystem::remove_all(out);
  std::remove(study.c_str());
}

}  // namespace
}  // namespace famvr
