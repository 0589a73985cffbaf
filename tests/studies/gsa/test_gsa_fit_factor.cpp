// The lab fit itself as one uncertain input of a gsa study (issue 14; docs/model.md section 14,
// X11-X14): "actuator": {"dist": "fit"} is one group factor of d unit columns (the fit's free
// coefficients), Saltelli's AB_i swaps the whole group, its S1 and ST are reported once, the
// plant is the draw while the controller keeps the study's actuator, a fit with a tiny covariance
// has no influence and a fit that is the only input that matters has ST near 1.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "base/input_error.h"
#include "studies/gsa/gsa_run.h"
#include "studies/io/study_file.h"
#include "studies/sampling/distribution.h"
#include "studies/sampling/fit_distribution.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadCsv;
using testing::UniqueTempPath;

/// famvr fit's output for the Latex fits (data/latex_fam.json) with covariance `scale` times that
/// of a typical polynomial fit: standard deviations 1 % of c1 and 5 % of c2 of F_fit (correlation
/// -0.9), 0.3, 1 and 1.5 % of d1..d3 of eps_fit (correlations -0.8, 0.6, -0.9); c_0 fixed at 0.
/// (The same deviations as tests/studies/uncertainty/test_fit_distribution.cpp.)
json LatexFit(double scale) {
  const double f[2] = {0.01 * 6.877e-4, 0.05 * 1.156e-10};
  const double s[3] = {0.003 * 1.0617e-6, 0.01 * 1.4624e-12, 0.015 * 6.71e-19};
  const double rho[3][3] = {{1.0, -0.8, 0.6}, {-0.8, 1.0, -0.9}, {0.6, -0.9, 1.0}};
  json force = json::array(), strain = json::array();
  for (int i = 0; i < 3; ++i) {
    json row = json::array();
    for (int k = 0; k < 3; ++k) {
      row.push_back(i == 0 || k == 0 ? 0.0 : scale * scale * f[i - 1] * f[k - 1] * (i == k ? 1.0 : -0.9));
    }
    force.push_back(row);
  }
  for (int i = 0; i < 4; ++i) {
    json row = json::array();
    for (int k = 0; k < 4; ++k) {
      row.push_back(i == 0 || k == 0 ? 0.0 : scale * scale * rho[i - 1][k - 1] * s[i - 1] * s[k - 1]);
    }
    strain.push_back(row);
  }
  return {
      {"blocked_force", {{"model", "polynomial"}, {"coefficients", {0, 6.877e-4, -1.156e-10}}, {"covariance", force}}},
      {"free_strain",
       {{"model", "polynomial"}, {"coefficients", {0, 1.0617e-6, -1.4624e-12, 6.71e-19}}, {"covariance", strain}}}};
}

/// A short lift of the Latex actuator on [0, 500 kPa] (its eps_fit is nearly flat at 700 kPa, so
/// a wider range would reject about half of any perturbation) at P_sys = 450 kPa.
json FitStudy(const json& factors, size_t n) {
  const std::string data = std::string(FAMVR_SOURCE_DIR) + "/data/";
  const json study = {{"actuator", {{"file", data + "latex_fam.json"}, {"pressure_range_Pa", {0, 500000}}}},
                      {"arm", {{"file", data + "arm.json"}, {"P_sys_Pa", 450000}}},
                      {"scheme", "batch"},
                      {"controller", {{"scenario", "corrected"}, {"c_SF", 1.05}}},
                      {"trajectory",
                       {{"theta_start_deg", 0},
                        {"theta_end_deg", 25},
                        {"duration_s", 0.5},
                        {"hold_before_s", 0.1},
                        {"hold_after_s", 0.2}}},
                      {"gsa",
                       {{"method", "sobol"},
                        {"N", n},
                        {"seed", 1},
                        {"bootstrap", 100},
                        {"outputs", {"IAE_rad_s", "efficiency"}},
                        {"factors", factors}}}};
  return ResolveStudyReferences(study, std::string(FAMVR_SOURCE_DIR) + "/studies/fit_test.json");
}

