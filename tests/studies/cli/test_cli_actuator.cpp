// `famvr actuator`: output fields, inversion, and exit code 2 on bad input.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using testing::RunFamvr;

TEST(CliActuator, EvaluatesTheModelWithEveryField) {
  const auto r = RunFamvr("actuator --pressure-kPa 600 --strain 0.15 --units 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* field :
       {"pressure_Pa", "strain", "force_ideal_N", "force_N", "kappa_F", "kappa_eps", "free_strain", "buckled",
        "threshold_pressure_Pa", "volume_m3", "dV_dstrain_m3", "max_force_N", "bundle_force_N"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  EXPECT_NEAR(j["bundle_force_N"].get<double>(), 403.9, 0.3);
  EXPECT_EQ(j["buckled"], false);
  EXPECT_EQ(j["pressure_Pa"], 600e3);
}

TEST(CliActuator, InvertsTheForce) {
  const auto r = RunFamvr("actuator --invert-force-N 200 --strain 0.1 --units 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reachable"].get<bool>());
  EXPECT_NEAR(j["achieved_force_N"].get<double>(), 200.0, 1e-7);
  const auto far = nlohmann::json::parse(RunFamvr("actuator --invert-force-N 5000 --strain 0.1").out);
  EXPECT_FALSE(far["reachable"].get<bool>());
  EXPECT_EQ(far["pressure_Pa"], 600e3);
}

TEST(CliActuator, HelpDescribesTheFlags) {
  const auto r = RunFamvr("actuator --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--actuator", "--pressure-kPa", "--strain", "--units", "--psys-kPa", "--invert-force-N"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(RunFamvr("--help").exit_code, 0);
}

TEST(CliActuator, BadInputExitsWithCode2) {
  const std::array<const char*, 9> bad = {
      "actuator --pressure-kPa -5 --strain 0.1",
      "actuator --pressure-kPa nan --strain 0.1",
      "actuator --pressure-kPa 100 --strain 1.5",
      "actuator --pressure-kPa 100",
      "actuator --pressure-kPa 100 --strain 0.1 --units 0",
      "actuator --pressure-kPa 100 --strain 0.1 --psys-kPa 900",
      "actuator --pressure-kPa 100 --strain 0.1 --actuator /nonexistent.json",
      "actuator --pressure-kPa 100 --strain 0.1 --bogus",
      "nosuchcommand",
  };
  for (const char* args : bad) {
    const auto r = RunFamvr(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("famvr: error: ", 0), 0u) << args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace famvr
