#pragma once
// Morris trajectories (docs/model.md X15; Morris 1991, the mu* of Campolongo et
// al. 2007): r trajectories on a p-level grid {0, 1/(p-1), ..., 1} of the unit
// cube, step Delta = p / (2 (p - 1)) (p/2 grid steps; p even). Each trajectory
// has d + 1 rows: a random base level for every unit column (levels below p/2
// step up, the others down, so every move stays on the grid and every level is
// equally likely), then the factors one at a time in a random order, each move
// changing all the unit columns of that factor by +-Delta.
//
// Random choices: boost::random::mt19937_64 with Boost's uniform_int_distribution
// (the same on every standard library). Row order: trajectory by trajectory
// (SALib's morris.sample order).

#include <cstdint>

#include "studies/sampling/factor_set.h"
#include "studies/sampling/unit_design.h"

namespace famvr {

/// Delta = p / (2 (p - 1)).
double MorrisDelta(int levels);

/// r (d + 1) unit rows. levels >= 2 and even, trajectories >= 1 (checked by the caller).
UnitDesign MorrisDesign(const FactorSet& factors, int trajectories, int levels, uint64_t seed);

}  // namespace famvr
