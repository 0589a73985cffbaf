// The gsa study and its run on the sweep engine (issue 14): every bad input
// names its field; the Ishigami run through RunGsa agrees with the closed form,
// is byte-identical for 1 and 2 threads, and --analyze of the same table (or of
// a table computed outside famvr) gives the same indices.

#include "studies/gsa/gsa_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "base/input_error.h"
#include "studies/gsa/test_functions.h"
#include "studies/io/study_file.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadCsv;
using testing::ReadWholeFile;
using testing::UniqueTempPath;

/// A short simulation gsa study (resolved from the project's defaults).
json LiftStudy(const json& gsa) {
  json study = {{"scheme", "batch"},
                {"controller", {{"scenario", "corrected"}, {"c_SF", 1.0}}},
                {"trajectory",
                 {{"theta_start_deg", 0},
                  {"theta_end_deg", 30},
                  {"duration_s", 0.5},
                  {"hold_before_s", 0.1},
                  {"hold_after_s", 0.2}}},
                {"gsa", gsa}};
  return ResolveStudyReferences(study, std::string(FAMVR_SOURCE_DIR) + "/studies/test.json");
}

json SobolGsa(const json& factors) {
  return {{"method", "sobol"}, {"N", 16}, {"seed", 1}, {"outputs", {"IAE_rad_s", "chatter"}}, {"factors", factors}};
}

