// Strict JSON (issue 17): the shipped files have no comments and say what they are in
// "description"; every study reader accepts "description" wherever it can appear (study, run,
// inline actuator and arm, sweep space, tune, tune_csf, the tuning sets) and still rejects a
// misspelled key; // comments stay accepted on input.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "base/input_error.h"
#include "studies/io/actuator_file.h"
#include "studies/io/arm_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/simulation_sweep.h"
#include "studies/tuning/csf_curve.h"
#include "studies/tuning/tuning.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadWholeFile;
using testing::UniqueTempPath;

const std::string kSource = FAMVR_SOURCE_DIR;
const std::string kStudy = kSource + "/studies/described.json";

json Resolved(const json& study) { return ResolveStudyReferences(study, kStudy); }

json DescribedBase() {
  json study = json::parse(R"({
    "description": "a study", "actuator": {"file": "../data/latex_fam.json", "description": "mine"},
    "arm": {"file": "../data/arm.json", "description": "my arm"}, "scheme": "batch",
    "controller": {"scenario": "under_eps", "c_SF": 1.0},
    "trajectory": {"theta_start_deg": 0, "theta_end_deg": 42, "duration_s": 2}})");
  return study;
}

TEST(DescriptionField, AcceptedInStudyRunsActuatorAndArm) {
  json study = DescribedBase();
  study["runs"] = json::parse(R"([{"name": "a", "description": "first run"}, {"name": "b"}])");
  const json resolved = Resolved(study);
  const std::vector<StudyRun> runs = ExpandRuns(resolved, kStudy);
  ASSERT_EQ(runs.size(), 2u);
  for (const StudyRun& run : runs) EXPECT_NO_THROW(ParseSimulationConfig(run.spec, kStudy));
  // The actuator and arm keep their description and write it back.
  const ActuatorData actuator = ParseActuatorJson(json::parse(R"({"name": "x", "source": "y", "description": "d",
      "l0_m": 0.16, "r0_m": 0.00635, "alpha0_deg": 28.7, "pressure_range_Pa": [0, 700000],
      "blocked_force": {"model": "polynomial", "coefficients": [0, 6.877e-4, -1.156e-10]},
      "free_strain": {"model": "polynomial", "coefficients": [0, 1.0617e-6, -1.4624e-12, 6.71e-19]}})"),
                                                  "a.json");
  EXPECT_EQ(ActuatorToJson(actuator)["description"], "d");
  ArmData arm = LoadArmFile(kSource + "/data/arm.json");
  EXPECT_FALSE(arm.description.empty());
  EXPECT_EQ(ArmToJson(arm)["description"], arm.description);
}

TEST(DescriptionField, MisspelledKeyIsStillAnError) {
  json study = DescribedBase();
  study["descripton"] = "typo";
  EXPECT_THROW(ParseSimulationConfig(ExpandRuns(Resolved(study), kStudy).at(0).spec, kStudy), InputError);
  json arm = ReadJsonFile(kSource + "/data/arm.json");
  arm["descripton"] = "typo";
  EXPECT_THROW(ParseArmJson(arm, "arm.json"), InputError);
  json space = DescribedBase();
  space["space"] = json::parse(R"({"descripton": "x", "points": [{"controller.c_SF": 1.1}]})");
  EXPECT_THROW(ParseSimulationSweepStudy(Resolved(space), kStudy), InputError);
}

TEST(DescriptionField, AcceptedInSpaceTuneAndTuneCsf) {
  json sweep = DescribedBase();
  sweep["space"] =
      json::parse(R"({"description": "two c_SF", "points": [{"controller.c_SF": 1.1}, {"controller.c_SF": 1.2}]})");
  EXPECT_EQ(ParseSimulationSweepStudy(Resolved(sweep), kStudy).space.points.size(), 2u);

  json tune = DescribedBase();
  tune["tune"] = json::parse(R"({"description": "tune KP",
    "variables": [{"name": "KP", "lower": 500, "upper": 2000}],
    "training": {"description": "slow lifts", "points": [{"trajectory.duration_s": 2}]},
    "test": {"points": [{"trajectory.duration_s": 3}]}})");
  EXPECT_EQ(ParseTuneStudy(Resolved(tune), kStudy).variables.size(), 1u);

  json csf = DescribedBase();
  csf["tune_csf"] = json::parse(R"({"description": "c_SF curve", "s_eps": [0.9, 1.0],
    "trajectories": {"points": [{"trajectory.duration_s": 2}]}})");
  EXPECT_EQ(ParseCsfStudy(Resolved(csf), kStudy).s_eps.size(), 2u);
}

TEST(StrictJson, CommentsStayAcceptedOnInput) {
  const std::string path = UniqueTempPath("famvr_comments_", "study.json");
  const std::string strict = ReadWholeFile(kSource + "/studies-data/fig10.json");
  {
    std::ofstream out(path);
    out << "// a comment line\n/* a block\n comment */\n" << strict << "\n// trailing\n";
  }
  EXPECT_EQ(ReadJsonFile(path), json::parse(strict));
  std::remove(path.c_str());
}

TEST(StrictJson, ShippedFilesParseWithoutCommentsAndDescribeThemselves) {
  int checked = 0;
  for (const char* file : {"studies-data/fig10.json", "studies-data/fig11.json", "studies-data/tune_gains.json",
                           "studies-data/tune_csf.json", "data/arm.json", "data/latex_fam.json"}) {
    const std::string text = ReadWholeFile(kSource + "/" + file);
    ASSERT_FALSE(text.empty()) << file;
    json j;
    EXPECT_NO_THROW(j = json::parse(text, nullptr, true, /*ignore_comments=*/false)) << file;
    EXPECT_TRUE(j.contains("description") && j["description"].is_string()) << file;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

}  // namespace
}  // namespace famvr
