// Identification of the plant from recorded lifts (docs/model.md section 18, X30, X31): the
// Coulomb term of the plant, the recording reader, the replay (against the simulator, and its
// Jet derivatives against central differences) and the multiple-shooting estimate.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "core/simulator.h"
#include "fitting/plant_identification.h"
#include "fitting/recording_csv.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---------------------------------------------------------------- X30

TEST(CoulombFriction, ClosedFormInThePlant) {
  ArmParameters arm;
  arm.tau_c_N_m = 0.3;
  const ArmPlant plant(arm, 0.16);
  ArmParameters smooth = arm;
  smooth.tau_c_N_m = 0.0;
  const ArmPlant frictionless(smooth, 0.16);
  const double I = arm.inertia_kg_m2();
  // tau_f = -tau_c tanh(omega / 0.01): tanh(1) = 0.7615941559557649 at omega = omega_s.
  for (const auto& [omega, tanh_value] : std::vector<std::pair<double, double>>{
           {0.01, 0.7615941559557649}, {-0.01, -0.7615941559557649}, {0.0, 0.0}, {1.0, 1.0}}) {
    const double difference =
        plant.AngularAcceleration(0.2, omega, 1.5) - frictionless.AngularAcceleration(0.2, omega, 1.5);
    EXPECT_NEAR(difference * I, -0.3 * tanh_value, 1e-12) << omega;
    EXPECT_NEAR(plant.AngularAccelerationFromCos(std::cos(0.2), omega, 1.5) * I,
                frictionless.AngularAccelerationFromCos(std::cos(0.2), omega, 1.5) * I - 0.3 * tanh_value, 1e-12);
    // The scalar-templated form the replay differentiates: the same value.
    const ArmCoefficients<double> c =
        MakeArmCoefficients(arm, arm.m_arm_kg, arm.M_ext_kg, arm.b_damping_N_s_per_m, arm.tau_c_N_m);
    EXPECT_NEAR(ArmAngularAcceleration(c, 0.2, omega, 1.5), plant.AngularAcceleration(0.2, omega, 1.5), 1e-12);
  }
}

TEST(CoulombFriction, ZeroIsTheStudyBitForBit) {
  // tau_c = 0: the templated E1 of the replay equals ArmPlant's arithmetic exactly, and the
  // simulator's run is the one without the field (the closed-loop reference numbers guard it).
  const ArmParameters arm;
  EXPECT_EQ(arm.tau_c_N_m, 0.0);
  const ArmPlant plant(arm, 0.16);
  const ArmCoefficients<double> c =
      MakeArmCoefficients(arm, arm.m_arm_kg, arm.M_ext_kg, arm.b_damping_N_s_per_m, arm.tau_c_N_m);
  for (double theta : {-0.3, 0.0, 0.41}) {
    for (double omega : {-0.7, 0.0, 0.003, 1.2}) {
      EXPECT_EQ(ArmAngularAcceleration(c, theta, omega, 2.25), plant.AngularAcceleration(theta, omega, 2.25));
      EXPECT_EQ(plant.AngularAccelerationFromCos(std::cos(theta), omega, 2.25),
                plant.AngularAcceleration(theta, omega, 2.25));
    }
  }
}

// ---------------------------------------------------------------- a simulated recording

SimulationConfig LiftConfig(double M_ext_kg, double b, double tau_c) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.trajectory = LiftTrajectory{0.0, 30.0 * kDeg, 1.0, 0.1, 0.4};
  c.arm.M_ext_kg = M_ext_kg;
  c.arm.b_damping_N_s_per_m = b;
  c.arm.tau_c_N_m = tau_c;
  // First-order valves (X8): the MU pressures are continuous states, as a transducer sees them
  // (with ideal valves they step at every sample and the replay's linear interpolation lags
  // the hold by half a sample).
  c.fluid_valve.valve = ValveModel::kFirstOrder;
  c.fluid_valve.tau_s = 0.01;
  return c;
}

