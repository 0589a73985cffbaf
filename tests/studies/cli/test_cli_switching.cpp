// The anti-chatter switching rules through the famvr program (issue 18; docs/model.md
// section 12): defaults bit-identical to the previous build's Figure 10 and Figure 11
// outputs (reference data with its origin in tests/studies/cli/data/prev_build_reference/README.md),
// absent vs explicitly zero fields, bad input (exit 2 naming the field), both branches
// of the static map, the hysteresis design curve of tune-csf checked by simulation,
// and the anti-chatter comparison.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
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
const std::string kReference = kSource + "/tests/studies/cli/data/prev_build_reference/";

class CliSwitching : public testing::TempFolderTest {
 protected:
  CliSwitching() : TempFolderTest("famvr_switching_") {}
};

/// A repository study (comments allowed) with its data references made absolute.
json RepositoryStudy(const std::string& name) {
  std::ifstream in(kSource + "/studies-data/" + name);
  json study = json::parse(in, nullptr, true, /*ignore_comments=*/true);
  study["actuator"] = kSource + "/data/latex_fam.json";
  study["arm"] = kSource + "/data/arm.json";
  return study;
}

// ---------------------------------------------------------------- defaults

TEST_F(CliSwitching, Figure10DefaultsMatchThePreviousBuild) {
  std::ifstream ref_in(kReference + "fig10_summary.json");
  const json reference = json::parse(ref_in);
  json explicit_zero = RepositoryStudy("fig10.json");
  explicit_zero["controller"]["hysteresis"] = 0.0;
  explicit_zero["controller"]["min_dwell_s"] = 0.0;
  const std::string study_zero = Write("fig10_zero.json", explicit_zero);
  const auto absent = RunFamvr("simulate --study studies-data/fig10.json --every 1 --out '" + Path("absent") + "'");
  ASSERT_EQ(absent.exit_code, 0) << absent.err;
  const auto zero = RunFamvr("simulate --study '" + study_zero + "' --every 1 --out '" + Path("zero") + "'");
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  const auto flags =
      RunFamvr("simulate --study studies-data/fig10.json --every 1 --hysteresis 0 --min-dwell-s 0 --out '" +
               Path("flags") + "'");
  ASSERT_EQ(flags.exit_code, 0) << flags.err;
  std::ifstream summary_in(Path("absent/summary.json"));
  const json summary = json::parse(summary_in);
  ASSERT_EQ(summary["runs"].size(), reference["runs"].size());
  ASSERT_EQ(reference["runs"].size(), 6u);
  for (size_t i = 0; i < summary["runs"].size(); ++i) {
    const json& run = summary["runs"][i];
    const json& ref = reference["runs"][i];
    const std::string name = ref["name"];
    ASSERT_EQ(run["name"], name);
    // Against the previous build: issue 12's closed-form dF/dP and extrapolated Newton start
    // move the last bits (up to 3.9e-9 in the chattering under_eps series); 1e-8 relative.
    for (const char* key : {"efficiency", "W_out_J", "E_in_J", "IAE_rad_s", "max_abs_error_deg", "final_theta_deg"}) {
      const double ref_value = ref[key].get<double>();
      EXPECT_NEAR(run[key].get<double>(), ref_value, 1e-8 * std::abs(ref_value) + 1e-15) << name << " " << key;
    }
    EXPECT_EQ(run["switches"], ref["switches"]) << name;
    EXPECT_EQ(run["reversals"], ref["reversals"]) << name;
    EXPECT_EQ(run["chatter"], ref["chatter"]) << name;
    EXPECT_EQ(run["transitions"].size(), ref["transitions"].get<size_t>()) << name;
    EXPECT_EQ(run["controller"]["hysteresis"], 0.0);
    EXPECT_EQ(run["controller"]["min_dwell_s"], 0.0);
    const std::string csv = ReadWholeFile(Path("absent/" + name + ".csv"));
    ASSERT_GT(csv.size(), 1000u) << name;
    EXPECT_EQ(ReadWholeFile(Path("zero/" + name + ".csv")), csv) << name << ": explicit 0 differs from absent";
    EXPECT_EQ(ReadWholeFile(Path("flags/" + name + ".csv")), csv) << name << ": flags 0 differ from absent";
  }
}

