// Study files: references, deep merge, run expansion, validation of every field.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_path.h"
#include "studies/io/study_file.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using nlohmann::json;

const std::string kSource = FAMVR_SOURCE_DIR;

json BaseStudy() {
  return json::parse(R"({
    "actuator": "data/latex_fam.json", "arm": "data/arm.json", "scheme": "batch",
    "controller": {"scenario": "corrected", "c_SF": 1.0},
    "trajectory": {"theta_start_deg": 0, "theta_end_deg": 42, "duration_s": 20}})");
}

/// A resolved single run from the base study (as the source folder's study file).
json ResolvedRun(const json& study = BaseStudy()) {
  const std::string path = kSource + "/study.json";
  return ExpandRuns(ResolveStudyReferences(study, path), path).at(0).spec;
}

std::string ErrorOf(const json& run) {
  try {
    ParseSimulationConfig(run, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeepMerge, MergesObjectsAndReplacesEverythingElse) {
  const json base = json::parse(R"({"a": 1, "o": {"x": 1, "y": [1, 2]}, "keep": true})");
  const json merged = DeepMerge(base, json::parse(R"({"a": 2, "o": {"y": [3], "z": "new"}})"));
  EXPECT_EQ(merged, json::parse(R"({"a": 2, "o": {"x": 1, "y": [3], "z": "new"}, "keep": true})"));
  EXPECT_EQ(DeepMerge(json(1), json::parse(R"({"a": 1})")), json::parse(R"({"a": 1})"));
}

TEST(SetJsonPath, CreatesObjectsAndRejectsNonObjects) {
  json j = json::parse(R"({"trajectory": {"duration_s": 1}, "scheme": "batch"})");
  SetJsonPath(j, "trajectory.duration_s", 5.0);
  SetJsonPath(j, "controller.c_SF", 1.1);
  EXPECT_EQ(j["trajectory"]["duration_s"], 5.0);
  EXPECT_EQ(j["controller"]["c_SF"], 1.1);
  EXPECT_THROW(SetJsonPath(j, "scheme.x", 1), InputError);
}

TEST(ResolveStudyReferences, InlinesFilesWithOverridesAndProvenance) {
  json study = BaseStudy();
  study["arm"] = json::parse(R"({"file": "data/arm.json", "M_ext_kg": 0.5})");
  const json resolved = ResolveStudyReferences(study, kSource + "/studies/../study.json");
  ASSERT_TRUE(resolved["actuator"].is_object());
  EXPECT_EQ(resolved["actuator"]["l0_m"], 0.16);
  EXPECT_EQ(resolved["actuator"]["file"], kSource + "/data/latex_fam.json");
  EXPECT_EQ(resolved["arm"]["M_ext_kg"], 0.5);  // override
  EXPECT_EQ(resolved["arm"]["m_arm_kg"], 0.5);  // from the file
  EXPECT_EQ(resolved["arm"]["P_sys_Pa"], 600000);
  // Relative to the study file's folder.
  const json nested =
      ResolveStudyReferences(json::parse(R"({"actuator": "../data/latex_fam.json"})"), kSource + "/studies/x.json");
  EXPECT_EQ(nested["actuator"]["file"], kSource + "/data/latex_fam.json");
  // Missing: the project defaults.
  const json defaults = ResolveStudyReferences(json::object(), "/nowhere/x.json");
  EXPECT_EQ(defaults["arm"]["units_per_bundle"], 3);
}

TEST(ResolveStudyReferences, MissingFileNamesStudyAndField) {
  json study = BaseStudy();
  study["actuator"] = "data/nope.json";
  try {
    ResolveStudyReferences(study, kSource + "/s.json");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.json"), std::string::npos) << m;
    EXPECT_NE(m.find("\"actuator\""), std::string::npos) << m;
    EXPECT_NE(m.find("nope.json"), std::string::npos) << m;
  }
  study["actuator"] = 3;
  EXPECT_THROW(ResolveStudyReferences(study, "s.json"), InputError);
}

TEST(ExpandRuns, DeepMergesEachRunOverTheBase) {
  json study = BaseStudy();
  study["runs"] = json::parse(R"([{"name": "a", "controller": {"c_SF": 1.1}},
                                   {"name": "b", "scheme": "orderly", "arm": {"M_ext_kg": 0.3}}])");
  const std::string path = kSource + "/study.json";
  const auto runs = ExpandRuns(ResolveStudyReferences(study, path), path);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].name, "a");
  EXPECT_EQ(runs[0].spec["controller"]["c_SF"], 1.1);
  EXPECT_EQ(runs[0].spec["controller"]["scenario"], "corrected");  // kept from the base
  EXPECT_FALSE(runs[0].spec.contains("runs"));
  EXPECT_EQ(runs[1].spec["scheme"], "orderly");
  EXPECT_EQ(runs[1].spec["arm"]["M_ext_kg"], 0.3);
  EXPECT_EQ(runs[1].spec["arm"]["r_pulley_m"], 0.05);
  const SimulationConfig b = ParseSimulationConfig(runs[1].spec, "b");
  EXPECT_EQ(b.scheme, RecruitmentScheme::kOrderly);
  EXPECT_EQ(b.arm.M_ext_kg, 0.3);

  // One run without "runs", named by the file stem; bad names and duplicates rejected.
  EXPECT_EQ(ExpandRuns(ResolveStudyReferences(BaseStudy(), path), path).at(0).name, "study");
  study["runs"] = json::parse(R"([{"name": "a"}, {"name": "a"}])");
  EXPECT_THROW(ExpandRuns(study, path), InputError);
  study["runs"] = json::parse(R"([{"name": "a/b"}])");
  EXPECT_THROW(ExpandRuns(study, path), InputError);
  study["runs"] = json::array();
  EXPECT_THROW(ExpandRuns(study, path), InputError);
}