class RecordingSink : public TraceSink {
 public:
  explicit RecordingSink(int units) { recording.units = units; }
  void Record(const TraceSample& s) override {
    recording.t_s.push_back(s.t_s);
    recording.theta_rad.push_back(s.theta_rad);
    for (int i = 0; i < s.units; ++i) recording.pressure_pa.push_back(s.P_plus_actual_pa[i]);
    for (int i = 0; i < s.units; ++i) recording.pressure_pa.push_back(s.P_minus_actual_pa[i]);
    recording.line.push_back(static_cast<int>(recording.line.size()) + 2);
  }
  Recording recording;
};

Recording Simulated(const SimulationConfig& config, int every, double sigma_theta_deg, double sigma_p_pa,
                    unsigned seed) {
  RecordingSink sink(config.arm.units_per_bundle);
  Simulate(config, &sink);
  const Recording& full = sink.recording;
  Recording r;
  r.units = full.units;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int per = 2 * r.units;
  for (size_t k = 0; k < full.samples(); k += every) {
    r.t_s.push_back(full.t_s[k]);
    r.theta_rad.push_back(full.theta_rad[k] + sigma_theta_deg * kDeg * normal(rng));
    for (int j = 0; j < per; ++j) r.pressure_pa.push_back(full.pressure_pa[k * per + j] + sigma_p_pa * normal(rng));
    r.line.push_back(static_cast<int>(k));
  }
  SetPressureNoiseFloor(r);
  return r;
}

ReplayPlant PlantOf(const SimulationConfig& config) {
  ReplayPlant p;
  p.arm = config.arm;
  p.plus = BundleUnits(config.truth, config.arm.units_per_bundle);
  p.minus = p.plus;
  p.fam_rest_length_m = config.truth.geometry().l0_m;
  return p;
}

/// RMS and largest |replay - simulated| [deg] of the replay from the simulation's initial state (at rest).
std::pair<double, double> ReplayError(const ReplayPlant& plant, const Recording& r) {
  std::vector<double> theta(r.samples());
  double end[2];
  const PlantUnknowns q = plant.Nominal();
  ReplaySegment(plant, r, 0, r.samples() - 1, q.data(), r.theta_rad[0], 0.0, theta.data(), end);
  double sum = 0.0, worst = 0.0;
  for (size_t k = 0; k < r.samples(); ++k) {
    const double e = (theta[k] - r.theta_rad[k]) / kDeg;
    sum += e * e;
    worst = std::max(worst, std::abs(e));
  }
  return {std::sqrt(sum / static_cast<double>(r.samples())), worst};
}

TEST(Replay, TruePlantReproducesTheSimulatedTrace) {
  // First-order valves: the pressures are continuous and the replay (linear between 1 ms samples)
  // follows the simulator's angle far below the 0.02 deg sensor noise.
  const SimulationConfig config = LiftConfig(0.25, 5.0, 0.05);
  const auto [rms, worst] = ReplayError(PlantOf(config), Simulated(config, 1, 0.0, 0.0, 1));
  EXPECT_LT(rms, 0.002);
  EXPECT_LT(worst, 0.005);
  // Ideal valves: the simulator holds each sample's pressures, the replay interpolates them: half
  // a sample of lag, still at the noise level.
  SimulationConfig ideal = config;
  ideal.fluid_valve.valve = ValveModel::kIdeal;
  EXPECT_LT(ReplayError(PlantOf(ideal), Simulated(ideal, 1, 0.0, 0.0, 1)).first, 0.02);
  // A wrong load is visible: the replay's error grows well above the noise.
  ReplayPlant heavy = PlantOf(config);
  heavy.arm.M_ext_kg = 0.3;
  EXPECT_GT(ReplayError(heavy, Simulated(config, 1, 0.0, 0.0, 1)).first, 0.1);
  // Without friction in the replay the friction of the simulated plant shows too.
  ReplayPlant smooth = PlantOf(config);
  smooth.arm.tau_c_N_m = 0.0;
  EXPECT_GT(ReplayError(smooth, Simulated(config, 1, 0.0, 0.0, 1)).first, 0.02);
}

