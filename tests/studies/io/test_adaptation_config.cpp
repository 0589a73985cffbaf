// The adaptive controller's study fields (docs/model.md section 19, X32-X40): validation, the
// bit-for-bit promise when it is off, and that every combination the issue names runs
// chatter-free with the estimates near the truth (batch, orderly, SEMU, listed MUs, switching
// rules, fixed-end resistance, incompressible and air paths).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/input_error.h"
#include "core/simulator.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"

namespace famvr {
namespace {

using nlohmann::json;
const std::string kSource = FAMVR_SOURCE_DIR;

std::vector<StudyRun> Runs(const std::string& file) {
  const std::string path = kSource + "/studies-data/" + file;
  return ExpandRuns(ResolveStudyReferences(ReadJsonFile(path), path), path);
}

json StudyRunSpec(const std::string& file, const std::string& name) {
  for (const StudyRun& run : Runs(file)) {
    if (run.name == name) return run.spec;
  }
  ADD_FAILURE() << "no run " << name << " in " << file;
  return {};
}

/// Every sample of a run (what the CSV writes) and its result.
struct Recorder : TraceSink {
  std::vector<double> values;
  void Record(const TraceSample& s) override {
    values.insert(values.end(), {s.t_s, s.theta_rad, s.theta_des_rad, s.F_tot_n, double(s.n_plus), double(s.n_minus),
                                 s.s_F_hat, s.s_eps_hat});
    for (int i = 0; i < s.units; ++i) values.insert(values.end(), {s.P_plus_pa[i], s.P_minus_pa[i]});
  }
};

void ExpectSameBits(const json& a, const json& b, const std::string& what) {
  Recorder ta, tb;
  const SimulationResult ra = Simulate(ParseSimulationConfig(a, what), &ta);
  const SimulationResult rb = Simulate(ParseSimulationConfig(b, what), &tb);
  EXPECT_EQ(ta.values, tb.values) << what;
  EXPECT_EQ(ra.IAE_rad_s, rb.IAE_rad_s) << what;
  EXPECT_EQ(ra.W_out_J, rb.W_out_J) << what;
  EXPECT_EQ(ra.E_in_J, rb.E_in_J) << what;
  EXPECT_EQ(ra.max_abs_error_deg, rb.max_abs_error_deg) << what;
  EXPECT_EQ(ra.switches_plus, rb.switches_plus) << what;
  EXPECT_EQ(ra.reversals_plus, rb.reversals_plus) << what;
  EXPECT_EQ(ra.final_state.theta_rad, rb.final_state.theta_rad) << what;
  EXPECT_EQ(ra.max_bulge_mm, rb.max_bulge_mm) << what;
}

TEST(AdaptiveStudyField, OffOrAbsentIsTodaysControllerBitForBit) {
  // Figure 10 (a chattering and a c_SF run), the resistive lift and a short air lift.
  // Figure 10's chattering run whole; the others on the first 5 s of the lift.
  std::vector<json> runs = {StudyRunSpec("fig10.json", "batch_under_eps"), StudyRunSpec("fig10.json", "orderly_csf"),
                            StudyRunSpec("resistive_fig10.json", "orderly_fixed_end_ignored")};
  for (size_t i = 1; i < runs.size(); ++i) {
    runs[i]["trajectory"]["duration_s"] = 5.0;
    runs[i]["trajectory"]["hold_after_s"] = 0.1;
  }
  json air = Runs("fig11_air.json").at(0).spec;
  air.erase("space");
  air["trajectory"]["duration_s"] = 0.3;
  air["trajectory"]["hold_after_s"] = 0.1;
  runs.push_back(air);
  for (const json& absent : runs) {
    json off = absent;
    off["controller"]["adaptive"] = false;
    off["controller"]["sensor"] = {{"sigma_theta_deg", 0.0}, {"resolution_deg", 0.0}};
    ExpectSameBits(absent, off, absent.value("name", "run"));
  }
}

std::string ErrorOf(const json& run) {
  try {
    ParseSimulationConfig(run, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AdaptiveStudyField, ReadsEverySettingAndRefusesBadOnesNamingThem) {
  json r = StudyRunSpec("fig10.json", "batch_under_eps");
  r["controller"]["adaptive"] = true;
  r["controller"]["adaptation"] = {{"forgetting", 0.999},
                                   {"filter_bandwidth_Hz", 8},
                                   {"initial_covariance_per_N2m2", 2},
                                   {"max_covariance_per_N2m2", 20},
                                   {"dead_zone_N_m", 0.01},
                                   {"s_min", 0.7},
                                   {"s_max", 1.3},
                                   {"s_F_initial", 1.2},
                                   {"s_eps_initial", 0.8},
                                   {"pressures", "measured"},
                                   {"convergence_tolerance", 0.05}};
  r["controller"]["sensor"] = {{"sigma_theta_deg", 0.01}, {"resolution_deg", 0.005}, {"seed", 3}};
  const SimulationConfig c = ParseSimulationConfig(r, "t");
  const AdaptationParameters& p = c.adaptation.parameters;
  EXPECT_TRUE(c.adaptation.enabled);
  EXPECT_EQ(p.forgetting, 0.999);
  EXPECT_EQ(p.filter_bandwidth_hz, 8.0);
  EXPECT_EQ(p.initial_covariance, 2.0);
  EXPECT_EQ(p.max_covariance, 20.0);
  EXPECT_EQ(p.dead_zone_N_m, 0.01);
  EXPECT_EQ(p.s_min, 0.7);
  EXPECT_EQ(p.s_max, 1.3);
  EXPECT_EQ(p.s_F_initial, 1.2);
  EXPECT_EQ(p.s_eps_initial, 0.8);
  EXPECT_EQ(p.pressures, AdaptationPressures::kMeasured);
  EXPECT_EQ(p.convergence_tolerance, 0.05);
  EXPECT_NEAR(c.sensor.sigma_theta_rad, 0.01 * 3.14159265358979 / 180, 1e-15);
  EXPECT_EQ(c.sensor.seed, 3u);

  const auto fails = [&](const json& patch, const std::string& needle) {
    json bad = r;
    bad["controller"] = DeepMerge(bad["controller"], patch);
    const std::string m = ErrorOf(bad);
    EXPECT_NE(m.find(needle), std::string::npos) << patch.dump() << ": " << m;
  };
  fails({{"adaptation", {{"gain", 1}}}}, "controller.adaptation.gain");
  fails({{"adaptation", {{"forgetting", 1.5}}}}, "controller.adaptation.forgetting");
  fails({{"adaptation", {{"s_min", 1.4}, {"s_max", 1.3}}}}, "s_min < s_max");
  fails({{"adaptation", {{"s_F_initial", 1.4}}}}, "controller.adaptation.s_F_initial");
  fails({{"adaptation", {{"pressures", "guessed"}}}}, "unknown pressures");
  fails({{"adaptation", {{"initial_covariance_per_N2m2", 50}}}}, "covariance bound");
  fails({{"sensor", {{"sigma_theta_deg", -1}}}}, "controller.sensor.sigma_theta_deg");
  fails({{"sensor", {{"noise", 1}}}}, "controller.sensor.noise");
  fails({{"adaptive", "yes"}}, "controller.adaptive");
  json off = r;
  off["controller"]["adaptive"] = false;
  EXPECT_NE(ErrorOf(off).find("has no effect without \"adaptive\": true"), std::string::npos) << ErrorOf(off);
}

TEST(AdaptiveStudyField, EveryCombinationRunsChatterFreeAndEstimatesTheError) {
  // A 2 s lift 0 -> 42 deg (two transitions) with s_F = 1.1, s_eps = 0.9 unknown to the controller.
  json base = StudyRunSpec("fig10.json", "batch_under_eps");
  base["controller"]["s_F"] = 1.1;
  base["controller"]["adaptive"] = true;
  base["trajectory"] = {
      {"theta_start_deg", 0}, {"theta_end_deg", 42}, {"duration_s", 2}, {"hold_before_s", 0.3}, {"hold_after_s", 0.5}};
  json resistive = StudyRunSpec("resistive_fig10.json", "batch_fixed_end_modelled");
  resistive["controller"] = base["controller"];
  resistive["trajectory"] = base["trajectory"];
  json air = base;
  air["fluid"] = "air";
  air["valve"] = {{"model", "iso6358"}, {"C_m3_per_s_Pa", 4e-9}, {"b_c", 0.3}, {"dP_band_Pa", 2000}};
  air["controller"]["adaptation"] = {{"pressures", "measured"}};
  struct Case {
    std::string name;
    json run;
  };
  std::vector<Case> cases;
  for (const char* scheme : {"batch", "orderly", "semu"}) {
    json r = base;
    r["scheme"] = scheme;
    cases.push_back({scheme, r});
  }
  json listed = base;
  listed["bundle"] = {
      {"units", {{{"actuator", base["actuator"]}, {"count", 2}}, {{"actuator", base["actuator"]}, {"count", 1}}}}};
  cases.push_back({"listed", listed});
  json hysteresis = base;
  hysteresis["controller"]["hysteresis"] = 0.1;
  hysteresis["controller"]["min_dwell_s"] = 0.05;
  cases.push_back({"switching", hysteresis});
  for (const char* scheme : {"batch", "orderly"}) {
    json r = resistive;
    r["scheme"] = scheme;
    cases.push_back({std::string("fixed_end_") + scheme, r});
  }
  cases.push_back({"air", air});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const SimulationResult r = Simulate(ParseSimulationConfig(c.run, c.name));
    EXPECT_FALSE(r.chatter);
    EXPECT_LE(r.reversals_plus, 1);
    EXPECT_NEAR(r.s_F_hat_final, 1.1, 0.02 * 1.1);
    EXPECT_NEAR(r.s_eps_hat_final, 0.9, 0.02 * 0.9);
    EXPECT_GE(r.estimate_convergence_time_s, 0.0);
    EXPECT_LT(r.estimate_convergence_time_s, r.simulated_time_s);
  }
}

}  // namespace
}  // namespace famvr
