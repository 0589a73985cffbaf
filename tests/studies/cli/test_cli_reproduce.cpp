// famvr reproduce --quick: every expected file exists and parses (JSON parses, CSV has a
// header and rows of the header's width), the manifest lists exactly what was written,
// the parts share the individual commands' implementation (byte-identical files), the
// anchors part gives docs/model.md's numbers, and reports/report.py turns it into REPORT.md.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "studies/io/provenance.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using testing::ReadWholeFile;
using testing::RunFamvr;

/// Fields of one CSV line (RFC 4180 quotes: "a, b" is one field, "" an escaped quote).
size_t CsvFieldCount(const std::string& line) {
  size_t fields = 1;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') {
      quoted = !quoted;
    } else if (line[i] == ',' && !quoted) {
      ++fields;
    }
  }
  return fields;
}

/// Empty when `path` is a CSV with a header and at least one row, all of the header's width.
std::string CsvProblem(const std::string& path) {
  std::istringstream in(ReadWholeFile(path));
  std::string line, header;
  size_t rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    if (CsvFieldCount(line) != CsvFieldCount(header)) return path + ": a row's width differs from the header: " + line;
    ++rows;
  }
  if (header.empty()) return path + ": no header";
  if (rows == 0) return path + ": no rows";
  return "";
}

class ReproduceQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(testing::UniqueTempPath("famvr_reproduce_", "quick"));
    std::filesystem::remove_all(*out_);
    result_ = new testing::RunResult(RunFamvr("reproduce --quick --out '" + *out_ + "'"));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*out_);
    delete out_;
    delete result_;
  }
  static std::string* out_;
  static testing::RunResult* result_;
};
std::string* ReproduceQuick::out_ = nullptr;
testing::RunResult* ReproduceQuick::result_ = nullptr;

// The outputs issue 8 asks for: each part in its own folder, with JSON and CSV.
const std::vector<std::string> kExpectedFiles = {
    "anchors/anchors.json",
    "anchors/anchors.csv",
    "robust_csf/robust_csf.json",
    "robust_csf/chatter_vs_csf.csv",
    "robust_csf/chatter_by_trajectory.csv",
    "robust_csf/runs/results.csv",
    "transition_risk/transition_risk.csv",
    "transition_risk/transition_risk.json",
    "plan/plan.csv",
    "plan/plan_risk.csv",
    "plan/plan_calibration.csv",
    "plan/plan.json",
    "fit/fit.json",
    "fit/fit.curves.csv",
    "fit/fit.residuals.csv",
    "sensitivity/sensitivity_point.json",
    "sensitivity/sensitivity_point.csv",
    "sensitivity/sensitivity_grid.json",
    "sensitivity/sensitivity_grid.csv",
    "control_map/control_map.json",
    "control_map/control_map.csv",
    "transition_map/transition_map.json",
    "transition_map/transition_map.csv",
    "transition_map/transition_map_model_error.csv",
    "force_strain/force_strain.json",
    "force_strain/force_strain_states.csv",
    "force_strain/force_strain_boundaries.csv",
    "fig10/summary.json",
    "fig10/batch_csf.csv",
    "fig10/orderly_csf.csv",
    "fig10/batch_under_eps.csv",
    "fig10/orderly_under_eps.csv",
    "fig10/batch_corrected.csv",
    "fig10/orderly_corrected.csv",
    "fig11/results.csv",
    "fig11/results.json",
    "csf_design/csf_curve.csv",
    "csf_design/csf_curve.json",
    "gsa_lift/study.json",
    "gsa_lift/design.csv",
    "gsa_lift/results.csv",
    "gsa_lift/results.json",
    "gsa_lift/indices.csv",
    "gsa_lift/convergence.csv",
    "gsa_lift/indices.json",
    "unequal_units/small_first/results.csv",
    "unequal_units/small_first/results.json",
    "unequal_units/small_first/bundle.json",
    "unequal_units/small_first/transition_map/transition_map.csv",
    "unequal_units/small_first/transition_map/transition_map.json",
    "unequal_units/large_first/results.csv",
    "unequal_units/large_first/results.json",
    "unequal_units/large_first/bundle.json",
    "unequal_units/large_first/transition_map/transition_map.csv",
    "unequal_units/large_first/transition_map/transition_map.json",
    "unequal_units/equal/results.csv",
    "unequal_units/equal/results.json",
    "unequal_units/equal/bundle.json",
    "unequal_units/equal/transition_map/transition_map.csv",
    "unequal_units/equal/transition_map/transition_map.json",
    "resistive/resistive.json",
    "resistive/tendon_bundle.json",
    "resistive/force_strain/fixed_end/force_strain.json",
    "resistive/force_strain/tendon/force_strain_states.csv",
    "resistive/transition_map/fixed_end_modelled/transition_map.json",
    "resistive/transition_map/fixed_end_ignored/transition_map.json",
    "resistive/transition_map/tendon/transition_map.csv",
    "resistive/fig10/summary.json",
    "resistive/fig10/batch_fixed_end_modelled.csv",
    "resistive/fig10/orderly_tendon.csv",
    "resistive/fig11/fixed_end_modelled/results.csv",
    "resistive/fig11/fixed_end_ignored/results.csv",
    "resistive/fig11/tendon/results.json",
    "identification/recording.csv",
    "identification/heldout.csv",
    "identification/truth.json",
    "identification/identified.json",
    "identification/residuals.csv",
    "identification/validation.csv",
};

