// The study commands: sensitivity, control-map, transition-map, force-strain. Output
// fields, inputs recorded, and exit code 2 with a clear message on bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/controller_model.h"
#include "core/recruitment.h"
#include "studies/io/actuator_file.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using testing::ReadWholeFile;
using testing::RunFamvr;

std::string OutDir(const std::string& name) { return testing::UniqueTempPath("famvr_studies_", name); }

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

/// The plant's output force at control signal F_tot (docs/model.md section 9), sampled
/// through E23 (CommandBundle) on the true actuator: an independent route to the
/// one-sided limits the transition map computes exactly.
double SampledOutput(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double strain,
                     double control_signal_n) {
  return BundleForce(truth, CommandBundle(model, spec, control_signal_n, strain), strain);
}

TEST(CliTransitionMap, RowsAgreeWithSampledLimitsAndTable2) {
  const std::string dir = OutDir("tm");
  const auto r = RunFamvr("transition-map --model-error-grid --grid-points 5 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadWholeFile(dir + "/transition_map.json"));
  EXPECT_EQ(j["strain"], 0.15);
  EXPECT_EQ(j["psys_Pa"], 600e3);
  EXPECT_EQ(j["units"], 3);
  ASSERT_EQ(j["rows"].size(), 16u);

  const Actuator truth = LoadActuatorFile(std::string(FAMVR_SOURCE_DIR) + "/data/latex_fam.json").actuator;
  const double strain = 0.15;
  int checked_transitions = 0;
  for (const auto& row : j["rows"]) {
    const std::string scenario_key = row["scenario"].get<std::string>();
    SCOPED_TRACE(row["scheme"].get<std::string>() + " " + scenario_key);
    const auto scheme = ParseScheme(row["scheme"].get<std::string>());
    const auto scenario = ParseScenario(scenario_key);
    ASSERT_TRUE(scheme && scenario);
    const Actuator model = BuildControllerModel(truth, SpecForScenario(*scenario, 1.0));
    const BundleSpec spec{*scheme, 3, 600e3};
    const double f_max = model.MaxForce(600e3, strain);  // E22
    const double full = 3.0 * truth.MaxForce(600e3, strain);
    const double tolerance_n = 1e-6 * full;
    const auto output = [&](double f) { return SampledOutput(truth, model, spec, strain, f); };

    // Onset: state 1 as F_tot -> 0+.
    EXPECT_NEAR(row["onset_force_N"].get<double>(), output(1e-9 * f_max), 1e-3) << "onset";

    ASSERT_EQ(row["transitions"].size(), 2u);
    bool any_jump_up = false, any_jump_down = false, any_dwell = false;
    for (size_t k = 1; k <= 2; ++k) {
      const auto& t = row["transitions"][k - 1];
      EXPECT_EQ(t["from"], k);
      EXPECT_EQ(t["to"], k + 1);
      const double signal = k * f_max;
      EXPECT_NEAR(t["control_signal_N"].get<double>(), signal, 1e-9 * signal);
      const double before = output(signal * (1.0 - 1e-10));
      const double after = output(signal * (1.0 + 1e-10));
      EXPECT_NEAR(t["force_before_N"].get<double>(), before, 1e-3) << "k = " << k;
      EXPECT_NEAR(t["force_after_N"].get<double>(), after, 1e-3) << "k = " << k;
      EXPECT_NEAR(t["jump_N"].get<double>(), after - before, 2e-3) << "k = " << k;
      const double width = t["dwell_width_N"].get<double>();
      if (width > 0.0) {
        // Constant output over the dwell, rising after it.
        EXPECT_NEAR(output(signal + 0.5 * width), after, 1e-6 * full) << "k = " << k;
        EXPECT_GT(output(signal + width + 0.01 * f_max), after + tolerance_n) << "k = " << k;
        any_dwell = true;
      } else {
        EXPECT_GT(output(signal + 0.01 * f_max), after + tolerance_n) << "no dwell, yet flat, k = " << k;
      }
      if (after - before > 10 * tolerance_n) any_jump_up = true;
      if (after - before < -10 * tolerance_n) any_jump_down = true;
      ++checked_transitions;
    }
    // The row's classification follows from its transitions (section 9 rules).
    const std::string type = row["discontinuity_type"].get<std::string>();
    const bool any_jump = any_jump_up || any_jump_down;
    EXPECT_EQ(type, any_jump && any_dwell ? "mixed" : any_jump ? "jump" : any_dwell ? "dwell" : "none");
    const std::string direction = row["direction"].get<std::string>();
    EXPECT_EQ(direction, any_jump_up && any_jump_down ? "mixed"
                         : any_jump_up                ? "increase"
                         : any_jump_down              ? "decrease"
                                                      : "none");
    // Table 2: an exact F_fit scale or the corrected model is smooth; an
    // over-estimated free strain dwells; an under-estimated one jumps up (chatter).
    if (scenario_key == "corrected" || scenario_key == "over_F" || scenario_key == "under_F") {
      EXPECT_EQ(type, "none");
      EXPECT_EQ(row["effect"], "Smooth transition");
    }
    // (Orderly: the new MU starts below the plant's threshold and dwells; batch lowers
    // every MU's pressure, so it may jump down but never up.)
    if (scenario_key == "over_eps" || scenario_key == "over_both") {
      if (*scheme == RecruitmentScheme::kOrderly) {
        EXPECT_TRUE(any_dwell);
      }
      EXPECT_FALSE(any_jump_up);
    }
    if (scenario_key == "under_eps" || scenario_key == "under_both") {
      EXPECT_TRUE(any_jump_up);
      EXPECT_NE(row["effect"].get<std::string>().find("Jerk upwards"), std::string::npos);
    }
    if (scenario_key == "under_eps") {
      EXPECT_GT(row["onset_force_N"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(checked_transitions, 32);

  // The CSV holds the same 16 rows; the model-error grid 2 schemes x 5 x 5 points.
  const auto csv = testing::ReadCsv(dir + "/transition_map.csv");
  ASSERT_EQ(csv.size(), 17u);
  const auto grid = testing::ReadCsv(dir + "/transition_map_model_error.csv");
  ASSERT_EQ(grid.size(), 1u + 2 * 25);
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
  const std::string out = " --out '" + OutDir("never_written") + "'";
  for (const std::string& args :
       {std::string("transition-map"), std::string("control-map"), std::string("force-strain"),
        "transition-map" + out + " --units 1", "control-map" + out + " --strain inf",
        "force-strain" + out + " --c-sf -1", "transition-map" + out + " --actuator /nonexistent.json"}) {
    const auto r = RunFamvr(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("famvr: error:"), std::string::npos) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(OutDir("never_written")));
}

}  // namespace
}  // namespace famvr
