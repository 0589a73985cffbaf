// Resistive forces of compressed fixed-end MUs through the famvr commands (docs/model.md
// section 17, issue 30): a tendon mounting gives every output of a run without a resistive
// block bit for bit; the resistive block, the mounting and the controller's resistance are
// validated (exit 2, the field named); `famvr actuator` prints the net force X25 and the bulge X29.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"
#include "tests/support/temp_path.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadWholeFile;
using testing::RunFamvr;

const std::string kSource = FAMVR_SOURCE_DIR;
const std::string kLatex = kSource + "/data/latex_fam.json";
const std::string kFixedEnd = kSource + "/data/latex_fam_fixed_end.json";

class CliResistive : public testing::TempFolderTest {
 protected:
  CliResistive() : TempFolderTest("famvr_resistive_") {}
};

json LiftStudy(const std::string& actuator) {
  return {{"actuator", actuator},
          {"arm", kSource + "/data/arm.json"},
          {"scheme", "batch"},
          {"controller", {{"scenario", "corrected"}}},
          {"trajectory",
           {{"theta_start_deg", 0},
            {"theta_end_deg", 42},
            {"duration_s", 1.5},
            {"hold_before_s", 0.2},
            {"hold_after_s", 0.3}}},
          {"runs", json::array({{{"name", "batch"}, {"scheme", "batch"}},
                                {{"name", "orderly"}, {"scheme", "orderly"}},
                                {{"name", "semu"}, {"scheme", "semu"}}})}};
}

/// summary.json's runs without the fields that name inputs or time the run.
json Results(const std::string& summary_path) {
  json runs = json::parse(ReadWholeFile(summary_path)).at("runs");
  for (json& r : runs) {
    r.erase("wall_s");
    r.erase("csv");
  }
  return runs;
}

TEST_F(CliResistive, TendonMountingEqualsTheStudyBitForBit) {
  json tendon = LiftStudy(kFixedEnd);
  tendon["bundle"] = {{"mounting", "tendon"}};
  const auto study = RunFamvr("simulate --study " + Write("study.json", LiftStudy(kLatex)) + " --out " + Path("study"));
  const auto mounted = RunFamvr("simulate --study " + Write("tendon.json", tendon) + " --out " + Path("tendon"));
  ASSERT_EQ(study.exit_code, 0) << study.err;
  ASSERT_EQ(mounted.exit_code, 0) << mounted.err;
  EXPECT_EQ(Results(Path("study/summary.json")).dump(), Results(Path("tendon/summary.json")).dump());
  for (const char* run : {"batch", "orderly", "semu"}) {
    const std::string csv = std::string("/") + run + ".csv";
    EXPECT_EQ(ReadWholeFile(Path("study") + csv), ReadWholeFile(Path("tendon") + csv)) << run;
  }
  // The same actuator fixed-end differs (the vented MUs resist) and reports its bulge.
  json fixed = LiftStudy(kFixedEnd);
  const auto resisting = RunFamvr("simulate --study " + Write("fixed.json", fixed) + " --out " + Path("fixed"));
  ASSERT_EQ(resisting.exit_code, 0) << resisting.err;
  const json runs = Results(Path("fixed/summary.json"));
  EXPECT_NE(runs.dump(), Results(Path("study/summary.json")).dump());
  EXPECT_GT(runs[0].at("resistive").at("max_bulge_mm").get<double>(), 0.0);
  EXPECT_EQ(runs[0].at("resistive").at("resistance").get<std::string>(), "modelled");
  const auto ignored =
      RunFamvr("simulate --study " + Path("fixed.json") + " --resistance ignored --run batch --out " + Path("ignored"));
  ASSERT_EQ(ignored.exit_code, 0) << ignored.err;
  EXPECT_EQ(Results(Path("ignored/summary.json"))[0].at("resistive").at("resistance").get<std::string>(), "ignored");
}

TEST_F(CliResistive, BadResistiveFieldsExitTwoNamingTheField) {
  json actuator = json::parse(ReadWholeFile(kFixedEnd));
  for (const auto& [field, value] : {std::pair{"delta_c", json(1.0)}, {"k0_N", json(-1.0)}, {"kc_N", json("x")}}) {
    json bad = actuator;
    bad["resistive"][field] = value;
    const auto r = RunFamvr("actuator --actuator " + Write("bad.json", bad) + " --pressure-kPa 100 --strain 0.1");
    EXPECT_EQ(r.exit_code, 2) << field;
    EXPECT_NE(r.err.find(std::string("resistive.") + field), std::string::npos) << r.err;
  }
  json study = LiftStudy(kFixedEnd);
  study["bundle"] = {{"mounting", "glued"}};
  auto r = RunFamvr("simulate --study " + Write("s.json", study) + " --out " + Path("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bundle.mounting"), std::string::npos) << r.err;
  r = RunFamvr("simulate --study " + Write("s2.json", LiftStudy(kFixedEnd)) + " --resistance maybe --out " +
               Path("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resistance"), std::string::npos) << r.err;
}

TEST_F(CliResistive, ActuatorPrintsNetForceAndBulge) {
  // A vented MU at eps = 0.15 with the EXAMPLE parameters: -13.5 N; w = 2 l0 / pi sqrt(0.15).
  const auto r = RunFamvr("actuator --actuator " + kFixedEnd + " --pressure-kPa 0 --strain 0.15");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j.at("force_N").get<double>(), -13.5, 1e-12);
  EXPECT_NEAR(j.at("bulge_mm").get<double>(), 1e3 * 2 * 0.16 / 3.141592653589793 * std::sqrt(0.15), 1e-9);
}

TEST_F(CliResistive, TransitionMapIgnoredJumpsUpByVentedResistance) {
  const auto modelled = RunFamvr("transition-map --actuator " + kFixedEnd + " --out " + Path("m"));
  const auto ignored = RunFamvr("transition-map --actuator " + kFixedEnd + " --resistance ignored --out " + Path("i"));
  ASSERT_EQ(modelled.exit_code, 0) << modelled.err;
  ASSERT_EQ(ignored.exit_code, 0) << ignored.err;
  const json m = json::parse(ReadWholeFile(Path("m/transition_map.json")));
  const json i = json::parse(ReadWholeFile(Path("i/transition_map.json")));
  EXPECT_EQ(m.at("resistance"), "modelled");
  int corrected_rows = 0;
  for (std::size_t row = 0; row < m.at("rows").size(); ++row) {
    if (m["rows"][row].at("scenario") != "corrected") continue;
    ++corrected_rows;
    for (const json& t : m["rows"][row].at("transitions")) EXPECT_NEAR(t.at("jump_N").get<double>(), 0.0, 1e-6);
    for (const json& t : i["rows"][row].at("transitions")) EXPECT_NEAR(t.at("jump_N").get<double>(), 13.5, 1e-6);
  }
  EXPECT_EQ(corrected_rows, 2);
}

}  // namespace
}  // namespace famvr
