#pragma once
// Quantiles for confidence intervals of fitted curves (no Boost.Math dependency).

namespace famvr {

/// Phi^-1(p): the standard normal quantile, 0 < p < 1 (bisection on erfc, ~1e-14 absolute).
double NormalQuantile(double p);

/// The quantile t_{p, dof} of Student's t distribution with `dof` >= 1 degrees of
/// freedom, 0 < p < 1. CDF through the regularized incomplete beta function
/// I_x(dof / 2, 1 / 2) (continued fraction), inverted by bisection.
double StudentTQuantile(double p, double dof);

/// Student's t cumulative distribution function.
double StudentTCdf(double t, double dof);

}  // namespace famvr
