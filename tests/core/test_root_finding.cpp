// SafeguardedNewton (core/root_finding.h), the bracketed Newton method of every pressure
// solve: its result against closed-form roots, and the early stop after a small Newton step
// (newton_step_accept_relative, issue 12) saving an evaluation without losing accuracy.

#include "core/root_finding.h"

#include <gtest/gtest.h>

#include <cmath>

namespace famvr {
namespace {

// f(x) = x^2 - 2 on [0, 2]: increasing, root sqrt(2).
RootResult SolveSqrt2(double x0, double accept) {
  RootOptions options;
  options.x_relative_tolerance = 1e-10;
  options.newton_step_accept_relative = accept;
  return SafeguardedNewton(
      [](double x, double* dfdx) {
        *dfdx = 2.0 * x;
        return x * x - 2.0;
      },
      0.0, 2.0, x0, options);
}

TEST(SafeguardedNewton, FindsTheClosedFormRootFromAnyStart) {
  for (double x0 : {0.0, 0.1, 1.0, 1.9, 2.0}) {
    const RootResult r = SolveSqrt2(x0, 0.0);
    EXPECT_TRUE(r.converged) << x0;
    EXPECT_NEAR(r.x, std::sqrt(2.0), 1e-12) << x0;
  }
}

TEST(SafeguardedNewton, SmallNewtonStepEndsTheSolveOneEvaluationEarlierAndAsAccurate) {
  // A warm start 1e-7 from the root: the first Newton step (~1e-7 |x|) is below 1e-6 |x|, so the
  // solve stops after one evaluation; the error left, ~(1e-7)^2 / (2 sqrt 2) |x|, is ~1e-15.
  const double x0 = std::sqrt(2.0) * (1.0 + 1e-7);
  const RootResult off = SolveSqrt2(x0, 0.0);
  const RootResult on = SolveSqrt2(x0, 1e-6);
  EXPECT_EQ(on.iterations, 1);
  EXPECT_EQ(off.iterations, on.iterations + 1);
  EXPECT_TRUE(on.converged);
  EXPECT_NEAR(on.x, std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(off.x, std::sqrt(2.0), 1e-14);
}

TEST(SafeguardedNewton, LargeStepsAndBisectionsDoNotEndTheSolveEarly) {
  // From 0.1 the first steps are large (and from 0 a bisection, the slope being 0): the early stop
  // must wait for a small Newton step, so the root is still found to the tolerance.
  for (double x0 : {0.0, 0.1, 1.9}) {
    const RootResult r = SolveSqrt2(x0, 1e-6);
    EXPECT_GT(r.iterations, 2) << x0;
    EXPECT_NEAR(r.x, std::sqrt(2.0), 1e-11) << x0;
  }
}

}  // namespace
}  // namespace famvr