// Resistive forces (docs/model.md section 17) on the quick Figure 11 grid. A SEMU bundle has one
// MU, so no MU of the active bundle is vented and X27 / X28 change nothing: the controller's
// "resistance" (modelled or ignored) gives the same SEMU rows (to 1e-9 relative: the net solve
// over [0, P_sys] and the study's solve round differently). Only the fixed-end
// variants report the bulge X29 (the tendon bundle has R = 0 and no max_bulge_mm column), and the
// bulge is the same for both of them wherever the lift's strains are the same (SEMU rows).
// The part's force-strain space of the tendon bundle is the force-strain command's output.
// (Checked inside the Figure 11 test below: each test of this suite runs its own reproduce.)
void CheckResistiveFig11(const std::string& out) {
  std::map<std::string, std::vector<std::vector<std::string>>> rows;
  for (const char* v : {"fixed_end_modelled", "fixed_end_ignored", "tendon"}) {
    rows[v] = testing::ReadCsv(out + "/resistive/fig11/" + v + "/results.csv");
    ASSERT_EQ(rows[v].size(), 37u) << v;  // 4 x 3 x 3 schemes + header
  }
  const auto column = [](const std::vector<std::string>& header, const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto& fixed = rows["fixed_end_modelled"][0];
  EXPECT_EQ(fixed, rows["fixed_end_ignored"][0]);
  ASSERT_LT(column(fixed, "max_bulge_mm"), fixed.size());
  EXPECT_EQ(column(rows["tendon"][0], "max_bulge_mm"), rows["tendon"][0].size());
  const size_t scheme = column(fixed, "scheme"), bulge = column(fixed, "max_bulge_mm");
  int semu = 0;
  for (size_t i = 1; i < rows["fixed_end_modelled"].size(); ++i) {
    const auto& m = rows["fixed_end_modelled"][i];
    EXPECT_GT(std::stod(m[bulge]), 0.0) << i;  // every lift compresses a vented MU of some bundle
    if (m[scheme] != "semu") continue;
    const auto& g = rows["fixed_end_ignored"][i];
    for (size_t c = 0; c < m.size(); ++c) {  // the same to rounding (the two paths solve differently)
      if (c == scheme) continue;
      const double a = std::stod(m[c]), b = std::stod(g[c]);
      EXPECT_NEAR(a, b, 1e-9 * std::max(1.0, std::abs(b))) << fixed[c] << " row " << i;
    }
    ++semu;
  }
  EXPECT_EQ(semu, 12);
  const std::string dir = out + "_resistive_commands";
  const auto part = nlohmann::json::parse(ReadWholeFile(out + "/resistive/resistive.json"));
  const std::string actuator = part["actuator"]["file"].get<std::string>();
  ASSERT_EQ(RunFamvr("force-strain --strain-points 11 --actuator '" + actuator + "' --bundle '" + out +
                     "/resistive/tendon_bundle.json' --out '" + dir + "'")
                .exit_code,
            0);
  EXPECT_EQ(ReadWholeFile(out + "/resistive/force_strain/tendon/force_strain_states.csv"),
            ReadWholeFile(dir + "/force_strain_states.csv"));
  std::filesystem::remove_all(dir);
  // Tendon = the study's model: the tendon bundle's force-strain space is the study's (the
  // force_strain part, data/latex_fam.json without a resistive block, on the same grid).
  const auto tendon = nlohmann::json::parse(ReadWholeFile(out + "/resistive/force_strain/tendon/force_strain.json"));
  const auto study = nlohmann::json::parse(ReadWholeFile(out + "/force_strain/force_strain.json"));
  EXPECT_EQ(tendon["curves"], study["curves"]);
}

TEST_F(ReproduceQuick, ExitsZeroWithProgressAndSummary) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_NE(result_->err.find("[1/"), std::string::npos) << result_->err;
  EXPECT_NE(result_->err.find("famvr: reproduce: done"), std::string::npos) << result_->err;
  const auto summary = nlohmann::json::parse(result_->out);
  EXPECT_EQ(summary["manifest"], *out_ + "/manifest.json");
}

