// Provenance in every output (issue 17): the famvr version, the git commit of the build, the
// command line and the fully resolved inputs; `famvr rerun DIR` repeats a result from its own
// record and says whether it matches; `famvr tune` names a best point that lies on a bound.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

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

/// The folder `dir` of a test: a temporary folder holding the inputs of several commands, some of
/// them read through other files (a bundle's actuator files, a points_file).
struct RerunInputs {
  std::string dir;
  explicit RerunInputs(const std::string& name) : dir(TempPath(name)) {
    std::filesystem::create_directories(dir);
    const std::string data = std::string(FAMVR_SOURCE_DIR) + "/data/";
    std::filesystem::copy_file(data + "latex_fam.json", dir + "/big.json");
    std::filesystem::copy_file(data + "latex_fam_small.json", dir + "/small.json");
    const std::string units =
        R"({"units": [{"actuator": "big.json", "count": 2}, {"actuator": "small.json", "count": 1}], "order": "size"})";
    const std::string lift = R"("controller": {"scenario": "under_eps", "c_SF": 1.0},
      "trajectory": {"theta_start_deg": 0, "theta_end_deg": 30, "duration_s": 0.3, "hold_before_s": 0.05,
                     "hold_after_s": 0.05})";
    std::ofstream(dir + "/bundle.json") << units;
    std::ofstream(dir + "/sim.json") << "{\"scheme\": \"batch\", \"bundle\": " << units << ", " << lift << "}";
    std::ofstream(dir + "/design.csv") << "controller.c_SF\n1.1\n1.2\n";
    std::ofstream(dir + "/sweep.json") << "{\"scheme\": \"batch\", " << lift
                                       << ", \"space\": {\"points_file\": \"design.csv\"}}";
    std::ofstream(dir + "/tune.json") << "{\"scheme\": \"batch\", " << lift << R"(,
      "tune": {"variables": [{"name": "KD", "lower": 10, "upper": 150, "start": 47}], "max_evaluations": 3,
               "training": {"points": [{"scheme": "batch"}]}, "test": {"points": [{"trajectory.duration_s": 0.4}]}}})";
    std::ofstream(dir + "/ac.json") << "{\"scheme\": \"batch\", " << lift << R"(,
      "anti_chatter": {"s_eps": [1.0], "schemes": ["batch"],
        "rules": [{"name": "hysteresis", "variable": "hysteresis", "lower": 0.0, "upper": 0.6, "tolerance": 0.1}],
        "design_set": {"points": [{"trajectory.duration_s": 0.3}]},
        "evaluation_set": {"points": [{"trajectory.duration_s": 0.3}, {"trajectory.duration_s": 0.4}]},
        "evaluation_labels": ["a,b", "x \"q\""]}})";
  }
  std::string Quoted(const std::string& name) const { return "'" + dir + "/" + name + "'"; }
};

TEST(Provenance, EveryFolderIsRerunFromItsRecordAloneAfterItsInputsChange) {
  const RerunInputs in("all");
  const std::string fit = in.dir + "/o_fit/FIT.json";
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"o_sim", "simulate --study " + in.Quoted("sim.json")},
      {"o_sweep", "sweep --threads 1 --study " + in.Quoted("sweep.json")},
      {"o_cm", "control-map --points 11 --bundle " + in.Quoted("bundle.json")},
      {"o_ac", "anti-chatter --threads 1 --study " + in.Quoted("ac.json")},
      {"o_fit", "fit --data data/latex_characterization.csv"},
      {"o_tr", "transition-risk --draws 40 --strain-points 3 --threads 1 --fit '" + fit + "'"},
  };
  for (const auto& [folder, command] : commands) {
    const std::string out = folder == "o_fit" ? fit : in.dir + "/" + folder;
    const auto r = RunFamvr(command + " --out '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.err;
  }
  // (Kept to six commands for ctest time; transition-map, force-strain, tune, sensitivity --grid and
  // plan-characterization rerun the same way, checked by hand.)
  // Every file that a run read through another file is in its record.
  const json sim = json::parse(ReadWholeFile(in.dir + "/o_sim/summary.json"))["provenance"];
  std::set<std::string> read;
  for (const json& f : sim["files_read"]) read.insert(std::filesystem::path(f["path"].get<std::string>()).filename());
  EXPECT_TRUE(read.count("big.json") && read.count("small.json") && read.count("sim.json")) << sim["files_read"];
  // The anti-chatter labels are the user's text: quoted by the one CSV writer.
  const std::string rows = ReadWholeFile(in.dir + "/o_ac/anti_chatter.csv");
  EXPECT_NE(rows.find(",\"a,b\","), std::string::npos) << rows;
  EXPECT_NE(rows.find(",\"x \"\"q\"\"\","), std::string::npos) << rows;

  // The inputs change or go away after the runs: the record alone repeats each of them.
  for (const char* f : {"big.json", "small.json", "bundle.json", "sim.json", "design.csv", "sweep.json"}) {
    std::ofstream(in.dir + "/" + f) << "{ not what was read";
  }
  std::filesystem::remove(in.dir + "/tune.json");
  std::filesystem::remove(in.dir + "/ac.json");
  for (const auto& [folder, command] : commands) {
    const auto r = RunFamvr("rerun '" + in.dir + "/" + folder + "'");
    EXPECT_EQ(r.exit_code, 0) << folder << "\n" << r.err;
    if (r.exit_code == 0) {
      EXPECT_TRUE(json::parse(r.out)["matches"].get<bool>()) << folder << r.out;
    }
  }
}

