#pragma once
// Bracketed, derivative-aided scalar root finding (docs/model.md section 6:
// "a bracketed, derivative-aided method; never return NaN").

#include <algorithm>
#include <cmath>

namespace famvr {

struct RootOptions {
  double x_relative_tolerance = 1e-10;  ///< stop when a step is below this times |x|
  double f_absolute_tolerance = 0.0;    ///< stop when |f(x)| <= this
  /// Also stop after a Newton step (inside the bracket, positive slope) of at most this times |x|:
  /// Newton converges quadratically, so the error left after it is of the order of that step
  /// squared over |x| (relative error ~1e-12 for 1e-6). 0: off (every solve ends on x_relative_tolerance).
  double newton_step_accept_relative = 0.0;
  int max_iterations = 100;
};

struct RootResult {
  double x = 0.0;
  int iterations = 0;
  bool converged = false;
};

/// Root of a non-decreasing f on [lo, hi] with f(lo) < 0 <= f(hi): Newton steps
/// when they stay inside the current bracket and the slope is positive,
/// bisection otherwise (the "rtsafe" scheme). fn(x, &dfdx) returns f(x).
/// Starts at x0 (clamped into the bracket; the midpoint when x0 is not finite).
/// The result always lies in [lo, hi] and is never NaN.
template <typename Fn>
RootResult SafeguardedNewton(Fn&& fn, double lo, double hi, double x0, const RootOptions& options = {}) {
  RootResult result;
  double x = std::isfinite(x0) ? std::clamp(x0, lo, hi) : 0.5 * (lo + hi);
  for (int it = 1; it <= options.max_iterations; ++it) {
    result.iterations = it;
    double dfdx = 0.0;
    const double f = fn(x, &dfdx);
    if (std::abs(f) <= options.f_absolute_tolerance) {
      result.converged = true;
      break;
    }
    if (f < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    double next = x - f / dfdx;
    const bool newton = dfdx > 0.0 && next > lo && next < hi;
    if (!newton) next = 0.5 * (lo + hi);
    const double step = std::abs(next - x);
    x = next;
    if (step <= options.x_relative_tolerance * std::abs(x) || hi - lo <= options.x_relative_tolerance * std::abs(x) ||
        (newton && step <= options.newton_step_accept_relative * std::abs(x))) {
      result.converged = true;
      break;
    }
  }
  result.x = x;
  return result;
}

}  // namespace famvr