TEST(ParseSimulationConfig, ReadsEveryField) {
  json run = ResolvedRun();
  run["controller"] = json::parse(R"({"scenario": "under_eps", "c_SF": 1.1, "KP": 1000, "KI": 600, "KD": 40,
                                      "Ts_s": 0.0005, "substeps": 2, "s_F": 0.95})");
  run["trajectory"] = json::parse(R"({"range_deg": 30, "center_deg": 5, "duration_s": 2, "hold_before_s": 0.1,
                                      "hold_after_s": 0.2})");
  run["arm"]["units_per_bundle"] = 4;
  const SimulationConfig c = ParseSimulationConfig(run, "t");
  constexpr double d = std::numbers::pi / 180.0;
  EXPECT_EQ(c.scheme, RecruitmentScheme::kBatch);
  EXPECT_EQ(c.controller_model.s_eps, 0.9);  // scenario under_eps
  EXPECT_EQ(c.controller_model.s_F, 0.95);   // explicit scale overrides the scenario
  EXPECT_EQ(c.controller_model.c_SF, 1.1);
  EXPECT_EQ(c.gains.KP_N_per_rad, 1000.0);
  EXPECT_EQ(c.gains.KI_N_per_rad_s, 600.0);
  EXPECT_EQ(c.gains.KD_N_s_per_rad, 40.0);
  EXPECT_EQ(c.Ts_s, 0.0005);
  EXPECT_EQ(c.substeps, 2);
  EXPECT_NEAR(c.trajectory.theta_start_rad, -10.0 * d, 1e-15);
  EXPECT_NEAR(c.trajectory.theta_end_rad, 20.0 * d, 1e-15);
  EXPECT_EQ(c.trajectory.duration_s, 2.0);
  EXPECT_EQ(c.trajectory.hold_before_s, 0.1);
  EXPECT_EQ(c.trajectory.hold_after_s, 0.2);
  EXPECT_EQ(c.arm.units_per_bundle, 4);
  EXPECT_NEAR(c.truth.BlockedForce(600e3), testing::LatexActuator().BlockedForce(600e3), 1e-12);
  // Gains default to the arm file's; defaults of section 10.
  const SimulationConfig plain = ParseSimulationConfig(ResolvedRun(), "t");
  EXPECT_EQ(plain.gains.KP_N_per_rad, 1090.0);
  EXPECT_EQ(plain.Ts_s, 1e-3);
  EXPECT_EQ(plain.substeps, 1);
  EXPECT_EQ(plain.trajectory.hold_before_s, 0.5);
  EXPECT_EQ(plain.trajectory.hold_after_s, 2.0);
  EXPECT_FALSE(plain.controller_model.uncorrected);
  // Every field a sweep sets by dotted path takes effect.
  json swept = ResolvedRun();
  SetJsonPath(swept, "trajectory.duration_s", 3.0);
  SetJsonPath(swept, "controller.c_SF", 1.2);
  SetJsonPath(swept, "arm.M_ext_kg", 0.4);
  SetJsonPath(swept, "arm.P_sys_Pa", 500e3);
  SetJsonPath(swept, "arm.units_per_bundle", 2);
  SetJsonPath(swept, "scheme", "semu");
  const SimulationConfig s = ParseSimulationConfig(swept, "t");
  EXPECT_EQ(s.trajectory.duration_s, 3.0);
  EXPECT_EQ(s.controller_model.c_SF, 1.2);
  EXPECT_EQ(s.arm.M_ext_kg, 0.4);
  EXPECT_EQ(s.arm.P_sys_Pa, 500e3);
  EXPECT_EQ(s.arm.units_per_bundle, 2);
  EXPECT_EQ(s.scheme, RecruitmentScheme::kSemu);
}

