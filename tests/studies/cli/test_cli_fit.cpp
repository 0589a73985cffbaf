// `famvr fit` and `famvr synthesize-characterization`: the written files, the
// actuator file that loads back through LoadActuatorFile, the regeneration of
// data/latex_characterization.csv, and exit code 2 with no output on bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "studies/io/actuator_file.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using testing::ReadCsv;
using testing::ReadWholeFile;
using testing::RunFamvr;

std::string TempPath(const std::string& name) { return testing::UniqueTempPath("famvr_fit_", name); }

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CliFit, ActuatorFileLoadsBackAndGivesTheAnchors) {
  const std::string out = TempPath("latex.json");
  const auto r =
      RunFamvr("fit --data data/latex_characterization.csv --actuator data/latex_fam.json --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("blocked_force: polynomial, 42 points, RMSE"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("R^2"), std::string::npos) << r.err;

  const ActuatorData data = LoadActuatorFile(out);
  EXPECT_EQ(data.pressure_max_pa, 700e3);
  EXPECT_NEAR(data.actuator.geometry().r0_m, 0.00635, 1e-15);
  EXPECT_NEAR(data.actuator.BlockedForce(600e3), 371.0, 3.71);
  EXPECT_NEAR(data.actuator.FreeStrain(600e3) * 0.16 / 0.05 * 180 / std::numbers::pi, 46.84, 0.4684);
  EXPECT_NEAR(3 * data.actuator.Force(600e3, 0.15), 403.9, 4.039);
  // Usable by another command.
  const auto a = RunFamvr("actuator --actuator '" + out + "' --pressure-kPa 600 --strain 0.15 --units 3");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NEAR(nlohmann::json::parse(a.out)["bundle_force_N"].get<double>(), 403.9, 4.039);

  const auto j = nlohmann::json::parse(ReadWholeFile(out));
  for (const char* curve : {"blocked_force", "free_strain"}) {
    const auto& fit = j[curve];
    EXPECT_EQ(fit["model"], "polynomial");
    const size_t count = fit["coefficients"].size();
    EXPECT_EQ(count, std::string(curve) == "blocked_force" ? 3u : 4u);
    EXPECT_EQ(fit["coefficients"][0], 0.0);
    ASSERT_EQ(fit["covariance"].size(), count);
    for (size_t i = 1; i < count; ++i) EXPECT_GT(fit["covariance"][i][i].get<double>(), 0.0);
    EXPECT_EQ(fit["n"], 42);
    EXPECT_GT(fit["r2"].get<double>(), 0.99);
    EXPECT_GT(fit["rmse"].get<double>(), 0.0);
    EXPECT_EQ(fit["pressure_range_Pa"], nlohmann::json({50000.0, 700000.0}));
  }
  EXPECT_NEAR(j["blocked_force"]["rmse"].get<double>(), 2.0, 0.5);  // the generating sigma_F = 2 N

  // FIT.curves.csv: 51 pressures over the data range, each value inside its band.
  const auto curves = ReadCsv(TempPath("latex.curves.csv"));
  ASSERT_EQ(curves.size(), 52u);
  const std::vector<std::string> header = {
      "pressure_kPa", "blocked_force_N", "blocked_force_lo_N", "blocked_force_hi_N", "kappa_F",
      "kappa_F_lo",   "kappa_F_hi",      "free_strain",        "free_strain_lo",     "free_strain_hi",
      "kappa_eps",    "kappa_eps_lo",    "kappa_eps_hi"};
  EXPECT_EQ(curves[0], header);
  EXPECT_EQ(std::stod(curves[1][0]), 50.0);
  EXPECT_EQ(std::stod(curves[51][0]), 700.0);
  for (size_t row = 1; row < curves.size(); ++row) {
    ASSERT_EQ(curves[row].size(), header.size());
    for (size_t c = 1; c < header.size(); c += 3) {
      EXPECT_LT(std::stod(curves[row][c + 1]), std::stod(curves[row][c])) << header[c] << " row " << row;
      EXPECT_GT(std::stod(curves[row][c + 2]), std::stod(curves[row][c])) << header[c] << " row " << row;
    }
    const double p = std::stod(curves[row][0]) * 1e3;
    EXPECT_NEAR(std::stod(curves[row][1]), data.actuator.BlockedForce(p), 1e-9);
    EXPECT_NEAR(std::stod(curves[row][4]), data.actuator.KappaF(p), 1e-12);
    EXPECT_NEAR(std::stod(curves[row][10]), data.actuator.KappaEps(p), 1e-9);
  }
  EXPECT_EQ(ReadCsv(TempPath("latex.residuals.csv")).size(), 1u + 2 * 42);
}

TEST(CliFit, PlainFitFileHoldsTheFitsAndTheirStatistics) {
  const std::string out = TempPath("plain.json");
  const auto r =
      RunFamvr("fit --data data/latex_characterization.csv --force-order 3 --with-constant --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadWholeFile(out));
  EXPECT_EQ(j["blocked_force"]["coefficients"].size(), 4u);
  EXPECT_NE(j["blocked_force"]["coefficients"][0], 0.0);
  EXPECT_GT(j["blocked_force"]["covariance"][0][0].get<double>(), 0.0);
  EXPECT_EQ(j["pressure_range_Pa"], nlohmann::json({50000.0, 700000.0}));
  EXPECT_FALSE(j.contains("l0_m"));
}

TEST(CliFit, LogStrainModelAndRobustLossMakeALoadableActuator) {
  const std::string out = TempPath("log.json");
  const auto r = RunFamvr(
      "fit --data data/latex_characterization.csv --strain-model log --loss cauchy --loss-scale 3 "
      "--actuator data/latex_fam.json --out '" +
      out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("loss cauchy"), std::string::npos) << r.err;
  const ActuatorData data = LoadActuatorFile(out);
  EXPECT_EQ(data.actuator.free_strain_fit().model(), FitModel::kLogarithmic);
  EXPECT_GT(data.actuator.FreeStrain(600e3), 0.2);
  EXPECT_LT(data.actuator.FreeStrain(600e3), 0.3);
}

TEST(CliFit, OneMeasuredCurveKeepsTheOtherFromBase) {
  const std::string csv =
      WriteTemp("force_only.csv", "pressure_bar,blocked_force_N\n1,68\n2,133\n3,196\n4,257\n5,315\n6,371\n7,427\n");
  const std::string out = TempPath("force_only.json");
  const auto r = RunFamvr("fit --data '" + csv + "' --actuator data/latex_fam.json --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ActuatorData data = LoadActuatorFile(out);
  EXPECT_NEAR(data.actuator.BlockedForce(600e3), 371.0, 2.0);
  EXPECT_DOUBLE_EQ(data.actuator.FreeStrain(600e3), 1.0617e-6 * 6e5 - 1.4624e-12 * 3.6e11 + 6.71e-19 * 2.16e17);
  EXPECT_EQ(ReadCsv(TempPath("force_only.curves.csv"))[0].size(), 7u);
}

TEST(CliFit, SyntheticDataFileRegeneratesByteForByte) {
  const std::string shipped = ReadWholeFile(std::string(FAMVR_SOURCE_DIR) + "/data/latex_characterization.csv");
  const std::string marker = "# regenerate: famvr ";
  const size_t at = shipped.find(marker);
  ASSERT_NE(at, std::string::npos);
  std::string command = shipped.substr(at + marker.size(), shipped.find('\n', at) - at - marker.size());
  ASSERT_EQ(command.substr(command.size() - 10), "--out FILE");
  const std::string out = TempPath("regenerated.csv");
  command = command.substr(0, command.size() - 4) + "'" + out + "'";
  const auto r = RunFamvr(command);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadWholeFile(out), shipped);
  EXPECT_NE(shipped.find("SYNTHETIC"), std::string::npos);
  // Another seed gives other data.
  ASSERT_EQ(RunFamvr("synthesize-characterization --seed 1 --out '" + out + "'").exit_code, 0);
  EXPECT_NE(ReadWholeFile(out), shipped);
}

TEST(CliFit, HelpDescribesTheFlags) {
  const auto r = RunFamvr("fit --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--data", "--force-order", "--strain-order", "--strain-model", "--loss", "--loss-scale",
                           "--with-constant", "--actuator", "--out"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(RunFamvr("synthesize-characterization --help").exit_code, 0);
}

TEST(CliFit, BadInputExitsWithCode2AndWritesNothing) {
  const std::string good =
      "pressure_kPa,blocked_force_N,free_strain\n100,68,0.1\n200,130,0.18\n300,190,0.22\n"
      "400,245,0.24\n500,300,0.25\n";
  struct Case {
    std::string csv;
    std::string flags;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"", "", ":0: empty file"},
      {"pressure_kPa,force_kgf\n100,60\n", "", ":1: column \"force_kgf\""},
      {"50,30,0.1\n", "", ":1: missing header row"},
      {"blocked_force_N\n60\n", "", ":1: no pressure column"},
      {"pressure_kPa,blocked_force_N\n100,60\n200,12O\n", "", ":3: blocked_force: \"12O\" is not a number"},
      {"pressure_kPa,blocked_force_N\n-100,60\n", "", ":2: negative pressure \"-100\""},
      {"pressure_kPa,free_strain\n100,1.2\n", "", ":2: free_strain \"1.2\" is outside [0, 1)"},
      {"pressure_kPa,free_strain\n100,0.1\n200,0.18\n300,0.22\n", "", "free_strain: 3 points, fewer than needed"},
      {good, "--force-order 0", "--force-order"},
      {good, "--strain-model cubic", "--strain-model"},
      {good, "--loss l1", "--loss"},
      {good, "--loss huber --loss-scale -1", "--loss-scale"},
      {good, "--loss huber --loss-scale nan", "--loss-scale"},
      {good, "--loss-scale 2", "--loss-scale needs --loss huber or --loss cauchy"},
      {good, "--actuator /nonexistent/base.json", "/nonexistent/base.json: cannot open"},
      // A falling free strain cannot make a valid actuator file.
      {"pressure_kPa,free_strain\n100,0.3\n200,0.25\n300,0.2\n400,0.15\n500,0.1\n", "--actuator data/latex_fam.json",
       "strictly increasing"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string csv = WriteTemp("bad" + std::to_string(i) + ".csv", cases[i].csv);
    const std::string out = TempPath("bad" + std::to_string(i) + ".json");
    const auto r = RunFamvr("fit --data '" + csv + "' " + cases[i].flags + " --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << cases[i].flags << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("famvr: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(cases[i].message), std::string::npos) << r.err << " / " << cases[i].message;
    EXPECT_FALSE(Exists(out)) << out;
    EXPECT_FALSE(Exists(TempPath("bad" + std::to_string(i) + ".curves.csv")));
  }
  const auto missing = RunFamvr("fit --data /nonexistent/lab.csv --out '" + TempPath("missing.json") + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/lab.csv: cannot open"), std::string::npos) << missing.err;
  EXPECT_EQ(RunFamvr("fit --data data/latex_characterization.csv").exit_code, 2);  // no --out
  EXPECT_EQ(RunFamvr("synthesize-characterization --repeats 0 --out '" + TempPath("s.csv") + "'").exit_code, 2);
  EXPECT_FALSE(Exists(TempPath("s.csv")));
}

}  // namespace
}  // namespace famvr