TEST(Replay, JetDerivativesEqualCentralDifferences) {
  const SimulationConfig config = LiftConfig(0.25, 5.0, 0.0);
  const Recording r = Simulated(config, 2, 0.0, 0.0, 1);
  const ReplayPlant plant = PlantOf(config);
  constexpr int kN = kUnknownCount + 2;
  using Jet = ceres::Jet<double, kN>;
  const PlantUnknowns q0 = {0.27, 0.52, 4.0, 0.08, 0.1, 1.03, 0.97, 0.0, 0.0, 0.5, 0.0};
  const size_t k0 = 200, k1 = 300;  // 0.4 s .. 0.6 s: the lift, the + bundle pressurized
  const double theta0 = r.theta_rad[k0], omega0 = 0.3;
  std::array<Jet, kUnknownCount> qj;
  for (int i = 0; i < kUnknownCount; ++i) qj[i] = Jet(q0[i], i);
  std::vector<Jet> theta(k1 - k0 + 1);
  Jet end[2];
  ReplaySegment(plant, r, k0, k1, qj.data(), Jet(theta0, kUnknownCount), Jet(omega0, kUnknownCount + 1), theta.data(),
                end);
  const auto evaluate = [&](int i, double step) {
    PlantUnknowns q = q0;
    double th = theta0, om = omega0;
    if (i < kUnknownCount) q[i] += step;
    if (i == kUnknownCount) th += step;
    if (i == kUnknownCount + 1) om += step;
    std::vector<double> out(k1 - k0 + 1);
    double e[2];
    ReplaySegment(plant, r, k0, k1, q.data(), th, om, out.data(), e);
    out.push_back(e[1]);
    return out;
  };
  for (int i = 0; i < kN; ++i) {
    const double h = 1e-5 * std::max(1.0, std::abs(i < kUnknownCount ? q0[i] : 1.0));
    const std::vector<double> up = evaluate(i, h), down = evaluate(i, -h);
    for (size_t k = 0; k < up.size(); k += 10) {
      const double fd = (up[k] - down[k]) / (2 * h);
      const double ad = k < theta.size() ? theta[k].v[i] : end[1].v[i];
      EXPECT_NEAR(ad, fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i << " sample " << k;
    }
  }
}

TEST(Identify, RecoversLoadDampingAndOffsetInsideItsIntervals) {
  // A plant with other load and damping than the nominal (0.25 kg, 5 N s/m), recorded at
  // 500 Hz with 0.02 deg and 500 Pa noise.
  const SimulationConfig truth = LiftConfig(0.31, 8.0, 0.0);
  const Recording r = Simulated(truth, 2, 0.02, 500.0, 7);
  const ReplayPlant nominal = PlantOf(LiftConfig(0.25, 5.0, 0.0));
  IdentificationOptions options;
  options.unknowns = {Unknown::kMExt, Unknown::kDamping, Unknown::kThetaOffset};
  options.pressure_noise_draws = 25;  // (100 by default; the Monte Carlo error of a std error ~14 %)
  const IdentificationResult result = IdentifyPlant(nominal, r, options);
  ASSERT_TRUE(result.converged) << result.termination;
  const std::vector<double> true_values = {0.31, 8.0, 0.0};
  for (size_t i = 0; i < true_values.size(); ++i) {
    // One recording: inside 3.29 standard errors (99.9 %); the 95 % coverage over 50 noise seeds
    // is measured once (docs/model.md section 18, the closing note of issue 31).
    EXPECT_LT(std::abs(result.value[i] - true_values[i]), 3.29 * result.std_error[i])
        << UnknownName(options.unknowns[i]) << " = " << result.value[i] << " +- " << result.std_error[i];
    EXPECT_GT(result.std_error[i], 0.0);
  }
  EXPECT_NEAR(result.value[0], 0.31, 0.05 * 0.31);
  EXPECT_NEAR(result.sigma_theta_estimate_deg, 0.02, 0.004);
  EXPECT_NEAR(result.correlation(0, 0), 1.0, 1e-12);
  // A determined estimate: no identifiability warning.
  EXPECT_TRUE(result.warnings.empty()) << result.warnings.front();
  // The pressure noise propagated (sigma_P from the negative readings, near the 500 Pa put in)
  // adds to the angle noise's covariance; it scales as sigma_P^2 (the same draws).
  EXPECT_NEAR(result.sigma_p_pa, 500.0, 50.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(result.covariance_pressure(i, i), 0.0);
    EXPECT_NEAR(result.covariance(i, i), result.covariance_white(i, i) + result.covariance_pressure(i, i),
                1e-12 * result.covariance(i, i));
  }
  // Half the noise: less than half the variance (the same draws; a quarter where the force is
  // linear in P, less where a reading near the vented MUs' floor of 4 sigma_P flips between 0
  // and the floor, which half the noise rarely does).
  IdentificationOptions quieter = options;
  quieter.sigma_p_pa = 0.5 * result.sigma_p_pa;
  const IdentificationResult half = IdentifyPlant(nominal, r, quieter);
  for (int i = 0; i < 3; ++i) {
    const double ratio = half.covariance_pressure(i, i) / result.covariance_pressure(i, i);
    EXPECT_GT(ratio, 0.0) << UnknownName(options.unknowns[i]);
    EXPECT_LT(ratio, 0.3) << UnknownName(options.unknowns[i]);
  }
  // The weights' common scale moves neither the estimate nor (sigma_theta from the residuals) the errors.
  options.sigma_theta_deg = 0.1;
  const IdentificationResult scaled = IdentifyPlant(nominal, r, options);
  for (size_t i = 0; i < true_values.size(); ++i) {
    EXPECT_NEAR(scaled.value[i], result.value[i], 1e-6 * (1.0 + std::abs(result.value[i])));
    EXPECT_NEAR(scaled.std_error[i], result.std_error[i], 1e-3 * result.std_error[i]);
    EXPECT_NEAR(scaled.covariance_white(i, i), result.covariance_white(i, i), 2e-3 * result.covariance_white(i, i));
  }
}

// ---------------------------------------------------------------- identifiability

TEST(Identify, WarnsNamingTheParameterTheRecordingDoesNotDetermine) {
  IdentificationResult r;
  r.unknowns = {Unknown::kMExt, Unknown::kDamping, Unknown::kThetaOffset, Unknown::kScaleEps};
  r.value = {0.33, 5.5e5, 0.2, 0.05};
  r.std_error = {0.01, 9e5, 0.01, 0.001};
  r.correlation = Eigen::MatrixXd::Identity(4, 4);
  r.correlation(0, 1) = r.correlation(1, 0) = -0.9995;
  const std::vector<std::string> w = IdentifiabilityWarnings(r);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("arm.b_damping_N_s_per_m: not identifiable: relative standard error 164 %"), std::string::npos)
      << w[0];
  EXPECT_NE(w[1].find("s_eps = 0.05 is at its bound"), std::string::npos) << w[1];
  EXPECT_NE(w[2].find("arm.M_ext_kg and arm.b_damping_N_s_per_m: correlation -0.9995"), std::string::npos) << w[2];
  // Below every threshold: none; the offset's is absolute (deg), a singular covariance is named.
  r.value = {0.33, 5.5, 0.0, 0.9};
  r.std_error = {0.16, 2.7, 0.9, 0.001};
  r.correlation(0, 1) = r.correlation(1, 0) = -0.98;
  EXPECT_TRUE(IdentifiabilityWarnings(r).empty());
  r.std_error[2] = 1.2;
  r.std_error[3] = std::nan("");
  const std::vector<std::string> w2 = IdentifiabilityWarnings(r);
  ASSERT_EQ(w2.size(), 2u);
  EXPECT_NE(w2[0].find("theta_offset_deg: not identifiable: standard error 1.2 deg"), std::string::npos) << w2[0];
  EXPECT_NE(w2[1].find("s_eps: not identifiable: the covariance is singular"), std::string::npos) << w2[1];
}