TEST_F(ReproduceQuick, EveryExpectedFileExistsAndParses) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  for (const std::string& f : kExpectedFiles) {
    const std::string path = *out_ + "/" + f;
    ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path;
    if (f.ends_with(".json")) {
      nlohmann::json parsed;
      EXPECT_NO_THROW(parsed = nlohmann::json::parse(ReadWholeFile(path))) << path;
    } else {
      EXPECT_EQ(CsvProblem(path), "");
    }
  }
}

TEST_F(ReproduceQuick, ManifestListsExactlyTheFilesWritten) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto m = nlohmann::json::parse(ReadWholeFile(*out_ + "/manifest.json"));
  EXPECT_EQ(m["quick"], true);
  EXPECT_FALSE(m["famvr_version"].get<std::string>().empty());
  EXPECT_FALSE(m["git_commit"].get<std::string>().empty());
  for (const char* input :
       {"actuator", "arm", "characterization", "fig10_study", "fig11_study", "csf_study", "gsa_study",
        "robust_csf_study", "unequal_study", "fixed_end_actuator", "resistive_fig10_study", "resistive_fig11_study"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(m["inputs"][input]["file"].get<std::string>())) << input;
    const std::string bytes = ReadWholeFile(m["inputs"][input]["file"].get<std::string>());
    EXPECT_EQ(m["inputs"][input]["bytes"].get<size_t>(), bytes.size()) << input;
    EXPECT_EQ(m["inputs"][input]["fnv1a64"].get<std::string>(), Fnv1a64Hex(bytes)) << input;
  }
  std::set<std::string> listed, in_parts;
  for (const auto& f : m["files"]) listed.insert(f.get<std::string>());
  ASSERT_FALSE(m["parts"].empty());
  for (const auto& part : m["parts"]) {
    EXPECT_GE(part["wall_s"].get<double>(), 0.0) << part["name"];
    EXPECT_FALSE(part["files"].empty()) << part["name"];
    for (const auto& f : part["files"]) {
      const std::string name = f.get<std::string>();
      EXPECT_EQ(name.substr(0, name.find('/')), part["folder"].get<std::string>()) << name;
      in_parts.insert(name);
    }
  }
  EXPECT_EQ(listed, in_parts);
  for (const std::string& f : kExpectedFiles) EXPECT_TRUE(listed.count(f)) << f << " not in the manifest";
  // Nothing else on disk than what the manifest lists (and the manifest itself).
  std::set<std::string> on_disk;
  for (const auto& e : std::filesystem::recursive_directory_iterator(*out_)) {
    if (e.is_regular_file()) on_disk.insert(std::filesystem::relative(e.path(), *out_).generic_string());
  }
  on_disk.erase("manifest.json");
  EXPECT_EQ(on_disk, listed);
}