// Issue 29: the commands whose output is one file that is not JSON write its record FILE.json,
// and `famvr rerun FILE` (or its folder) repeats it: the same CSV / MAT-file, and a changed byte
// of either is found.
TEST(Provenance, OneFileOutputsAreRerunFromTheirRecord) {
  const std::string dir = TempPath("one_file");
  std::filesystem::create_directories(dir + "/export");
  const std::string csv = dir + "/synthetic.csv", mat = dir + "/export/sim.mat";
  ASSERT_EQ(RunFamvr("synthesize-characterization --repeats 2 --out '" + csv + "'").exit_code, 0);
  const std::string study = WriteShortStudy("one_file_sim");
  ASSERT_EQ(RunFamvr("simulate --study '" + study + "' --every 50 --out '" + dir + "/sim'").exit_code, 0);
  auto r = RunFamvr("export --mat '" + mat + "' '" + dir + "/sim'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string& file : {csv, mat}) {
    const json record = json::parse(ReadWholeFile(file + ".json"));
    EXPECT_TRUE(record.at("provenance").contains("command_line")) << file;
    r = RunFamvr("rerun '" + file + "'");
    ASSERT_EQ(r.exit_code, 0) << file << "\n" << r.err;
    const json result = json::parse(r.out);
    EXPECT_TRUE(result.at("matches").get<bool>()) << r.out;
    EXPECT_EQ(result.at("compared").size(), 2u) << r.out;  // the file and its record
    // One byte changed after the header (a MAT-file's first 128 bytes hold its time of writing).
    std::string bytes = ReadWholeFile(file);
    bytes[bytes.size() - 3] = static_cast<char>(bytes[bytes.size() - 3] ^ 1);
    std::ofstream(file, std::ios::binary) << bytes;
    r = RunFamvr("rerun '" + std::filesystem::path(file).parent_path().string() + "'");
    EXPECT_EQ(r.exit_code, 3) << file << "\n" << r.err;
  }
}

// Issue 29: SIGINT or SIGTERM while the repeated command runs: the rerun passes the signal on,
// removes its temporary folder and ends by the signal. The record is written by hand with a
// command that runs for seconds (a 1000 s hold), interrupted as soon as its folder exists.
TEST(Provenance, ASignalDuringARerunRemovesItsTemporaryFolder) {
  const std::string dir = TempPath("signal");
  std::filesystem::create_directories(dir + "/record");
  std::filesystem::create_directories(dir + "/tmp");
  std::ofstream(dir + "/long.json") << R"({"scheme": "batch",
    "trajectory": {"theta_start_deg": 0, "theta_end_deg": 0, "duration_s": 1000}})";
  const json record = {
      {"provenance",
       {{"command_line", {"famvr", "simulate", "--study", "long.json", "--every", "100000", "--out", "o"}},
        {"working_directory", dir}}}};
  std::ofstream(dir + "/record/summary.json") << record.dump();
  for (int signal_number : {SIGINT, SIGTERM}) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      setenv("TMPDIR", (dir + "/tmp").c_str(), 1);
      for (int s : {SIGINT, SIGTERM}) signal(s, SIG_DFL);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
      execl(FAMVR_BINARY, FAMVR_BINARY, "rerun", (dir + "/record").c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const std::string work = dir + "/tmp/famvr_rerun_" + std::to_string(pid);
    // Until the repeated command has started (its output folder exists), at most 5 s.
    for (int i = 0; i < 1000 && !std::filesystem::exists(work + "/out/long.csv.tmp") &&
                    !std::filesystem::exists(work + "/stdout.txt");
         ++i) {
      usleep(5000);
    }
    EXPECT_TRUE(std::filesystem::exists(work)) << work;
    usleep(20000);
    kill(pid, signal_number);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << status;
    EXPECT_FALSE(std::filesystem::exists(work)) << work;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir + "/tmp"));
}

