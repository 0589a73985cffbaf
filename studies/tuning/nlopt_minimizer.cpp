#include "studies/tuning/nlopt_minimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

namespace famvr {

namespace {

nlopt::algorithm AlgorithmFromName(const std::string& name) {
  const nlopt_algorithm a = nlopt_algorithm_from_string(name.c_str());
  if (static_cast<int>(a) < 0) throw std::invalid_argument("unknown NLopt algorithm \"" + name + "\"");
  return static_cast<nlopt::algorithm>(a);
}

std::string ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval_reached";
    case nlopt::FTOL_REACHED:
      return "ftol_reached";
    case nlopt::XTOL_REACHED:
      return "xtol_reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval_reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime_reached";
    case nlopt::FAILURE:
      return "failure";
    case nlopt::INVALID_ARGS:
      return "invalid_args";
    case nlopt::OUT_OF_MEMORY:
      return "out_of_memory";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff_limited";
    case nlopt::FORCED_STOP:
      return "forced_stop";
    default:
      return "unknown";
  }
}

/// Objective wrapper: counts evaluations, records history, enforces the budget.
struct Recorder {
  const std::function<double(const std::vector<double>&)>* objective;
  MinimizerSummary* summary;
  int budget;
  std::string phase;
  std::vector<double> run_best_x;
  double run_best = std::numeric_limits<double>::infinity();

  double Evaluate(const std::vector<double>& x) {
    if (summary->evaluations >= budget) throw nlopt::forced_stop();
    const double f = (*objective)(x);
    ++summary->evaluations;
    summary->history.push_back({x, f, phase});
    if (f < run_best) {
      run_best = f;
      run_best_x = x;
    }
    return std::isfinite(f) ? f : std::numeric_limits<double>::max();
  }
  static double Callback(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
    return static_cast<Recorder*>(data)->Evaluate(x);
  }
};

/// One NLopt run from x0; updates the summary's best point.
void Run(const std::string& algorithm, std::vector<double> x0, int budget_end, const std::string& phase,
         const std::function<double(const std::vector<double>&)>& objective, const MinimizerOptions& options,
         MinimizerSummary& summary) {
  const int remaining = budget_end - summary.evaluations;
  if (remaining <= 0) return;
  const size_t n = options.lower.size();
  nlopt::opt opt(AlgorithmFromName(algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(options.lower);
  opt.set_upper_bounds(options.upper);
  opt.set_xtol_rel(options.x_tolerance_relative);
  opt.set_ftol_rel(options.f_tolerance_relative);
  opt.set_maxeval(remaining);
  // Initial step: a tenth of each range (NLopt's default can be tiny at a bound).
  std::vector<double> step(n);
  for (size_t i = 0; i < n; ++i) step[i] = 0.1 * (options.upper[i] - options.lower[i]);
  opt.set_initial_step(step);
  if (algorithm.rfind("GN_CRS2", 0) == 0 || algorithm.rfind("GN_ISRES", 0) == 0 || algorithm.rfind("GN_ESCH", 0) == 0) {
    nlopt::srand(options.seed);  // stochastic global methods: reproducible
  }
  Recorder recorder{&objective, &summary, budget_end, phase, {}, std::numeric_limits<double>::infinity()};
  opt.set_min_objective(&Recorder::Callback, &recorder);
  double f = 0.0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(x0, f);
  } catch (const nlopt::forced_stop&) {
    result = nlopt::MAXEVAL_REACHED;  // our evaluation budget
  } catch (const nlopt::roundoff_limited&) {
    result = nlopt::ROUNDOFF_LIMITED;
  }
  if (recorder.run_best < summary.best_objective || summary.best_x.empty()) {
    summary.best_objective = recorder.run_best;
    summary.best_x = recorder.run_best_x;
    summary.stop_reason = ResultName(result);
  }
}

}  // namespace

bool IsKnownAlgorithm(const std::string& name) {
  return static_cast<int>(nlopt_algorithm_from_string(name.c_str())) >= 0;
}
bool IsGlobalAlgorithm(const std::string& name) { return name.rfind("GN_", 0) == 0 || name.rfind("GD_", 0) == 0; }
bool IsDerivativeFreeAlgorithm(const std::string& name) {
  return name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0;
}

std::string MinimizerSummary::BriefReport() const {
  std::ostringstream s;
  s << algorithm << ": best objective " << best_objective << " after " << evaluations << " evaluations (" << stop_reason
    << ")";
  return s.str();
}

MinimizerSummary MinimizeBounded(const std::function<double(const std::vector<double>&)>& objective,
                                 const MinimizerOptions& options) {
  const size_t n = options.lower.size();
  if (n == 0) throw std::invalid_argument("no decision variables");
  if (options.upper.size() != n || options.start.size() != n) {
    throw std::invalid_argument("bounds and start point must have one value per variable");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!(options.lower[i] < options.upper[i])) {
      throw std::invalid_argument("variable " + std::to_string(i) + ": lower bound must be below the upper bound");
    }
    if (!(options.start[i] >= options.lower[i] && options.start[i] <= options.upper[i])) {
      throw std::invalid_argument("variable " + std::to_string(i) + ": start point outside the bounds");
    }
  }
  for (const std::string& name : {options.algorithm, options.local_algorithm}) {
    if (!IsKnownAlgorithm(name)) throw std::invalid_argument("unknown NLopt algorithm \"" + name + "\"");
    if (!IsDerivativeFreeAlgorithm(name)) {
      throw std::invalid_argument("NLopt algorithm \"" + name +
                                  "\" needs gradients; use a derivative-free one (LN_*, GN_*)");
    }
  }
  if (IsGlobalAlgorithm(options.local_algorithm)) {
    throw std::invalid_argument("local_algorithm \"" + options.local_algorithm + "\" is a global method");
  }
  if (options.starts < 1) throw std::invalid_argument("starts must be >= 1");
  if (options.max_evaluations < 1) throw std::invalid_argument("max_evaluations must be >= 1");

  MinimizerSummary summary;
  summary.algorithm = options.algorithm;
  summary.best_objective = std::numeric_limits<double>::infinity();
  if (IsGlobalAlgorithm(options.algorithm)) {
    const int global_budget =
        std::max(1, static_cast<int>(std::lround(options.global_fraction * options.max_evaluations)));
    Run(options.algorithm, options.start, global_budget, "global", objective, options, summary);
    summary.algorithm += " + " + options.local_algorithm;
    Run(options.local_algorithm, summary.best_x, options.max_evaluations, "polish", objective, options, summary);
    return summary;
  }
  // Local method from several starts, each with an equal share of the budget.
  std::mt19937_64 rng(options.seed);
  for (int s = 0; s < options.starts; ++s) {
    std::vector<double> x0 = options.start;
    if (s > 0) {
      for (size_t i = 0; i < n; ++i) {
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // portable uniform [0, 1)
        x0[i] = options.lower[i] + u * (options.upper[i] - options.lower[i]);
      }
    }
    const int budget_end = static_cast<int>(static_cast<long long>(options.max_evaluations) * (s + 1) / options.starts);
    Run(options.algorithm, x0, budget_end, "start " + std::to_string(s + 1), objective, options, summary);
  }
  return summary;
}

}  // namespace famvr
