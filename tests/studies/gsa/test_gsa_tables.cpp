// The stages of a gsa analysis after the estimators (issue 27): the table stage
// (gsa_tables.h) on hand-made estimates gives the columns, kinds, units and rows of
// indices.csv, convergence.csv and indices2.csv in their order; the writers
// (gsa_writers.h) give exact CSV bytes for a small hand-made table, refuse a table whose
// cells do not fit its columns, and write the console summary and indices.json of
// hand-made estimates.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "studies/gsa/gsa_tables.h"
#include "studies/gsa/gsa_writers.h"

namespace famvr {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> Names(const GsaTable& t) {
  std::vector<std::string> names;
  for (const GsaColumn& c : t.columns) names.push_back(c.name);
  return names;
}

std::string Text(const GsaCell& cell) { return std::get<std::string>(cell); }
double Number(const GsaCell& cell) { return std::get<double>(cell); }

SobolIndex Sobol(double base) {
  return {base, base - 0.1, base + 0.1, base + 0.2, base + 0.15, base + 0.25, 0.09, 0.05};
}

/// Two runs, one output "y", two factors; sizes 2 and 4 (the full N); second order at N = 4.
GsaEstimates HandMadeSobol() {
  GsaEstimates e;
  e.method = GsaMethod::kSobol;
  e.second_order = true;
  e.named_runs = true;
  e.results = "results.csv";
  e.factors = {"a.x", "b.y"};
  e.runs = {"r1", "r2"};
  e.rows_per_run = 24;
  e.design_size = 4;
  for (const char* run : {"r1", "r2"}) {
    GsaOutputEstimates o;
    o.run = run;
    o.output = "y";
    o.rows = 24;
    const double shift = o.run == "r1" ? 0.0 : 0.5;
    o.convergence.push_back({2, {Sobol(0.1 + shift), Sobol(0.2 + shift)}, {}});
    o.convergence.push_back({4, {Sobol(0.3 + shift), Sobol(kNaN)}, {}});
    o.second.push_back({0, 1, 0.05 + shift, -0.01, 0.125, 0.07});
    e.outputs.push_back(o);
  }
  return e;
}

TEST(GsaTables, SobolColumnsAndRowsInTheFilesOrder) {
  const GsaTables t = GsaIndexTables(HandMadeSobol());
  EXPECT_EQ(Names(t.indices), (std::vector<std::string>{"run", "output", "factor", "S1", "S1_low", "S1_high", "S1_conf",
                                                        "ST", "ST_low", "ST_high", "ST_conf"}));
  EXPECT_EQ(Names(t.convergence), (std::vector<std::string>{"run", "output", "factor", "N", "S1", "S1_low", "S1_high",
                                                            "S1_conf", "ST", "ST_low", "ST_high", "ST_conf"}));
  ASSERT_TRUE(t.indices2);
  EXPECT_EQ(Names(*t.indices2),
            (std::vector<std::string>{"run", "output", "factor_i", "factor_j", "S2", "S2_low", "S2_high", "S2_conf"}));
  // Kinds and units: keys are text, N an integer count, the indices dimensionless numbers.
  EXPECT_EQ(t.convergence.columns[0].kind, GsaCellKind::kText);
  EXPECT_EQ(t.convergence.columns[2].unit, "");
  EXPECT_EQ(t.convergence.columns[3].kind, GsaCellKind::kInteger);
  EXPECT_EQ(t.convergence.columns[3].unit, "1");
  EXPECT_EQ(t.convergence.columns[4].kind, GsaCellKind::kNumber);
  EXPECT_EQ(t.convergence.columns[4].unit, "1");
  EXPECT_EQ(t.indices.column("ST_high"), 9u);
  EXPECT_EQ(t.indices.column("N"), SIZE_MAX);

  // indices: the full N only, per run, per factor.
  ASSERT_EQ(t.indices.rows.size(), 4u);
  EXPECT_EQ(Text(t.indices.rows[0][0]), "r1");
  EXPECT_EQ(Text(t.indices.rows[0][1]), "y");
  EXPECT_EQ(Text(t.indices.rows[0][2]), "a.x");
  EXPECT_EQ(Text(t.indices.rows[1][2]), "b.y");
  EXPECT_EQ(Text(t.indices.rows[2][0]), "r2");
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][3]), 0.3);    // S1
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][4]), 0.2);    // S1_low
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][5]), 0.4);    // S1_high
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][6]), 0.09);   // S1_conf
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][7]), 0.5);    // ST
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][8]), 0.45);   // ST_low
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][9]), 0.55);   // ST_high
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][10]), 0.05);  // ST_conf
  EXPECT_TRUE(std::isnan(Number(t.indices.rows[1][3])));
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[2][3]), 0.8);

  // convergence: per run, per size (ascending), per factor, with the size.
  ASSERT_EQ(t.convergence.rows.size(), 8u);
  const std::vector<std::int64_t> sizes = {2, 2, 4, 4, 2, 2, 4, 4};
  for (size_t r = 0; r < sizes.size(); ++r) {
    EXPECT_EQ(std::get<std::int64_t>(t.convergence.rows[r][3]), sizes[r]) << r;
    EXPECT_EQ(Text(t.convergence.rows[r][0]), r < 4 ? "r1" : "r2") << r;
    EXPECT_EQ(Text(t.convergence.rows[r][2]), r % 2 ? "b.y" : "a.x") << r;
  }
  EXPECT_DOUBLE_EQ(Number(t.convergence.rows[1][4]), 0.2);
  EXPECT_DOUBLE_EQ(Number(t.convergence.rows[2][4]), 0.3);

  // indices2: per run, per pair.
  ASSERT_EQ(t.indices2->rows.size(), 2u);
  EXPECT_EQ(Text(t.indices2->rows[1][0]), "r2");
  EXPECT_EQ(Text(t.indices2->rows[1][2]), "a.x");
  EXPECT_EQ(Text(t.indices2->rows[1][3]), "b.y");
  EXPECT_DOUBLE_EQ(Number(t.indices2->rows[1][4]), 0.55);
  EXPECT_DOUBLE_EQ(Number(t.indices2->rows[1][5]), -0.01);
  EXPECT_DOUBLE_EQ(Number(t.indices2->rows[1][6]), 0.125);
  EXPECT_DOUBLE_EQ(Number(t.indices2->rows[1][7]), 0.07);
}

