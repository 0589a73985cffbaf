// The sweep's point setters (issue 33, studies/sweep/point_setters.h) against the study parser:
// a point built by setters on the parsed base is the configuration ParseSimulationConfig builds
// from the study JSON with the field set (two independent paths, compared through a simulated
// 10-sample lift), and a bad value gets the parser's message word for word.

#include "studies/sweep/point_setters.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/input_error.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_sweep.h"

namespace famvr {
namespace {

using nlohmann::json;

json RangedBase() {
  const json study = {{"scheme", "batch"},
                      {"controller", {{"scenario", "corrected"}, {"c_SF", 1.1}, {"Ts_s", 0.001}}},
                      {"trajectory",
                       {{"range_deg", 30.0},
                        {"center_deg", 0.0},
                        {"duration_s", 0.01},
                        {"hold_before_s", 0.0},
                        {"hold_after_s", 0.0}}}};
  return ResolveStudyReferences(study, std::string(FAMVR_SOURCE_DIR) + "/studies/test.json");
}

json EndsBase() {
  json study = RangedBase();
  study["trajectory"].erase("range_deg");
  study["trajectory"].erase("center_deg");
  study["trajectory"]["theta_start_deg"] = -10.0;
  study["trajectory"]["theta_end_deg"] = 15.0;
  return study;
}

/// What a parsed study's lift gives: compared bit for bit.
void ExpectSameLift(const SimulationConfig& a, const SimulationConfig& b, const std::string& what) {
  const SimulationResult ra = Simulate(a);
  const SimulationResult rb = Simulate(b);
  EXPECT_EQ(ra.steps, rb.steps) << what;
  EXPECT_EQ(ra.IAE_rad_s, rb.IAE_rad_s) << what;
  EXPECT_EQ(ra.E_in_J, rb.E_in_J) << what;
  EXPECT_EQ(ra.W_out_J, rb.W_out_J) << what;
  EXPECT_EQ(a.trajectory.theta_start_rad, b.trajectory.theta_start_rad) << what;
  EXPECT_EQ(a.trajectory.theta_end_rad, b.trajectory.theta_end_rad) << what;
  EXPECT_EQ(a.switching.hysteresis, b.switching.hysteresis) << what;
  EXPECT_EQ(a.switching.min_dwell_s, b.switching.min_dwell_s) << what;
  EXPECT_EQ(a.controller_model.c_SF, b.controller_model.c_SF) << what;
  EXPECT_EQ(a.controller_model.s_F, b.controller_model.s_F) << what;
  EXPECT_EQ(a.controller_model.s_eps, b.controller_model.s_eps) << what;
  EXPECT_EQ(a.substeps, b.substeps) << what;
}

struct FieldCase {
  const char* field;
  json good;              ///< differs from the base, so a setter writing another field is seen
  std::vector<json> bad;  ///< each refused by the parser
};

const std::vector<FieldCase>& Cases() {
  static const std::vector<FieldCase> cases = {
      {"scheme", "semu", {"fastest", 3}},
      {"controller.c_SF", 1.25, {0.0, -1.0, "big", 1e9}},
      {"controller.s_F", 0.8, {0.0, -2.0}},
      {"controller.s_eps", 1.2, {0.0, -0.5}},
      {"controller.KP", 1500.0, {-1.0, 1e12, "x"}},
      {"controller.KI", 100.0, {-1.0, 1e12}},
      {"controller.KD", 5.0, {-1.0, 1e12}},
      {"controller.Ts_s", 0.0005, {0.0, -1.0, 0.01}},  // 0.01: the 10 ms lift has one sample
      {"controller.substeps", 3, {0, 1001, 2.5}},
      {"controller.hysteresis", 0.05, {1.0, -0.1, "h"}},
      {"controller.min_dwell_s", 0.002, {-1.0}},
      {"trajectory.duration_s", 0.02, {0.0, -1.0, 0.005}},  // 0.005 s: fewer than 10 samples
      {"trajectory.hold_before_s", 0.003, {-1.0, 1e12}},
      {"trajectory.hold_after_s", 0.004, {-1.0, 1e12}},
      {"trajectory.range_deg", 20.0, {0.0, -5.0, 200.0}},
      {"trajectory.center_deg", 10.0, {80.0, "c"}},  // 80: the lift ends at 95 deg
  };
  return cases;
}

const std::vector<FieldCase>& EndsCases() {
  static const std::vector<FieldCase> cases = {
      {"trajectory.theta_start_deg", 5.0, {90.0, -91.0, "a"}},
      {"trajectory.theta_end_deg", -20.0, {90.0, 100.0}},
  };
  return cases;
}

std::string ParserMessage(const json& base, const std::string& field, const json& value, const std::string& where) {
  try {
    ParseSimulationConfig(StudyAtPoint(base, {field}, {value}), where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string BuilderMessage(const PointConfigBuilder& builder, const json& value, const std::string& where) {
  try {
    builder.Build({value}, [&] { return where; });
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

void CheckCases(const json& base, const std::vector<FieldCase>& cases) {
  for (const FieldCase& c : cases) {
    const PointConfigBuilder builder(base, {c.field}, "study.json");
    ASSERT_TRUE(builder.uses_setters()) << c.field;
    const std::string where = "study.json point 3 (" + std::string(c.field) + "=...)";
    const SimulationConfig by_setter = builder.Build({c.good}, [&] { return where; });
    const SimulationConfig by_parser = ParseSimulationConfig(StudyAtPoint(base, {c.field}, {c.good}), where);
    ExpectSameLift(by_setter, by_parser, c.field);
    for (const json& bad : c.bad) {
      const std::string expected = ParserMessage(base, c.field, bad, where);
      ASSERT_NE(expected, "(accepted)") << c.field << " = " << bad.dump();
      EXPECT_EQ(BuilderMessage(builder, bad, where), expected) << c.field << " = " << bad.dump();
      EXPECT_NE(expected.find(where), std::string::npos) << expected;  // names the point
    }
  }
}

TEST(PointSetters, EveryFieldBuildsWhatTheParserBuildsAndFailsWithItsMessage) {
  CheckCases(RangedBase(), Cases());
  CheckCases(EndsBase(), EndsCases());
}

TEST(PointSetters, SeveralFieldsAtOnceAndTheBaseUnchanged) {
  const json base = RangedBase();
  const std::vector<std::string> fields = {"trajectory.range_deg", "controller.KP", "trajectory.center_deg", "scheme"};
  const PointConfigBuilder builder(base, fields, "study.json");
  ASSERT_TRUE(builder.uses_setters());
  const std::vector<json> values = {24.0, 900.0, -5.0, "orderly"};
  ExpectSameLift(builder.Build(values, [] { return "p"; }),
                 ParseSimulationConfig(StudyAtPoint(base, fields, values), "p"), "four fields");
  // Each point starts from the base: a second point does not see the first one's values.
  const std::vector<json> other = {30.0, base["arm"]["gains"]["KP_N_per_rad"], 0.0, "batch"};
  ExpectSameLift(builder.Build(other, [] { return "p"; }), ParseSimulationConfig(base, "p"), "back to the base");
}

TEST(PointSetters, FieldsWithoutSettersAreParsedFromTheStudy) {
  const json base = RangedBase();
  EXPECT_EQ(FindPointSetter(base, "arm.M_ext_kg"), nullptr);
  EXPECT_EQ(FindPointSetter(base, "controller.scenario"), nullptr);         // resets s_F, s_eps: the parser's job
  EXPECT_EQ(FindPointSetter(base, "trajectory.theta_start_deg"), nullptr);  // the base gives a range
  EXPECT_EQ(FindPointSetter(EndsBase(), "trajectory.range_deg"), nullptr);
  json no_controller = base;
  no_controller.erase("controller");
  EXPECT_EQ(FindPointSetter(no_controller, "controller.KP"), nullptr);  // the parser's defaults differ
  const PointConfigBuilder builder(base, {"controller.KP", "controller.scenario"}, "study.json");
  EXPECT_FALSE(builder.uses_setters());
  const std::vector<json> values = {700.0, "uncorrected"};
  ExpectSameLift(builder.Build(values, [] { return "p"; }),
                 ParseSimulationConfig(StudyAtPoint(base, {"controller.KP", "controller.scenario"}, values), "p"),
                 "fallback");
}

TEST(PointSetters, ABadValueInTheSpaceHasTheMessageOfTheStudyFile) {
  // A study file with the bad value, and a sweep whose space lists it: the same message.
  for (const auto& [field, value] : std::vector<std::pair<std::string, json>>{
           {"controller.KP", -3.0}, {"trajectory.duration_s", 0.005}, {"trajectory.center_deg", 80.0}}) {
    const std::string file_message = ParserMessage(RangedBase(), field, value, "the study");
    json sweep = RangedBase();
    sweep["space"] = {{"grid", {{{"field", field}, {"values", {value}}}}}};
    std::string sweep_message;
    try {
      ParseSimulationSweepStudy(sweep, "sweep.json");
    } catch (const InputError& e) {
      sweep_message = e.what();
    }
    EXPECT_NE(sweep_message.find(file_message), std::string::npos) << sweep_message << "\nvs\n" << file_message;
    EXPECT_NE(sweep_message.find("space.grid[0]"), std::string::npos) << sweep_message;
  }
  // A point whose fields are good alone and bad together (the lift from -5 to 95 deg): refused
  // when the point is built, named by its index and values, in the parser's words.
  json sweep = RangedBase();
  sweep["space"] = {{"points",
                     {{{"trajectory.range_deg", 40.0}, {"trajectory.center_deg", 10.0}},
                      {{"trajectory.range_deg", 100.0}, {"trajectory.center_deg", 45.0}}}}};
  const SimulationSweepStudy study = ParseSimulationSweepStudy(sweep, "sweep.json");
  ASSERT_TRUE(study.builder->uses_setters());
  const std::string where = "sweep.json point 1 (trajectory.center_deg=45, trajectory.range_deg=100)";
  std::string expected;
  try {
    ParseSimulationConfig(StudyAtPoint(study.base, study.space.fields, study.space.points[1]), where);
  } catch (const InputError& e) {
    expected = e.what();
  }
  ASSERT_NE(expected.find("leaves the range (-90, 90) deg"), std::string::npos) << expected;
  try {
    (void)ShardConfigs(study, {});
    ADD_FAILURE() << "accepted a lift to 95 deg";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

}  // namespace
}  // namespace famvr