TEST(ParseSimulationConfig, RejectsBadFieldsNamingThem) {
  const auto expect_error = [](json run, const std::string& fragment1, const std::string& fragment2) {
    const std::string m = ErrorOf(run);
    EXPECT_NE(m.find(fragment1), std::string::npos) << "message: " << m;
    EXPECT_NE(m.find(fragment2), std::string::npos) << "message: " << m;
  };
  json r = ResolvedRun();
  r["scheme"] = "lazy";
  expect_error(r, "\"scheme\"", "lazy");
  r = ResolvedRun();
  r["colour"] = 1;
  expect_error(r, "\"colour\"", "unknown field");
  r = ResolvedRun();
  r["controller"]["gain"] = 1;
  expect_error(r, "controller.gain", "unknown field");
  r = ResolvedRun();
  r["trajectory"]["duration_s"] = -1;
  expect_error(r, "trajectory.duration_s", "-1");
  r = ResolvedRun();
  r["controller"]["Ts_s"] = 0;
  expect_error(r, "controller.Ts_s", "> 0");
  r = ResolvedRun();
  r["controller"]["substeps"] = 0;
  expect_error(r, "controller.substeps", "0");
  r = ResolvedRun();
  r["controller"]["scenario"] = "under_everything";
  expect_error(r, "controller.scenario", "under_eps");
  r = ResolvedRun();
  r["trajectory"]["range_deg"] = 10;
  expect_error(r, "range_deg", "not both");
  r = ResolvedRun();
  r["trajectory"].erase("theta_end_deg");
  expect_error(r, "trajectory.theta_end_deg", "missing");
  r = ResolvedRun();
  r["trajectory"]["theta_end_deg"] = 95;
  expect_error(r, "theta_end_deg", "95");
  r = ResolvedRun();
  r["arm"]["P_sys_Pa"] = 800e3;  // beyond the fits' 700 kPa
  expect_error(r, "P_sys_Pa", "800 kPa");
  r = ResolvedRun();
  r["arm"]["units_per_bundle"] = 0;
  expect_error(r, "units_per_bundle", "arm.json");
  r = ResolvedRun();
  r["actuator"]["l0_m"] = -0.16;
  expect_error(r, "l0_m", "latex_fam.json");
  r = ResolvedRun();
  r["controller"]["Ts_s"] = 1e-12;
  expect_error(r, "Ts_s", "samples");
  r = ResolvedRun();
  r["actuator"] = "data/latex_fam.json";  // unresolved
  expect_error(r, "actuator", "resolved");
  // A caller's extra keys are allowed.
  r = ResolvedRun();
  r["space"] = json::object();
  EXPECT_NO_THROW(ParseSimulationConfig(r, "t", {"space"}));
  EXPECT_THROW(ParseSimulationConfig(r, "t"), InputError);
}

TEST(ParseSimulationConfig, ControllerActuatorWithAListedBundleIsRefusedNotIgnored) {
  // Issue 28: a bundle that lists its MUs builds every controller model from the MUs' own actuator
  // files (docs/model.md section 16), so "controller_actuator" would apply to none of them.
  json study = BaseStudy();
  study["controller_actuator"] = "data/latex_fam.json";
  EXPECT_EQ(ErrorOf(ResolvedRun(study)), "");  // without a listed bundle it is the unlisted MUs' model
  study["bundle"] = json::parse(R"({"units": [{"actuator": "data/latex_fam.json", "count": 3}]})");
  const std::string error = ErrorOf(ResolvedRun(study));
  EXPECT_NE(error.find("\"controller_actuator\""), std::string::npos) << error;
  EXPECT_NE(error.find("listed"), std::string::npos) << error;
  // One side listed: the other side's MUs still use it.
  study.erase("bundle");
  study["bundle_plus"] = json::parse(R"({"units": [{"actuator": "data/latex_fam.json", "count": 3}]})");
  EXPECT_EQ(ErrorOf(ResolvedRun(study)), "");
}