TEST(GsaTables, MorrisWithoutRunsHasNoRunColumnAndTrajectories) {
  GsaEstimates e;
  e.method = GsaMethod::kMorris;
  e.factors = {"x1"};
  e.runs = {""};
  e.design_size = 8;
  GsaOutputEstimates o;
  o.output = "y";
  o.convergence.push_back({4, {}, {{1.0, 2.0, 3.0, 1.5, 2.5, 0.4}}});
  o.convergence.push_back({8, {}, {{-1.0, 4.0, 0.5, 3.5, 4.5, 0.25}}});
  e.outputs.push_back(o);
  const GsaTables t = GsaIndexTables(e);
  EXPECT_EQ(Names(t.indices), (std::vector<std::string>{"output", "factor", "mu", "mu_star", "sigma", "mu_star_low",
                                                        "mu_star_high", "mu_star_conf"}));
  EXPECT_EQ(Names(t.convergence), (std::vector<std::string>{"output", "factor", "trajectories", "mu", "mu_star",
                                                            "sigma", "mu_star_low", "mu_star_high", "mu_star_conf"}));
  EXPECT_FALSE(t.indices2);
  EXPECT_EQ(t.indices.columns[2].unit, "output");  // an elementary effect is in the output's unit
  ASSERT_EQ(t.indices.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][2]), -1.0);
  EXPECT_DOUBLE_EQ(Number(t.indices.rows[0][6]), 4.5);
  EXPECT_EQ(GsaTableCsv(t.convergence),
            "output,factor,trajectories,mu,mu_star,sigma,mu_star_low,mu_star_high,mu_star_conf\n"
            "y,x1,4,1,2,3,1.5,2.5,0.4\n"
            "y,x1,8,-1,4,0.5,3.5,4.5,0.25\n");
}

