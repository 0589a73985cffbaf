// famvr gsa as a user runs it (issue 14): --help, bad input exits 2 naming the
// field, --design-only + "points_file" in a sweep gives the gsa's own runs,
// 1 and 2 threads and a run killed with SIGKILL then resumed give byte-identical
// files, the study's runs (batch, orderly) get a run column and the chatter
// probability.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/support/cli_runner.h"

namespace famvr::testing {
namespace {

using nlohmann::json;

struct Temp {
  std::vector<std::string> paths;
  ~Temp() {
    for (const auto& p : paths) std::filesystem::remove_all(p);
  }
  std::string Dir(const std::string& name) {
    paths.push_back(UniqueTempPath("cli_gsa_", name));
    std::filesystem::remove_all(paths.back());
    return paths.back();
  }
  std::string Study(const std::string& name, const json& study) {
    const std::string path = Dir(name + ".json");
    std::ofstream(path) << study.dump(2);
    return path;
  }
};

/// A short lift study of the project's default actuator and arm with `gsa`.
json Lift(const json& gsa, double duration_s = 0.5) {
  return {{"actuator", std::string(FAMVR_SOURCE_DIR) + "/data/latex_fam.json"},
          {"arm", std::string(FAMVR_SOURCE_DIR) + "/data/arm.json"},
          {"scheme", "batch"},
          {"controller", {{"scenario", "corrected"}, {"c_SF", 1.0}}},
          {"trajectory",
           {{"theta_start_deg", 0},
            {"theta_end_deg", 42},
            {"duration_s", duration_s},
            {"hold_before_s", 0.1},
            {"hold_after_s", 0.2}}},
          {"gsa", gsa}};
}

const json kFactors = {{"controller.s_eps", {{"dist", "uniform"}, {"a", 0.85}, {"b", 1.15}}},
                       {"controller.c_SF", {{"dist", "uniform"}, {"a", 1.0}, {"b", 1.2}}}};

json Sobol(size_t n, const json& factors = kFactors) {
  return {{"method", "sobol"},
          {"N", n},
          {"seed", 1},
          {"bootstrap", 200},
          {"outputs", {"efficiency", "IAE_rad_s", "chatter"}},
          {"factors", factors}};
}

TEST(CliGsa, HelpListsTheFlags) {
  const RunResult r = RunFamvr("gsa --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--study", "--out", "--threads", "--resume", "--shard", "--design-only", "--analyze"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

TEST(CliGsa, BadInputExitsTwoNamingTheField) {
  Temp t;
  const auto expect = [&](const std::string& name, const json& study, const std::string& text) {
    const std::string file = t.Study(name, study);
    const RunResult r = RunFamvr("gsa --study '" + file + "' --out '" + t.Dir(name + "_out") + "'");
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find("famvr: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << name << ": " << r.err;
  };
  json f = kFactors;
  f["controller.s_eps"] = {{"dist", "weibull"}};
  expect("unknown_dist", Lift(Sobol(16, f)), "\"gsa.factors.controller.s_eps.dist\": unknown distribution");
  f["controller.s_eps"] = {{"dist", "uniform"}, {"a", 1.15}, {"b", 0.85}};
  expect("a_gt_b", Lift(Sobol(16, f)), "\"gsa.factors.controller.s_eps.b\": must be > a");
  f["controller.s_eps"] = {{"dist", "truncnormal"}, {"mu", 1}, {"sigma", -0.1}, {"a", 0.8}, {"b", 1.2}};
  expect("sigma", Lift(Sobol(16, f)), "\"gsa.factors.controller.s_eps.sigma\": must be > 0");
  f = kFactors;
  f["arm.M_ext"] = {{"dist", "uniform"}, {"a", 0.1}, {"b", 0.5}};
  expect("no_such_field", Lift(Sobol(16, f)), "\"gsa.factors.arm.M_ext\": setting");
  expect("n_not_power", Lift(Sobol(1000)), "\"gsa.N\": a Sobol' design needs N a power of 2");
  expect("second_order_morris",
         {{"gsa",
           {{"method", "morris"}, {"trajectories", 10}, {"seed", 1}, {"model", "ishigami"}, {"second_order", true}}}},
         "\"gsa.second_order\": only for \"method\": \"sobol\"");
  f = kFactors;
  f["actuator"] = {{"dist", "fit"}, {"file", "nope.json"}};
  expect("fit", Lift(Sobol(16, f)), "\"gsa.factors.actuator.file\"");
  // A fit file without covariance (famvr fit writes it; a hand-made file may lack it): the
  // fit factor cannot be drawn; the message names the fit file and the field. The file is
  // given relative to the study file.
  const std::string fit_dir = t.Dir("fit_dir");
  std::filesystem::create_directories(fit_dir);
  std::ofstream(fit_dir + "/nocov.json")
      << json{{"blocked_force",
               {{"model", "polynomial"},
                {"coefficients", {0, 6.877e-4, -1.156e-10}},
                {"covariance", {{0, 0, 0}, {0, 4.7e-17, 0}, {0, 0, 3.3e-23}}}}},
              {"free_strain", {{"model", "polynomial"}, {"coefficients", {0, 1.0617e-6, -1.4624e-12, 6.71e-19}}}}}
             .dump();
  f["actuator"] = {{"dist", "fit"}, {"file", "nocov.json"}};
  const std::string study = fit_dir + "/study.json";
  std::ofstream(study) << Lift(Sobol(16, f)).dump(2);
  const RunResult nocov = RunFamvr("gsa --study '" + study + "' --out '" + t.Dir("nocov_out") + "'");
  EXPECT_EQ(nocov.exit_code, 2) << nocov.err;
  EXPECT_NE(nocov.err.find("famvr: error: "), std::string::npos) << nocov.err;
  EXPECT_NE(nocov.err.find("nocov.json"), std::string::npos) << nocov.err;
  EXPECT_NE(nocov.err.find("free_strain.covariance"), std::string::npos) << nocov.err;
  const RunResult none = RunFamvr("gsa --out '" + t.Dir("x") + "'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--study"), std::string::npos);
}

TEST(CliGsa, DesignOnlyRunsAsAPointsFileInAnySweep) {
  Temp t;
  const std::string study = t.Study("design", Lift(Sobol(8)));
  const std::string gsa_dir = t.Dir("design_gsa");
  const RunResult d = RunFamvr("gsa --study '" + study + "' --out '" + gsa_dir + "' --design-only");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_FALSE(std::filesystem::exists(gsa_dir + "/results.csv"));
  const auto design = ReadCsv(gsa_dir + "/design.csv");
  ASSERT_EQ(design.size(), 1u + 8 * 4);
  EXPECT_EQ(design[0], (std::vector<std::string>{"controller.c_SF", "controller.s_eps"}));

  // The same base study as a sweep over the design file.
  json sweep = Lift(Sobol(8));
  sweep.erase("gsa");
  sweep["space"] = {{"points_file", gsa_dir + "/design.csv"}};
  const std::string sweep_study = t.Study("design_sweep", sweep);
  const std::string sweep_dir = t.Dir("design_sweep_out");
  const RunResult s = RunFamvr("sweep --study '" + sweep_study + "' --out '" + sweep_dir + "' --threads 2");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const RunResult g = RunFamvr("gsa --study '" + study + "' --out '" + gsa_dir + "' --threads 2");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto a = ReadCsv(sweep_dir + "/results.csv"), b = ReadCsv(gsa_dir + "/results.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a[0][2], "efficiency");
  ASSERT_EQ(b[0][2], "efficiency");
  ASSERT_EQ(a[0][3], "IAE_rad_s");
  ASSERT_EQ(b[0][3], "IAE_rad_s");
  for (size_t r = 1; r < a.size(); ++r) {
    EXPECT_EQ(a[r][0], b[r][0]);
    EXPECT_EQ(a[r][1], b[r][1]);
    EXPECT_EQ(a[r][2], b[r][2]) << "row " << r;
    EXPECT_EQ(a[r][3], b[r][3]) << "row " << r;
  }
  // A bad design file names the file and the line.
  std::ofstream(gsa_dir + "/bad.csv") << "controller.c_SF,controller.s_eps\n1.1,0.9\n1.1\n";
  sweep["space"] = {{"points_file", gsa_dir + "/bad.csv"}};
  const RunResult bad = RunFamvr("sweep --study '" + t.Study("bad_sweep", sweep) + "' --out '" + t.Dir("bad") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("\"space.points_file\""), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("bad.csv:3: expected 2 cells"), std::string::npos) << bad.err;
}

TEST(CliGsa, RunsGetARunColumnAndTheChatterProbability) {
  Temp t;
  json study = Lift(Sobol(8));
  study["runs"] = {{{"name", "batch"}, {"scheme", "batch"}}, {{"name", "orderly"}, {"scheme", "orderly"}}};
  const std::string file = t.Study("runs", study);
  const std::string one = t.Dir("runs_1"), two = t.Dir("runs_2");
  const RunResult a = RunFamvr("gsa --study '" + file + "' --out '" + one + "' --threads 1");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const RunResult b = RunFamvr("gsa --study '" + file + "' --out '" + two + "' --threads 2");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* f : {"results.csv", "indices.csv", "convergence.csv", "indices.json"}) {
    EXPECT_EQ(ReadWholeFile(one + "/" + f), ReadWholeFile(two + "/" + f)) << f;
  }
  const auto rows = ReadCsv(one + "/indices.csv");
  const json j = json::parse(ReadWholeFile(one + "/indices.json"));
  size_t constant = 0;  // a constant output (e.g. chatter never happening) has no index rows
  for (const json& w : j["warnings"])
    constant += w.get<std::string>().find("constant output, no index") != std::string::npos;
  ASSERT_EQ(rows.size(), 1u + (2 * 3 - constant) * 2);  // (runs x outputs - constant ones) x factors
  EXPECT_EQ(rows[0][0], "run");
  EXPECT_EQ(rows[1][0], "batch");
  EXPECT_EQ(rows.back()[0], "orderly");
  // X17: per run and for "any" run, over the N = 8 draws (the rows of A).
  ASSERT_EQ(j["chatter_probability"].size(), 3u);
  EXPECT_EQ(j["chatter_probability"][2]["run"], "any");
  EXPECT_EQ(j["chatter_probability"][2]["runs_counted"], json({"batch", "orderly"}));
  for (const json& c : j["chatter_probability"]) {
    EXPECT_EQ(c["draws"], 8);
    EXPECT_FALSE(c.contains("runs"));
    EXPECT_LE(c["wilson_low"].get<double>(), c["probability"].get<double>());
    EXPECT_GE(c["wilson_high"].get<double>(), c["probability"].get<double>());
    EXPECT_LE(c["clopper_pearson_low"].get<double>(), c["probability"].get<double>());
    EXPECT_GE(c["clopper_pearson_high"].get<double>(), c["probability"].get<double>());
  }
  // A draw chatters when any run does: at least as often as either run.
  EXPECT_GE(j["chatter_probability"][2]["chattering_draws"], j["chatter_probability"][0]["chattering_draws"]);
  EXPECT_GE(j["chatter_probability"][2]["chattering_draws"], j["chatter_probability"][1]["chattering_draws"]);
  EXPECT_NE(a.err.find("chatter probability [batch]"), std::string::npos) << a.err;
  // Every row of the results is one lift: the orderly block is rows 33 ... 64.
  const auto results = ReadCsv(one + "/results.csv");
  ASSERT_EQ(results.size(), 1u + 2 * 32);
  EXPECT_EQ(results[1][0], "batch");
  EXPECT_EQ(results[33][0], "orderly");
  EXPECT_EQ(results[1][1], results[33][1]);  // the same design for both runs
}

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

size_t Lines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(CliGsa, KilledWithSigkillAndResumedGivesTheSameFiles) {
  Temp t;
  // 64 lifts of about 3.3 s each: long enough to kill the run part way.
  const std::string file = t.Study("kill", Lift(Sobol(16), 3.0));
  const std::string whole = t.Dir("kill_whole"), killed = t.Dir("kill_resumed");
  ASSERT_EQ(RunFamvr("gsa --study '" + file + "' --out '" + whole + "' --threads 2").exit_code, 0);

  const pid_t pid = Spawn({"gsa", "--study", file, "--out", killed, "--threads", "1"});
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
    if (Lines(ReadWholeFile(partial)) >= 2 + 8) break;  // header + 8 rows
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the gsa run wrote no rows";
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(exited_early) << "the run finished before it could be killed";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(std::filesystem::exists(killed + "/indices.csv"));
  const size_t before = Lines(ReadWholeFile(partial)) - 2;
  EXPECT_LT(before, 64u);

  const RunResult resumed = RunFamvr("gsa --study '" + file + "' --out '" + killed + "' --threads 2 --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(before) + " resumed"), std::string::npos) << resumed.err;
  for (const char* f :
       {"design.csv", "results.csv", "results.json", "indices.csv", "convergence.csv", "indices.json"}) {
    EXPECT_EQ(ReadWholeFile(killed + "/" + f), ReadWholeFile(whole + "/" + f)) << f;
  }
  // --analyze DIR recomputes the same indices from results.csv and DIR/study.json.
  std::filesystem::remove(killed + "/indices.csv");
  const RunResult analyzed = RunFamvr("gsa --analyze '" + killed + "'");
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.err;
  EXPECT_EQ(ReadWholeFile(killed + "/indices.csv"), ReadWholeFile(whole + "/indices.csv"));
}

/// The text of a file, with line `line` (1-based) replaced by `f(line)`.
void EditLines(const std::string& path, const std::function<std::string(int, const std::string&)>& f) {
  std::ifstream in(path);
  std::string text, line;
  for (int n = 1; std::getline(in, line); ++n) text += f(n, line) + "\n";
  in.close();
  std::ofstream(path) << text;
}

TEST(CliGsa, AnalyzeRefusesAReorderedTableAForeignStudyAndATextCell) {
  // Issue 29: an analysis of rows that are not the study's design in its order, of a study
  // whose factors are not the table's columns, or of a text output, is refused with exit 2.
  Temp t;
  const std::string study =
      t.Study("ish", {{"gsa", {{"N", 16}, {"seed", 2}, {"model", "ishigami"}, {"bootstrap", 50}}}});
  const std::string dir = t.Dir("ish_out");
  ASSERT_EQ(RunFamvr("gsa --study '" + study + "' --out '" + dir + "'").exit_code, 0);
  // The test function's table holds the design (x1, x2, x3) and y; swap data rows 2 and 3 (lines 3, 4).
  const std::string shuffled = t.Dir("shuffled");
  std::filesystem::create_directories(shuffled);
  std::filesystem::copy(dir + "/study.json", shuffled + "/study.json");
  std::filesystem::copy(dir + "/results.csv", shuffled + "/results.csv");
  std::string line3, line4;
  EditLines(shuffled + "/results.csv", [&](int n, const std::string& l) {
    if (n == 3) line3 = l;
    if (n == 4) line4 = l;
    return l;
  });
  EditLines(shuffled + "/results.csv", [&](int n, const std::string& l) {
    return n == 3 ? line4 : n == 4 ? line3 : l;
  });
  const RunResult a = RunFamvr("gsa --analyze '" + shuffled + "'");
  EXPECT_EQ(a.exit_code, 2) << a.err;
  EXPECT_NE(a.err.find(shuffled + "/results.csv:3, column \"x"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("not a Saltelli design"), std::string::npos) << a.err;
  // A study whose factors are not the table's columns (the G function of x1, x2; the table has x3 too).
  const std::string other =
      t.Study("other", {{"gsa", {{"N", 16}, {"seed", 2}, {"model", {{"sobol_g", {0, 1}}}}, {"bootstrap", 50}}}});
  const RunResult b = RunFamvr("gsa --analyze '" + dir + "' --study '" + other + "' --out '" + t.Dir("b") + "'");
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find(dir + "/results.csv: the table's design columns are not the study's factors"), std::string::npos)
      << b.err;
  EXPECT_NE(b.err.find("not factors of the study: x3"), std::string::npos) << b.err;
  // A text cell in the output column: the file, line, column and value.
  const std::string text = t.Dir("text");
  std::filesystem::create_directories(text);
  std::filesystem::copy(dir + "/study.json", text + "/study.json");
  std::filesystem::copy(dir + "/results.csv", text + "/results.csv");
  EditLines(text + "/results.csv",
            [](int n, const std::string& l) { return n == 5 ? l.substr(0, l.rfind(',')) + ",oops" : l; });
  const RunResult c = RunFamvr("gsa --analyze '" + text + "'");
  EXPECT_EQ(c.exit_code, 2) << c.err;
  EXPECT_NE(c.err.find(text + "/results.csv:5, column \"y\": expected a number, got \"oops\""), std::string::npos)
      << c.err;
}

TEST(CliGsa, RerunRepeatsAGsaFolderAndAnAnalysis) {
  // Issue 29: every gsa folder records its provenance (indices.json), so famvr rerun repeats it.
  Temp t;
  const std::string study =
      t.Study("ish", {{"gsa", {{"N", 32}, {"seed", 3}, {"model", "ishigami"}, {"bootstrap", 100}}}});
  const std::string dir = t.Dir("ish_out");
  ASSERT_EQ(RunFamvr("gsa --study '" + study + "' --out '" + dir + "'").exit_code, 0);
  std::filesystem::remove(study);  // the rerun uses the recorded study
  const RunResult again = RunFamvr("rerun '" + dir + "'");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("matches"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("indices.csv: same"), std::string::npos) << again.err;
  // An analysis written into its own folder (no --out) is repeated into another one.
  ASSERT_EQ(RunFamvr("gsa --analyze '" + dir + "'").exit_code, 0);
  const RunResult analyzed = RunFamvr("rerun '" + dir + "'");
  EXPECT_EQ(analyzed.exit_code, 0) << analyzed.err;
  EXPECT_NE(analyzed.err.find("--analyze"), std::string::npos) << analyzed.err;
  EXPECT_NE(analyzed.err.find("indices.json: same"), std::string::npos) << analyzed.err;
}

}  // namespace
}  // namespace famvr::testing
