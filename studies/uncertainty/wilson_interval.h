#pragma once
// Wilson score interval of a binomial proportion (docs/model.md section 15, X17): k successes
// in n trials, z = 1.959963984540054 for 95 %:
//
//     center = (p + z^2 / (2 n)) / (1 + z^2 / n),   half = z sqrt(p (1 - p) / n + z^2 / (4 n^2)) / (1 + z^2 / n)
//
// with p = k / n; [center - half, center + half] (clamped to [0, 1]). At k = 0 the upper
// bound is z^2 / (n + z^2).

#include <algorithm>
#include <cmath>

namespace famvr {

struct ProportionInterval {
  double p = 0.0;     ///< k / n
  double low = 0.0;   ///< lower Wilson bound
  double high = 0.0;  ///< upper Wilson bound
};

inline constexpr double kWilsonZ95 = 1.959963984540054;

inline ProportionInterval WilsonInterval(long successes, long trials, double z = kWilsonZ95) {
  if (trials <= 0) return {NAN, 0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double center = (p + z2 / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denominator;
  return {p, std::max(0.0, center - half), std::min(1.0, center + half)};
}

}  // namespace famvr
