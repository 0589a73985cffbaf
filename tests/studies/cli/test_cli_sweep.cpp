// `famvr sweep` on real simulations (issue 6): rows equal direct simulations,
// 1 and 2 threads give byte-identical files, a run killed with SIGKILL and
// resumed equals an uninterrupted run, merged shards equal a single run, and
// malformed spaces exit 2 with a message naming the field.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/simulator.h"
#include "studies/io/json_fields.h"
#include "studies/io/number_format.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_sweep.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::JsonWithoutProvenance;
using testing::ReadCsv;
using testing::ReadWholeFile;
using testing::RunFamvr;

std::string TempPath(const std::string& name) { return testing::UniqueTempPath("famvr_cli_sweep_", name); }

std::string Fresh(const std::string& name) {
  const std::string dir = TempPath(name);
  std::filesystem::remove_all(dir);
  return dir;
}

const std::string kData = std::string(FAMVR_SOURCE_DIR) + "/data/";

/// A Figure 11-like sweep study with short holds; `space` is the "space" object.
std::string WriteStudy(const std::string& name, const std::string& space, const std::string& trajectory_extra = "") {
  const std::string path = TempPath(name + ".json");
  std::ofstream(path) << R"({"actuator": ")" + kData + R"(latex_fam.json", "arm": ")" + kData +
                             R"(arm.json", "scheme": "batch", "controller": {"c_SF": 1.1},
      "trajectory": {"range_deg": 20, "duration_s": 0.3, "hold_before_s": 0.05, "hold_after_s": 0.1)" +
                             trajectory_extra + R"(},
      "space": )" + space + "}";
  return path;
}

/// 18 short lifts: 3 durations x 2 ranges x 3 schemes.
const std::string kSmallSpace = R"({"grid": [
    {"field": "trajectory.duration_s", "from": 0.1, "to": 0.4, "count": 3, "spacing": "log"},
    {"field": "trajectory.range_deg", "from": 10, "to": 40, "count": 2},
    {"field": "scheme", "values": ["batch", "orderly", "semu"]}]})";

