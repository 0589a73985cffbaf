// Bundles of unequal motor units through the famvr commands (docs/model.md section 16,
// issue 20): a list of N identical MUs reproduces today's results of every command bit for
// bit; per-MU fields are reachable by field paths; bad lists exit 2 naming the field.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"
#include "tests/support/temp_path.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadCsv;
using testing::ReadWholeFile;
using testing::RunFamvr;

const std::string kSource = FAMVR_SOURCE_DIR;
const std::string kLatex = kSource + "/data/latex_fam.json";
const std::string kSmall = kSource + "/data/latex_fam_small.json";

class CliUnequal : public testing::TempFolderTest {
 protected:
  CliUnequal() : TempFolderTest("famvr_unequal_") {}
};

/// A short lift that recruits (0 -> 42 deg crosses two transitions), with runs of every scheme
/// and the switching rules.
json LiftStudy() {
  return {{"actuator", kLatex},
          {"arm", kSource + "/data/arm.json"},
          {"scheme", "batch"},
          {"controller", {{"scenario", "corrected"}, {"c_SF", 1.1}}},
          {"trajectory",
           {{"theta_start_deg", 0},
            {"theta_end_deg", 42},
            {"duration_s", 1.5},
            {"hold_before_s", 0.2},
            {"hold_after_s", 0.3}}},
          {"runs",
           json::array({{{"name", "batch"}, {"scheme", "batch"}},
                        {{"name", "orderly"}, {"scheme", "orderly"}},
                        {{"name", "semu"}, {"scheme", "semu"}},
                        {{"name", "orderly_hyst"},
                         {"scheme", "orderly"},
                         {"controller", {{"scenario", "under_eps"}, {"hysteresis", 0.1}, {"min_dwell_s", 0.05}}}}})}};
}

json ThreeIdentical() { return {{"units", json::array({{{"actuator", kLatex}, {"count", 3}}})}, {"order", "size"}}; }

/// The JSON without what records the inputs (provenance, wall times): the results only.
json Results(json j) {
  if (j.is_object()) {
    for (const char* key : {"provenance", "wall_s", "study", "file", "bundle", "inputs"}) j.erase(key);
    for (auto& item : j.items()) item.value() = Results(item.value());
  } else if (j.is_array()) {
    for (auto& v : j) v = Results(v);
  }
  return j;
}

TEST_F(CliUnequal, SimulateWithThreeListedIdenticalMusIsTodaysRunBitForBit) {
  const json plain = LiftStudy();
  json listed = plain;
  listed["bundle"] = ThreeIdentical();
  ASSERT_EQ(RunFamvr("simulate --study " + Write("plain.json", plain) + " --out " + Path("a")).exit_code, 0);
  ASSERT_EQ(RunFamvr("simulate --study " + Write("listed.json", listed) + " --out " + Path("b")).exit_code, 0);
  for (const char* run : {"batch", "orderly", "semu", "orderly_hyst"}) {
    const std::string csv = ReadWholeFile(Path(std::string("a/") + run + ".csv"));
    EXPECT_GT(csv.size(), 1000u);
    EXPECT_EQ(csv, ReadWholeFile(Path(std::string("b/") + run + ".csv"))) << run;
  }
  const json a = Results(json::parse(ReadWholeFile(Path("a/summary.json"))));
  const json b = Results(json::parse(ReadWholeFile(Path("b/summary.json"))));
  EXPECT_EQ(a, b);
}

