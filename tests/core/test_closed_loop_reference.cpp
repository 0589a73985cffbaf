// The closed loop against an independent implementation of docs/model.md (issue 13):
// 14 lifts and lowerings (Figure 10 lifts, fast lifts and lowerings for batch,
// orderly and SEMU, N = 2 and 4, another load, an over-estimated F_fit, other
// gains) whose efficiency (E5), E_in (E6), W_out (E9, E10) and IAE must agree
// within 1e-3 relative, and whose first recruitment transitions of the + bundle
// (section 10) must fall on the same sample with the same new state.
// The numbers are in tests/data/closed_loop_reference.json with their origin.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRelativeTolerance = 1e-3;

nlohmann::json ReferenceFile() {
  const std::string path = std::string(FAMVR_SOURCE_DIR) + "/tests/data/closed_loop_reference.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

const nlohmann::json& Reference() {
  static const nlohmann::json reference = ReferenceFile();
  return reference;
}

const nlohmann::json& Cases() { return Reference().at("cases"); }

/// The configuration a case describes: the docs/model.md section 3 actuator, the
/// section 5 arm and the study's gains, then the case's scheme, controller
/// (scenario, s_F, s_eps, c_SF), trajectory and overrides (N, M, KP, KI, KD).
SimulationConfig CaseConfig(const nlohmann::json& c) {
  SimulationConfig config;
  config.truth = testing::LatexActuator();
  const nlohmann::json& defaults = Reference().at("model_defaults");
  config.Ts_s = defaults.at("Ts_s").get<double>();
  config.substeps = 1;  // the reference: one RK4 step per 1 ms sample
  config.arm.units_per_bundle = defaults.at("N").get<int>();
  config.arm.P_sys_Pa = defaults.at("P_sys_kPa").get<double>() * 1e3;
  config.gains = {defaults.at("KP").get<double>(), defaults.at("KI").get<double>(), defaults.at("KD").get<double>()};

  const auto scheme = ParseScheme(c.at("scheme").get<std::string>());
  if (!scheme) throw std::runtime_error("unknown scheme in " + c.at("name").get<std::string>());
  config.scheme = *scheme;

  const nlohmann::json& controller = c.at("controller");
  const auto scenario = ParseScenario(controller.at("scenario").get<std::string>());
  if (!scenario) throw std::runtime_error("unknown scenario in " + c.at("name").get<std::string>());
  config.controller_model = SpecForScenario(*scenario, controller.value("c_SF", 1.0));
  if (controller.contains("s_F")) config.controller_model.s_F = controller.at("s_F").get<double>();
  if (controller.contains("s_eps")) config.controller_model.s_eps = controller.at("s_eps").get<double>();

  const nlohmann::json& t = c.at("trajectory");
  config.trajectory = LiftTrajectory{t.at("theta_start_deg").get<double>() * kDeg,
                                     t.at("theta_end_deg").get<double>() * kDeg, t.at("duration_s").get<double>(),
                                     t.at("hold_before_s").get<double>(), t.at("hold_after_s").get<double>()};

  for (const auto& [key, value] : c.at("arm_overrides").items()) {
    if (key == "N") {
      config.arm.units_per_bundle = value.get<int>();
    } else if (key == "M") {
      config.arm.M_ext_kg = value.get<double>();
    } else if (key == "KP") {
      config.gains.KP_N_per_rad = value.get<double>();
    } else if (key == "KI") {
      config.gains.KI_N_per_rad_s = value.get<double>();
    } else if (key == "KD") {
      config.gains.KD_N_s_per_rad = value.get<double>();
    } else {
      throw std::runtime_error("unknown override " + key + " in " + c.at("name").get<std::string>());
    }
  }
  return config;
}

double RelativeDifference(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

TEST(ClosedLoopReference, FileHoldsTheFourteenCases) {
  ASSERT_EQ(Cases().size(), 14u);
  int schemes_semu = 0, with_overrides = 0;
  for (const auto& c : Cases()) {
    schemes_semu += c.at("scheme") == "semu";
    with_overrides += !c.at("arm_overrides").empty();
  }
  EXPECT_EQ(schemes_semu, 2);
  EXPECT_EQ(with_overrides, 3);
}

class ClosedLoopReferenceCase : public ::testing::TestWithParam<size_t> {};

TEST_P(ClosedLoopReferenceCase, EnergeticsIaeAndTransitionsAgree) {
  const nlohmann::json& c = Cases().at(GetParam());
  SCOPED_TRACE(c.at("name").get<std::string>());
  const SimulationConfig config = CaseConfig(c);
  const SimulationResult r = Simulate(config);

  EXPECT_LE(RelativeDifference(r.efficiency, c.at("efficiency").get<double>()), kRelativeTolerance)
      << "efficiency " << r.efficiency << " vs " << c.at("efficiency");
  EXPECT_LE(RelativeDifference(r.E_in_J, c.at("E_in_J").get<double>()), kRelativeTolerance)
      << "E_in " << r.E_in_J << " vs " << c.at("E_in_J");
  EXPECT_LE(RelativeDifference(r.W_out_J, c.at("W_out_J").get<double>()), kRelativeTolerance)
      << "W_out " << r.W_out_J << " vs " << c.at("W_out_J");
  EXPECT_LE(RelativeDifference(r.IAE_rad_s, c.at("IAE_rad_s").get<double>()), kRelativeTolerance)
      << "IAE " << r.IAE_rad_s << " vs " << c.at("IAE_rad_s");
  EXPECT_EQ(r.switches_plus, c.at("plus_bundle_switches").get<int>());
  // For the record (the closing note of issue 13 quotes the largest of each).
  std::cout << "relative difference " << c.at("name").get<std::string>() << ": efficiency "
            << RelativeDifference(r.efficiency, c.at("efficiency").get<double>()) << " E_in "
            << RelativeDifference(r.E_in_J, c.at("E_in_J").get<double>()) << " W_out "
            << RelativeDifference(r.W_out_J, c.at("W_out_J").get<double>()) << " IAE "
            << RelativeDifference(r.IAE_rad_s, c.at("IAE_rad_s").get<double>()) << "\n";

  std::vector<Transition> plus;
  for (const Transition& t : r.transitions) {
    if (t.bundle == BundleSide::kPlus) plus.push_back(t);
  }
  const nlohmann::json& expected = c.at("first_plus_transitions");
  // The reference lists the first min(4, switches) changes; a case without any has none here either.
  ASSERT_EQ(expected.size(), std::min<size_t>(4, static_cast<size_t>(c.at("plus_bundle_switches").get<int>())));
  ASSERT_GE(plus.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const long expected_sample = std::lround(expected[i].at("t_s").get<double>() / config.Ts_s);
    EXPECT_EQ(std::lround(plus[i].t_s / config.Ts_s), expected_sample) << "transition " << i;
    EXPECT_EQ(plus[i].to, expected[i].at("to").get<int>()) << "transition " << i;
  }
}

std::string CaseName(const ::testing::TestParamInfo<size_t>& info) {
  std::string name = Cases().at(info.param).at("name").get<std::string>();
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(AllCases, ClosedLoopReferenceCase, ::testing::Range<size_t>(0, 14), CaseName);

}  // namespace
}  // namespace famvr