std::string ErrorOf(const json& study) {
  try {
    ParseGsaStudy(study, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const json kSEps = {{"dist", "uniform"}, {"a", 0.85}, {"b", 1.15}};

TEST(GsaEstimates, ChatterCountsTheRowsOfAOnlyMorrisReportsNoneAConstantOutputNoIndex) {
  // X17 (revised): in a Saltelli design only the N rows of A are draws. Hand table, N = 8, d = 1
  // (blocks A, AB_1, B): A rows j = 0 and 3 chatter, and every AB_1 and B row does: 2 of 8 draws.
  const GsaStudy sobol = ParseGsaStudy(LiftStudy({{"method", "sobol"},
                                                  {"N", 8},
                                                  {"seed", 1},
                                                  {"outputs", {"IAE_rad_s", "chatter"}},
                                                  {"factors", {{"controller.s_eps", kSEps}}}}),
                                       "s.json");
  const auto values = GsaDesignValues(sobol, GsaUnitDesign(sobol));
  ASSERT_EQ(values.size(), 24u);
  DesignTable t;
  t.fields = {"controller.s_eps", "IAE_rad_s", "chatter"};
  for (size_t r = 0; r < values.size(); ++r) {
    const size_t j = r / 3, in_block = r % 3;
    t.rows.push_back({values[r][0], json(0.5), json(in_block != 0 || j == 0 || j == 3)});
  }
  GsaEstimates e = EstimateGsa(sobol, t, "t.csv", 1);
  ASSERT_EQ(e.chatter.size(), 1u);
  EXPECT_EQ(e.chatter[0].wilson.successes, 2);
  EXPECT_EQ(e.chatter[0].wilson.trials, 8);
  EXPECT_DOUBLE_EQ(e.chatter[0].wilson.p, 0.25);
  // IAE is constant (0.5 in every row): no index, a warning, no "largest ST" for it.
  ASSERT_EQ(e.outputs.size(), 2u);
  EXPECT_TRUE(e.outputs[0].constant);
  EXPECT_TRUE(e.outputs[0].convergence.empty());
  ASSERT_FALSE(e.warnings.empty());
  EXPECT_NE(e.warnings[0].find("IAE_rad_s: constant output, no index"), std::string::npos) << e.warnings[0];
  EXPECT_EQ(GsaSummaryText(e).find("IAE_rad_s: largest"), std::string::npos) << GsaSummaryText(e);
  EXPECT_EQ(GsaIndexTables(e).indices.rows.size(), 1u);  // chatter x s_eps only
  // Morris trajectories are no sample of the inputs: no chatter probability at all.
  const GsaStudy morris = ParseGsaStudy(LiftStudy({{"method", "morris"},
                                                   {"trajectories", 4},
                                                   {"levels", 4},
                                                   {"seed", 1},
                                                   {"outputs", {"IAE_rad_s", "chatter"}},
                                                   {"factors", {{"controller.s_eps", kSEps}}}}),
                                        "m.json");
  const auto mvalues = GsaDesignValues(morris, GsaUnitDesign(morris));
  DesignTable m;
  m.fields = t.fields;
  for (size_t r = 0; r < mvalues.size(); ++r) m.rows.push_back({mvalues[r][0], json(0.1 * r), json(r % 2 == 0)});
  e = EstimateGsa(morris, m, "m.csv", 1);
  EXPECT_TRUE(e.chatter.empty());
  EXPECT_FALSE(GsaIndicesJson(morris, e, "test").contains("chatter_probability"));
}

TEST(GsaStudy, BadInputNamesTheField) {
  EXPECT_NE(ErrorOf(LiftStudy(SobolGsa({{"controller.s_eps", {{"dist", "beta"}}}})))
                .find("\"gsa.factors.controller.s_eps.dist\": unknown distribution"),
            std::string::npos);
  EXPECT_NE(ErrorOf(LiftStudy(SobolGsa({{"controller.s_eps", {{"dist", "uniform"}, {"a", 1.2}, {"b", 1.0}}}})))
                .find("\"gsa.factors.controller.s_eps.b\": must be > a"),
            std::string::npos);
  EXPECT_NE(ErrorOf(LiftStudy(SobolGsa({{"arm.M_ext_kg", {{"dist", "normal"}, {"mu", 0.2}, {"sigma", 0}}}})))
                .find("\"gsa.factors.arm.M_ext_kg.sigma\": must be > 0"),
            std::string::npos);
  const std::string path = ErrorOf(LiftStudy(SobolGsa({{"controller.K_P", kSEps}})));
  EXPECT_NE(path.find("\"gsa.factors.controller.K_P\": setting"), std::string::npos) << path;
  EXPECT_NE(path.find("K_P"), std::string::npos) << path;
  EXPECT_NE(
      ErrorOf(LiftStudy(SobolGsa({{"controller.s_eps", {{"dist", "fit"}}}}))).find("gsa.factors.controller.s_eps"),
      std::string::npos);
  // N unsuitable for a Sobol' design: refused, with the nearest powers of 2.
  json gsa = SobolGsa({{"controller.s_eps", kSEps}});
  gsa["N"] = 1000;
  const std::string n = ErrorOf(LiftStudy(gsa));
  EXPECT_NE(n.find("\"gsa.N\": a Sobol' design needs N a power of 2"), std::string::npos) << n;
  EXPECT_NE(n.find("use 512 or 1024"), std::string::npos) << n;
  gsa["design"] = "random";  // a random design takes any N >= 8
  EXPECT_EQ(ErrorOf(LiftStudy(gsa)), "");
  gsa["N"] = 4;
  EXPECT_NE(ErrorOf(LiftStudy(gsa)).find("\"gsa.N\": expected an integer >= 8"), std::string::npos);
  json morris = {{"method", "morris"},
                 {"trajectories", 4},
                 {"levels", 5},
                 {"seed", 1},
                 {"factors", {{"controller.s_eps", kSEps}}}};
  EXPECT_NE(ErrorOf(LiftStudy(morris)).find("\"gsa.levels\": must be even"), std::string::npos);
  morris["levels"] = 4;
  morris["factors"] = {{"controller.s_eps", {{"dist", "normal"}, {"mu", 1}, {"sigma", 0.05}}}};
  EXPECT_NE(ErrorOf(LiftStudy(morris)).find("needs a bounded distribution"), std::string::npos);
  morris["factors"] = {{"controller.s_eps", kSEps}};
  morris["second_order"] = true;  // S_ij need Saltelli's BA_i blocks
  EXPECT_NE(ErrorOf(LiftStudy(morris)).find("\"gsa.second_order\": only for \"method\": \"sobol\""), std::string::npos)
      << ErrorOf(LiftStudy(morris));
  json second = SobolGsa({{"controller.s_eps", kSEps}});
  second["second_order"] = "yes";
  EXPECT_NE(ErrorOf(LiftStudy(second)).find("\"gsa.second_order\""), std::string::npos) << ErrorOf(LiftStudy(second));
  json out = SobolGsa({{"controller.s_eps", kSEps}});
  out["outputs"] = {"IAE"};
  EXPECT_NE(ErrorOf(LiftStudy(out)).find("\"gsa.outputs[0]\": unknown output \"IAE\""), std::string::npos);
  EXPECT_NE(ErrorOf({{"gsa", {{"N", 16}, {"seed", 1}, {"model", "ishigami"}, {"factors", json::object()}}}})
                .find("\"gsa.factors\""),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"gsa", {{"N", 16}, {"seed", -1}, {"model", "ishigami"}}}}).find("\"gsa.seed\""),
            std::string::npos);
}

