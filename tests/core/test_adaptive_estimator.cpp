// The adaptive recruitment law (docs/model.md section 19, X32-X40): the P^-1-metric projection
// against a brute-force search, the estimator's convergence to known scales on a lift, its bounds
// and forgetting under a mid-run change of the plant, and the sensor's noise statistics.

#include "core/adaptive_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/pid_controller.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// A lift 0 -> 40 deg in 3 s with short holds: the strain sweeps 0 .. 0.22 and the pressure the
/// whole range, so both scales are excited (persistent excitation, X35).
SimulationConfig Lift(double s_F, double s_eps, RecruitmentScheme scheme = RecruitmentScheme::kBatch) {
  SimulationConfig c;
  c.truth = testing::LatexActuator();
  c.controller_model.s_F = s_F;
  c.controller_model.s_eps = s_eps;
  c.scheme = scheme;
  c.trajectory.theta_start_rad = 0.0;
  c.trajectory.theta_end_rad = 40.0 * kDeg;
  c.trajectory.duration_s = 3.0;
  c.trajectory.hold_before_s = 0.3;
  c.trajectory.hold_after_s = 0.5;
  c.adaptation.enabled = true;
  return c;
}

TEST(AdaptiveProjection, IsTheClosestBoxPointInTheInverseCovarianceMetric) {
  // Brute force over a fine grid of the box: no grid point is closer in (z - x)^T P^-1 (z - x).
  Eigen::Matrix2d P;
  P << 2.0, 1.5, 1.5, 1.5;  // positive definite, strongly correlated
  const Eigen::Matrix2d W = P.inverse();
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(1.8, 1.0), Eigen::Vector2d(0.2, 1.7), Eigen::Vector2d(1.6, 0.4),
                                   Eigen::Vector2d(1.0, 1.6), Eigen::Vector2d(2.5, 2.5)}) {
    const Eigen::Vector2d z = AdaptiveEstimator::ProjectOntoBox(x, P, 0.5, 1.5);
    const double cost = (z - x).dot(W * (z - x));
    EXPECT_TRUE(z(0) >= 0.5 && z(0) <= 1.5 && z(1) >= 0.5 && z(1) <= 1.5);
    double best = 1e300;
    for (int i = 0; i <= 400; ++i) {
      for (int j = 0; j <= 400; ++j) {
        const Eigen::Vector2d g(0.5 + i / 400.0, 0.5 + j / 400.0);
        best = std::min(best, (g - x).dot(W * (g - x)));
      }
    }
    EXPECT_LE(cost, best + 1e-9) << x.transpose();
    EXPECT_GE(cost, best - 1e-3) << x.transpose();
  }
  // Inside the box: unchanged; P = I: the componentwise clamp.
  EXPECT_EQ(AdaptiveEstimator::ProjectOntoBox(Eigen::Vector2d(1.1, 0.9), P, 0.5, 1.5), Eigen::Vector2d(1.1, 0.9));
  EXPECT_EQ(AdaptiveEstimator::ProjectOntoBox(Eigen::Vector2d(2.0, 0.1), Eigen::Matrix2d::Identity(), 0.5, 1.5),
            Eigen::Vector2d(1.5, 0.5));
}

TEST(AdaptiveTorqueModel, GradientMatchesCentralDifferencesOfTheForce) {
  // X34: d F / d s by Jets equals a central difference of the same force in s_F and s_eps.
  const Actuator model = testing::LatexActuator();
  const PressureTerms<double> terms = model.AtPressure(300e3);
  for (double strain : {0.0, 0.1, 0.2}) {
    using Jet = ceres::Jet<double, 2>;
    const Jet f = ScaledUnitForce(model, terms, strain, Jet(1.05, 0), Jet(0.95, 1));
    const double h = 1e-6;
    const double dF = (ScaledUnitForce(model, terms, strain, 1.05 + h, 0.95) -
                       ScaledUnitForce(model, terms, strain, 1.05 - h, 0.95)) /
                      (2 * h);
    const double dE = (ScaledUnitForce(model, terms, strain, 1.05, 0.95 + h) -
                       ScaledUnitForce(model, terms, strain, 1.05, 0.95 - h)) /
                      (2 * h);
    EXPECT_NEAR(f.v(0), dF, 1e-6 * std::max(1.0, std::abs(dF)));
    EXPECT_NEAR(f.v(1), dE, 1e-6 * std::max(1.0, std::abs(dE)));
    // At the true scales the model is the true actuator: F_fit,c / s_F with F_fit,c = s_F F_fit.
    const Actuator scaled = model.WithScaledFits(1.05, 0.95);
    EXPECT_NEAR(ScaledUnitForce(scaled, scaled.AtPressure(300e3), strain, 1.05, 0.95), model.Force(300e3, strain),
                1e-9 * std::max(1.0, model.Force(300e3, strain)));
  }
  // At eps = 0 the force does not depend on s_eps (why a hold at theta = 0 cannot excite it).
  using Jet = ceres::Jet<double, 2>;
  EXPECT_EQ(ScaledUnitForce(model, terms, 0.0, Jet(1.0, 0), Jet(1.0, 1)).v(1), 0.0);
}

