#pragma once
// Saltelli's design (docs/model.md X12): two N x k sample matrices A and B of the
// unit cube (k = unit columns of the factors; A the first k columns of a 2k-
// dimensional point set, B the last k) and, for each factor i, AB_i = A with the
// columns of factor i taken from B: N (d + 2) runs for d factors.
//
// Row order (SALib's saltelli.sample with calc_second_order=False, so a design
// or results table made by SALib analyzes as is): for each j = 0 ... N-1 a block
// of d + 2 rows  A_j, AB_1,j, ..., AB_d,j, B_j.
//
// With second_order (SALib's calc_second_order=True) also BA_i = B with the columns
// of factor i taken from A: blocks of 2d + 2 rows  A_j, AB_1,j ... AB_d,j, BA_1,j ... BA_d,j, B_j,
// N (2d + 2) runs (the second-order estimator, docs/model.md section 15).

#include <cstdint>
#include <string>

#include "studies/sampling/factor_set.h"
#include "studies/sampling/unit_design.h"

namespace famvr {

/// How A and B are drawn.
enum class BaseSampler { kSobol, kRandom, kLatinHypercube };

/// "sobol", "random" or "lhs"; throws InputError naming `where` otherwise.
BaseSampler ParseBaseSampler(const std::string& name, const std::string& where);
std::string BaseSamplerName(BaseSampler sampler);

/// The 2k-dimensional base point set of N rows (A | B).
UnitDesign SaltelliBase(size_t n, int unit_dimension, BaseSampler sampler, uint64_t seed);

/// The N (d + 2) (second_order: N (2d + 2)) unit rows of Saltelli's design, in the block order above.
UnitDesign SaltelliDesign(const FactorSet& factors, size_t n, BaseSampler sampler, uint64_t seed,
                          bool second_order = false);

/// Rows per block: d + 2 (second_order: 2d + 2).
inline size_t SaltelliBlockSize(size_t factors, bool second_order = false) {
  return second_order ? 2 * factors + 2 : factors + 2;
}

}  // namespace famvr
