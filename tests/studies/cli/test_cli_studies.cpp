// The study commands: sensitivity, control-map, transition-map, force-strain. Output
// fields, inputs recorded, and exit code 2 with a clear message on bad input.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using testing::ReadWholeFile;
using testing::RunFamvr;

std::string OutDir(const std::string& name) { return ::testing::TempDir() + "/famvr_studies_" + name; }

TEST(CliSensitivity, PointHasEveryFieldAndAgrees) {
  const auto r = RunFamvr("sensitivity --pressure-kPa 300 --strain 0.15");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pressure_Pa"], 300e3);
  EXPECT_EQ(j["strain"], 0.15);
  for (const char* key : {"dF_dkappa_F", "dF_dkappa_eps", "dF_dF_fit", "dF_deps_fit"}) {
    for (const char* method : {"analytic", "autodiff", "finite_difference"}) {
      ASSERT_TRUE(j[key].contains(method)) << key << " " << method;
    }
  }
  for (const char* scheme : {"batch", "orderly"}) {
    EXPECT_TRUE(j["bundle"][scheme]["dF_dP_act"].contains("autodiff"));
    EXPECT_TRUE(j["bundle"][scheme]["dF_dP_sys"].contains("finite_difference"));
  }
  EXPECT_EQ(j["bundle"]["units"], 3);
  EXPECT_LT(j["max_relative_disagreement"].get<double>(), 1e-6);
  EXPECT_GT(j["ratio_eps_to_F_10pct"].get<double>(), 1.0);
  EXPECT_TRUE(j["inputs"]["actuator"].contains("free_strain"));
}

TEST(CliSensitivity, GridWritesCsvAndJson) {
  const std::string dir = OutDir("sens");
  const auto r = RunFamvr("sensitivity --grid --pressure-points 5 --strain-points 6 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_LT(summary["max_relative_disagreement"].get<double>(), 1e-6);
  const auto j = nlohmann::json::parse(ReadWholeFile(dir + "/sensitivity_grid.json"));
  EXPECT_EQ(j["points"].size(), summary["points"].get<size_t>());
  EXPECT_EQ(j["inputs"]["pressure_points"], 5);
  const std::string csv = ReadWholeFile(dir + "/sensitivity_grid.csv");
  EXPECT_EQ(csv.rfind("psys_Pa,units,fd_relative_step,pressure_Pa,strain", 0), 0u);
  EXPECT_NE(csv.find("dF_deps_fit_N_finite_difference"), std::string::npos);
}

TEST(CliSensitivity, BadInputExitsTwo) {
  for (const char* args : {"sensitivity --pressure-kPa 100 --strain 0.2",  // buckled
                           "sensitivity --pressure-kPa 300 --strain nan", "sensitivity --pressure-kPa -5 --strain 0.1",
                           "sensitivity --strain 0.1", "sensitivity --grid",
                           "sensitivity --pressure-kPa 300 --strain 0.1 --psys-kPa 900"}) {
    const auto r = RunFamvr(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find("famvr: error:"), std::string::npos) << args;
  }
}

TEST(CliTransitionMap, WritesSixteenRowsWithInputs) {
  const std::string dir = OutDir("tm");
  const auto r = RunFamvr("transition-map --model-error-grid --grid-points 5 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadWholeFile(dir + "/transition_map.json"));
  EXPECT_EQ(j["strain"], 0.15);
  EXPECT_EQ(j["psys_Pa"], 600e3);
  EXPECT_EQ(j["units"], 3);
  EXPECT_TRUE(j["actuator"].contains("blocked_force"));
  ASSERT_EQ(j["rows"].size(), 16u);
  for (const auto& row : j["rows"]) {
    for (const char* key : {"scheme", "scenario", "discontinuity_type", "direction", "effect", "transitions"}) {
      ASSERT_TRUE(row.contains(key)) << key;
    }
    ASSERT_EQ(row["transitions"].size(), 2u);
    for (const char* key :
         {"from", "to", "control_signal_N", "force_before_N", "force_after_N", "jump_N", "dwell_width_N"}) {
      EXPECT_TRUE(row["transitions"][0].contains(key)) << key;
    }
  }
  const std::string csv = ReadWholeFile(dir + "/transition_map.csv");
  int lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, 17);
  const std::string grid = ReadWholeFile(dir + "/transition_map_model_error.csv");
  lines = 0;
  for (char c : grid) lines += c == '\n';
  EXPECT_EQ(lines, 1 + 2 * 25);
}

TEST(CliControlMap, WritesCurvesAndTransitions) {
  const std::string dir = OutDir("cm");
  const auto r = RunFamvr("control-map --points 11 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadWholeFile(dir + "/control_map.csv");
  EXPECT_EQ(csv.rfind("strain,psys_Pa,units,c_SF,actuator_file,scheme,scenario,F_tot_N,output_force_N,n\n", 0), 0u);
  int lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, 1 + 16 * 11);
  const auto j = nlohmann::json::parse(ReadWholeFile(dir + "/control_map.json"));
  EXPECT_EQ(j["curves"].size(), 16u);
  EXPECT_EQ(j["inputs"]["points"], 11);
}

TEST(CliForceStrain, WritesStatesAndBoundaries) {
  const std::string dir = OutDir("fs");
  const auto r = RunFamvr("force-strain --strain-points 5 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadWholeFile(dir + "/force_strain.json"));
  EXPECT_EQ(j["curves"].size(), 8u);
  EXPECT_EQ(j["inputs"]["scenarios"].size(), 4u);
  EXPECT_NE(ReadWholeFile(dir + "/force_strain_states.csv").find("lowest_force_N"), std::string::npos);
  EXPECT_NE(ReadWholeFile(dir + "/force_strain_boundaries.csv").find("gap_N,overlap_N,dwell_width_N"),
            std::string::npos);
}

TEST(CliStudies, MissingOutOrBadFlagsExitTwo) {
  for (const char* args : {"transition-map", "control-map", "force-strain", "transition-map --out /tmp/x --units 1",
                           "control-map --out /tmp/x --strain inf", "force-strain --out /tmp/x --c-sf -1",
                           "transition-map --out /tmp/x --actuator /nonexistent.json"}) {
    const auto r = RunFamvr(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("famvr: error:"), std::string::npos) << args;
  }
}

}  // namespace
}  // namespace famvr
