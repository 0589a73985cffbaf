// The NLopt wrapper finds known optima through the code path the tuner uses.

#include "studies/tuning/nlopt_minimizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace famvr {
namespace {

/// Shifted, scaled quadratic with minimum 3 at `center`.
double Quadratic(const std::vector<double>& x, const std::vector<double>& center) {
  double f = 3.0;
  for (size_t i = 0; i < x.size(); ++i) f += (i + 1.0) * (x[i] - center[i]) * (x[i] - center[i]);
  return f;
}

MinimizerOptions Box3() {
  MinimizerOptions o;
  o.lower = {0.0, -5.0, 10.0};
  o.upper = {4.0, 5.0, 50.0};
  o.start = {0.5, 4.0, 45.0};
  o.max_evaluations = 400;
  o.x_tolerance_relative = 1e-8;
  o.f_tolerance_relative = 1e-12;
  return o;
}

TEST(NloptMinimizer, LocalMethodsFindAnInteriorOptimum) {
  const std::vector<double> center{1.3, -2.2, 31.0};
  // The two methods the tuner recommends (Nelder-Mead can stall on a bound, COBYLA is slow here).
  for (const char* algorithm : {"LN_BOBYQA", "LN_SBPLX"}) {
    MinimizerOptions o = Box3();
    o.algorithm = algorithm;
    o.local_algorithm = algorithm;
    const MinimizerSummary s = MinimizeBounded([&](const std::vector<double>& x) { return Quadratic(x, center); }, o);
    ASSERT_EQ(s.best_x.size(), 3u) << algorithm;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(s.best_x[i], center[i], 1e-3 * std::max(1.0, std::abs(center[i]))) << algorithm;
    EXPECT_NEAR(s.best_objective, 3.0, 1e-5) << algorithm;
    EXPECT_EQ(static_cast<int>(s.history.size()), s.evaluations);
    EXPECT_LE(s.evaluations, o.max_evaluations);
  }
}

TEST(NloptMinimizer, OptimumOutsideTheBoxLandsOnTheBound) {
  const std::vector<double> center{6.0, -2.0, 5.0};  // x0 above, x2 below the box
  const MinimizerSummary s =
      MinimizeBounded([&](const std::vector<double>& x) { return Quadratic(x, center); }, Box3());
  EXPECT_NEAR(s.best_x[0], 4.0, 1e-6);
  EXPECT_NEAR(s.best_x[1], -2.0, 1e-3);
  EXPECT_NEAR(s.best_x[2], 10.0, 1e-6);
}

TEST(NloptMinimizer, GlobalThenPolishEscapesALocalMinimum) {
  // Two wells in 1-D: a shallow one near the start, the deep one far away.
  const auto f = [](const std::vector<double>& x) {
    const double a = x[0] - 1.0, b = x[0] - 8.0;
    return std::min(a * a + 1.0, 2.0 * b * b);
  };
  MinimizerOptions o;
  o.lower = {0.0};
  o.upper = {10.0};
  o.start = {1.0};
  o.algorithm = "GN_DIRECT_L";
  o.max_evaluations = 300;
  const MinimizerSummary global = MinimizeBounded(f, o);
  EXPECT_NEAR(global.best_x[0], 8.0, 1e-3);
  EXPECT_NE(global.algorithm.find("GN_DIRECT_L"), std::string::npos);
  // A single local start stays in the shallow well: the test can tell them apart.
  o.algorithm = "LN_BOBYQA";
  const MinimizerSummary local = MinimizeBounded(f, o);
  EXPECT_NEAR(local.best_x[0], 1.0, 1e-2);
}

TEST(NloptMinimizer, SeededMultiStartIsDeterministicAndFindsTheOptimum) {
  const std::vector<double> center{2.0, 1.0, 20.0};
  MinimizerOptions o = Box3();
  o.starts = 4;
  o.seed = 42;
  o.max_evaluations = 200;
  const auto f = [&](const std::vector<double>& x) { return Quadratic(x, center); };
  const MinimizerSummary a = MinimizeBounded(f, o);
  const MinimizerSummary b = MinimizeBounded(f, o);
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.evaluations, b.evaluations);
  // Not "no worse than the start" (the start is evaluated first, so that cannot fail):
  // the known minimum 3 at the center (center[2] = 20 is inside [10, 50]).
  EXPECT_NEAR(a.best_objective, 3.0, 1e-4);
  ASSERT_EQ(a.best_x.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.best_x[i], center[i], 1e-2 * std::max(1.0, std::abs(center[i])));
}

TEST(NloptMinimizer, InvalidOptionsAreRejected) {
  const auto f = [](const std::vector<double>& x) { return x[0] * x[0]; };
  MinimizerOptions o;
  o.lower = {1.0};
  o.upper = {0.0};
  o.start = {0.5};
  EXPECT_THROW(MinimizeBounded(f, o), std::invalid_argument);  // reversed bounds
  o.lower = {0.0};
  o.upper = {1.0};
  o.start = {2.0};
  EXPECT_THROW(MinimizeBounded(f, o), std::invalid_argument);  // start outside
  o.start = {0.5};
  o.algorithm = "LN_WHATEVER";
  EXPECT_THROW(MinimizeBounded(f, o), std::invalid_argument);
  o.algorithm = "LD_LBFGS";
  EXPECT_THROW(MinimizeBounded(f, o), std::invalid_argument);  // needs gradients
  o.algorithm = "LN_BOBYQA";
  o.lower.clear();
  o.upper.clear();
  o.start.clear();
  EXPECT_THROW(MinimizeBounded(f, o), std::invalid_argument);  // no variables
}

}  // namespace
}  // namespace famvr