// Issue 29: the arm file's N is a default a listed bundle replaces; an arm.units_per_bundle the
// study gives itself (inline override, a run, a sweep point) must agree with the listed MU count.
TEST(ParseSimulationConfig, AnExplicitUnitsPerBundleThatContradictsAListedBundleIsRefused) {
  json study = BaseStudy();
  study["bundle"] = json::parse(R"({"units": [{"actuator": "data/latex_fam.json", "count": 2}]})");
  // The default arm file's 3 is replaced by the bundle's 2 (the run simulates 2 MUs per bundle).
  EXPECT_EQ(ParseSimulationConfig(ResolvedRun(study), "test.json").arm.units_per_bundle, 2);
  // A consistent explicit value runs.
  study["arm"] = json::parse(R"({"file": "data/arm.json", "units_per_bundle": 2})");
  EXPECT_EQ(ParseSimulationConfig(ResolvedRun(study), "test.json").arm.units_per_bundle, 2);
  // A contradicting one is named with both values and the arm file; an explicit 3 equal to the
  // file's 3 contradicts the bundle as much as 4 does.
  for (int n : {3, 4}) {
    study["arm"]["units_per_bundle"] = n;
    const std::string error = ErrorOf(ResolvedRun(study));
    EXPECT_NE(error.find("test.json: field \"arm.units_per_bundle\": " + std::to_string(n)), std::string::npos)
        << error;
    EXPECT_NE(error.find("lists 2 MUs"), std::string::npos) << error;
    EXPECT_NE(error.find(kSource + "/data/arm.json"), std::string::npos) << error;
  }
  // Set by a run or by a sweep point on the resolved run (after the file's fields were merged).
  study["arm"] = "data/arm.json";
  json run = ResolvedRun(study);
  SetJsonPath(run, "arm.units_per_bundle", 4);
  EXPECT_NE(ErrorOf(run).find("\"arm.units_per_bundle\": 4"), std::string::npos) << ErrorOf(run);
  SetJsonPath(run, "arm.units_per_bundle", 2);
  EXPECT_EQ(ErrorOf(run), "");
  json with_runs = study;
  with_runs["runs"] = json::parse(R"([{"name": "a", "arm": {"units_per_bundle": 5}}])");
  const std::string path = kSource + "/study.json";
  const json spec = ExpandRuns(ResolveStudyReferences(with_runs, path), path).at(0).spec;
  EXPECT_NE(ErrorOf(spec).find("\"arm.units_per_bundle\": 5"), std::string::npos) << ErrorOf(spec);
  // An inline arm states every field: its N must agree too.
  json inline_arm = ResolveStudyReferences(BaseStudy(), path)["arm"];
  inline_arm.erase("file");
  inline_arm.erase("file_fields");
  study["arm"] = inline_arm;
  EXPECT_NE(ErrorOf(ResolvedRun(study)).find("\"arm.units_per_bundle\": 3"), std::string::npos);
  // Without a listed bundle any N is the study's.
  study.erase("bundle");
  EXPECT_EQ(ParseSimulationConfig(ResolvedRun(study), "test.json").arm.units_per_bundle, 3);
}

// Issue 29: a valve's fields belong to its model; a field of another model, or a valve without
// a model, is refused naming the field, never ignored.
TEST(ParseSimulationConfig, ValveFieldsOfAnotherModelAreRefused) {
  const auto run_with = [](const json& fluid, const json& valve) {
    json r = ResolvedRun();
    r["trajectory"]["duration_s"] = 1.0;
    if (!fluid.is_null()) r["fluid"] = fluid;
    r["valve"] = valve;
    return r;
  };
  const auto expect_error = [](const json& run, const std::string& field, const std::string& fragment) {
    const std::string m = ErrorOf(run);
    EXPECT_NE(m.find("\"" + field + "\""), std::string::npos) << "message: " << m;
    EXPECT_NE(m.find(fragment), std::string::npos) << "message: " << m;
  };
  expect_error(run_with(nullptr, {{"model", "ideal"}, {"tau_s", 0.01}}), "valve.tau_s", "first_order");
  expect_error(run_with("air", {{"model", "first_order"}, {"C_m3_per_s_Pa", 4e-9}}), "valve.C_m3_per_s_Pa", "iso6358");
  expect_error(run_with("air", {{"model", "iso6358"}, {"tau_s", 0.01}}), "valve.tau_s", "\"iso6358\"");
  expect_error(run_with(nullptr, {{"model", "first_order"}, {"b_c", 0.3}}), "valve.b_c", "iso6358");
  expect_error(run_with(nullptr, {{"tau_s", 0.01}}), "valve.model", "needs");
  // Each model with its own fields is accepted.
  EXPECT_EQ(ErrorOf(run_with(nullptr, {{"model", "first_order"}, {"tau_s", 0.01}})), "");
  EXPECT_EQ(ErrorOf(run_with("air", {{"model", "iso6358"}, {"C_m3_per_s_Pa", 4e-9}, {"b_c", 0.3}})), "");
}

