#pragma once
// Bounded derivative-free minimization with NLopt: a local method from several
// seeded starts, or a global method followed by a local polish. The tuner
// (famvr tune) and its tests go through this one code path.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace famvr {

struct MinimizerOptions {
  /// NLopt algorithm name without the NLOPT_ prefix: a derivative-free local
  /// method (LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, LN_COBYLA) or a global one
  /// (GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH, ...).
  std::string algorithm = "LN_BOBYQA";
  /// Local method for the polish after a global one (and for every start of a local run).
  std::string local_algorithm = "LN_BOBYQA";
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> start;
  /// Local runs: number of starts; the first is `start`, the others drawn
  /// uniformly in the bounds from `seed`.
  int starts = 1;
  std::uint64_t seed = 1;
  double x_tolerance_relative = 1e-4;
  double f_tolerance_relative = 1e-6;
  /// Total objective evaluations over all starts and the polish.
  int max_evaluations = 200;
  /// Fraction of max_evaluations given to the global phase (rest: polish).
  double global_fraction = 0.7;
};

struct MinimizerEvaluation {
  std::vector<double> x;
  double objective = 0.0;
  std::string phase;  ///< "start 1", "global", "polish", ...
};

struct MinimizerSummary {
  std::vector<double> best_x;
  double best_objective = 0.0;
  int evaluations = 0;
  std::string algorithm;
  std::string stop_reason;                   ///< NLopt's result of the run that found the best point
  std::vector<MinimizerEvaluation> history;  ///< every evaluation, in order
  std::string BriefReport() const;
};

/// True for the names NLopt knows (without the NLOPT_ prefix).
bool IsKnownAlgorithm(const std::string& name);
/// True for global (GN_/GD_) algorithms.
bool IsGlobalAlgorithm(const std::string& name);
/// True for derivative-free algorithms (LN_/GN_), the only ones the tuner accepts.
bool IsDerivativeFreeAlgorithm(const std::string& name);

/// Validates the options (throws std::invalid_argument naming the problem) and
/// minimizes `objective` over the box. Deterministic for a given seed.
MinimizerSummary MinimizeBounded(const std::function<double(const std::vector<double>&)>& objective,
                                 const MinimizerOptions& options);

}  // namespace famvr