struct TempDir {
  std::string path = UniqueTempPath("gsa_fit_", "out");
  TempDir() { std::filesystem::remove_all(path); }
  ~TempDir() { std::filesystem::remove_all(path); }
};

GsaRunOptions Options(const std::string& dir) {
  GsaRunOptions o;
  o.out_dir = dir;
  o.threads = 2;
  o.progress = false;
  return o;
}

/// The indices.json entry of (output, factor).
json Entry(const json& indices, const std::string& output, const std::string& factor) {
  for (const json& e : indices["indices"]) {
    if (e["output"] == output && e["factor"] == factor) return e;
  }
  ADD_FAILURE() << "no entry " << output << " / " << factor;
  return json::object();
}

TEST(GsaFitFactor, IsOneGroupSwappedAsAWholeInSaltellisDesign) {
  // 30x the deviations: the cubic eps_fit often turns down within 500 kPa, so redraws happen.
  const GsaStudy study = ParseGsaStudy(FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(30.0)}}},
                                                 {"controller.s_eps", {{"dist", "uniform"}, {"a", 0.85}, {"b", 1.15}}}},
                                                64),
                                       "fit_test.json");
  const FactorSet& f = study.gsa.factors;
  ASSERT_EQ(f.size(), 2u);
  const Factor& fit = f.factors[0];  // "actuator" sorts first
  ASSERT_EQ(fit.field, "actuator");
  ASSERT_TRUE(fit.distribution.fit);
  const int d = fit.distribution.dimension;
  EXPECT_EQ(d, 5);  // c1, c2 of F_fit; d1, d2, d3 of eps_fit (c_0 fixed)
  EXPECT_EQ(f.unit_dimension, d + 1);
  std::vector<std::string> columns = {"actuator.z1", "actuator.z2", "actuator.z3",
                                      "actuator.z4", "actuator.z5", "controller.s_eps"};
  EXPECT_EQ(f.columns(), columns);

  const UnitDesign unit = GsaUnitDesign(study);
  const std::vector<std::vector<json>> values = GsaDesignValues(study, unit);
  ASSERT_EQ(unit.rows, 64u * 4);
  long rejected = 0;
  for (size_t j = 0; j < 64; ++j) {
    const double* a = unit.row(4 * j);
    const double* ab_fit = unit.row(4 * j + 1);
    const double* ab_eps = unit.row(4 * j + 2);
    const double* b = unit.row(4 * j + 3);
    for (int c = 0; c < d; ++c) {  // AB_fit takes the whole group from B, AB_s_eps keeps A's
      EXPECT_EQ(ab_fit[c], b[c]);
      EXPECT_EQ(ab_eps[c], a[c]);
    }
    EXPECT_EQ(ab_fit[d], a[d]);
    EXPECT_EQ(ab_eps[d], b[d]);
    // The values: AB_fit's draw is B's draw (also when it was redrawn), AB_s_eps's is A's.
    for (int c = 0; c < d; ++c) {
      EXPECT_EQ(values[4 * j + 1][c], values[4 * j + 3][c]);
      EXPECT_EQ(values[4 * j + 2][c], values[4 * j][c]);
    }
    for (size_t row : {4 * j, 4 * j + 3}) {
      const FitDistribution::UnitDraw draw =
          fit.distribution.fit->FromUnit(std::span<const double>(unit.row(row), static_cast<size_t>(d)));
      rejected += draw.rejected;
      std::vector<double> z;
      for (int c = 0; c < d; ++c) z.push_back(values[row][c].get<double>());
      EXPECT_EQ(z, draw.z);
      EXPECT_TRUE(fit.distribution.fit->FromStandardNormals(z).has_value());  // every value is accepted
      if (draw.rejected == 0) {                                               // not redrawn: z = Phi^-1(u)
        for (int c = 0; c < d; ++c) EXPECT_EQ(z[c], StandardNormalQuantile(unit.row(row)[c]));
      }
    }
  }
  EXPECT_GT(rejected, 0);  // the redraw path was exercised
}

