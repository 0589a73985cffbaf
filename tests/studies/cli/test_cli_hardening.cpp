// Issue 13 as a hostile user would try it: every example gives exit 2 with a
// message naming the file, field or flag (or runs correctly where the input is
// legitimate); no signal, no hang.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadWholeFile;

/// famvr ARGS, optionally with environment assignments (e.g. "OMP_NUM_THREADS=4").
testing::RunResult RunFamvr(const std::string& args, const std::string& env = "") {
  if (env.empty()) return testing::RunFamvr(args);
  static int counter = 0;
  const std::string base = testing::UniqueTempPath("famvr_harden_env_", std::to_string(counter++));
  const std::string command = std::string("cd '") + FAMVR_SOURCE_DIR + "' && env " + env + " '" + FAMVR_BINARY + "' " +
                              args + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(command.c_str());
  testing::RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadWholeFile(base + ".out");
  result.err = ReadWholeFile(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return result;
}

const std::string kData = std::string(FAMVR_SOURCE_DIR) + "/data/";

class CliHardening : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::UniqueTempPath("famvr_harden_", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
    return Path(name);
  }
  /// A short valid simulation study (0.5 s in all) with absolute data paths.
  static json SmallStudy() {
    return {{"actuator", kData + "latex_fam.json"},
            {"arm", kData + "arm.json"},
            {"scheme", "batch"},
            {"controller", {{"scenario", "corrected"}, {"c_SF", 1.1}}},
            {"trajectory",
             {{"theta_start_deg", 0},
              {"theta_end_deg", 10},
              {"duration_s", 0.3},
              {"hold_before_s", 0.1},
              {"hold_after_s", 0.1}}}};
  }
  std::string WriteJson(const std::string& name, const json& j) const { return Write(name, j.dump(1)); }

  std::string dir_;
};

/// Exit 2, "famvr: error:", every needle in stderr.
void ExpectInputError(const testing::RunResult& r, std::initializer_list<std::string> needles) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("famvr: error:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  for (const std::string& needle : needles)
    EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " in: " << r.err;
}