TEST(AdaptiveEstimator, ConvergesToKnownScalesOnAPersistentlyExcitingLift) {
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    for (const auto& [s_F, s_eps] : {std::pair{1.1, 0.9}, std::pair{0.85, 1.15}}) {
      ClosedLoopSimulation sim(Lift(s_F, s_eps, scheme));
      while (!sim.done()) sim.Step();
      const AdaptiveEstimator& e = sim.adaptive()->estimator();
      EXPECT_NEAR(e.s_F(), s_F, 0.01 * s_F) << s_F << " " << s_eps;
      EXPECT_NEAR(e.s_eps(), s_eps, 0.01 * s_eps) << s_F << " " << s_eps;
      EXPECT_GT(e.updates(), 0);
    }
  }
}

TEST(AdaptiveEstimator, EstimatesTheFitErrorNotTheMarginCsfOnTop) {
  // X34: with c_SF = 1.1 the controller's free strain is s_eps c_SF eps_fit; the estimate is s_eps
  // (the margin stays applied on top, X38), not s_eps c_SF.
  SimulationConfig c = Lift(1.1, 0.9);
  c.controller_model.c_SF = 1.1;
  const SimulationResult r = Simulate(c);
  EXPECT_EQ(r.steps, 3800);
  EXPECT_GE(r.switches_plus, 1);  // it crosses a transition
  EXPECT_NEAR(r.s_F_hat_final, 1.1, 0.011);
  EXPECT_NEAR(r.s_eps_hat_final, 0.9, 0.009);
}

TEST(AdaptiveEstimator, BoundsAndForgettingHoldUnderAStepChangeOfThePlant) {
  // The plant's fits change mid-lift: F_fit / 1.1, eps_fit / 0.9, i.e. the controller's model
  // becomes s_F = 1.1, s_eps = 0.9 too big / small. With forgetting the estimates follow; in a
  // narrow box they stay inside it and end on its bound.
  SimulationConfig c = Lift(1.0, 1.0);
  c.trajectory.duration_s = 6.0;
  c.adaptation.parameters.forgetting = 0.999;
  for (const double box : {0.5, 0.04}) {
    c.adaptation.parameters.s_min = 1.0 - box;
    c.adaptation.parameters.s_max = 1.0 + box;
    ClosedLoopSimulation sim(c);
    bool changed = false;
    double before_F = 0.0, before_eps = 0.0;
    while (!sim.done()) {
      if (!changed && sim.Result().simulated_time_s >= 3.0) {
        before_F = sim.adaptive()->estimator().s_F();
        before_eps = sim.adaptive()->estimator().s_eps();
        sim.ScalePlantFits(1.0 / 1.1, 1.0 / 0.9);
        changed = true;
      }
      sim.Step();
      const AdaptiveEstimator& e = sim.adaptive()->estimator();
      ASSERT_TRUE(e.s_F() >= 1.0 - box && e.s_F() <= 1.0 + box) << e.s_F();
      ASSERT_TRUE(e.s_eps() >= 1.0 - box && e.s_eps() <= 1.0 + box) << e.s_eps();
    }
    const AdaptiveEstimator& e = sim.adaptive()->estimator();
    EXPECT_NEAR(before_F, 1.0, 0.005);
    EXPECT_NEAR(before_eps, 1.0, 0.005);
    if (box > 0.1) {
      EXPECT_NEAR(e.s_F(), 1.1, 0.011);
      EXPECT_NEAR(e.s_eps(), 0.9, 0.009);
    } else {
      // The truth (1.1, 0.9) is outside the box: the estimate ends on its boundary, s_eps at the
      // bound nearest its truth (s_F follows from the correlation of the two, X36).
      EXPECT_DOUBLE_EQ(e.s_eps(), 0.96) << e.s_F();
      const bool on_boundary = std::abs(e.s_F() - 0.96) < 1e-12 || std::abs(e.s_F() - 1.04) < 1e-12;
      EXPECT_TRUE(on_boundary || std::abs(e.s_eps() - 0.96) < 1e-12) << e.s_F() << " " << e.s_eps();
    }
  }
}