TEST(GsaFitFactor, AListedBundleIsRefusedNotIgnored) {
  // Issue 28: with a listed bundle every MU has its own actuator file, so the fit's draws of the
  // study's actuator would change nothing; the study is refused naming the factor and the bundle.
  const std::string data = std::string(FAMVR_SOURCE_DIR) + "/data/";
  for (const char* key : {"bundle", "bundle_plus"}) {
    json study = FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(1.0)}}}}, 8);
    study[key] = {{"units", {{{"actuator", data + "latex_fam.json"}, {"count", 2}}}}};
    try {
      ParseGsaStudy(study, "fit_test.json");
      ADD_FAILURE() << key << ": a listed bundle with a fit factor was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("gsa.factors.actuator"), std::string::npos) << message;
      EXPECT_NE(message.find(std::string("\"") + key + "\" lists its MUs"), std::string::npos) << message;
    }
  }
  // A bundle object without "units" (e.g. only its mounting) is not a listed bundle.
  json plain = FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(1.0)}}}}, 8);
  EXPECT_NO_THROW(ParseGsaStudy(plain, "fit_test.json"));
}

TEST(GsaFitFactor, TinyCovarianceHasNoInfluence) {
  TempDir out;
  const GsaStudy study = ParseGsaStudy(FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(1e-6)}}},
                                                 {"controller.s_eps", {{"dist", "uniform"}, {"a", 0.85}, {"b", 1.15}}}},
                                                32),
                                       "fit_test.json");
  const GsaRunSummary s = RunGsa(study, Options(out.path));
  ASSERT_TRUE(s.analyzed);
  const json j = GsaIndicesJson(study, s.analysis.estimates, "test");
  ASSERT_EQ(j["indices"].size(), 4u);  // 2 outputs x 2 factors: the group once
  for (const char* output : {"IAE_rad_s", "efficiency"}) {
    const json fit = Entry(j, output, "actuator");
    const json eps = Entry(j, output, "controller.s_eps");
    // Coefficients within 1e-6 of their deviations: effects ~1e-8 of the output, variance ~1e-16.
    EXPECT_LT(std::abs(fit["S1"].get<double>()), 1e-4) << output;
    EXPECT_LT(std::abs(fit["ST"].get<double>()), 1e-4) << output;
    EXPECT_GT(eps["ST"].get<double>(), 0.5) << output;  // the variance is s_eps's
  }
  ASSERT_EQ(j["fit_draws"].size(), 1u);
  EXPECT_EQ(j["fit_draws"][0]["draws"], 64);
  EXPECT_EQ(j["fit_draws"][0]["rejected"], 0);
  // results.csv: the group's columns, then s_eps.
  const auto rows = ReadCsv(out.path + "/results.csv");
  ASSERT_EQ(rows.size(), 1u + 32 * 4);
  EXPECT_EQ(rows[0][0], "actuator.z1");
  EXPECT_EQ(rows[0][5], "controller.s_eps");
}

