// Simulation sweeps (issue 6): studies-data/fig11.json is Figure 11 of docs/model.md
// section 10, the metrics are the simulation's, shards partition the space.

#include "studies/sweep/simulation_sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"

namespace famvr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

TEST(SimulationSweep, Fig11IsTheStudysGrid) {
  const SimulationSweepStudy study =
      LoadSimulationSweepStudy(std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11.json");
  ASSERT_EQ(study.space.size(), 25u * 16u * 3u);
  EXPECT_EQ(study.space.shape, (std::vector<size_t>{25, 16, 3}));
  EXPECT_EQ(study.space.fields, (std::vector<std::string>{"trajectory.duration_s", "trajectory.range_deg", "scheme"}));
  const std::vector<SimulationConfig> configs = ShardConfigs(study, {});
  ASSERT_EQ(configs.size(), study.space.size());
  // Durations 0.1 ... 10 s log-spaced (the first dimension varies slowest).
  const auto duration = [&](size_t i) { return configs[i * 16 * 3].trajectory.duration_s; };
  EXPECT_DOUBLE_EQ(duration(0), 0.1);
  EXPECT_DOUBLE_EQ(duration(24), 10.0);
  for (size_t i = 1; i < 25; ++i) EXPECT_NEAR(duration(i) / duration(i - 1), std::pow(100.0, 1.0 / 24), 1e-12);
  // Ranges 10 ... 40 deg, lifts from -range/2 to +range/2.
  for (size_t j = 0; j < 16; ++j) {
    const SimulationConfig& c = configs[j * 3];
    const double range_deg = 10.0 + 2.0 * j;
    EXPECT_NEAR(c.trajectory.theta_start_rad, -0.5 * range_deg * kDegToRad, 1e-15);
    EXPECT_NEAR(c.trajectory.theta_end_rad, 0.5 * range_deg * kDegToRad, 1e-15);
  }
  EXPECT_EQ(configs[0].scheme, RecruitmentScheme::kBatch);
  EXPECT_EQ(configs[1].scheme, RecruitmentScheme::kOrderly);
  EXPECT_EQ(configs[2].scheme, RecruitmentScheme::kSemu);
  for (const SimulationConfig& c : configs) {
    // c_SF = 1.1, corrected otherwise; Table 3 and the section 6 defaults.
    EXPECT_EQ(c.controller_model.c_SF, 1.1);
    EXPECT_EQ(c.controller_model.s_F, 1.0);
    EXPECT_EQ(c.controller_model.s_eps, 1.0);
    EXPECT_FALSE(c.controller_model.uncorrected);
    EXPECT_EQ(c.Ts_s, 1e-3);
    EXPECT_EQ(c.arm.P_sys_Pa, 600e3);
    EXPECT_EQ(c.arm.units_per_bundle, 3);
  }
}

TEST(SimulationSweep, MetricsAreTheSimulationsInColumnOrder) {
  SimulationResult r;
  r.efficiency = 0.25;
  r.IAE_rad_s = 0.5;
  r.W_out_J = 1.5;
  r.E_in_J = 6.0;
  r.switches_plus = 4;
  r.reversals_plus = 2;
  r.chatter = true;
  r.max_units_plus = 3;
  r.steps = 1234;
  const std::vector<double> values = SimulationSweepMetricValues(r);
  const std::vector<SweepMetric>& metrics = SimulationSweepMetrics();
  ASSERT_EQ(values.size(), metrics.size());
  std::vector<std::string> names;
  for (const SweepMetric& m : metrics) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"efficiency", "IAE_rad_s", "W_out_J", "E_in_J", "switches_plus",
                                             "reversals_plus", "chatter", "max_units_plus", "steps"}));
  EXPECT_EQ(values, (std::vector<double>{0.25, 0.5, 1.5, 6.0, 4, 2, 1, 3, 1234}));
  EXPECT_EQ(metrics[6].kind, SweepMetricKind::kBoolean);
  EXPECT_EQ(metrics[8].kind, SweepMetricKind::kInteger);
}

/// Air with ISO 6358 valves (docs/model.md section 13): the sweep's rows carry the air and valve
/// columns, each equal to the point's own simulation, and the air balance (X5) holds in them.
TEST(SimulationSweep, AirStudiesCarryTheFluidColumns) {
  EXPECT_FALSE(LoadSimulationSweepStudy(std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11.json").fluid_columns);
  nlohmann::json resolved =
      ResolveStudyReferences(ReadJsonFile(std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11_air.json"),
                             std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11_air.json");
  resolved["space"] = {{"grid",
                        {{{"field", "trajectory.duration_s"}, {"values", {0.3}}},
                         {{"field", "scheme"}, {"values", {"batch", "orderly", "semu"}}}}}};
  resolved["trajectory"]["hold_after_s"] = 0.2;
  const SimulationSweepStudy study = ParseSimulationSweepStudy(resolved, "fig11_air.json");
  ASSERT_TRUE(study.fluid_columns);
  SweepOptions options;
  options.in_memory = true;
  options.progress = false;
  options.threads = 1;
  const SweepResult result = RunSimulationSweep(study, options);
  const std::vector<SweepMetric>& metrics = SimulationSweepMetrics(true);
  ASSERT_EQ(result.table.metrics.size(), metrics.size());
  ASSERT_EQ(result.table.rows.size(), 3u);
  const auto column = [&](const std::string& name) {
    for (size_t m = 0; m < metrics.size(); ++m) {
      if (metrics[m].name == name) return m;
    }
    ADD_FAILURE() << name;
    return size_t{0};
  };
  for (const SweepRow& row : result.table.rows) {
    const SimulationResult r = Simulate(PointConfig(study, row.point));
    EXPECT_EQ(row.metrics, SimulationSweepMetricValues(r, true)) << row.point;
    const double drawn = row.metrics[column("air_mass_drawn_kg")];
    const double vented = row.metrics[column("air_mass_vented_kg")];
    EXPECT_GT(drawn, 0.0) << row.point;
    EXPECT_NEAR(drawn - vented, r.air_mass_change_kg, 1e-9 * drawn) << row.point;
    EXPECT_GT(row.metrics[column("peak_valve_flow_kg_per_s")], 0.0) << row.point;
    EXPECT_GT(row.metrics[column("pressure_error_max_kPa")], row.metrics[column("pressure_error_rms_kPa")]);
    EXPECT_DOUBLE_EQ(row.metrics[column("pressure_error_max_kPa")], r.pressure_error_max_Pa / 1e3);
  }
}

TEST(SimulationSweep, ShardsPartitionThePoints) {
  const SimulationSweepStudy study =
      LoadSimulationSweepStudy(std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11.json");
  const std::vector<SimulationConfig> all = ShardConfigs(study, {});
  size_t total = 0;
  for (int k = 0; k < 7; ++k) {
    const std::vector<SimulationConfig> part = ShardConfigs(study, {k, 7});
    for (size_t i = 0; i < part.size(); ++i) {
      const SimulationConfig& expected = all[k + 7 * i];
      EXPECT_EQ(part[i].trajectory.duration_s, expected.trajectory.duration_s);
      EXPECT_EQ(part[i].trajectory.theta_end_rad, expected.trajectory.theta_end_rad);
      EXPECT_EQ(part[i].scheme, expected.scheme);
    }
    total += part.size();
  }
  EXPECT_EQ(total, all.size());
  EXPECT_THROW(ShardConfigs(study, {7, 7}), InputError);
  EXPECT_THROW(ShardConfigs(study, {0, 0}), InputError);
}

}  // namespace
}  // namespace famvr