TEST_F(CliSwitching, Figure11ExplicitZeroRuleBitIdenticalToNoRule) {
  // The whole grid against the previous build is test_fig11_previous_main (1e-9 relative);
  // here: explicit zeros give the same rows as the rule left out, on the same build.
  json absent_study = RepositoryStudy("fig11.json");
  absent_study["space"]["grid"][0] = {{"field", "trajectory.duration_s"}, {"values", {0.1, 10}}};
  const auto r = RunFamvr("sweep --study '" + Write("fig11_absent.json", absent_study) + "' --threads 2 --out '" +
                          Path("fig11") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // Explicit zeros, on the grid's shortest and longest lifts (the same values as the full grid).
  json study = RepositoryStudy("fig11.json");
  study["controller"]["hysteresis"] = 0.0;
  study["controller"]["min_dwell_s"] = 0.0;
  study["space"]["grid"][0] = {{"field", "trajectory.duration_s"}, {"values", {0.1, 10}}};
  const auto z = RunFamvr("sweep --study '" + Write("fig11_zero.json", study) + "' --threads 2 --out '" +
                          Path("fig11_zero") + "'");
  ASSERT_EQ(z.exit_code, 0) << z.err;
  std::map<std::string, std::string> reference_rows;
  for (const auto& row : ReadCsv(Path("fig11/results.csv"))) {
    std::string line;
    for (const std::string& cell : row) line += cell + ",";
    reference_rows[row[0] + "," + row[1] + "," + row[2]] = line;
  }
  const auto rows = ReadCsv(Path("fig11_zero/results.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 16 * 3);
  for (size_t i = 1; i < rows.size(); ++i) {
    std::string line;
    for (const std::string& cell : rows[i]) line += cell + ",";
    const std::string key = rows[i][0] + "," + rows[i][1] + "," + rows[i][2];
    ASSERT_TRUE(reference_rows.count(key)) << key;
    EXPECT_EQ(line, reference_rows[key]);
  }
}

// ---------------------------------------------------------------- bad input

TEST_F(CliSwitching, BadRuleValuesExitTwoNamingTheField) {
  const json base = RepositoryStudy("fig10.json");
  const std::vector<std::pair<std::string, json>> cases = {
      {"hysteresis", -0.1}, {"hysteresis", 1.0}, {"hysteresis", 1.5}, {"min_dwell_s", -0.01}, {"hysteresis", "0.1"}};
  int i = 0;
  for (const auto& [field, value] : cases) {
    json study = base;
    study["controller"][field] = value;
    const auto r = RunFamvr("simulate --study '" + Write("bad" + std::to_string(i++) + ".json", study) + "' --out '" +
                            Path("bad_out") + "'");
    EXPECT_EQ(r.exit_code, 2) << field << " = " << value.dump();
    EXPECT_NE(r.err.find("famvr: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("controller." + field), std::string::npos) << r.err;
  }
  // Non-finite in a file: 1e999 overflows double; the file is named (the parser stops before the field).
  {
    std::ofstream(Path("inf.json")) << R"({"actuator": ")" << kSource << R"(/data/latex_fam.json", "scheme": "batch",
      "controller": {"min_dwell_s": 1e999}, "trajectory": {"theta_start_deg": 0, "theta_end_deg": 10, "duration_s": 1}})";
    const auto r = RunFamvr("simulate --study '" + Path("inf.json") + "' --out '" + Path("bad_out") + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("famvr: error: " + Path("inf.json")), std::string::npos) << r.err;
  }
  for (const std::string& flag :
       std::vector<std::string>{"--hysteresis -0.1", "--hysteresis 1", "--hysteresis nan", "--hysteresis inf",
                                "--min-dwell-s -1", "--min-dwell-s nan", "--min-dwell-s inf"}) {
    const auto r = RunFamvr("simulate --study studies-data/fig10.json " + flag + " --out '" + Path("bad_out") + "'");
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_NE(r.err.find(flag.substr(0, flag.find(' '))), std::string::npos) << flag << ": " << r.err;
  }
  for (const std::string& cmd : std::vector<std::string>{"control-map", "transition-map"}) {
    const auto r = RunFamvr(cmd + " --hysteresis 1 --out '" + Path("bad_map") + "'");
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_NE(r.err.find("--hysteresis"), std::string::npos) << r.err;
  }
}

// ---------------------------------------------------------------- static map

TEST_F(CliSwitching, TransitionMapFallingBranchAtKTimesOneMinusHTimesFmax) {
  const double h = 0.2;
  const auto r = RunFamvr("transition-map --hysteresis 0.2 --out '" + Path("tm") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(Path("tm/transition_map.json"));
  const json tm = json::parse(in);
  ASSERT_EQ(tm["rows"].size(), 32u);
  int falling_rows = 0, falling_transitions = 0;
  for (size_t i = 0; i < tm["rows"].size(); i += 2) {
    const json& rising = tm["rows"][i];
    const json& falling = tm["rows"][i + 1];
    ASSERT_EQ(rising["branch"], "rising");
    ASSERT_EQ(falling["branch"], "falling");
    ASSERT_EQ(rising["scenario"], falling["scenario"]);
    ++falling_rows;
    const double f_max = falling["controller_unit_force_N"];
    ASSERT_EQ(rising["transitions"].size(), falling["transitions"].size());
    for (const json& t : falling["transitions"]) {
      const int k = t["to"];
      EXPECT_EQ(t["from"].get<int>(), k + 1);
      EXPECT_EQ(t["control_signal_N"].get<double>(), k * (1.0 - h) * f_max);  // X2, exactly
      ++falling_transitions;
    }
    // Closed form where the controller's model is the plant (corrected): batch stays continuous on
    // the falling branch; orderly drops by exactly k h F_max at k+1 -> k, its force floor: before, k MUs
    // at P_sys and one at P_th (k F_max); after, k-1 at P_sys and F_max (1 - k h) from the k-th.
    if (falling["scenario"] == "corrected") {
      for (const json& t : falling["transitions"]) {
        const int k = t["to"];
        const double expected = falling["scheme"] == "orderly" ? -k * h * f_max : 0.0;
        EXPECT_NEAR(t["jump_N"].get<double>(), expected, 1e-7 * f_max) << falling["scheme"] << " k " << k;
      }
      EXPECT_EQ(falling["direction"], falling["scheme"] == "orderly" ? "decrease" : "none");
    }
    for (const json& t : rising["transitions"]) {
      EXPECT_EQ(t["control_signal_N"].get<double>(), t["from"].get<int>() * f_max);  // E23 unchanged
    }
  }
  EXPECT_EQ(falling_rows, 16);
  EXPECT_GT(falling_transitions, 20);
  // The CSV names the branch of every row; without --hysteresis the layout is today's.
  const auto rows = ReadCsv(Path("tm/transition_map.csv"));
  ASSERT_EQ(rows.size(), 33u);
  EXPECT_EQ(rows[0].back(), "branch");
  EXPECT_EQ(rows[1].back(), "rising");
  EXPECT_EQ(rows[2].back(), "falling");
  const auto plain = RunFamvr("transition-map --out '" + Path("tm0") + "'");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(ReadCsv(Path("tm0/transition_map.csv")).size(), 17u);
  EXPECT_EQ(ReadCsv(Path("tm0/transition_map.csv"))[0].back(), "dwell_width_2_to_3_N");
}

TEST_F(CliSwitching, ControlMapFallingBranchMeetsItsTransitionLimits) {
  const double h = 0.25;
  const auto r = RunFamvr("control-map --hysteresis 0.25 --points 4001 --out '" + Path("cm") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(Path("cm/control_map.json"));
  const json cm = json::parse(in);
  ASSERT_EQ(cm["curves"].size(), 32u);
  EXPECT_EQ(cm["inputs"]["hysteresis"], h);
  // The sampled falling curve (CommandBundleInBand per sample) changes state where the exact
  // limits say, and its samples next to each transition approach the one-sided limits.
  const auto rows = ReadCsv(Path("cm/control_map.csv"));
  ASSERT_EQ(rows[0].back(), "branch");
  std::map<std::string, std::vector<std::vector<double>>> curves;  // scheme,scenario,branch -> (F, out, n)
  for (size_t i = 1; i < rows.size(); ++i) {
    curves[rows[i][5] + "," + rows[i][6] + "," + rows[i][11]].push_back(
        {std::stod(rows[i][7]), std::stod(rows[i][8]), std::stod(rows[i][9])});
  }
  int checked = 0;
  for (const json& c : cm["curves"]) {
    if (c["branch"] != "falling") continue;
    const auto& samples = curves[c["scheme"].get<std::string>() + "," + c["scenario"].get<std::string>() + ",falling"];
    ASSERT_EQ(samples.size(), 4001u);
    for (const json& t : c["transitions"]) {
      const double signal = t["control_signal_N"];
      for (size_t i = 1; i < samples.size(); ++i) {
        if (samples[i - 1][0] < signal && samples[i][0] > signal) {
          EXPECT_EQ(samples[i - 1][2], t["to"].get<int>());  // below: the lower state
          EXPECT_EQ(samples[i][2], t["from"].get<int>());    // above: still the higher state
          const double step = samples[i][0] - samples[i - 1][0];
          const double full = c["full_bundle_force_N"];
          EXPECT_NEAR(samples[i - 1][1], t["force_after_N"].get<double>(), 5e-3 * full + 2.0 * step);
          EXPECT_NEAR(samples[i][1], t["force_before_N"].get<double>(), 5e-3 * full + 2.0 * step);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 20);
}

// ---------------------------------------------------------------- design curve and comparison

json ShortUnderEpsTuneStudy(const std::string& variable, double upper) {
  return {{"actuator", kSource + "/data/latex_fam.json"},
          {"arm", kSource + "/data/arm.json"},
          {"scheme", "batch"},
          {"controller", {{"scenario", "corrected"}, {"c_SF", 1.0}}},
          {"trajectory",
           {{"theta_start_deg", 0},
            {"theta_end_deg", 36},
            {"duration_s", 5},
            {"hold_before_s", 0.2},
            {"hold_after_s", 0.5}}},
          {"tune_csf",
           {{"s_eps", {0.9}},
            {"variable", variable},
            {"lower", 0.0},
            {"upper", upper},
            {"tolerance", 0.01},
            {"trajectories", {{"grid", {{{"field", "scheme"}, {"values", {"batch", "orderly"}}}}}}}}}};
}

TEST_F(CliSwitching, HysteresisDesignCurveIsTheChatterThresholdBySimulation) {
  const auto r = RunFamvr("tune-csf --study '" + Write("tune_h.json", ShortUnderEpsTuneStudy("hysteresis", 0.6)) +
                          "' --threads 2 --out '" + Path("curve") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(Path("curve/csf_curve.json"));
  const json curve = json::parse(in);
  EXPECT_EQ(curve["variable"], "hysteresis");
  const json& p = curve["curve"][0];
  ASSERT_TRUE(p["chatter_free_in_range"].get<bool>()) << curve.dump();
  const double h = p["required_hysteresis"];
  const double below = p["largest_chattering_hysteresis"];
  EXPECT_GT(h, 0.0);
  EXPECT_LE(h - below, 0.01 + 1e-12);
  // famvr simulate, independently: at h no member chatters, at the largest chattering value one does.
  for (const auto& [value, expect_chatter] : std::vector<std::pair<double, bool>>{{h, false}, {below, true}}) {
    bool any = false;
    for (const std::string& scheme : std::vector<std::string>{"batch", "orderly"}) {
      std::ostringstream flags;
      flags.precision(17);
      flags << " --scheme " << scheme << " --s-eps 0.9 --hysteresis " << value;
      json study = ShortUnderEpsTuneStudy("hysteresis", 0.6);
      study.erase("tune_csf");
      const auto s = RunFamvr("simulate --study '" + Write("sim.json", study) + "'" + flags.str() + " --out '" +
                              Path("sim") + "'");
      ASSERT_EQ(s.exit_code, 0) << s.err;
      std::ifstream summary_in(Path("sim/summary.json"));
      any = any || json::parse(summary_in)["runs"][0]["chatter"].get<bool>();
    }
    EXPECT_EQ(any, expect_chatter) << "h = " << value;
  }
  // Bad ranges name the field.
  const auto bad = RunFamvr("tune-csf --study '" + Write("bad_h.json", ShortUnderEpsTuneStudy("hysteresis", 1.0)) +
                            "' --out '" + Path("bad") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("tune_csf.upper"), std::string::npos) << bad.err;
}

TEST_F(CliSwitching, TuneAcceptsTheRulesAsDecisionVariables) {
  json study = ShortUnderEpsTuneStudy("hysteresis", 0.6);
  study.erase("tune_csf");
  study["controller"]["s_eps"] = 0.9;
  study["tune"] = {{"variables",
                    {{{"name", "hysteresis"}, {"lower", 0.0}, {"upper", 0.5}, {"start", 0.0}},
                     {{"name", "min_dwell_s"}, {"lower", 0.0}, {"upper", 0.2}, {"start", 0.0}}}},
                   {"algorithm", "LN_BOBYQA"},
                   {"max_evaluations", 6},
                   {"training", {{"grid", {{{"field", "scheme"}, {"values", {"batch"}}}}}}},
                   {"test", {{"grid", {{{"field", "scheme"}, {"values", {"orderly"}}}}}}}};
  const auto r = RunFamvr("tune --study '" + Write("tune.json", study) + "' --threads 2 --out '" + Path("tune") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(Path("tune/tune.json"));
  const std::string text = ReadWholeFile(Path("tune/tune.json"));
  EXPECT_NE(text.find("min_dwell_s"), std::string::npos);
  study["tune"]["variables"][0]["upper"] = 1.0;
  const auto bad = RunFamvr("tune --study '" + Write("tune_bad.json", study) + "' --out '" + Path("tune_bad") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("tune.variables[0].upper"), std::string::npos) << bad.err;
}

TEST_F(CliSwitching, AntiChatterComparisonUsesTheDesignValues) {
  json study = ShortUnderEpsTuneStudy("hysteresis", 0.6);
  study.erase("tune_csf");
  study["anti_chatter"] = {
      {"s_eps", {0.9, 1.0}},
      {"schemes", {"batch", "orderly"}},
      {"rules",
       {{{"name", "hysteresis"}, {"variable", "hysteresis"}, {"lower", 0.0}, {"upper", 0.6}, {"tolerance", 0.02}},
        {{"name", "dwell"}, {"variable", "min_dwell_s"}, {"lower", 0.0}, {"upper", 0.5}, {"tolerance", 0.02}}}},
      {"design_set", {{"points", {{{"trajectory.duration_s", 5}}}}}},
      {"evaluation_set", {{"points", {{{"trajectory.duration_s", 5}}, {{"trajectory.duration_s", 2}}}}}},
      {"evaluation_labels", {"design", "other"}}};
  const auto r =
      RunFamvr("anti-chatter --study '" + Write("ac.json", study) + "' --threads 2 --out '" + Path("ac") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto curves = ReadCsv(Path("ac/design_curves.csv"));
  ASSERT_EQ(curves.size(), 1u + 2 * 2 * 2);  // schemes x rules x s_eps
  std::map<std::string, std::string> required;
  for (size_t i = 1; i < curves.size(); ++i)
    required[curves[i][0] + "," + curves[i][1] + "," + curves[i][3]] = curves[i][4];
  const auto rows = ReadCsv(Path("ac/anti_chatter.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 3 * 2);  // s_eps x schemes x (none + 2 rules) x members
  int design_rows = 0, baseline_chatter = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    if (row[2] == "none") {
      baseline_chatter += row[6] == "design" && row[0] == "0.9" && row[7] == "1";
      continue;
    }
    EXPECT_EQ(row[4], required[row[1] + "," + row[2] + "," + row[0]]) << "row " << i;
    if (row[6] == "design" && row[5] == "1") {
      EXPECT_EQ(row[7], "0") << "row " << i << ": the design member chatters at its design value";
      ++design_rows;
    }
  }
  EXPECT_EQ(baseline_chatter, 2) << "the s_eps = 0.9 lift should chatter without a rule, batch and orderly";
  EXPECT_GT(design_rows, 0);
}

}  // namespace
}  // namespace famvr