TEST(GsaWriters, CsvBytesOfAHandMadeTable) {
  GsaTable t;
  t.columns = {{"name", "", GsaCellKind::kText}, {"n", "1", GsaCellKind::kInteger}, {"x", "1", GsaCellKind::kNumber}};
  t.rows.push_back({std::string("a.b"), std::int64_t{1024}, 0.1});
  t.rows.push_back({std::string("c"), std::int64_t{-3}, kNaN});
  t.rows.push_back({std::string(""), std::int64_t{0}, 1e-300});
  t.rows.push_back({std::string("d"), std::int64_t{7}, -0.0});
  t.rows.push_back({std::string("e"), std::int64_t{8}, 1.0 / 3.0});
  t.rows.push_back({std::string("f"), std::int64_t{9}, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(GsaTableCsv(t),
            "name,n,x\n"
            "a.b,1024,0.1\n"
            "c,-3,nan\n"
            ",0,1e-300\n"
            "d,7,-0\n"
            "e,8,0.3333333333333333\n"
            "f,9,inf\n");
  GsaTable empty;
  empty.columns = t.columns;
  EXPECT_EQ(GsaTableCsv(empty), "name,n,x\n");
}

TEST(GsaWriters, CsvRefusesCellsThatDoNotFitTheColumns) {
  GsaTable t;
  t.columns = {{"n", "1", GsaCellKind::kInteger}, {"x", "1", GsaCellKind::kNumber}};
  t.rows.push_back({1.0, 2.0});  // a number in the integer column
  EXPECT_THROW(GsaTableCsv(t), std::logic_error);
  t.rows = {std::vector<GsaCell>{std::int64_t{1}}};  // one cell for two columns
  EXPECT_THROW(GsaTableCsv(t), std::logic_error);
}

TEST(GsaWriters, SummaryAndConsoleReportOfHandMadeEstimates) {
  GsaEstimates e = HandMadeSobol();
  e.outputs[1].output = "chatter";
  GsaChatter c;
  c.run = "r2";
  c.runs = {"r2"};
  c.wilson = WilsonInterval(3, 8);
  ClopperPearsonInterval(3, 8, 0.05, &c.clopper_pearson_low, &c.clopper_pearson_high);
  e.chatter.push_back(c);
  e.warnings = {"y [r1]: 1 of 24 runs are not finite"};
  const std::string summary = GsaSummaryText(e);
  // r1: b.y's ST is NaN, so a.x (ST 0.5) is the largest; the S2 line; r2 likewise plus chatter.
  EXPECT_EQ(summary,
            "famvr: gsa: y [r1]: largest ST a.x 0.5 [0.45, 0.55], its S1 0.3 [0.2, 0.4]\n"
            "famvr: gsa: y [r1]: largest S2 a.x x b.y 0.05 [-0.01, 0.125]\n"
            "famvr: gsa: chatter [r2]: largest ST a.x 1 [0.95, 1.05], its S1 0.8 [0.7, 0.9]\n"
            "famvr: gsa: chatter [r2]: largest S2 a.x x b.y 0.55 [-0.01, 0.125]\n"
            "famvr: gsa: chatter probability [r2]: 0.375 [0.137, 0.694] (Wilson 95 %; Clopper-Pearson [0.0852, "
            "0.755]; 3 of 8 draws, the rows of A)\n");
  EXPECT_EQ(GsaConsoleReport(e, "out"), "famvr: warning: y [r1]: 1 of 24 runs are not finite\n" + summary +
                                            "famvr: gsa: wrote out/indices.csv, out/convergence.csv, "
                                            "out/indices2.csv and out/indices.json\n");
}

TEST(GsaWriters, IndicesJsonOfHandMadeEstimates) {
  const GsaStudy study = ParseGsaStudy(
      {{"gsa", {{"method", "sobol"}, {"model", {{"sobol_g", {0, 1}}}}, {"N", 8}, {"seed", 1}, {"bootstrap", 10}}}},
      "g.json");
  GsaEstimates e = HandMadeSobol();
  e.named_runs = false;
  e.runs = {""};
  e.outputs.resize(1);
  e.outputs[0].run = "";
  const json j = GsaIndicesJson(study, e, "v1");
  EXPECT_EQ(j["famvr_version"], "v1");
  EXPECT_EQ(j["results"], "results.csv");
  EXPECT_EQ(j["method"], "sobol");
  EXPECT_FALSE(j.contains("runs"));
  ASSERT_EQ(j["indices"].size(), 2u);
  EXPECT_EQ(j["indices"][0], json({{"output", "y"},
                                   {"factor", "a.x"},
                                   {"S1", 0.3},
                                   {"S1_low", 0.3 - 0.1},
                                   {"S1_high", 0.3 + 0.1},
                                   {"S1_conf", 0.09},
                                   {"ST", 0.3 + 0.2},
                                   {"ST_low", 0.3 + 0.15},
                                   {"ST_high", 0.3 + 0.25},
                                   {"ST_conf", 0.05}}));
  EXPECT_TRUE(j["indices"][1]["S1"].is_null());  // NaN
  ASSERT_EQ(j["convergence"].size(), 4u);
  EXPECT_EQ(j["convergence"][0]["N"], 2);
  EXPECT_EQ(j["convergence"][3]["N"], 4);
  ASSERT_EQ(j["indices2"].size(), 1u);
  EXPECT_EQ(j["indices2"][0]["factor_j"], "b.y");
  EXPECT_EQ(j["estimators"]["S1"], "Saltelli et al. 2010 (docs/model.md X13)");
}

}  // namespace
}  // namespace famvr
