#pragma once
// Morris screening (docs/model.md X15; studies/sampling/morris_design.h): along
// each trajectory every factor moves once, by +-Delta in the unit cube, and its
// elementary effect is
//
//   EE_i = (f(x after the move) - f(x before)) / Delta   (sign: for a move that raises the factor)
//
// Over the r trajectories: mu_i = mean EE_i, mu*_i = mean |EE_i| (Campolongo et
// al. 2007), sigma_i = standard deviation of EE_i (1 / (r - 1)), and a 95 %
// bootstrap interval of mu* over the trajectories, as a percentile interval and in SALib's
// normal form (mu_star_conf); mu, mu*, sigma equal SALib's morris.analyze on the same table.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/sampling/factor_set.h"
#include "studies/sampling/unit_design.h"

namespace famvr {

/// One move of a trajectory: which factor moved, and +1 when it rose, -1 when it fell.
struct MorrisStep {
  size_t factor = 0;
  double sign = 1.0;
};

/// The moves of a design generated here, from its unit rows (exact).
std::vector<MorrisStep> MorrisStepsFromUnitDesign(const UnitDesign& design, const FactorSet& factors);

/// The moves of a design known only by its values (a table from another tool):
/// the one factor whose value differs between consecutive rows of a trajectory,
/// its sign from the change of a numeric value (+1 for text). Throws InputError
/// naming `where` and the row when a move changes no factor or several.
std::vector<MorrisStep> MorrisStepsFromValues(const std::vector<std::vector<nlohmann::json>>& values, size_t factors,
                                              const std::string& where);

struct MorrisIndex {
  double mu = 0.0, mu_star = 0.0, sigma = 0.0, mu_star_low = 0.0, mu_star_high = 0.0;
  double mu_star_conf = 0.0;  ///< kNormalZ95 x sd (ddof 1) of the resamples (SALib's mu_star_conf)
};

struct MorrisOptions {
  double delta = 2.0 / 3.0;  ///< MorrisDelta(levels)
  size_t trajectories = 0;   ///< use the first ones only (0: all)
  int resamples = 1000;
  uint64_t seed = 1;
};

/// `outputs`: r (d + 1) values in trajectory order; `steps`: r d moves.
std::vector<MorrisIndex> EstimateMorrisIndices(const std::vector<double>& outputs, const std::vector<MorrisStep>& steps,
                                               size_t factors, const MorrisOptions& options);

}  // namespace famvr
