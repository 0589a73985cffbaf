// Actuator and arm files: the shipped data load, and every validated field
// gives an error that names the file, the field and the value.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "base/input_error.h"
#include "studies/io/actuator_file.h"
#include "studies/io/arm_file.h"
#include "studies/io/atomic_file.h"
#include "studies/io/provenance.h"
#include "tests/support/temp_path.h"

namespace famvr {
namespace {

using nlohmann::json;

const std::string kActuatorFile = std::string(FAMVR_SOURCE_DIR) + "/data/latex_fam.json";
const std::string kArmFile = std::string(FAMVR_SOURCE_DIR) + "/data/arm.json";

TEST(ActuatorFile, DefaultLatexLoadsAndReproducesTheBlockedForce) {
  const ActuatorData data = LoadActuatorFile(kActuatorFile);
  EXPECT_NE(data.source.find("reconstructed"), std::string::npos);
  EXPECT_EQ(data.pressure_max_pa, 700e3);
  EXPECT_NEAR(data.actuator.Force(600e3, 0.0), 371.0, 0.1);
  EXPECT_NEAR(data.actuator.geometry().alpha0_rad * 180 / M_PI, 28.7, 1e-12);
  // Round trip through JSON.
  const ActuatorData again = ParseActuatorJson(ActuatorToJson(data), "roundtrip");
  EXPECT_DOUBLE_EQ(again.actuator.Force(345e3, 0.12), data.actuator.Force(345e3, 0.12));
}

TEST(ArmFile, DefaultArmLoads) {
  const ArmData data = LoadArmFile(kArmFile);
  EXPECT_EQ(data.arm.units_per_bundle, 3);
  EXPECT_EQ(data.arm.P_sys_Pa, 600e3);
  EXPECT_EQ(data.gains.KP_N_per_rad, 1090.0);
  EXPECT_NEAR(data.arm.inertia_kg_m2(), 0.5 / 3 + 0.25 + 0.005 * 0.0025, 1e-15);
  const ArmData again = ParseArmJson(ArmToJson(data), "roundtrip");
  EXPECT_EQ(again.arm.M_ext_kg, data.arm.M_ext_kg);
}

/// Loads `base` modified by `edit` and expects an InputError mentioning every one of `parts`.
void ExpectError(const std::string& base_file, const std::function<void(json&)>& edit,
                 std::initializer_list<std::string> parts, bool actuator) {
  json j = ReadJsonFile(base_file);
  edit(j);
  try {
    if (actuator) {
      ParseActuatorJson(j, "test.json");
    } else {
      ParseArmJson(j, "test.json");
    }
    ADD_FAILURE() << "no error for " << j.dump();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("test.json"), std::string::npos) << message;
    for (const std::string& part : parts) EXPECT_NE(message.find(part), std::string::npos) << message << " / " << part;
  }
}

void ExpectActuatorError(const std::function<void(json&)>& edit, std::initializer_list<std::string> parts) {
  ExpectError(kActuatorFile, edit, parts, true);
}
void ExpectArmError(const std::function<void(json&)>& edit, std::initializer_list<std::string> parts) {
  ExpectError(kArmFile, edit, parts, false);
}

TEST(ActuatorFile, EveryFieldIsValidated) {
  ExpectActuatorError([](json& j) { j.erase("name"); }, {"\"name\"", "missing"});
  ExpectActuatorError([](json& j) { j["name"] = 3; }, {"\"name\"", "string", "3"});
  ExpectActuatorError([](json& j) { j.erase("source"); }, {"\"source\"", "missing"});
  ExpectActuatorError([](json& j) { j["l0_m"] = -0.16; }, {"\"l0_m\"", "> 0", "-0.16"});
  ExpectActuatorError([](json& j) { j["l0_m"] = "16 cm"; }, {"\"l0_m\"", "number", "16 cm"});
  ExpectActuatorError([](json& j) { j["r0_m"] = 0; }, {"\"r0_m\"", "> 0", "0"});
  ExpectActuatorError([](json& j) { j["alpha0_deg"] = 60; }, {"\"alpha0_deg\"", "54.7", "60"});
  ExpectActuatorError([](json& j) { j["alpha0_deg"] = 0; }, {"\"alpha0_deg\"", "0"});
  ExpectActuatorError([](json& j) { j["pressure_range_Pa"] = {700000}; }, {"\"pressure_range_Pa\"", "[lo, hi]"});
  ExpectActuatorError([](json& j) { j["pressure_range_Pa"] = {5, 1}; }, {"\"pressure_range_Pa\"", "lo < hi"});
  ExpectActuatorError([](json& j) { j["pressure_range_Pa"] = {-1, 700000}; }, {"\"pressure_range_Pa\"", "0 <= lo"});
  ExpectActuatorError([](json& j) { j["blocked_force"]["model"] = "spline"; }, {"\"blocked_force.model\"", "spline"});
  ExpectActuatorError([](json& j) { j["blocked_force"].erase("coefficients"); },
                      {"\"blocked_force.coefficients\"", "missing"});
  ExpectActuatorError([](json& j) { j["blocked_force"]["coefficients"] = json::array(); },
                      {"\"blocked_force.coefficients\"", "1 to 8"});
  ExpectActuatorError([](json& j) { j["blocked_force"]["coefficients"][1] = "x"; },
                      {"\"blocked_force.coefficients[1]\"", "\"x\""});
  // Decreasing beyond ~2975 kPa with this quadratic: not increasing on the range.
  ExpectActuatorError(
      [](json& j) {
        j["blocked_force"]["coefficients"] = {0, 6.877e-4, -1.156e-9};
      },
      {"\"blocked_force\"", "strictly increasing", "F_fit("});
  ExpectActuatorError(
      [](json& j) {
        j["blocked_force"]["coefficients"] = {0, -6.877e-4};
      },
      {"\"blocked_force\"", "positive"});
  ExpectActuatorError(
      [](json& j) {
        j["free_strain"]["coefficients"] = {0, 1.0617e-5};
      },
      {"\"free_strain\"", "below 1", "eps_fit("});
  ExpectActuatorError(
      [](json& j) {
        j["free_strain"] = {{"model", "log"}, {"coefficients", {0.3, -5}}};
      },
      {"\"free_strain.coefficients\"", "c2 > 0"});
  ExpectActuatorError(
      [](json& j) {
        j["free_strain"] = {{"model", "log"}, {"coefficients", {0.3}}};
      },
      {"\"free_strain.coefficients\"", "[c1, c2]"});
  ExpectActuatorError([](json& j) { j["colour"] = "red"; }, {"\"colour\"", "unknown field"});
}

TEST(ActuatorFile, LogarithmicFreeStrainIsAccepted) {
  json j = ReadJsonFile(kActuatorFile);
  j["free_strain"] = {{"model", "log"}, {"coefficients", {0.3, 200e3}}};
  const ActuatorData data = ParseActuatorJson(j, "log.json");
  EXPECT_EQ(data.actuator.free_strain_fit().model(), FitModel::kLogarithmic);
  EXPECT_NEAR(data.actuator.FreeStrain(200e3), 0.3 * std::log(2.0), 1e-15);
}

TEST(ActuatorFile, FileErrors) {
  try {
    LoadActuatorFile("/nonexistent/famvr.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/famvr.json: cannot open"), std::string::npos);
  }
  const std::string bad = testing::UniqueTempPath("famvr_io_", "bad.json");
  std::ofstream(bad) << "{\n \"name\": \"x\",\n oops }";
  try {
    LoadActuatorFile(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(ActuatorFile, RememberedFitChecksNeverHideAFailure) {
  // y = P - P^2 / 1.4e6 rises up to 700 kPa and falls beyond: valid on (0, 700 kPa] only.
  const std::array<double, 3> c{0.0, 1.0, -1.0 / 1.4e6};
  const FitCurve fit = FitCurve::Polynomial(c);
  const nlohmann::json j = nlohmann::json::object();
  const FieldReader where(j, "check.json");
  const double inf = std::numeric_limits<double>::infinity();
  for (int repeat = 0; repeat < 3; ++repeat) {  // the pass is remembered; each failure is still found
    EXPECT_NO_THROW(ValidateFitIncreasing(fit, 600e3, inf, where, "blocked_force", "F_fit"));
    EXPECT_THROW(ValidateFitIncreasing(fit, 900e3, inf, where, "blocked_force", "F_fit"), InputError);
    EXPECT_THROW(ValidateFitIncreasing(fit, 600e3, 1e5, where, "blocked_force", "F_fit"), InputError);
    EXPECT_THROW(ValidateFitIncreasing(fit.Scaled(-1.0), 600e3, inf, where, "blocked_force", "F_fit"), InputError);
  }
  // Many distinct fits (more than are remembered) then the first again: still checked correctly.
  for (int k = 1; k <= 20; ++k) {
    EXPECT_NO_THROW(ValidateFitIncreasing(fit.Scaled(k), 600e3, inf, where, "blocked_force", "F_fit"));
  }
  EXPECT_THROW(ValidateFitIncreasing(fit, 900e3, inf, where, "blocked_force", "F_fit"), InputError);
}

TEST(ActuatorFile, SupplyPressureMustBeInsideTheFitRange) {
  const ActuatorData data = LoadActuatorFile(kActuatorFile);
  EXPECT_NO_THROW(ValidateSupplyPressure(data, 600e3, "arm.json"));
  try {
    ValidateSupplyPressure(data, 800e3, "arm.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("800 kPa"), std::string::npos) << e.what();
  }
}

TEST(ActuatorFile, FitStatisticsFromFamvrFitAreAcceptedAndValidated) {
  json j = ReadJsonFile(kActuatorFile);
  j["blocked_force"]["covariance"] = {{0, 0, 0}, {0, 1e-12, -1e-17}, {0, -1e-17, 3e-23}};
  j["blocked_force"]["rmse"] = 2.0;
  j["blocked_force"]["r2"] = 0.9997;
  j["blocked_force"]["n"] = 42;
  j["blocked_force"]["pressure_range_Pa"] = {50000, 700000};
  EXPECT_NEAR(ParseActuatorJson(j, "stats.json").actuator.BlockedForce(600e3), 371.0, 0.1);
  const auto with_stats = [&j](const std::function<void(json&)>& edit) {
    return [&j, edit](json& k) {
      k = j;
      edit(k);
    };
  };
  ExpectActuatorError(with_stats([](json& k) {
                        k["blocked_force"]["covariance"] = {{1, 0}, {0, 1}};
                      }),
                      {"\"blocked_force.covariance\"", "3 x 3"});
  ExpectActuatorError(with_stats([](json& k) {
                        k["blocked_force"]["covariance"][1] = {0, "x", 0};
                      }),
                      {"\"blocked_force.covariance\"", "non-number"});
  ExpectActuatorError(with_stats([](json& k) { k["blocked_force"]["rmse"] = -1; }), {"\"blocked_force.rmse\"", "-1"});
  ExpectActuatorError(with_stats([](json& k) { k["blocked_force"]["n"] = 0.5; }), {"\"blocked_force.n\"", "integer"});
  ExpectActuatorError(with_stats([](json& k) {
                        k["blocked_force"]["pressure_range_Pa"] = {5, 1};
                      }),
                      {"\"blocked_force.pressure_range_Pa\"", "[lo, hi]"});
  ExpectActuatorError(with_stats([](json& k) { k["blocked_force"]["sigma"] = 1; }), {"sigma"});
}

TEST(ArmFile, EveryFieldIsValidated) {
  ExpectArmError([](json& j) { j["r_pulley_m"] = -0.05; }, {"\"r_pulley_m\"", "-0.05"});
  ExpectArmError([](json& j) { j["m_pulley_kg"] = -1; }, {"\"m_pulley_kg\"", ">= 0"});
  ExpectArmError([](json& j) { j["m_arm_kg"] = "heavy"; }, {"\"m_arm_kg\"", "heavy"});
  ExpectArmError([](json& j) { j["L_arm_m"] = 0; }, {"\"L_arm_m\"", "> 0"});
  ExpectArmError([](json& j) { j["M_ext_kg"] = -0.25; }, {"\"M_ext_kg\"", "-0.25"});
  ExpectArmError([](json& j) { j["b_damping_N_s_per_m"] = -5; }, {"\"b_damping_N_s_per_m\""});
  ExpectArmError([](json& j) { j["tau_c_N_m"] = -0.1; }, {"\"tau_c_N_m\"", "-0.1", ">= 0"});
  ExpectArmError([](json& j) { j["tau_c_N_m"] = "sticky"; }, {"\"tau_c_N_m\"", "sticky"});
  ExpectArmError([](json& j) { j["g_m_per_s2"] = -9.81; }, {"\"g_m_per_s2\""});
  ExpectArmError([](json& j) { j["P_sys_Pa"] = -600000; }, {"\"P_sys_Pa\"", "-600000"});
  ExpectArmError([](json& j) { j["units_per_bundle"] = 0; }, {"\"units_per_bundle\"", "1 to 16"});
  ExpectArmError([](json& j) { j["units_per_bundle"] = 2.5; }, {"\"units_per_bundle\"", "integer"});
  ExpectArmError([](json& j) { j["gains"]["KP_N_per_rad"] = -1; }, {"\"gains.KP_N_per_rad\""});
  ExpectArmError([](json& j) { j["gains"].erase("KI_N_per_rad_s"); }, {"\"gains.KI_N_per_rad_s\"", "missing"});
  ExpectArmError([](json& j) { j["gains"]["KD"] = 1; }, {"\"gains.KD\"", "unknown"});
  ExpectArmError(
      [](json& j) {
        j["m_arm_kg"] = 0;
        j["M_ext_kg"] = 0;
        j["m_pulley_kg"] = 0;
      },
      {"inertia"});
}

// The published FNV-1a 64 test vectors (Fowler, Noll, Vo: offset basis 14695981039346656037,
// prime 1099511628211): the hash behind every "fnv1a64" field (inputs, study identities).
TEST(Provenance, Fnv1a64HexMatchesThePublishedTestVectors) {
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(Fnv1a64Hex("foobar"), "85944171f73967e8");
}

TEST(AtomicFile, WritesCompleteFilesOnly) {
  const std::string dir = testing::UniqueTempPath("famvr_io_", "atomic") + "/sub";
  const std::string path = dir + "/out.txt";
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
  EXPECT_THROW(WriteFileAtomically("/proc/famvr/forbidden.txt", "x"), InputError);
}

}  // namespace
}  // namespace famvr