std::string FreshDir(const std::string& name) {
  const std::string dir = UniqueTempPath("gsa_run_", name);
  std::filesystem::remove_all(dir);
  return dir;
}

struct TempDirs {
  std::vector<std::string> dirs;
  ~TempDirs() {
    for (const auto& d : dirs) std::filesystem::remove_all(d);
  }
  std::string Make(const std::string& name) {
    dirs.push_back(FreshDir(name));
    return dirs.back();
  }
};

GsaRunOptions Options(const std::string& dir, int threads) {
  GsaRunOptions o;
  o.out_dir = dir;
  o.threads = threads;
  o.progress = false;
  return o;
}

TEST(GsaRun, IshigamiRunAgreesAndIsThreadIndependent) {
  TempDirs temp;
  const GsaStudy study = ParseGsaStudy({{"gsa", {{"N", 2048}, {"seed", 2}, {"model", "ishigami"}}}}, "ishigami.json");
  const std::string one = temp.Make("ish1"), two = temp.Make("ish2");
  const GsaRunSummary a = RunGsa(study, Options(one, 1));
  const GsaRunSummary b = RunGsa(study, Options(two, 2));
  ASSERT_TRUE(a.analyzed);
  EXPECT_EQ(a.design_rows, 2048u * 5);
  for (const char* f :
       {"design.csv", "results.csv", "results.json", "indices.csv", "convergence.csv", "indices.json", "study.json"}) {
    EXPECT_EQ(ReadWholeFile(one + "/" + f), ReadWholeFile(two + "/" + f)) << f;
  }
  // indices.csv: output, factor, S1, S1_low, S1_high, S1_conf, ST, ...; near the closed form.
  const auto rows = ReadCsv(one + "/indices.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"output", "factor", "S1", "S1_low", "S1_high", "S1_conf", "ST", "ST_low",
                                               "ST_high", "ST_conf"}));
  const ClosedFormIndices truth = IshigamiIndices();
  for (int i = 0; i < 3; ++i) {
    // std::string("x"), not "x" + string&&: GCC 12 at -O3 reports a false -Warray-bounds there.
    EXPECT_EQ(rows[i + 1][1], std::string("x") + std::to_string(i + 1));
    EXPECT_NEAR(std::stod(rows[i + 1][2]), truth.S1[i], 0.05);
    EXPECT_NEAR(std::stod(rows[i + 1][6]), truth.ST[i], 0.05);
  }
  // Convergence: N/8, N/4, N/2, N for each factor; the last equals indices.csv.
  const auto conv = ReadCsv(one + "/convergence.csv");
  ASSERT_EQ(conv.size(), 1u + 4 * 3);
  EXPECT_EQ(conv[1][2], "256");
  EXPECT_EQ(conv[12][2], "2048");
  EXPECT_EQ(conv[12][3], rows[3][2]);
  // --analyze of the same table gives the same indices.
  const std::string again = temp.Make("ish_again");
  std::filesystem::create_directories(again);
  AnalyzeGsaDirectory(study, one, again, 2, "test");
  EXPECT_EQ(ReadWholeFile(again + "/indices.csv"), ReadWholeFile(one + "/indices.csv"));
  const json j = json::parse(ReadWholeFile(one + "/indices.json"));
  EXPECT_EQ(j["method"], "sobol");
  EXPECT_EQ(j["N"], 2048);
  EXPECT_EQ(j["seed"], 2);
  EXPECT_EQ(j["indices"].size(), 3u);
  EXPECT_EQ(j["study"]["gsa"]["model"], "ishigami");
}

