#include "studies/gsa/morris_indices.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "base/input_error.h"
#include "studies/gsa/sobol_indices.h"

namespace famvr {

std::vector<MorrisStep> MorrisStepsFromUnitDesign(const UnitDesign& design, const FactorSet& factors) {
  const size_t d = factors.size();
  const size_t r = design.rows / (d + 1);
  std::vector<MorrisStep> steps;
  steps.reserve(r * d);
  for (size_t t = 0; t < r; ++t) {
    for (size_t m = 0; m < d; ++m) {
      const size_t row = t * (d + 1) + m;
      bool found = false;
      for (size_t i = 0; i < d && !found; ++i) {
        const int c = factors.factors[i].first_column;
        const double change = design.at(row + 1, c) - design.at(row, c);
        if (change != 0.0) {
          steps.push_back({i, change > 0 ? 1.0 : -1.0});
          found = true;
        }
      }
      if (!found) throw std::logic_error("Morris design: a move that changes no factor");
    }
  }
  return steps;
}

std::vector<MorrisStep> MorrisStepsFromValues(const std::vector<std::vector<nlohmann::json>>& values, size_t factors,
                                              const std::string& where) {
  const size_t d = factors;
  if (values.size() % (d + 1) != 0) {
    throw InputError(where + ": " + std::to_string(values.size()) + " rows is not a whole number of Morris " +
                     "trajectories of " + std::to_string(d + 1) + " rows");
  }
  std::vector<MorrisStep> steps;
  for (size_t row = 0; row + 1 < values.size(); ++row) {
    if ((row + 1) % (d + 1) == 0) continue;  // next trajectory
    std::vector<size_t> changed;
    for (size_t i = 0; i < d; ++i) {
      if (values[row][i] != values[row + 1][i]) changed.push_back(i);
    }
    if (changed.size() != 1) {
      throw InputError(where + ": rows " + std::to_string(row + 1) + " and " + std::to_string(row + 2) + " change " +
                       std::to_string(changed.size()) +
                       " factors; a Morris trajectory changes exactly one factor per row");
    }
    const auto& before = values[row][changed[0]];
    const auto& after = values[row + 1][changed[0]];
    double sign = 1.0;
    if (before.is_number() && after.is_number()) sign = after.get<double>() > before.get<double>() ? 1.0 : -1.0;
    steps.push_back({changed[0], sign});
  }
  return steps;
}

namespace {

/// mu* per factor over trajectories traj[0 .. count-1] (effects[t * d + i]).
void MuStar(const std::vector<double>& effects, size_t d, const size_t* traj, size_t count, double* out) {
  for (size_t i = 0; i < d; ++i) {
    double s = 0.0;
    for (size_t k = 0; k < count; ++k) s += std::fabs(effects[traj[k] * d + i]);
    out[i] = s / count;
  }
}

}  // namespace

std::vector<MorrisIndex> EstimateMorrisIndices(const std::vector<double>& outputs, const std::vector<MorrisStep>& steps,
                                               size_t factors, const MorrisOptions& options) {
  const size_t d = factors;
  const size_t all = outputs.size() / (d + 1);
  if (steps.size() != all * d) throw std::invalid_argument("Morris: moves and outputs do not match");
  const size_t r = options.trajectories == 0 ? all : std::min(options.trajectories, all);
  // effects[t * d + i]: the elementary effect of factor i on trajectory t.
  std::vector<double> effects(r * d, std::numeric_limits<double>::quiet_NaN());
  for (size_t t = 0; t < r; ++t) {
    for (size_t m = 0; m < d; ++m) {
      const MorrisStep& s = steps[t * d + m];
      const double before = outputs[t * (d + 1) + m], after = outputs[t * (d + 1) + m + 1];
      effects[t * d + s.factor] = s.sign * (after - before) / options.delta;
    }
  }
  std::vector<MorrisIndex> result(d);
  for (size_t i = 0; i < d; ++i) {
    double sum = 0.0, sum_abs = 0.0;
    for (size_t t = 0; t < r; ++t) {
      sum += effects[t * d + i];
      sum_abs += std::fabs(effects[t * d + i]);
    }
    const double mu = sum / r;
    double squares = 0.0;
    for (size_t t = 0; t < r; ++t) squares += (effects[t * d + i] - mu) * (effects[t * d + i] - mu);
    result[i].mu = mu;
    result[i].mu_star = sum_abs / r;
    result[i].sigma = r > 1 ? std::sqrt(squares / (r - 1)) : std::numeric_limits<double>::quiet_NaN();
    result[i].mu_star_low = result[i].mu_star_high = result[i].mu_star;
  }
  if (options.resamples <= 0 || r < 2) return result;
  std::vector<double> boot(static_cast<size_t>(options.resamples) * d);
  std::vector<size_t> traj(r);
  for (int b = 0; b < options.resamples; ++b) {
    BootstrapRows(options.seed, b, r, traj.data());
    MuStar(effects, d, traj.data(), r, boot.data() + static_cast<size_t>(b) * d);
  }
  for (size_t i = 0; i < d; ++i) {
    std::vector<double> values;
    for (int b = 0; b < options.resamples; ++b) values.push_back(boot[static_cast<size_t>(b) * d + i]);
    values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
                 values.end());
    result[i].mu_star_conf = NormalHalfWidth(values);
    std::sort(values.begin(), values.end());
    result[i].mu_star_low = SortedPercentile(values, 0.025);
    result[i].mu_star_high = SortedPercentile(values, 0.975);
  }
  return result;
}

}  // namespace famvr