TEST_F(ReproduceQuick, AnchorsMatchModelMd) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto a = nlohmann::json::parse(ReadWholeFile(*out_ + "/anchors/anchors.json"))["anchors"];
  ASSERT_EQ(a.size(), 3u);
  // docs/model.md section 3: 371.0 N, 46.84 deg, 403.9 N with its fits (study: 371, 46.84, 403.7).
  EXPECT_NEAR(a[0]["computed"].get<double>(), 371.0, 0.05);
  EXPECT_NEAR(a[1]["computed"].get<double>(), 46.84, 0.005);
  EXPECT_NEAR(a[2]["computed"].get<double>(), 403.9, 0.05);
  EXPECT_NEAR(a[2]["computed"].get<double>(), 403.7, 0.001 * 403.7);
}

// reproduce calls the commands' own run functions: the same options give the same bytes.
TEST_F(ReproduceQuick, PartsAreByteIdenticalToTheCommands) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string dir = *out_ + "_commands";
  ASSERT_EQ(RunFamvr("control-map --points 201 --out '" + dir + "/cm'").exit_code, 0);
  ASSERT_EQ(RunFamvr("force-strain --strain-points 11 --out '" + dir + "/fs'").exit_code, 0);
  ASSERT_EQ(RunFamvr("transition-map --model-error-grid --grid-points 5 --out '" + dir + "/tm'").exit_code, 0);
  const auto same = [&](const std::string& a, const std::string& b) {
    EXPECT_EQ(ReadWholeFile(*out_ + "/" + a), ReadWholeFile(dir + "/" + b)) << a << " vs " << b;
  };
  same("control_map/control_map.csv", "cm/control_map.csv");
  same("force_strain/force_strain_states.csv", "fs/force_strain_states.csv");
  same("transition_map/transition_map_model_error.csv", "tm/transition_map_model_error.csv");
  std::filesystem::remove_all(dir);
}

// Bundles of unequal MUs (docs/model.md section 16): three variants on the quick grid. The
// equal MUs have the same total blocked-force fit, area and volume as one small + two large
// MUs, so the SEMU baseline (X23) is the same for all three (to the rounding of the equal MU's
// coefficients in the study file), while recruitment differs: small first is the most efficient.
TEST_F(ReproduceQuick, UnequalUnitsVariantsShareTheSemuAndSmallFirstWins) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  std::map<std::string, std::vector<std::vector<std::string>>> rows;
  for (const char* v : {"small_first", "large_first", "equal"}) {
    rows[v] = testing::ReadCsv(*out_ + "/unequal_units/" + v + "/results.csv");
    ASSERT_EQ(rows[v].size(), 37u) << v;  // 4 x 3 x 3 schemes + header
  }
  const auto& header = rows["equal"][0];
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t scheme = column("scheme"), eta = column("efficiency");
  ASSERT_LT(eta, header.size());
  int semu = 0, small_first_best = 0, batch = 0;
  for (size_t i = 1; i < rows["equal"].size(); ++i) {
    const double e = std::stod(rows["equal"][i][eta]);
    const double s = std::stod(rows["small_first"][i][eta]);
    const double l = std::stod(rows["large_first"][i][eta]);
    if (rows["equal"][i][scheme] == "semu") {
      EXPECT_NEAR(s, e, 1e-6 * e);
      EXPECT_NEAR(l, e, 1e-6 * e);
      ++semu;
    } else if (rows["equal"][i][scheme] == "batch") {
      small_first_best += s > e && s > l;
      ++batch;
    }
  }
  EXPECT_EQ(semu, 12);
  EXPECT_GE(small_first_best, batch / 2);
}