TEST(GsaRun, SecondOrderIshigamiWritesIndices2AndAnalyzesAgain) {
  TempDirs temp;
  const GsaStudy study = ParseGsaStudy(
      {{"gsa", {{"N", 8192}, {"seed", 3}, {"model", "ishigami"}, {"second_order", true}}}}, "ishigami2.json");
  EXPECT_EQ(study.design_rows(), 8192u * 8);
  const std::string one = temp.Make("ish2_1"), two = temp.Make("ish2_2");
  const GsaRunSummary a = RunGsa(study, Options(one, 1));
  RunGsa(study, Options(two, 2));
  ASSERT_TRUE(a.analyzed);
  for (const char* f : {"design.csv", "results.csv", "indices.csv", "indices2.csv", "indices.json"}) {
    EXPECT_EQ(ReadWholeFile(one + "/" + f), ReadWholeFile(two + "/" + f)) << f;
  }
  // indices2.csv: output, factor_i, factor_j, S2, S2_low, S2_high, S2_conf for (x1,x2), (x1,x3), (x2,x3).
  const auto rows = ReadCsv(one + "/indices2.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"output", "factor_i", "factor_j", "S2", "S2_low", "S2_high", "S2_conf"}));
  const double pi = std::numbers::pi, p8 = std::pow(pi, 8);
  const double s13 = 0.01 * p8 * (1.0 / 18 - 1.0 / 50) / (49.0 / 8 + 0.1 * std::pow(pi, 4) / 5 + 0.01 * p8 / 18 + 0.5);
  const double truth[3] = {0.0, s13, 0.0};
  for (int q = 0; q < 3; ++q) {
    EXPECT_NEAR(std::stod(rows[q + 1][3]), truth[q], 0.03) << rows[q + 1][1] << "," << rows[q + 1][2];
    EXPECT_LE(std::stod(rows[q + 1][4]), truth[q]);
    EXPECT_GE(std::stod(rows[q + 1][5]), truth[q]);
  }
  EXPECT_EQ(rows[2][1], "x1");
  EXPECT_EQ(rows[2][2], "x3");
  // The first-order indices keep their meaning on the larger design.
  const auto first = ReadCsv(one + "/indices.csv");
  const ClosedFormIndices c = IshigamiIndices();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::stod(first[i + 1][6]), c.ST[i], 0.03);
  const json j = json::parse(ReadWholeFile(one + "/indices.json"));
  EXPECT_EQ(j["second_order"], true);
  ASSERT_EQ(j["indices2"].size(), 3u);
  EXPECT_EQ(j["indices2"][1]["factor_j"], "x3");
  EXPECT_EQ(j["indices2"][1]["S2"].get<double>(), std::stod(rows[2][3]));
  // --analyze DIR gives the same files.
  const std::string again = temp.Make("ish2_again");
  std::filesystem::create_directories(again);
  AnalyzeGsaDirectory(study, one, again, 2, "test");
  EXPECT_EQ(ReadWholeFile(again + "/indices2.csv"), ReadWholeFile(one + "/indices2.csv"));
  EXPECT_EQ(ReadWholeFile(again + "/indices.csv"), ReadWholeFile(one + "/indices.csv"));
  // A first-order table is refused by the second-order study, naming the block size.
  const GsaStudy plain = ParseGsaStudy({{"gsa", {{"N", 8}, {"seed", 3}, {"model", "ishigami"}}}}, "plain.json");
  const std::string small = temp.Make("ish2_plain");
  RunGsa(plain, Options(small, 1));
  try {
    AnalyzeGsaDirectory(study, small, small, 1, "test");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("40 rows is not N (2d + 2) (second_order)"), std::string::npos) << e.what();
  }
}

