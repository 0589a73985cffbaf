// Points of a space applied to a study, and parallel simulation in input order.

#include "studies/sweep/point_evaluation.h"

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "studies/io/study_file.h"

namespace famvr {
namespace {

nlohmann::json BaseStudy() {
  const nlohmann::json study = {{"scheme", "batch"},
                                {"controller", {{"c_SF", 1.1}}},
                                {"trajectory",
                                 {{"theta_start_deg", 0.0},
                                  {"theta_end_deg", 20.0},
                                  {"duration_s", 0.5},
                                  {"hold_before_s", 0.1},
                                  {"hold_after_s", 0.2}}}};
  return ResolveStudyReferences(study, std::string(FAMVR_SOURCE_DIR) + "/studies/test.json");
}

TEST(PointEvaluation, TrajectoryFormsReplaceEachOther) {
  nlohmann::json study = BaseStudy();
  SetStudyField(study, "trajectory.range_deg", 30.0);
  EXPECT_FALSE(study["trajectory"].contains("theta_start_deg"));
  EXPECT_FALSE(study["trajectory"].contains("theta_end_deg"));
  const SimulationConfig ranged = ParseSimulationConfig(study, "point");
  EXPECT_NEAR(ranged.trajectory.theta_start_rad, -15.0 * M_PI / 180, 1e-15);
  SetStudyField(study, "trajectory.theta_end_deg", 10.0);
  EXPECT_FALSE(study["trajectory"].contains("range_deg"));
  EXPECT_THROW(ParseSimulationConfig(study, "point"), InputError);  // start missing now
  SetStudyField(study, "trajectory.theta_start_deg", 0.0);
  EXPECT_NO_THROW(ParseSimulationConfig(study, "point"));
}

TEST(PointEvaluation, SimulateAllIsInInputOrderAndThreadCountIndependent) {
  std::vector<SimulationConfig> configs;
  for (const char* scheme : {"batch", "orderly", "semu"}) {
    for (double duration : {0.2, 0.6}) {
      const nlohmann::json point = StudyAtPoint(BaseStudy(), {"scheme", "trajectory.duration_s"}, {scheme, duration});
      configs.push_back(ParseSimulationConfig(point, "point"));
    }
  }
  const std::vector<SimulationResult> one = SimulateAll(configs, 1);
  const std::vector<SimulationResult> two = SimulateAll(configs, 2);
  ASSERT_EQ(one.size(), configs.size());
  for (size_t i = 0; i < configs.size(); ++i) {
    const SimulationResult direct = Simulate(configs[i]);
    EXPECT_EQ(one[i].IAE_rad_s, direct.IAE_rad_s) << i;
    EXPECT_EQ(two[i].IAE_rad_s, direct.IAE_rad_s) << i;
    EXPECT_EQ(two[i].E_in_J, direct.E_in_J) << i;
    EXPECT_EQ(two[i].steps, direct.steps) << i;
  }
  // Different points really differ (the order check above can fail).
  EXPECT_NE(one[0].IAE_rad_s, one[1].IAE_rad_s);
}

}  // namespace
}  // namespace famvr