TEST(AdaptiveEstimator, DeadZoneLargerThanEveryErrorFreezesTheEstimates) {
  SimulationConfig c = Lift(1.1, 0.9);
  c.adaptation.parameters.dead_zone_N_m = 1e3;  // X37: no update ever
  const SimulationResult r = Simulate(c);
  EXPECT_EQ(r.estimator_updates, 0);
  EXPECT_EQ(r.s_F_hat_final, 1.0);
  EXPECT_EQ(r.s_eps_hat_final, 1.0);
  // Then the run is the non-adaptive one's, bit for bit (X38 rebuilds the models unchanged).
  SimulationConfig off = c;
  off.adaptation.enabled = false;
  const SimulationResult plain = Simulate(off);
  EXPECT_EQ(r.IAE_rad_s, plain.IAE_rad_s);
  EXPECT_EQ(r.efficiency, plain.efficiency);
  EXPECT_EQ(r.switches_plus, plain.switches_plus);
}

TEST(DerivativeFilter, FollowsTheFirstOrderRecursionOnARamp) {
  // X41 with K_D only: e_k = c k Ts gives raw derivative c for k >= 1 (0 at k = 0), and
  // D_k = c (1 - (1 - a)^k), a = 1 - exp(-2 pi f Ts).
  const double Ts = 1e-3, f = 10.0, slope = 0.3, kd = 47.0;
  PidController pid(PidGains{0.0, 0.0, kd}, Ts);
  pid.SetDerivativeFilter(f);
  const double a = 1.0 - std::exp(-2.0 * std::numbers::pi * f * Ts);
  EXPECT_EQ(pid.Update(0.0), 0.0);
  for (int k = 1; k <= 200; ++k) {
    EXPECT_NEAR(pid.Update(slope * k * Ts), kd * slope * (1.0 - std::pow(1.0 - a, k)), 1e-9) << k;
  }
  PidController raw(PidGains{0.0, 0.0, kd}, Ts);
  raw.SetDerivativeFilter(0.0);  // off: E17 exactly
  raw.Update(0.0);
  EXPECT_DOUBLE_EQ(raw.Update(slope * Ts), kd * slope);
}

TEST(AdaptiveEstimator, Figure10LiftWithEncoderNoiseDoesNotChatterAndEstimatesWithin2Percent) {
  // Acceptance (issue 32): 0.01 deg rms angle noise at 1 kHz on Figure 10's lift (0 -> 42 deg in
  // 20 s), s_F = 1.1 and s_eps = 0.9 unknown, c_SF = 1; with E17's derivative filtered at 10 Hz
  // (X41) and a 10 % hysteresis band (X1-X3) the lift is chatter-free, and the estimates end
  // within 2 % of the truth.
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    SimulationConfig c = Lift(1.1, 0.9, scheme);
    c.trajectory.theta_end_rad = 42.0 * kDeg;
    c.trajectory.duration_s = 20.0;
    c.trajectory.hold_before_s = 0.5;
    c.trajectory.hold_after_s = 2.0;
    c.sensor.sigma_theta_rad = 0.01 * kDeg;
    c.sensor.derivative_filter_hz = 10.0;
    c.switching.hysteresis = 0.1;
    const SimulationResult r = Simulate(c);
    EXPECT_FALSE(r.chatter);
    EXPECT_NEAR(r.s_F_hat_final, 1.1, 0.02 * 1.1);
    EXPECT_NEAR(r.s_eps_hat_final, 0.9, 0.02 * 0.9);
    EXPECT_GT(r.switches_plus, 1);  // it does cross the transitions
  }
}

TEST(AngleSensor, NoiseIsStandardNormalAndAPureFunctionOfSeedAndSample) {
  const long n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (long k = 0; k < n; ++k) {
    const double z = CounterNormal(7, static_cast<std::uint64_t>(k));
    sum += z;
    sum_sq += z * z;
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(static_cast<double>(n)));       // 5 standard errors
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / static_cast<double>(n)));  // var of s^2 = 2 / n
  EXPECT_EQ(CounterNormal(7, 12345), CounterNormal(7, 12345));
  EXPECT_NE(CounterNormal(7, 12345), CounterNormal(8, 12345));
  AngleSensor s;
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.Measure(0.123456789, 3), 0.123456789);
  s.resolution_rad = 0.01 * kDeg;  // X40: rounding to the resolution
  EXPECT_DOUBLE_EQ(s.Measure(0.0126 * kDeg, 0), 0.01 * kDeg);
  EXPECT_DOUBLE_EQ(s.Measure(0.0151 * kDeg, 0), 0.02 * kDeg);
}

}  // namespace
}  // namespace famvr