TEST(GsaRun, AnalyzesATableComputedOutsideFamvr) {
  // The design from --design-only, y computed here, written as another tool would (x1,x2,x3,y).
  TempDirs temp;
  const GsaStudy study = ParseGsaStudy({{"gsa", {{"N", 4096}, {"seed", 5}, {"model", "ishigami"}}}}, "ishigami.json");
  const std::string dir = temp.Make("external");
  GsaRunOptions o = Options(dir, 1);
  o.design_only = true;
  RunGsa(study, o);
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.csv"));
  const auto design = ReadCsv(dir + "/design.csv");
  ASSERT_EQ(design.size(), 1u + 4096 * 5);
  std::ostringstream table;
  table << "x1,x2,x3,y\n";
  for (size_t r = 1; r < design.size(); ++r) {
    const double x1 = std::stod(design[r][0]), x2 = std::stod(design[r][1]), x3 = std::stod(design[r][2]);
    table << design[r][0] << "," << design[r][1] << "," << design[r][2] << ","
          << std::sin(x1) + 7 * std::pow(std::sin(x2), 2) + 0.1 * std::pow(x3, 4) * std::sin(x1) << "\n";
  }
  std::ofstream(dir + "/results.csv") << table.str();
  const GsaAnalysis analysis = AnalyzeGsaDirectory(study, dir, dir, 1, "test");
  const ClosedFormIndices truth = IshigamiIndices();
  ASSERT_EQ(analysis.estimates.outputs.size(), 1u);  // y
  const GsaSizeEstimates& full = analysis.estimates.outputs[0].convergence.back();
  ASSERT_EQ(full.size, analysis.estimates.design_size);
  ASSERT_EQ(full.sobol.size(), 3u);
  ASSERT_EQ(analysis.tables.indices.rows.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(full.sobol[i].S1, truth.S1[i], 0.03);
    EXPECT_NEAR(full.sobol[i].ST, truth.ST[i], 0.03);
  }
  // A table that does not fit the design is refused, naming it.
  std::ofstream(dir + "/results.csv") << "x1,x2,x3,y\n1,2,3,4\n";
  try {
    AnalyzeGsaDirectory(study, dir, dir, 1, "test");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("results.csv: 1 rows is not N (d + 2)"), std::string::npos) << e.what();
  }
}

TEST(GsaRun, AnalyzeReadsAQuotedTable) {
  // results.csv saved again by a spreadsheet or pandas: a BOM, CRLF, every cell quoted, a comment.
  // --analyze (ReadDesignCsv) reads the same table from it and gives the same indices.
  TempDirs temp;
  const GsaStudy study = ParseGsaStudy({{"gsa", {{"N", 256}, {"seed", 3}, {"model", "ishigami"}}}}, "ishigami.json");
  const std::string dir = temp.Make("plain"), quoted = temp.Make("quoted");
  ASSERT_TRUE(RunGsa(study, Options(dir, 1)).analyzed);
  std::filesystem::create_directories(quoted);
  std::string text = "\xEF\xBB\xBF# saved again by a spreadsheet\r\n";
  const auto rows = ReadCsv(dir + "/results.csv");  // numbers and plain names: no quotes to read
  ASSERT_EQ(rows.size(), 1u + 256 * 5);
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) text += (i ? ",\"" : "\"") + row[i] + "\"";
    text += "\r\n";
  }
  std::ofstream(quoted + "/results.csv", std::ios::binary) << text;
  AnalyzeGsaDirectory(study, quoted, quoted, 1, "test");
  EXPECT_EQ(ReadWholeFile(quoted + "/indices.csv"), ReadWholeFile(dir + "/indices.csv"));
  EXPECT_EQ(ReadWholeFile(quoted + "/convergence.csv"), ReadWholeFile(dir + "/convergence.csv"));
}

