#pragma once
// The Wilson score interval of a binomial proportion (docs/model.md section 15, X17): k
// successes in n trials (a chatter probability over draws, a jump-up probability over draws),
// z = 1.959963984540054 for 95 %:
//
//     center = (p + z^2 / (2 n)) / (1 + z^2 / n),   half = z sqrt(p (1 - p) / n + z^2 / (4 n^2)) / (1 + z^2 / n)
//
// with p = k / n, [center - half, center + half]; exactly 0 at k = 0 and 1 at k = n (where the
// upper bound at k = 0 is z^2 / (n + z^2)). No trials: p, low and high are NaN (written null).
// The one interval of the sampling layer, used by famvr gsa and the uncertainty commands.
//
// Where a decision needs a guaranteed bound (X18, the safe c_SF of X24), the one-sided
// Clopper-Pearson upper bound at confidence 1 - a (Boost.Math, binomial_distribution::
// find_upper_bound_on_p, the exact interval): the p_U with P(K <= k | n, p_U) = a, so that
// P(p <= p_U) >= 1 - a for every p; at k = 0 it is 1 - a^(1/n), at k = n it is 1. Its coverage
// is at least 1 - a whatever p and n (the Wilson interval's is only about 95 % on average).

#include <boost/math/distributions/binomial.hpp>
#include <cmath>

namespace famvr {

inline constexpr double kWilsonZ95 = 1.959963984540054;
/// The one-sided level of the decision bound: 95 % confidence that p <= the bound.
inline constexpr double kDecisionBoundLevel = 0.05;

struct ProportionInterval {
  double p = 0.0;     ///< k / n
  double low = 0.0;   ///< lower Wilson bound
  double high = 0.0;  ///< upper Wilson bound
  long successes = 0;
  long trials = 0;
};

inline ProportionInterval WilsonInterval(long successes, long trials, double z = kWilsonZ95) {
  ProportionInterval r;
  r.successes = successes;
  r.trials = trials;
  if (trials <= 0) {
    r.p = r.low = r.high = std::nan("");
    return r;
  }
  const double n = static_cast<double>(trials);
  r.p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double center = (r.p + z2 / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(r.p * (1.0 - r.p) / n + z2 / (4.0 * n * n)) / denominator;
  r.low = successes == 0 ? 0.0 : std::fmax(0.0, center - half);
  r.high = successes == trials ? 1.0 : std::fmin(1.0, center + half);
  return r;
}

/// One-sided Clopper-Pearson upper bound of k successes in n trials at confidence 1 - a
/// (default 95 %); NaN without trials.
inline double ClopperPearsonUpper(long successes, long trials, double a = kDecisionBoundLevel) {
  if (trials <= 0) return std::nan("");
  if (successes >= trials) return 1.0;
  return boost::math::binomial_distribution<double>::find_upper_bound_on_p(static_cast<double>(trials),
                                                                           static_cast<double>(successes), a);
}

/// The exact two-sided (Clopper-Pearson) interval of k successes in n trials, alpha / 2 on each
/// side (binomial_distribution::find_lower/upper_bound_on_p), reported beside the Wilson interval
/// (gsa's chatter probability); NaN for n = 0.
inline void ClopperPearsonInterval(long successes, long trials, double alpha, double* low, double* high) {
  if (trials <= 0) {
    *low = *high = std::nan("");
    return;
  }
  using boost::math::binomial_distribution;
  const double n = static_cast<double>(trials), k = static_cast<double>(successes);
  *low = binomial_distribution<double>::find_lower_bound_on_p(n, k, alpha / 2);
  *high = binomial_distribution<double>::find_upper_bound_on_p(n, k, alpha / 2);
}

}  // namespace famvr
