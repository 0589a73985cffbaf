// famvr under mpirun (issue 9): sweeps and tuning give byte-identical results
// to one process for 2 and 3 ranks, --resume works across ranks, and a rank
// that fails mid-run ends the whole run with a non-zero exit naming the point.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using testing::JsonWithoutProvenance;
using testing::ReadWholeFile;
using testing::RunResult;

const std::string kData = std::string(FAMVR_SOURCE_DIR) + "/data/";

std::string TempPath(const std::string& name) { return testing::UniqueTempPath("famvr_mpi_", name); }

std::string Fresh(const std::string& name) {
  const std::string dir = TempPath(name);
  std::filesystem::remove_all(dir);
  return dir;
}

/// Runs `famvr ARGS` under `mpirun -np RANKS` (RANKS = 0: a plain process), with `env` before it.
RunResult RunRanks(int ranks, const std::string& args, const std::string& env = "") {
  static int counter = 0;
  const std::string base = TempPath("run" + std::to_string(counter++));
  const std::string launcher = ranks > 0 ? std::string(FAMVR_MPIRUN_LINE) + " -np " + std::to_string(ranks) + " " : "";
  const std::string command = "cd '" + std::string(FAMVR_SOURCE_DIR) + "' && " + env + " OMP_NUM_THREADS=1 " +
                              launcher + "'" + FAMVR_BINARY + "' " + args + " >'" + base + ".out' 2>'" + base +
                              ".err' </dev/null";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadWholeFile(base + ".out");
  r.err = ReadWholeFile(base + ".err");
  return r;
}

std::string SweepStudy() {
  const std::string path = TempPath("sweep.json");
  std::ofstream(path) << R"({"actuator": ")" + kData + R"(latex_fam.json", "arm": ")" + kData + R"(arm.json",
    "scheme": "batch", "controller": {"c_SF": 1.1},
    "trajectory": {"range_deg": 20, "duration_s": 0.3, "hold_before_s": 0.05, "hold_after_s": 0.1},
    "space": {"grid": [{"field": "trajectory.duration_s", "from": 0.1, "to": 0.6, "count": 4, "spacing": "log"},
                       {"field": "trajectory.range_deg", "values": [10, 30]},
                       {"field": "scheme", "values": ["batch", "orderly", "semu"]}]}})";
  return path;
}