TEST(GsaFitFactor, TheOnlyFactorThatMattersHasTotalIndexNearOne) {
  TempDir out;
  const GsaStudy study =
      ParseGsaStudy(FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(3.0)}}},
                              {"controller.s_F", {{"dist", "uniform"}, {"a", 1.0}, {"b", 1.0 + 1e-9}}}},
                             128),
                    "fit_test.json");
  const GsaRunSummary s = RunGsa(study, Options(out.path));
  ASSERT_TRUE(s.analyzed);
  const json j = GsaIndicesJson(study, s.analysis.estimates, "test");
  for (const char* output : {"IAE_rad_s", "efficiency"}) {
    const json fit = Entry(j, output, "actuator");
    const json other = Entry(j, output, "controller.s_F");
    // The fit carries all the variance: ST = S1 = 1 up to the estimators' sampling error at N = 128.
    EXPECT_NEAR(fit["ST"].get<double>(), 1.0, 0.15) << output;
    // S1 (X13) on centred outputs (section 15): also for efficiency, whose mean^2 / variance is
    // about 10^3 (the uncentred estimator was off by ~0.3 there).
    EXPECT_NEAR(fit["S1"].get<double>(), 1.0, 0.15) << output;
    EXPECT_LT(std::abs(other["ST"].get<double>()), 1e-3) << output;
  }
  const json& draws = j["fit_draws"][0];
  EXPECT_EQ(draws["draws"], 256);
  EXPECT_GE(draws["rejection_rate"].get<double>(), 0.0);
  EXPECT_LT(draws["rejection_rate"].get<double>(), 0.5);
}

TEST(GsaFitFactor, ThePlantIsTheDrawAndTheControllerKeepsTheStudysActuator) {
  // A fit factor only on "actuator", and not for a plain sweep distribution.
  json study = FitStudy({{"arm.M_ext_kg", {{"dist", "fit"}, {"fit", LatexFit(1.0)}}}}, 16);
  try {
    ParseGsaStudy(study, "fit_test.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"gsa.factors.arm.M_ext_kg\": a \"fit\" distribution draws the plant"),
              std::string::npos)
        << e.what();
  }
  try {
    ParseDistribution({{"dist", "fit"}, {"fit", LatexFit(1.0)}}, "s.json", "space.x");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"space.x.dist\""), std::string::npos) << e.what();
  }
  // A design row: the plant is mu + D L z, the controller's model the study's actuator.
  const GsaStudy g = ParseGsaStudy(FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(3.0)}}}}, 16), "f.json");
  const UnitDesign unit = GsaUnitDesign(g);
  const std::vector<std::vector<json>> values = GsaDesignValues(g, unit);
  const Actuator nominal = ParseSimulationConfig(g.runs[0].spec, "nominal").truth;
  for (size_t row : {0, 2}) {  // A_0 and B_0: two different draws
    const SimulationConfig config = GsaDesignRowConfig(g.runs[0], g.gsa.factors, values[row].data(), "row");
    ASSERT_TRUE(config.controller_nominal.has_value());
    EXPECT_EQ(config.controller_nominal->FreeStrain(300e3), nominal.FreeStrain(300e3));
    EXPECT_EQ(config.controller_nominal->BlockedForce(300e3), nominal.BlockedForce(300e3));
    std::vector<double> z;
    for (const json& v : values[row]) z.push_back(v.get<double>());
    const Actuator draw = *g.gsa.factors.factors[0].distribution.fit->FromStandardNormals(z);
    EXPECT_EQ(config.truth.FreeStrain(300e3), draw.FreeStrain(300e3));
    EXPECT_NE(config.truth.FreeStrain(300e3), nominal.FreeStrain(300e3));
  }
  // "controller_actuator" names another model for the controller; the plant is still the draw.
  json other = FitStudy({{"actuator", {{"dist", "fit"}, {"fit", LatexFit(3.0)}}}}, 16);
  other["controller_actuator"] = other["actuator"];
  other["controller_actuator"]["free_strain"]["coefficients"] = {0, 1.1e-6, -1.4624e-12, 6.71e-19};
  const GsaStudy h = ParseGsaStudy(other, "f.json");
  const SimulationConfig config = GsaDesignRowConfig(h.runs[0], h.gsa.factors, values[0].data(), "row");
  EXPECT_NEAR(config.controller_nominal->FreeStrain(1e5), 1.1e-6 * 1e5 - 1.4624e-12 * 1e10 + 6.71e-19 * 1e15, 1e-15);
}

}  // namespace
}  // namespace famvr