TEST(Provenance, AFailedRerunLeavesNoTemporaryFolder) {
  const RerunInputs in("failed");
  ASSERT_EQ(RunFamvr("control-map --points 5 --out '" + in.dir + "/cm'").exit_code, 0);
  json j = json::parse(ReadWholeFile(in.dir + "/cm/control_map.json"));
  j["provenance"]["command_line"].push_back("--no-such-flag");
  std::ofstream(in.dir + "/cm/control_map.json") << j.dump();
  const auto r = RunFamvr("rerun '" + in.dir + "/cm'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // The rerun's folder is named by its pid, which the log shows: it must be gone.
  const auto at = r.err.find("famvr_rerun_");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string name = r.err.substr(at, r.err.find('/', at) - at);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::temp_directory_path() / name)) << name;
}

TEST(Provenance, AnOutputNeverReplacesAnInput) {
  const RerunInputs in("clobber");
  // `sweep --out .` in the folder of its points_file results.csv: refused before any point is run.
  std::ofstream(in.dir + "/results.csv") << "controller.c_SF\n1.1\n1.2\n";
  std::ofstream(in.dir + "/s.json") << R"({"scheme": "batch", "trajectory": {"theta_start_deg": 0,
    "theta_end_deg": 30, "duration_s": 0.3, "hold_before_s": 0.05, "hold_after_s": 0.05},
    "space": {"points_file": "results.csv"}})";
  const auto r = RunFamvr("sweep --threads 1 --study '" + in.dir + "/s.json' --out '" + in.dir + "/.'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("results.csv: would replace"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a file this run read"), std::string::npos) << r.err;
  EXPECT_EQ(ReadWholeFile(in.dir + "/results.csv"), "controller.c_SF\n1.1\n1.2\n");
  EXPECT_FALSE(std::filesystem::exists(in.dir + "/results.partial.csv"));
  // The same file through a link.
  std::filesystem::create_directories(in.dir + "/o");
  std::filesystem::create_symlink(in.dir + "/results.csv", in.dir + "/o/results.csv");
  const auto linked = RunFamvr("sweep --threads 1 --study '" + in.dir + "/s.json' --out '" + in.dir + "/o'");
  EXPECT_EQ(linked.exit_code, 2) << linked.err;
  EXPECT_EQ(ReadWholeFile(in.dir + "/results.csv"), "controller.c_SF\n1.1\n1.2\n");
  // export --mat onto one of the folder's own files.
  ASSERT_EQ(RunFamvr("control-map --points 5 --out '" + in.dir + "/cm'").exit_code, 0);
  const std::string before = ReadWholeFile(in.dir + "/cm/control_map.csv");
  const auto mat = RunFamvr("export --mat '" + in.dir + "/cm/control_map.csv' '" + in.dir + "/cm'");
  EXPECT_EQ(mat.exit_code, 2) << mat.err;
  EXPECT_NE(mat.err.find("would replace"), std::string::npos) << mat.err;
  EXPECT_EQ(ReadWholeFile(in.dir + "/cm/control_map.csv"), before);
}

TEST(Provenance, ErrorsNameTheSystemsReason) {
  const RerunInputs in("errno");
  // A loop of links is not "no such file".
  std::filesystem::create_symlink(in.dir + "/loop_a", in.dir + "/loop_b");
  std::filesystem::create_symlink(in.dir + "/loop_b", in.dir + "/loop_a");
  const auto loop = RunFamvr("control-map --actuator '" + in.dir + "/loop_a' --out '" + in.dir + "/x'");
  EXPECT_EQ(loop.exit_code, 2);
  EXPECT_NE(loop.err.find("Too many levels of symbolic links"), std::string::npos) << loop.err;
  // A MAT-file that cannot be moved into place says why (not "Success").
  ASSERT_EQ(RunFamvr("control-map --points 5 --out '" + in.dir + "/cm'").exit_code, 0);
  std::filesystem::create_directories(in.dir + "/taken.mat/inside");
  const auto mat = RunFamvr("export --mat '" + in.dir + "/taken.mat' '" + in.dir + "/cm'");
  EXPECT_EQ(mat.exit_code, 2) << mat.err;
  EXPECT_EQ(mat.err.find("Success"), std::string::npos) << mat.err;
  EXPECT_NE(mat.err.find("cannot write ("), std::string::npos) << mat.err;
}

TEST(Provenance, OmpNumThreadsIsChecked) {
  const RerunInputs in("omp");
  for (const char* bad : {"abc", "-3", "0", "2,x"}) {
    setenv("OMP_NUM_THREADS", bad, 1);
    const auto r = RunFamvr("sweep --study " + in.Quoted("sweep.json") + " --out " + in.Quoted("s"));
    unsetenv("OMP_NUM_THREADS");
    EXPECT_EQ(r.exit_code, 2) << bad << r.err;
    EXPECT_NE(r.err.find(std::string("famvr: error: OMP_NUM_THREADS=") + bad + ":"), std::string::npos) << r.err;
  }
  setenv("OMP_NUM_THREADS", "2", 1);
  const auto good = RunFamvr("sweep --study " + in.Quoted("sweep.json") + " --out " + in.Quoted("s"));
  unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(good.exit_code, 0) << good.err;
}

}  // namespace
}  // namespace famvr