TEST(CliMpi, SweepOnTwoAndThreeRanksEqualsOneProcessByteForByte) {
  const std::string study = SweepStudy();
  const std::string single = Fresh("sweep_single");
  const RunResult one = RunRanks(0, "sweep --study '" + study + "' --out '" + single + "' --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (int ranks : {2, 3}) {
    const std::string out = Fresh("sweep_ranks" + std::to_string(ranks));
    const RunResult r = RunRanks(ranks, "sweep --study '" + study + "' --out '" + out + "' --threads 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(ReadWholeFile(out + "/results.csv"), ReadWholeFile(single + "/results.csv")) << ranks;
    EXPECT_EQ(JsonWithoutProvenance(out + "/results.json"), JsonWithoutProvenance(single + "/results.json")) << ranks;
    // One summary, from rank 0, naming the ranks.
    EXPECT_NE(r.err.find(std::to_string(ranks) + " ranks x 1 thread"), std::string::npos) << r.err;
    size_t summaries = 0;
    for (size_t at = r.err.find("simulations/s"); at != std::string::npos; at = r.err.find("simulations/s", at + 1)) {
      ++summaries;
    }
    EXPECT_EQ(summaries, 1u) << r.err;
  }
}

TEST(CliMpi, AFailingRankEndsTheRunNamingThePointAndResumeFinishesIt) {
  const std::string study = SweepStudy();
  const std::string single = Fresh("fail_single");
  ASSERT_EQ(RunRanks(0, "sweep --study '" + study + "' --out '" + single + "'").exit_code, 0);

  const std::string out = Fresh("fail_ranks");
  const RunResult failed =
      RunRanks(2, "sweep --study '" + study + "' --out '" + out + "' --threads 1", "FAMVR_FAULT_INJECT_POINT=13");
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_NE(failed.err.find("famvr: error: "), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("point 13 ("), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("trajectory.duration_s="), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("injected failure"), std::string::npos) << failed.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/results.csv"));  // no final file
  EXPECT_FALSE(std::filesystem::exists(out + "/results.json"));
  ASSERT_TRUE(std::filesystem::exists(out + "/results.partial.csv"));

  const RunResult resumed = RunRanks(3, "sweep --study '" + study + "' --out '" + out + "' --threads 1 --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadWholeFile(out + "/results.csv"), ReadWholeFile(single + "/results.csv"));
  EXPECT_EQ(JsonWithoutProvenance(out + "/results.json"), JsonWithoutProvenance(single + "/results.json"));
}

TEST(CliMpi, BadInputUnderMpiExitsWithOneMessage) {
  const RunResult r = RunRanks(2, "sweep --study /nonexistent.json --out " + Fresh("bad"));
  EXPECT_NE(r.exit_code, 0);
  size_t messages = 0;
  for (size_t at = r.err.find("famvr: error:"); at != std::string::npos; at = r.err.find("famvr: error:", at + 1)) {
    ++messages;
  }
  EXPECT_EQ(messages, 1u) << r.err;
}

nlohmann::json WithoutTimings(nlohmann::json j) {
  j.erase("wall_s");
  j.erase("provenance");
  j.erase("threads");
  j.erase("ranks");
  return j;
}

TEST(CliMpi, TuneAndTuneCsfOnRanksEqualOneProcess) {
  nlohmann::json study = {{"scheme", "batch"},
                          {"controller", {{"scenario", "under_eps"}, {"c_SF", 1.0}}},
                          {"trajectory",
                           {{"theta_start_deg", 0},
                            {"theta_end_deg", 42},
                            {"duration_s", 2},
                            {"hold_before_s", 0.2},
                            {"hold_after_s", 0.3}}},
                          {"tune",
                           {{"variables",
                             {{{"name", "KD"}, {"lower", 10}, {"upper", 150}, {"start", 47}},
                              {{"name", "c_SF"}, {"lower", 1.0}, {"upper", 1.3}}}},
                            {"algorithm", "LN_SBPLX"},
                            {"max_evaluations", 10},
                            {"training", {{"grid", {{{"field", "scheme"}, {"values", {"batch", "orderly", "semu"}}}}}}},
                            {"test", {{"points", {{{"trajectory.duration_s", 1.5}}}}}}}}};
  const std::string tune_file = TempPath("tune.json");
  std::ofstream(tune_file) << study.dump(2);
  const std::string single = Fresh("tune_single");
  const RunResult one = RunRanks(0, "tune --study '" + tune_file + "' --out '" + single + "' --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string out = Fresh("tune_ranks");
  const RunResult r = RunRanks(2, "tune --study '" + tune_file + "' --out '" + out + "' --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(WithoutTimings(nlohmann::json::parse(ReadWholeFile(out + "/tune.json"))),
            WithoutTimings(nlohmann::json::parse(ReadWholeFile(single + "/tune.json"))));
  EXPECT_EQ(ReadWholeFile(out + "/history.csv"), ReadWholeFile(single + "/history.csv"));

  study.erase("tune");
  study["controller"] = {{"scenario", "corrected"}};
  study["tune_csf"] = {{"s_eps", {0.85, 1.0}},
                       {"c_SF_lower", 1.0},
                       {"c_SF_upper", 1.3},
                       {"tolerance", 0.02},
                       {"trajectories", {{"points", {{{"scheme", "batch"}}, {{"scheme", "orderly"}}}}}}};
  const std::string csf_file = TempPath("csf.json");
  std::ofstream(csf_file) << study.dump(2);
  const std::string csf_single = Fresh("csf_single");
  ASSERT_EQ(RunRanks(0, "tune-csf --study '" + csf_file + "' --out '" + csf_single + "'").exit_code, 0);
  const std::string csf_out = Fresh("csf_ranks");
  const RunResult c = RunRanks(3, "tune-csf --study '" + csf_file + "' --out '" + csf_out + "' --threads 1");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(ReadWholeFile(csf_out + "/csf_curve.csv"), ReadWholeFile(csf_single + "/csf_curve.csv"));
}

}  // namespace
}  // namespace famvr