TEST_F(CliUnequal, SweepAndTuneWithListedIdenticalMusAreTodaysBitForBit) {
  json sweep = LiftStudy();
  sweep.erase("runs");
  sweep["space"] = {{"grid", json::array({{{"field", "trajectory.duration_s"}, {"values", {0.8, 1.5}}},
                                          {{"field", "scheme"}, {"values", {"batch", "orderly", "semu"}}}})}};
  json listed = sweep;
  listed["bundle"] = ThreeIdentical();
  ASSERT_EQ(RunFamvr("sweep --threads 2 --study " + Write("s1.json", sweep) + " --out " + Path("s1")).exit_code, 0);
  ASSERT_EQ(RunFamvr("sweep --threads 2 --study " + Write("s2.json", listed) + " --out " + Path("s2")).exit_code, 0);
  const auto rows = ReadCsv(Path("s1/results.csv"));
  EXPECT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows, ReadCsv(Path("s2/results.csv")));

  json tune = sweep;
  tune.erase("space");
  tune["tune"] = {{"variables", json::array({{{"name", "KP"}, {"lower", 500}, {"upper", 2000}, {"start", 1090}}})},
                  {"objective", {{"IAE_weight", 1.0}, {"energy_weight", 1.0}, {"chatter_penalty", 10.0}}},
                  {"algorithm", "LN_BOBYQA"},
                  {"starts", 1},
                  {"seed", 3},
                  {"max_evaluations", 5},
                  {"training", {{"grid", json::array({{{"field", "scheme"}, {"values", {"batch", "orderly"}}}})}}},
                  {"test", {{"grid", json::array({{{"field", "scheme"}, {"values", {"batch"}}}})}}}};
  json tune_listed = tune;
  tune_listed["bundle"] = ThreeIdentical();
  ASSERT_EQ(RunFamvr("tune --study " + Write("t1.json", tune) + " --out " + Path("t1")).exit_code, 0);
  ASSERT_EQ(RunFamvr("tune --study " + Write("t2.json", tune_listed) + " --out " + Path("t2")).exit_code, 0);
  EXPECT_EQ(ReadWholeFile(Path("t1/history.csv")), ReadWholeFile(Path("t2/history.csv")));
  EXPECT_EQ(Results(json::parse(ReadWholeFile(Path("t1/tune.json")))),
            Results(json::parse(ReadWholeFile(Path("t2/tune.json")))));
}

/// The CSV without its actuator_file column (it names the input file).
std::vector<std::vector<std::string>> WithoutFileColumn(std::vector<std::vector<std::string>> rows) {
  if (rows.empty()) return rows;
  size_t column = rows[0].size();
  for (size_t c = 0; c < rows[0].size(); ++c) {
    if (rows[0][c] == "actuator_file") column = c;
  }
  for (auto& row : rows) {
    if (column < row.size()) row.erase(row.begin() + static_cast<long>(column));
  }
  return rows;
}

TEST_F(CliUnequal, MapsWithABundleFileOfIdenticalMusAreTodaysBitForBit) {
  const std::string bundle = Write("bundle.json", ThreeIdentical());
  struct Map {
    std::string command, flags;
    std::vector<std::string> files;
  };
  const std::vector<Map> maps = {
      {"transition-map", "--hysteresis 0.1", {"transition_map.csv"}},
      {"control-map", "--hysteresis 0.1 --points 301", {"control_map.csv"}},
      {"force-strain", "--strain-points 9", {"force_strain_states.csv", "force_strain_boundaries.csv"}}};
  for (const Map& m : maps) {
    const std::string a = Path(m.command + "_a"), b = Path(m.command + "_b");
    ASSERT_EQ(RunFamvr(m.command + " " + m.flags + " --actuator " + kLatex + " --out " + a).exit_code, 0);
    const auto r = RunFamvr(m.command + " " + m.flags + " --bundle " + bundle + " --out " + b);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const std::string& f : m.files) {
      const auto rows = ReadCsv(a + "/" + f);
      EXPECT_GT(rows.size(), 8u) << m.command;
      EXPECT_EQ(WithoutFileColumn(rows), WithoutFileColumn(ReadCsv(b + "/" + f))) << m.command << " " << f;
    }
  }
}

