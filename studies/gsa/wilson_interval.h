#pragma once
// The Wilson score interval of a binomial proportion (docs/model.md X17): the
// chatter probability k / n of a set of runs with its 95 % interval
//
//   center = (p + z^2 / (2n)) / (1 + z^2 / n),
//   half   = z / (1 + z^2 / n) sqrt(p (1 - p) / n + z^2 / (4 n^2)),   z = 1.959964 (95 %).

#include <cmath>
#include <cstddef>

namespace famvr {

struct ProportionInterval {
  double p = 0.0, low = 0.0, high = 0.0;
  size_t successes = 0, trials = 0;
};

inline ProportionInterval WilsonInterval(size_t successes, size_t trials, double z = 1.959963984540054) {
  ProportionInterval r;
  r.successes = successes;
  r.trials = trials;
  if (trials == 0) {
    r.p = r.low = r.high = std::nan("");
    return r;
  }
  const double n = static_cast<double>(trials);
  r.p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double center = (r.p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(r.p * (1.0 - r.p) / n + z2 / (4.0 * n * n));
  r.low = successes == 0 ? 0.0 : std::fmax(0.0, center - half);
  r.high = successes == trials ? 1.0 : std::fmin(1.0, center + half);
  return r;
}

}  // namespace famvr