// Issue 33: the first-order valve's speed sets no limit any more (X8 integrated exactly): tau_s of
// 1e-9 s and 2e-8 s, refused by issue 29's fixed-step limits, are accepted. Issue 29: a C too small to fill one MU in
// the run is refused with the smallest C that can: the choked-flow fill time of X9 with X5, P_sys V(0) / (R T) / (C
// rho_0 (P_sys + P_atm)).
TEST(ParseSimulationConfig, AnyValveSpeedAndTheSmallestUsefulConductance) {
  json r = ResolvedRun();
  r["trajectory"]["duration_s"] = 1.0;
  r["trajectory"]["hold_before_s"] = 0.5;
  r["trajectory"]["hold_after_s"] = 1.0;
  for (double tau : {1e-9, 2e-8, 1e-3, 10.0}) {
    r["valve"] = {{"model", "first_order"}, {"tau_s", tau}};
    EXPECT_EQ(ErrorOf(r), "") << tau;
  }
  // iso6358 keeps the RK4's limits (its SDIRK is opt-in, docs/decisions.md): C = 1e-4 is refused.
  r["fluid"] = "air";
  r["valve"] = {{"model", "iso6358"}, {"C_m3_per_s_Pa", 1e-4}};
  std::string m = ErrorOf(r);
  EXPECT_NE(m.find("\"valve.C_m3_per_s_Pa\""), std::string::npos) << m;
  EXPECT_NE(m.find("RK4 steps per sample"), std::string::npos) << m;

  r["fluid"] = "air";
  const double v0 = std::numbers::pi * 0.00635 * 0.00635 * 0.16;  // E7 at eps = 0: pi r0^2 l0
  const double p_sys = 600e3, rt = 287.05 * 293.15;
  const double fill_at_unit_c = p_sys * v0 / rt / (1.185 * (p_sys + 101325.0));  // [s] times C
  const double c_min = fill_at_unit_c / 2.5;                                     // fills in the 2.5 s run
  r["valve"] = {{"model", "iso6358"}, {"C_m3_per_s_Pa", 0.5 * c_min}};
  m = ErrorOf(r);
  EXPECT_NE(m.find("\"valve.C_m3_per_s_Pa\""), std::string::npos) << m;
  EXPECT_NE(m.find("longer than the whole run"), std::string::npos) << m;
  const std::string tail = "C must be at least ";
  ASSERT_NE(m.find(tail), std::string::npos) << m;
  EXPECT_NEAR(std::stod(m.substr(m.find(tail) + tail.size())), c_min, 1e-5 * c_min) << m;
  r["valve"]["C_m3_per_s_Pa"] = 1e-300;
  EXPECT_NE(ErrorOf(r).find("longer than the whole run"), std::string::npos);
  r["valve"]["C_m3_per_s_Pa"] = 2.0 * c_min;
  EXPECT_EQ(ErrorOf(r), "");
}

TEST(StudyFiles, Fig10StudyHasTheSixRunsOfSection10) {
  const std::string path = kSource + "/studies-data/fig10.json";
  const auto runs = ExpandRuns(ResolveStudyReferences(ReadJsonFile(path), path), path);
  ASSERT_EQ(runs.size(), 6u);
  int csf = 0, under = 0, corrected = 0;
  for (const StudyRun& run : runs) {
    const SimulationConfig c = ParseSimulationConfig(run.spec, run.name);
    EXPECT_NE(c.scheme, RecruitmentScheme::kSemu);
    EXPECT_NEAR(c.trajectory.theta_end_rad, 42.0 * std::numbers::pi / 180, 1e-12);
    EXPECT_EQ(c.trajectory.duration_s, 20.0);
    if (c.controller_model.c_SF == 1.1 && c.controller_model.s_eps == 1.0) ++csf;
    if (c.controller_model.c_SF == 1.0 && c.controller_model.s_eps == 0.9 && c.controller_model.s_F == 1.0) ++under;
    if (c.controller_model.c_SF == 1.0 && c.controller_model.s_eps == 1.0) ++corrected;
  }
  EXPECT_EQ(csf, 2);
  EXPECT_EQ(under, 2);
  EXPECT_EQ(corrected, 2);
}

}  // namespace
}  // namespace famvr