TEST_F(CliUnequal, TransitionMapOfTwoSizesDiffersAndRecordsTheBundle) {
  // One small then two large MUs: the transition 1 -> 2 is at the small MU's F_max.
  const json bundle = {
      {"units", json::array({{{"actuator", kLatex}, {"count", 2}}, {{"actuator", kSmall}, {"count", 1}}})},
      {"order", "size"}};
  const auto r = RunFamvr("transition-map --bundle " + Write("b.json", bundle) + " --out " + Path("tm"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadWholeFile(Path("tm/transition_map.json")));
  EXPECT_EQ(j.at("bundle").at("contents"), bundle);
  ASSERT_EQ(RunFamvr("transition-map --actuator " + kLatex + " --out " + Path("tm3")).exit_code, 0);
  const json k = json::parse(ReadWholeFile(Path("tm3/transition_map.json")));
  // Row 0: batch, corrected. Size order: 1 -> 2 at the small MU's capacity, 2 -> 3 at small + large.
  const json& t = j.at("rows").at(0).at("transitions");
  const json& t3 = k.at("rows").at(0).at("transitions");
  const double large = t3.at(0).at("control_signal_N").get<double>();  // one large MU's F_max
  const double small = t.at(0).at("control_signal_N").get<double>();
  EXPECT_NEAR(small / large, 0.502201, 1e-5);  // the example's area ratio (4.5 / 6.35)^2
  EXPECT_NEAR(t.at(1).at("control_signal_N").get<double>(), small + large, 1e-9 * large);
}

TEST_F(CliUnequal, PerMuFieldsAreSweptByFieldPath) {
  json sweep = LiftStudy();
  sweep.erase("runs");
  sweep["bundle"] = {
      {"units", json::array({{{"actuator", kSmall}, {"count", 1}}, {{"actuator", kLatex}, {"count", 2}}})}};
  sweep["space"] = {{"grid", json::array({{{"field", "bundle.units.0.actuator.r0_m"}, {"values", {0.004, 0.0045}}},
                                          {{"field", "bundle.units.1.count"}, {"values", {1, 2}}}})}};
  const auto r = RunFamvr("sweep --threads 2 --study " + Write("s.json", sweep) + " --out " + Path("s"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = ReadCsv(Path("s/results.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0][0], "bundle.units.0.actuator.r0_m");
  // Different MUs give different energies (each MU's own volume, E6).
  size_t column = 0;
  for (size_t c = 0; c < rows[0].size(); ++c) {
    if (rows[0][c] == "E_in_J") column = c;
  }
  ASSERT_GT(column, 0u);
  EXPECT_NE(rows[1][column], rows[2][column]);
  EXPECT_NE(rows[1][column], rows[3][column]);
  // An index beyond the list names the path.
  sweep["space"] = {{"grid", json::array({{{"field", "bundle.units.2.count"}, {"values", {1}}}})}};
  const auto bad = RunFamvr("sweep --study " + Write("bad.json", sweep) + " --out " + Path("bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bundle.units.2"), std::string::npos) << bad.err;
}

TEST_F(CliUnequal, BadListsExitTwoNamingTheField) {
  json other_l0 = json::parse(ReadWholeFile(kSmall));
  other_l0["l0_m"] = 0.2;
  const std::string other = Write("other_l0.json", other_l0);
  struct Case {
    json bundle;
    std::string field, fragment;
  };
  const std::vector<Case> cases = {
      {{{"units", json::array({{{"actuator", kLatex}, {"count", 2}}, {{"actuator", other}, {"count", 1}}})}},
       "bundle.units[1].actuator",
       "l0_m"},
      {{{"units", json::array()}}, "bundle.units", "non-empty"},
      {{{"units", json::array({{{"actuator", kLatex}, {"count", 0}}})}}, "bundle.units[0].count", "0"},
      {{{"units", json::array({{{"actuator", kLatex}, {"count", 3}}})}, {"order", "random"}}, "bundle.order", "random"},
      {{{"units", json::array({{{"actuator", kLatex}}})}}, "bundle.units[0].count", "missing"},
      {{{"units", json::array({{{"actuator", kLatex}, {"count", 12}}, {{"actuator", kSmall}, {"count", 5}}})}},
       "bundle.units[1].count",
       "16"}};
  for (const Case& c : cases) {
    json study = LiftStudy();
    study["bundle"] = c.bundle;
    const auto r = RunFamvr("simulate --study " + Write("bad.json", study) + " --out " + Path("bad"));
    EXPECT_EQ(r.exit_code, 2) << c.field << ": " << r.err;
    EXPECT_NE(r.err.find("famvr: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("\"" + c.field), std::string::npos) << c.field << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.field << ": " << r.err;
    // The same list as a map's --bundle file: the message names the file's field.
    const auto m = RunFamvr("transition-map --bundle " + Write("bad_bundle.json", c.bundle) + " --out " + Path("m"));
    EXPECT_EQ(m.exit_code, 2) << m.err;
    EXPECT_NE(m.err.find(c.field.substr(std::string("bundle.").size())), std::string::npos) << m.err;
  }
  // Both sides listed with different N, and "bundle" together with a side.
  json study = LiftStudy();
  study["bundle_plus"] = ThreeIdentical();
  study["bundle_minus"] = {{"units", json::array({{{"actuator", kLatex}, {"count", 2}}})}};
  auto r = RunFamvr("simulate --study " + Write("n.json", study) + " --out " + Path("n"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("\"bundle_minus\""), std::string::npos) << r.err;
  study.erase("bundle_minus");
  study["bundle"] = ThreeIdentical();
  r = RunFamvr("simulate --study " + Write("both.json", study) + " --out " + Path("both"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("\"bundle_plus\""), std::string::npos) << r.err;
}

// Issue 29: --units beside a bundle that lists its MUs would be ignored (the list gives N):
// refused naming the flag and the bundle, in simulate and in the maps; without --units they run
// with the list's N, and a bundle holding only a mounting keeps --units.
TEST_F(CliUnequal, UnitsBesideAListedBundleIsRefusedNotIgnored) {
  json study = LiftStudy();
  study.erase("runs");
  study["trajectory"]["duration_s"] = 0.2;
  study["trajectory"]["hold_after_s"] = 0.0;
  study["bundle"] = {{"units", json::array({{{"actuator", kLatex}, {"count", 2}}})}};
  const std::string file = Write("two.json", study);
  auto r = RunFamvr("simulate --study " + file + " --units 3 --out " + Path("u"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--units 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"bundle\""), std::string::npos) << r.err;
  r = RunFamvr("simulate --study " + file + " --out " + Path("ok"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadCsv(Path("ok/two.csv")).at(0).size(), 6u + 2 * 2);  // P_plus_1..2, P_minus_1..2
  const std::string bundle = Write("b2.json", study["bundle"]);
  r = RunFamvr("transition-map --bundle " + bundle + " --units 3 --out " + Path("tm"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--units 3 / --bundle " + bundle), std::string::npos) << r.err;
  r = RunFamvr("force-strain --strain-points 5 --bundle " + bundle + " --out " + Path("fs"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(ReadWholeFile(Path("fs/force_strain.json"))).at("inputs").at("units"), 2);
  r = RunFamvr("force-strain --strain-points 5 --units 4 --bundle " + Write("m.json", {{"mounting", "tendon"}}) +
               " --out " + Path("fm"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(ReadWholeFile(Path("fm/force_strain.json"))).at("inputs").at("units"), 4);
}

TEST_F(CliUnequal, UnequalUnitsStudyRunsItsBaseAndListsItsVariants) {
  std::ifstream in(kSource + "/studies-data/unequal_units.json");
  json study = json::parse(in);
  // Coarse grid; the study's relative references resolve from its own folder.
  study["space"]["grid"][0]["count"] = 2;
  study["space"]["grid"][1]["count"] = 2;
  for (auto& unit : study["bundle"]["units"]) {
    unit["actuator"] = kSource + "/studies-data/" + unit["actuator"].get<std::string>();
  }
  study["actuator"] = kLatex;
  study["arm"] = kSource + "/data/arm.json";
  study["variants"][2]["bundle"]["units"][0]["actuator"]["file"] = kLatex;
  const auto r = RunFamvr("sweep --threads 2 --study " + Write("unequal.json", study) + " --out " + Path("u"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadCsv(Path("u/results.csv")).size(), 13u);  // 2 x 2 x 3 schemes + header
  EXPECT_EQ(study["variants"].size(), 3u);
}

}  // namespace
}  // namespace famvr