TEST(Identify, DampingOfAnArmAtRestIsNotIdentifiableAndSaysSo) {
  // A held arm (no motion): the damping torque b r^2 omega is 0 throughout, the recording
  // carries nothing on b, while the load balances the measured pressures' torque.
  SimulationConfig still = LiftConfig(0.31, 8.0, 0.0);
  still.trajectory = LiftTrajectory{20.0 * kDeg, 20.0 * kDeg, 0.3, 0.1, 0.2};
  const Recording r = Simulated(still, 2, 0.02, 500.0, 11);
  IdentificationOptions options;
  options.unknowns = {Unknown::kMExt, Unknown::kDamping};
  options.pressure_noise_draws = 10;
  options.max_iterations = 20;
  const IdentificationResult result = IdentifyPlant(PlantOf(LiftConfig(0.25, 5.0, 0.0)), r, options);
  bool named = false;
  for (const std::string& w : result.warnings) named = named || w.rfind("arm.b_damping_N_s_per_m", 0) == 0;
  EXPECT_TRUE(named) << "b = " << result.value[1] << " +- " << result.std_error[1] << ", " << result.warnings.size()
                     << " warnings";
  for (const std::string& w : result.warnings) EXPECT_EQ(w.find("arm.M_ext_kg:"), std::string::npos) << w;
}