TEST(GsaRun, MorrisOfTheGFunctionRanksAsOneOverOnePlusA) {
  TempDirs temp;
  const GsaStudy study = ParseGsaStudy({{"gsa",
                                         {{"method", "morris"},
                                          {"trajectories", 60},
                                          {"levels", 4},
                                          {"seed", 1},
                                          {"model", {{"sobol_g", {0, 2, 9, 50}}}}}}},
                                       "g.json");
  const std::string dir = temp.Make("morris");
  const GsaRunSummary s = RunGsa(study, Options(dir, 2));
  const auto rows = ReadCsv(dir + "/indices.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"output", "factor", "mu", "mu_star", "sigma", "mu_star_low",
                                               "mu_star_high", "mu_star_conf"}));
  for (int i = 1; i < 4; ++i) EXPECT_GT(std::stod(rows[i][3]), std::stod(rows[i + 1][3])) << rows[i][1];
  // --analyze of the table gives the same indices.
  const std::string again = temp.Make("morris_again");
  std::filesystem::create_directories(again);
  const std::string csv = ReadWholeFile(dir + "/results.csv");
  std::ofstream(again + "/results.csv") << csv;
  AnalyzeGsaDirectory(study, again, again, 1, "test");
  EXPECT_EQ(ReadWholeFile(again + "/indices.csv"), ReadWholeFile(dir + "/indices.csv"));
}

}  // namespace
}  // namespace famvr