TEST_F(CliHardening, DeeplyNestedJsonIsRefusedByEveryReader) {
  const std::string deep = Write("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  ExpectInputError(RunFamvr("simulate --study '" + deep + "' --out '" + Path("o") + "'"), {deep, "nested deeper"});
  ExpectInputError(RunFamvr("actuator --actuator '" + deep + "' --pressure-kPa 300 --strain 0.1"), {deep, "nested"});
  json study = SmallStudy();
  study["arm"] = deep;
  ExpectInputError(RunFamvr("simulate --study '" + WriteJson("s.json", study) + "' --out '" + Path("o") + "'"),
                   {"field \"arm\"", "nested deeper"});
}

TEST_F(CliHardening, DuplicateKeysOverflowBomAndComments) {
  const std::string dup = Write("dup.json", R"({"scheme": "batch", "scheme": "orderly"})");
  ExpectInputError(RunFamvr("simulate --study '" + dup + "' --out '" + Path("o") + "'"), {dup, "\"scheme\"", "twice"});
  std::string big = SmallStudy().dump();
  big.replace(big.find("\"duration_s\":0.3"), 16, "\"duration_s\":1e999");
  const std::string big_file = Write("big.json", big);
  ExpectInputError(RunFamvr("simulate --study '" + big_file + "' --out '" + Path("o") + "'"),
                   {big_file, "trajectory.duration_s", "outside the range of a double"});
  // A BOM and // comments are fine: the study runs.
  const std::string bom = Write("bom.json", "\xEF\xBB\xBF// a comment\n" + SmallStudy().dump());
  const auto ok = RunFamvr("simulate --study '" + bom + "' --out '" + Path("bom_out") + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(Path("bom_out/summary.json")));
}

TEST_F(CliHardening, BinaryGarbageIsEscapedInMessages) {
  const std::string garbage = Write("garbage.json", std::string("{\"a\": \x01\x80\xfe\xff}"));
  const auto r = RunFamvr("actuator --actuator '" + garbage + "' --pressure-kPa 300 --strain 0.1");
  ExpectInputError(r, {garbage});
  for (char c : r.err) {
    const auto byte = static_cast<unsigned char>(c);
    EXPECT_TRUE(c == '\n' || (byte >= 0x20 && byte < 0x7f)) << "raw byte " << static_cast<int>(byte);
  }
}

TEST_F(CliHardening, FoldersWhereFilesAreExpected) {
  ExpectInputError(RunFamvr("actuator --actuator /tmp --pressure-kPa 300 --strain 0.1"), {"/tmp", "is a folder"});
  ExpectInputError(RunFamvr("simulate --study '" + dir_ + "' --out '" + Path("o") + "'"), {dir_, "is a folder"});
  json study = SmallStudy();
  study["actuator"] = "../data";  // relative to the study file: DIR/data, a folder
  std::filesystem::create_directories(Path("data"));
  std::filesystem::create_directories(Path("sub"));
  ExpectInputError(RunFamvr("simulate --study '" + WriteJson("sub/s.json", study) + "' --out '" + Path("o") + "'"),
                   {"field \"actuator\"", "is a folder"});
  std::filesystem::create_directories(Path("part/results.json"));  // merge input whose table is a folder
  ExpectInputError(RunFamvr("merge '" + Path("part") + "' --out '" + Path("merged") + "'"),
                   {Path("part/results.json"), "is a folder"});
  ExpectInputError(RunFamvr("fit --data /tmp --out '" + Path("fit.json") + "'"), {"--data /tmp", "is a folder"});
}

TEST_F(CliHardening, NumbersAreDecimalFiniteAndInRange) {
  const std::string point = "actuator --strain 0.1 --pressure-kPa ";
  ExpectInputError(RunFamvr(point + "0x10"), {"--pressure-kPa", "hexadecimal"});
  ExpectInputError(RunFamvr(point + "1e308"), {"--pressure-kPa", "1e308"});
  ExpectInputError(RunFamvr("actuator --pressure-kPa 300 --strain -0.99"), {"--strain", "-0.99"});
  ExpectInputError(RunFamvr("actuator --strain 0.1 --invert-force-N -100"), {"--invert-force-N", "-100"});
  ExpectInputError(RunFamvr("actuator --pressure-kPa 300 --strain 0.1 --units 010"), {"--units", "leading zeros"});
  // 1e-320 kPa is a (subnormal) number: evaluated, not "expected a number".
  const auto tiny = RunFamvr(point + "1e-320");
  EXPECT_EQ(tiny.exit_code, 0) << tiny.err;
  const std::string synth = "synthesize-characterization --out '" + Path("c.csv") + "' ";
  ExpectInputError(RunFamvr(synth + "--seed -1"), {"--seed", "-1"});
  ExpectInputError(RunFamvr(synth + "--seed 1e23"), {"--seed", "1e23"});
  ExpectInputError(RunFamvr(synth + "--strain-sigma 1e308"), {"--strain-sigma"});
  ExpectInputError(RunFamvr(synth + "--force-sigma-N 1e308"), {"--force-sigma-N"});
  EXPECT_FALSE(std::filesystem::exists(Path("c.csv")));
}

TEST_F(CliHardening, SimulateFlagsAreConsistentWithTheRun) {
  const std::string study = WriteJson("s.json", SmallStudy());
  const std::string run = "simulate --study '" + study + "' --out '" + Path("o") + "' ";
  ExpectInputError(RunFamvr(run + "--ts-s 0.9"), {"Ts_s", "at least 10"});
  ExpectInputError(RunFamvr(run + "--range-deg 0"), {"--range-deg", "0"});
  ExpectInputError(RunFamvr(run + "--range-deg -20"), {"--range-deg", "-20"});
  ExpectInputError(RunFamvr(run + "--theta-start-deg 5 --range-deg 20"), {"--theta-start-deg", "--range-deg"});
  ExpectInputError(RunFamvr(run + "--m-ext-kg 1e308"), {"--m-ext-kg", "1e308"});
  ExpectInputError(RunFamvr(run + "--ki 1e308"), {"--ki"});
  ExpectInputError(RunFamvr(run + "--s-f 1e308"), {"--s-f"});
  EXPECT_FALSE(std::filesystem::exists(Path("o/summary.json")));
}

TEST_F(CliHardening, ARunLeavingThePhysicalDomainIsANamedError) {
  // In range, but 50 kg at the tip: the arm falls; no NaN or -90 deg rows are written.
  const std::string study = WriteJson("s.json", SmallStudy());
  const auto r = RunFamvr("simulate --study '" + study + "' --out '" + Path("o") + "' --m-ext-kg 50 --duration-s 2");
  ExpectInputError(r, {"run s", "left the physical domain", "t = ", "90 deg"});
  EXPECT_FALSE(std::filesystem::exists(Path("o/s.csv")));
  // In a sweep the point is named.
  json sweep = SmallStudy();
  sweep["trajectory"]["duration_s"] = 2;
  sweep["space"] = {{"points", {{{"arm.M_ext_kg", 0.25}}, {{"arm.M_ext_kg", 50}}}}};
  const auto s = RunFamvr("sweep --threads 1 --study '" + WriteJson("sw.json", sweep) + "' --out '" + Path("sw") + "'");
  ExpectInputError(s, {"point 1", "arm.M_ext_kg", "left the physical domain"});
}

TEST_F(CliHardening, OmpNumThreadsIsCappedLikeTheFlag) {
  json sweep = SmallStudy();
  sweep["space"] = {{"points", {{{"scheme", "batch"}}, {{"scheme", "orderly"}}}}};
  const std::string file = WriteJson("sw.json", sweep);
  const auto r = RunFamvr("sweep --study '" + file + "' --out '" + Path("sw") + "'", "OMP_NUM_THREADS=100000");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("OMP_NUM_THREADS = 100000"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(Path("sw/results.json")));
}

TEST_F(CliHardening, MergeAndResumeDoNotTrustEditedRows) {
  json sweep = SmallStudy();
  sweep["space"] = {{"grid",
                     {{{"field", "trajectory.duration_s"}, {"values", {0.3, 0.4}}},
                      {{"field", "scheme"}, {"values", {"batch", "orderly"}}}}}};
  const std::string file = WriteJson("sw.json", sweep);
  for (const char* shard : {"0/2", "1/2"}) {
    const auto r = RunFamvr("sweep --threads 1 --study '" + file + "' --out '" + Path(std::string("p") + shard[0]) +
                            "' --shard " + shard);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto merged = RunFamvr("merge '" + Path("p0") + "' '" + Path("p1") + "' --out '" + Path("m") + "'");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  const std::string table = Path("p1/results.json");
  const json original = json::parse(ReadWholeFile(table));
  const auto edit = [&](auto change) {
    json j = original;
    change(j["rows"][0]);
    std::ofstream(table) << j.dump(1);
    return RunFamvr("merge '" + Path("p0") + "' '" + Path("p1") + "' --out '" + Path("m2") + "'");
  };
  ExpectInputError(edit([](json& row) { row["steps"] = -5; }), {"steps", "-5"});
  ExpectInputError(edit([](json& row) { row["trajectory.duration_s"] = 0.35; }), {"trajectory.duration_s", "grid"});
  ExpectInputError(edit([](json& row) { row["chatter"] = 7; }), {"chatter"});

  // --resume: an interrupted run (point 2 fails by injection) whose partial file is then edited.
  const std::string out = Path("r");
  const auto failed =
      RunFamvr("sweep --threads 1 --study '" + file + "' --out '" + out + "'", "FAMVR_FAULT_INJECT_POINT=2");
  ASSERT_NE(failed.exit_code, 0);
  const std::string partial = out + "/results.partial.csv";
  std::string text = ReadWholeFile(partial);
  ASSERT_NE(text.find("\n0,"), std::string::npos) << text;
  const size_t last_comma = text.rfind(',', text.find('\n', text.find("\n0,") + 1));
  text.replace(last_comma + 1, text.find('\n', last_comma) - last_comma - 1, "-5");  // steps is the last column
  std::ofstream(partial) << text;
  ExpectInputError(RunFamvr("sweep --threads 1 --resume --study '" + file + "' --out '" + out + "'"),
                   {partial, "steps", "-5"});
  // The efficiency of a resumed row is W_out / E_in (E5) of that row: 12.5 or nan beside its own
  // finite energies is refused with the file and line (line 3: the row of point 0 after the header).
  for (const char* tampered : {"12.5", "nan"}) {
    std::string row = ReadWholeFile(partial);
    const size_t begin = row.find("\n0,") + 3, end = row.find(',', begin);  // efficiency is the first metric
    row.replace(begin, end - begin, tampered);
    if (row.rfind(",-5\n") != std::string::npos) row.replace(row.rfind(",-5\n"), 4, ",1\n");  // steps valid again
    std::ofstream(partial) << row;
    ExpectInputError(RunFamvr("sweep --threads 1 --resume --study '" + file + "' --out '" + out + "'"),
                     {partial + ": line ", "column efficiency: " + std::string(tampered) + " is not W_out_J / E_in_J"});
  }
}

TEST_F(CliHardening, AControlMapTooLargeForMemoryIsRefusedWithItsEstimate) {
  // 2 schemes x 8 scenarios x 1e6 points = 1.6e7 rows, about 3.5 GB of CSV text held in memory.
  const auto r = RunFamvr("control-map --points 1000000 --out '" + Path("cm") + "'");
  ExpectInputError(r, {"--points 1000000", "1.6e+07 rows", "3.5 GB", "284090 at most"});
  EXPECT_FALSE(std::filesystem::exists(Path("cm/control_map.csv")));
}

TEST_F(CliHardening, RunNamesAreCheckedBeforeSimulating) {
  json study = SmallStudy();
  study["name"] = std::string(300, 'a');
  const auto r = RunFamvr("simulate --study '" + WriteJson("long.json", study) + "' --out '" + Path("o") + "'");
  ExpectInputError(r, {"field \"name\"", "at most 200"});
  EXPECT_EQ(r.err.find("simulate: "), std::string::npos) << "simulated before refusing: " << r.err;
  study["name"] = std::string(200, 'a');
  EXPECT_EQ(RunFamvr("simulate --study '" + WriteJson("ok.json", study) + "' --out '" + Path("o") + "'").exit_code, 0);
}

TEST_F(CliHardening, LoopsTerminateOnTheirInputs) {
  json study = json::parse(ReadWholeFile(std::string(FAMVR_SOURCE_DIR) + "/studies-data/tune_csf.json"));
  study["actuator"] = kData + "latex_fam.json";
  study["arm"] = kData + "arm.json";
  study["tune_csf"]["tolerance"] = 1e-17;
  ExpectInputError(RunFamvr("tune-csf --study '" + WriteJson("t.json", study) + "' --out '" + Path("t") + "'"),
                   {"tune_csf.tolerance", "1e-17"});
  study["tune_csf"]["tolerance"] = 0.001;
  study["controller"]["scenario"] = "uncorrected";
  ExpectInputError(RunFamvr("tune-csf --study '" + WriteJson("u.json", study) + "' --out '" + Path("u") + "'"),
                   {"uncorrected"});
}

TEST_F(CliHardening, TuneWeightsAndBoundsAreInRange) {
  json study = json::parse(ReadWholeFile(std::string(FAMVR_SOURCE_DIR) + "/studies-data/tune_gains.json"));
  study["actuator"] = kData + "latex_fam.json";
  study["arm"] = kData + "arm.json";
  study["tune"]["objective"]["IAE_weight"] = 1e308;
  ExpectInputError(RunFamvr("tune --study '" + WriteJson("w.json", study) + "' --out '" + Path("w") + "'"),
                   {"IAE_weight", "1e+308"});
}

TEST_F(CliHardening, FitRefusesOrdersTheDataCannotDetermineAndAbsurdPressures) {
  const auto r = RunFamvr("fit --data data/latex_characterization.csv --out '" + Path("f.json") + "' --force-order 7");
  ExpectInputError(r, {"blocked_force", "order 7", "use order <="});
  std::string csv = ReadWholeFile(kData + "latex_characterization.csv");
  csv += "1e200,100,0.1\n";
  const std::string data = Write("c.csv", csv);
  ExpectInputError(RunFamvr("fit --data '" + data + "' --out '" + Path("g.json") + "'"), {"line", "Pa"});
  // The default orders still fit the repo's data.
  const auto ok = RunFamvr("fit --data data/latex_characterization.csv --out '" + Path("h.json") + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST_F(CliHardening, MapsRefuseWhatWouldBeEmptyOrHuge) {
  // At eps = 0.2 the FAM needs more than 100 kPa (eps_fit(100 kPa) = 0.092): every force would be 0.
  ExpectInputError(RunFamvr("control-map --out '" + Path("cm") + "' --strain 0.2 --psys-kPa 100"),
                   {"--strain", "threshold pressure"});
  ExpectInputError(RunFamvr("transition-map --out '" + Path("tm") + "' --strain 0.3 --psys-kPa 100"),
                   {"buckled at every pressure"});
  ExpectInputError(RunFamvr("force-strain --out '" + Path("fs") + "' --strain-points 100000"),
                   {"--strain-points 100000", "would take about", "GB"});
  ExpectInputError(RunFamvr("sensitivity --pressure-kPa 1e-300 --strain 0"), {"not finite"});
  ExpectInputError(
      RunFamvr("sensitivity --grid --out '" + Path("sg") + "' --pressure-points 10000 --strain-points 10000"),
      {"1e+08 grid points", "GB"});
}

}  // namespace
}  // namespace famvr