// ---------------------------------------------------------------- section 17 unknowns

TEST(Identify, ResistiveParametersOfAFixedEndBundle) {
  // The true MUs resist in compression (X25, X26: k_0 200 N, k_1 2e-4 N/Pa, delta_c 0.04, k_c
  // 50 N); the nominal actuator's block is off by a factor 2 on k_0 and k_c. In a 30 deg lift the
  // vented + MUs are compressed past delta_c (strain 0.16): k_0 and k_c are both seen.
  ResistiveParameters true_block{200.0, 2e-4, 0.04, 50.0};
  SimulationConfig truth = LiftConfig(0.25, 5.0, 0.0);
  truth.truth = truth.truth.WithResistance(true_block);
  const Recording r = Simulated(truth, 2, 0.02, 500.0, 5);
  SimulationConfig nominal = LiftConfig(0.25, 5.0, 0.0);
  nominal.truth = nominal.truth.WithResistance(ResistiveParameters{100.0, 2e-4, 0.04, 25.0});
  ReplayPlant plant = PlantOf(nominal);
  EXPECT_EQ(plant.Nominal()[static_cast<int>(Unknown::kResistiveK0)], 100.0);
  IdentificationOptions options;
  options.unknowns = {Unknown::kResistiveK0, Unknown::kResistiveKc};
  options.pressure_noise_draws = 25;
  const IdentificationResult result = IdentifyPlant(plant, r, options);
  ASSERT_TRUE(result.converged) << result.termination;
  const std::vector<double> true_values = {200.0, 50.0};
  for (size_t i = 0; i < true_values.size(); ++i) {
    EXPECT_NEAR(result.value[i], true_values[i], 0.05 * true_values[i]) << UnknownName(options.unknowns[i]);
    EXPECT_LT(std::abs(result.value[i] - true_values[i]), 3.29 * result.std_error[i])
        << UnknownName(options.unknowns[i]) << " = " << result.value[i] << " +- " << result.std_error[i];
  }
  // A tendon mounting on both bundles: R = 0, the resistive parameters cannot be estimated.
  plant.fixed_end = {false, false};
  EXPECT_THROW(IdentifyPlant(plant, r, options), InputError);
}

// ---------------------------------------------------------------- the reader

std::string Header() { return "t_s,theta_deg,P_plus_1_kPa,P_plus_2_kPa,P_minus_1_kPa,P_minus_2_kPa,note\n"; }