// Figure 11 goes through the sweep engine: the quick grid (4 durations x 3 ranges x 3 schemes),
// one row per point, and a recruiting bundle is more efficient than the SEMU at every lift; the
// resistive part's variants on the same grid (CheckResistiveFig11).
TEST_F(ReproduceQuick, Fig11IsTheSweepOfTheStudyOnACoarseGrid) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto j = nlohmann::json::parse(ReadWholeFile(*out_ + "/fig11/results.json"));
  EXPECT_EQ(j["space"]["points"], 36);
  EXPECT_EQ(j["space"]["shape"], nlohmann::json({4, 3, 3}));
  EXPECT_EQ(j["space"]["fields"], nlohmann::json({"trajectory.duration_s", "trajectory.range_deg", "scheme"}));
  ASSERT_EQ(j["rows"].size(), 36u);
  const std::string csv = ReadWholeFile(*out_ + "/fig11/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 37);
  std::map<std::pair<double, double>, std::map<std::string, double>> eta;
  for (const auto& row : j["rows"]) {
    eta[{row["trajectory.duration_s"].get<double>(), row["trajectory.range_deg"].get<double>()}]
       [row["scheme"].get<std::string>()] = row["efficiency"].get<double>();
  }
  ASSERT_EQ(eta.size(), 12u);
  for (const auto& [lift, by_scheme] : eta) {
    EXPECT_GT(by_scheme.at("batch"), by_scheme.at("semu")) << lift.first << " s, " << lift.second << " deg";
    EXPECT_GT(by_scheme.at("orderly"), by_scheme.at("semu")) << lift.first << " s, " << lift.second << " deg";
  }
  CheckResistiveFig11(*out_);
}

// The c_SF curve runs tune-csf on the quick s_eps list; c_SF = 1 suffices for the exact model
// (s_eps = 1) and an under-estimated free strain needs more (docs/model.md section 7).
TEST_F(ReproduceQuick, CsfDesignCurveNeedsMoreSafetyForLargerFreeStrainErrors) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto j = nlohmann::json::parse(ReadWholeFile(*out_ + "/csf_design/csf_curve.json"));
  const auto& curve = j["curve"];
  ASSERT_EQ(curve.size(), 3u);
  EXPECT_EQ(curve[0]["s_eps"], 0.8);
  EXPECT_EQ(curve[2]["s_eps"], 1.0);
  for (const auto& p : curve) ASSERT_TRUE(p["chatter_free_in_range"].get<bool>()) << p.dump();
  EXPECT_EQ(curve[2]["required_c_SF"], 1.0);
  EXPECT_GT(curve[1]["required_c_SF"].get<double>(), 1.0);
  EXPECT_GT(curve[0]["required_c_SF"].get<double>(), curve[1]["required_c_SF"].get<double>());
}

TEST_F(ReproduceQuick, ReportPyWritesTheReport) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string command =
      std::string("/usr/bin/python3 '") + FAMVR_SOURCE_DIR + "/reports/report.py' '" + *out_ + "' >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string report = ReadWholeFile(*out_ + "/REPORT.md");
  EXPECT_NE(report.find("Anchors of docs/model.md"), std::string::npos);
  EXPECT_NE(report.find("Table 2"), std::string::npos);
  EXPECT_NE(report.find("371.00"), std::string::npos);
  EXPECT_NE(report.find("Efficiency gain of recruitment over SEMU"), std::string::npos);
  EXPECT_NE(report.find("c_SF design curve"), std::string::npos);
  EXPECT_NE(report.find("Resistive forces of compressed MUs"), std::string::npos);
  EXPECT_NE(report.find("Table 2 with the resistance modelled and ignored"), std::string::npos);
  std::filesystem::remove(*out_ + "/REPORT.md");
}

TEST(CliReproduce, NeedsOut) {
  const auto r = RunFamvr("reproduce --quick");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

// A studies folder without the study files (FAMVR_STUDIES_DIR set to an empty folder): exit 2
// naming the missing file, before any output is written (was an "internal" filesystem error).
TEST(CliReproduce, MissingStudyFileIsNamed) {
  const std::string studies = testing::UniqueTempPath("famvr_no_studies_", "dir");
  const std::string out = testing::UniqueTempPath("famvr_reproduce_", "out");
  std::filesystem::create_directories(studies);
  ASSERT_EQ(setenv("FAMVR_STUDIES_DIR", studies.c_str(), 1), 0);
  const auto r = RunFamvr("reproduce --quick --out '" + out + "'");
  unsetenv("FAMVR_STUDIES_DIR");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string missing = (std::filesystem::path(studies) / "fig10.json").lexically_normal().string();
  EXPECT_NE(r.err.find("famvr: error: " + missing + ": cannot open: no such file"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(studies);
}

}  // namespace
}  // namespace famvr