size_t CountLines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(CliSweep, RowsAreDirectSimulationsInTheSpacesOrder) {
  const std::string study_file = WriteStudy("rows", kSmallSpace);
  const std::string out = Fresh("rows_out");
  const auto r = RunFamvr("sweep --study '" + study_file + "' --out '" + out + "' --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Closing summary on stderr.
  EXPECT_NE(r.err.find("18 points (18 evaluated, 0 resumed) on 2 threads"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simulations/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("control steps/s"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/results.partial.csv"));

  const auto rows = ReadCsv(out + "/results.csv");
  ASSERT_EQ(rows.size(), 19u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"trajectory.duration_s", "trajectory.range_deg", "scheme", "efficiency",
                                               "IAE_rad_s", "W_out_J", "E_in_J", "switches_plus", "reversals_plus",
                                               "chatter", "max_units_plus", "steps"}));
  // Independently: the study at each point, parsed and simulated directly.
  const json resolved = ResolveStudyReferences(ReadJsonFile(study_file), study_file);
  json base = resolved;
  base.erase("space");
  const std::vector<double> durations = {0.1, 0.2, 0.4};
  size_t i = 1;
  for (double duration : durations) {
    for (double range : {10.0, 40.0}) {
      for (const char* scheme : {"batch", "orderly", "semu"}) {
        const std::vector<std::string>& row = rows[i++];
        ASSERT_EQ(row.size(), 12u);
        // Log-spaced: 10^(log10 0.1 + k/2 log10 4) is 0.2 up to rounding; the table holds the exact value.
        const double swept_duration = std::stod(row[0]);
        EXPECT_NEAR(swept_duration, duration, 1e-12 * duration);
        const json point = StudyAtPoint(base, {"trajectory.duration_s", "trajectory.range_deg", "scheme"},
                                        {swept_duration, range, scheme});
        const SimulationResult expected = Simulate(ParseSimulationConfig(point, "test"));
        EXPECT_EQ(row[1], FormatNumber(range));
        EXPECT_EQ(row[2], scheme);
        EXPECT_EQ(row[3], FormatNumber(expected.efficiency)) << "row " << i - 1;
        EXPECT_EQ(row[4], FormatNumber(expected.IAE_rad_s)) << "row " << i - 1;
        EXPECT_EQ(row[5], FormatNumber(expected.W_out_J));
        EXPECT_EQ(row[6], FormatNumber(expected.E_in_J));
        EXPECT_EQ(row[7], std::to_string(expected.switches_plus));
        EXPECT_EQ(row[8], std::to_string(expected.reversals_plus));
        EXPECT_EQ(row[9], expected.chatter ? "1" : "0");
        EXPECT_EQ(row[10], std::to_string(expected.max_units_plus));
        EXPECT_EQ(row[11], std::to_string(expected.steps));
      }
    }
  }
  // A 40 deg lift needs more than one MU (the sweep really varies the range).
  EXPECT_NE(rows[4][10], rows[1][10]);
  const json j = json::parse(ReadWholeFile(out + "/results.json"));
  EXPECT_EQ(j["rows"].size(), 18u);
  EXPECT_EQ(j["space"]["shape"], json({3, 2, 3}));
}

TEST(CliSweep, OneAndTwoThreadsGiveByteIdenticalFiles) {
  const std::string study_file = WriteStudy("threads", kSmallSpace);
  const std::string one = Fresh("threads_1");
  const std::string two = Fresh("threads_2");
  ASSERT_EQ(RunFamvr("sweep --study '" + study_file + "' --out '" + one + "' --threads 1").exit_code, 0);
  ASSERT_EQ(RunFamvr("sweep --study '" + study_file + "' --out '" + two + "' --threads 2").exit_code, 0);
  const std::string csv = ReadWholeFile(one + "/results.csv");
  ASSERT_EQ(CountLines(csv), 19u);
  EXPECT_EQ(csv, ReadWholeFile(two + "/results.csv"));
  EXPECT_EQ(JsonWithoutProvenance(one + "/results.json"), JsonWithoutProvenance(two + "/results.json"));
}

/// Starts `famvr ARGS...` in the background (stdout and stderr to /dev/null).
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = FAMVR_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(FAMVR_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

TEST(CliSweep, KilledWithSigkillAndResumedEqualsUninterrupted) {
  // 120 lifts of about 4.3 s each (0.5 M control steps): long enough to kill the run part way.
  const std::string study_file = WriteStudy("kill", R"({"grid": [
      {"field": "trajectory.duration_s", "from": 3.5, "to": 4.5, "count": 20},
      {"field": "trajectory.range_deg", "from": 10, "to": 40, "count": 2},
      {"field": "scheme", "values": ["batch", "orderly", "semu"]}]})");
  const std::string whole = Fresh("kill_whole");
  const std::string killed = Fresh("kill_resumed");
  ASSERT_EQ(RunFamvr("sweep --study '" + study_file + "' --out '" + whole + "' --threads 1").exit_code, 0);

  const pid_t pid = Spawn({"sweep", "--study", study_file, "--out", killed, "--threads", "1"});
  ASSERT_GT(pid, 0);
  const std::string partial = killed + "/results.partial.csv";
  bool exited_early = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (true) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited_early = true;
      break;
    }
    if (CountLines(ReadWholeFile(partial)) >= 2 + 10) break;  // header + 10 rows
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the sweep wrote no rows";
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(exited_early) << "the sweep finished before it could be killed";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  // Killed part way: some rows in the partial file, no final table.
  const size_t rows_before = CountLines(ReadWholeFile(partial)) - 2;
  EXPECT_GE(rows_before, 10u);
  EXPECT_LT(rows_before, 120u);
  EXPECT_FALSE(std::filesystem::exists(killed + "/results.csv"));

  // Without --resume the partial file is not overwritten.
  const auto refused = RunFamvr("sweep --study '" + study_file + "' --out '" + killed + "' --threads 1");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;

  const auto resumed = RunFamvr("sweep --study '" + study_file + "' --out '" + killed + "' --threads 2 --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  std::ostringstream counts;
  counts << "(" << 120 - rows_before << " evaluated, " << rows_before << " resumed)";
  EXPECT_NE(resumed.err.find(counts.str()), std::string::npos) << resumed.err;
  EXPECT_EQ(ReadWholeFile(killed + "/results.csv"), ReadWholeFile(whole + "/results.csv"));
  EXPECT_EQ(JsonWithoutProvenance(killed + "/results.json"), JsonWithoutProvenance(whole + "/results.json"));
  EXPECT_FALSE(std::filesystem::exists(partial));
}

TEST(CliSweep, MergedShardsEqualASingleRunByteForByte) {
  const std::string study_file = WriteStudy("shards", kSmallSpace);
  const std::string single = Fresh("shards_single");
  const std::string s0 = Fresh("shards_0");
  const std::string s1 = Fresh("shards_1");
  const std::string s2 = Fresh("shards_2");
  const std::string merged = Fresh("shards_merged");
  ASSERT_EQ(RunFamvr("sweep --study '" + study_file + "' --out '" + single + "'").exit_code, 0);
  ASSERT_EQ(RunFamvr("sweep --study '" + study_file + "' --out '" + s0 + "' --shard 0/3 --threads 1").exit_code, 0);
  const auto r1 = RunFamvr("sweep --study '" + study_file + "' --out '" + s1 + "' --shard 1/3 --threads 2");
  ASSERT_EQ(r1.exit_code, 0);
  EXPECT_NE(r1.err.find("6 points (shard 1/3 of 18)"), std::string::npos) << r1.err;
  ASSERT_EQ(RunFamvr("sweep --study '" + study_file + "' --out '" + s2 + "' --shard 2/3").exit_code, 0);
  EXPECT_EQ(CountLines(ReadWholeFile(s1 + "/results.csv")), 7u);
  // Merging needs every shard.
  const auto partial = RunFamvr("merge '" + s0 + "' '" + s2 + "' --out '" + merged + "'");
  EXPECT_EQ(partial.exit_code, 2);
  const auto r = RunFamvr("merge '" + s2 + "' '" + s0 + "' '" + s1 + "' --out '" + merged + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadWholeFile(merged + "/results.csv"), ReadWholeFile(single + "/results.csv"));
  EXPECT_EQ(JsonWithoutProvenance(merged + "/results.json"), JsonWithoutProvenance(single + "/results.json"));
}

TEST(CliSweep, MalformedStudiesAndFlagsExit2NamingTheProblem) {
  const auto expect_error = [](const std::string& name, const std::string& space, const std::string& flags,
                               std::vector<std::string> fragments, const std::string& trajectory_extra = "") {
    const std::string study_file = WriteStudy(name, space, trajectory_extra);
    const std::string out = Fresh(name + "_out");
    const auto r = RunFamvr("sweep --study '" + study_file + "' --out '" + out + "' " + flags);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("famvr: error: ", 0), 0u) << name << ": " << r.err;
    for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out + "/results.csv")) << name;
  };
  expect_error("unknown_field", R"({"grid": [{"field": "trajectory.durations_s", "values": [1, 2]}]})", "",
               {"space.grid[0]", "trajectory.durations_s", "unknown"});
  expect_error("unknown_top", R"({"grid": [{"field": "speed", "values": [1]}]})", "", {"speed", "unknown field"});
  expect_error("count0", R"({"grid": [{"field": "trajectory.duration_s", "from": 1, "to": 2, "count": 0}]})", "",
               {"space.grid[0].count", "0"});
  expect_error("log_nonpositive",
               R"({"grid": [{"field": "trajectory.center_deg", "from": 0, "to": 5, "count": 3, "spacing": "log"}]})",
               "", {"space.grid[0].from", "log"});
  expect_error("empty_values", R"({"grid": [{"field": "scheme", "values": []}]})", "", {"space.grid[0].values"});
  expect_error("bad_value", R"({"grid": [{"field": "scheme", "values": ["batch", "random"]}]})", "",
               {"space.grid[0].values", "random", "scheme"});
  expect_error("out_of_range", R"({"grid": [{"field": "controller.c_SF", "from": -1, "to": 1.2, "count": 3}]})", "",
               {"space.grid[0].from", "c_SF"});
  expect_error("shard", kSmallSpace, "--shard 3/3", {"--shard", "3/3"});
  expect_error("shard_text", kSmallSpace, "--shard two", {"--shard", "two"});
  expect_error("threads", kSmallSpace, "--threads -1", {"--threads", ">= 0"});
  // Both trajectory forms in the base study.
  expect_error("base", kSmallSpace, "", {"range_deg", "without its space"}, R"(, "theta_start_deg": 0)");
  // A sweep study has a space, not runs.
  const std::string with_runs = TempPath("runs.json");
  std::ofstream(with_runs) << R"({"scheme": "batch", "trajectory": {"range_deg": 10, "duration_s": 1},
      "runs": [{"name": "a"}], "space": {"points": [{"scheme": "semu"}]}})";
  const auto runs = RunFamvr("sweep --study '" + with_runs + "' --out '" + Fresh("runs_out") + "'");
  EXPECT_EQ(runs.exit_code, 2);
  EXPECT_NE(runs.err.find("\"runs\""), std::string::npos) << runs.err;
  const std::string no_space = TempPath("nospace.json");
  std::ofstream(no_space) << R"({"scheme": "batch", "trajectory": {"range_deg": 10, "duration_s": 1}})";
  const auto missing = RunFamvr("sweep --study '" + no_space + "' --out '" + Fresh("nospace_out") + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("\"space\" is missing"), std::string::npos) << missing.err;
}

TEST(CliSweep, HelpNamesTheFlags) {
  const auto r = RunFamvr("sweep --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--study", "--out", "--threads", "--resume", "--shard"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace famvr