TEST(RecordingCsv, ReadsUnitsExtraColumnsAndNegativeGauge) {
  const Recording r =
      ParseRecordingCsv(Header() + "0,1.5,100,-0.4,0,0,a\n0.002,1.6,101,0,0,2.5,7\n0.003,1.7,102,0,0,2,8\n", "rec.csv");
  ASSERT_EQ(r.units, 2);
  ASSERT_EQ(r.samples(), 3u);
  EXPECT_DOUBLE_EQ(r.theta_rad[1], 1.6 * kDeg);
  EXPECT_DOUBLE_EQ(r.Pressure(0, 0), 100e3);
  EXPECT_DOUBLE_EQ(r.pressure_pa[1], -400.0);  // kept as read
  EXPECT_EQ(r.Pressure(0, 1), 0.0);            // counts as 0 for the force
  EXPECT_DOUBLE_EQ(r.Pressure(1, 3), 2.5e3);
  ASSERT_EQ(r.extra_columns.size(), 1u);
  EXPECT_EQ(r.extra_columns[0], "note");
  EXPECT_TRUE(std::isnan(r.extra_values[0][0]));
  EXPECT_EQ(r.extra_values[0][1], 7.0);
  const Recording psi = ParseRecordingCsv("t_s,theta_deg,P_plus_1_psi,P_minus_1_bar\n0,0,1,1\n1,0,1,1\n", "p.csv");
  EXPECT_NEAR(psi.Pressure(0, 0), 6894.757293168361, 1e-9);
  EXPECT_EQ(psi.Pressure(0, 1), 1e5);
}

void ExpectRefused(const std::string& text, const std::vector<std::string>& parts) {
  try {
    ParseRecordingCsv(text, "rec.csv");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(RecordingCsv, RefusesNaNGapsDuplicatesAndWrongMuCounts) {
  ExpectRefused(Header() + "0,1,1,1,1,1,x\n0.001,nan,1,1,1,1,x\n", {"rec.csv:3", "theta_deg", "nan"});
  ExpectRefused(Header() + "0,1,1,1,1,1,x\n0.001,1,,1,1,1,x\n", {"rec.csv:3", "missing value", "P_plus_1_kPa"});
  ExpectRefused(Header() + "0,1,1,1,1,1,x\n0,1,1,1,1,1,x\n", {"rec.csv:3", "repeats"});
  ExpectRefused(Header() + "0,1,1,1,1,1,x\n0.002,1,1,1,1,1,x\n0.001,1,1,1,1,1,x\n", {"rec.csv:4", "decreases"});
  ExpectRefused(Header() + "0,1,1,1,1,1,x\n0.001,1,1,1,1,1,x\n0.002,1,1,1,1,1,x\n0.5,1,1,1,1,1,x\n",
                {"rec.csv:5", "gap"});
  ExpectRefused("t_s,theta_deg,P_plus_1_Pa,P_plus_2_Pa,P_minus_1_Pa\n0,0,0,0,0\n", {"rec.csv:1", "wrong MU count"});
  ExpectRefused("t_s,theta_deg,P_plus_1_Pa,P_plus_3_Pa,P_minus_1_Pa,P_minus_2_Pa\n0,0,0,0,0,0\n",
                {"rec.csv:1", "wrong MU count"});
  ExpectRefused("t_s,theta_deg,P_plus_1_atm,P_minus_1_Pa\n0,0,0,0\n", {"rec.csv:1", "known unit"});
  ExpectRefused("t_s,P_plus_1_Pa,P_minus_1_Pa\n0,0,0\n", {"theta_deg"});
  ExpectRefused(Header() + "0,1,1,1,1,1\n", {"rec.csv:2", "expected 7 cells"});
  // The plant's MU count is checked against the recording's.
  const Recording r = ParseRecordingCsv(Header() + "0,1,1,1,1,1,x\n0.001,1,1,1,1,1,x\n", "rec.csv");
  ReplayPlant three;
  three.plus = BundleUnits(testing::LatexActuator(), 3);
  three.minus = three.plus;
  try {
    PredictRecording(three, r, three.Nominal());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wrong MU count"), std::string::npos);
  }
}

}  // namespace
}  // namespace famvr