namespace famvr {
namespace {

// Resistive forces (docs/model.md section 17, issue 30): the four parameters of X26 as factors and
// the bulge X29 as an output. A fixed-end bundle of data/latex_fam_fixed_end.json and the same
// study with a tendon bundle (R = 0 whatever the actuator says), N = 8.
json ResistiveGsaStudy() {
  const auto uniform = [](double a, double b) { return json{{"dist", "uniform"}, {"a", a}, {"b", b}}; };
  json study = {{"actuator", "../data/latex_fam_fixed_end.json"},
                {"scheme", "batch"},
                {"controller", {{"scenario", "corrected"}, {"c_SF", 1.0}}},
                {"trajectory",
                 {{"theta_start_deg", 0},
                  {"theta_end_deg", 30},
                  {"duration_s", 0.5},
                  {"hold_before_s", 0.1},
                  {"hold_after_s", 0.2}}},
                {"runs", {{{"name", "fixed_end"}}, {{"name", "tendon"}, {"bundle", {{"mounting", "tendon"}}}}}},
                {"gsa",
                 {{"method", "sobol"},
                  {"N", 8},
                  {"seed", 1},
                  {"bootstrap", 10},
                  {"outputs", {"efficiency", "IAE_rad_s", "max_bulge_mm"}},
                  {"factors",
                   {{"actuator.resistive.k0_N", uniform(100, 300)},
                    {"actuator.resistive.k1_N_per_Pa", uniform(1e-4, 3e-4)},
                    {"actuator.resistive.delta_c", uniform(0.02, 0.06)},
                    {"actuator.resistive.kc_N", uniform(25, 75)},
                    {"arm.M_ext_kg", uniform(0.1, 0.5)}}}}}};
  return ResolveStudyReferences(study, std::string(FAMVR_SOURCE_DIR) + "/studies/test.json");
}

TEST(GsaResistive, TendonIndicesOfTheResistiveFactorsAreZeroFixedEndBulgeDependsOnThem) {
  const GsaStudy study = ParseGsaStudy(ResistiveGsaStudy(), "resistive.json");
  ASSERT_TRUE(study.resistive_columns);
  std::vector<std::string> metrics;
  for (const SweepMetric& m : GsaMetrics(study)) metrics.push_back(m.name);
  EXPECT_EQ(metrics.back(), "max_bulge_mm");
  GsaRunOptions options;
  options.in_memory = true;
  options.threads = 1;
  options.progress = false;
  const GsaRunSummary r = RunGsa(study, options);
  ASSERT_TRUE(r.analyzed);
  const std::vector<std::string>& factors = r.analysis.estimates.factors;
  ASSERT_EQ(factors.size(), 5u);
  const auto at = [&factors](const std::string& field) {
    return static_cast<size_t>(std::find(factors.begin(), factors.end(), field) - factors.begin());
  };
  const size_t k0 = at("actuator.resistive.k0_N"), delta_c = at("actuator.resistive.delta_c"),
               kc = at("actuator.resistive.kc_N"), load = at("arm.M_ext_kg");
  ASSERT_LT(std::max({k0, delta_c, kc, load, at("actuator.resistive.k1_N_per_Pa")}), factors.size());
  int tendon_outputs = 0, fixed_bulge = 0;
  for (const GsaOutputEstimates& o : r.analysis.estimates.outputs) {
    if (o.run == "tendon" && o.output == "max_bulge_mm") {
      EXPECT_TRUE(o.constant);  // R = 0: no MU bows out
      continue;
    }
    ASSERT_FALSE(o.constant) << o.run << " " << o.output;
    const std::vector<SobolIndex>& s = o.convergence.back().sobol;
    if (o.run == "tendon") {
      // The tendon mounting strips the resistive block: the rows A and AB_i (A with one resistive
      // factor from B) are the same simulation, so f(AB_i) - f(A) = 0 in every row: exactly 0.
      for (size_t i = 0; i < factors.size(); ++i) {
        if (i == load) continue;
        EXPECT_EQ(s[i].S1, 0.0) << o.output << " " << factors[i];
        EXPECT_EQ(s[i].ST, 0.0) << o.output << " " << factors[i];
      }
      EXPECT_GT(s[load].ST, 0.1) << o.output;  // the load still matters
      ++tendon_outputs;
    } else if (o.output == "max_bulge_mm") {
      // Fixed end: the vented MUs' resistance slows the contraction, so the largest compression
      // (and bulge) depends on how stiff they are (k_0 before collapse, k_c after).
      EXPECT_GT(s[k0].ST + s[kc].ST, 1e-4);
      EXPECT_GT(s[delta_c].ST, 0.0);
      ++fixed_bulge;
    }
  }
  EXPECT_EQ(tendon_outputs, 2);
  EXPECT_EQ(fixed_bulge, 1);
}

TEST(GsaResistive, BulgeIsAnOutputOnlyWhereMUsResist) {
  json study = ResistiveGsaStudy();
  study.erase("runs");
  study["bundle"] = {{"mounting", "tendon"}};
  study["gsa"]["factors"] = {{"arm.M_ext_kg", {{"dist", "uniform"}, {"a", 0.1}, {"b", 0.5}}}};
  const std::string e = ErrorOf(study);
  EXPECT_NE(e.find("outputs[2]"), std::string::npos) << e;
  EXPECT_NE(e.find("max_bulge_mm"), std::string::npos) << e;
  EXPECT_NE(e.find("section 17"), std::string::npos) << e;
  study["gsa"].erase("outputs");  // the default outputs of a study without resistance: unchanged
  const GsaStudy tendon = ParseGsaStudy(study, "s.json");
  EXPECT_FALSE(tendon.resistive_columns);
  EXPECT_EQ(tendon.gsa.outputs, GsaSimulationOutputs());
  std::vector<std::string> metrics;
  for (const SweepMetric& m : GsaMetrics(tendon)) metrics.push_back(m.name);
  EXPECT_EQ(metrics.back(), "steps");
  // A factor on a resistive parameter makes it a column even where no MU resists (as a sweep over
  // such a field): the tendon bundle's bulge is then the constant 0.
  study["gsa"]["factors"]["actuator.resistive.kc_N"] = {{"dist", "uniform"}, {"a", 25}, {"b", 75}};
  study["gsa"]["outputs"] = {"efficiency", "max_bulge_mm"};
  const GsaStudy factor = ParseGsaStudy(study, "s.json");
  EXPECT_TRUE(factor.resistive_columns);
  EXPECT_EQ(factor.gsa.outputs.back(), "max_bulge_mm");
}

}  // namespace
}  // namespace famvr
