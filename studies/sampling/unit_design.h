#pragma once
// Point sets in the unit cube [0, 1)^dimension: the raw material of every design
// (Saltelli, Morris, sweeps), mapped to field values by the factors' inverse CDFs
// (factor_set.h). All are deterministic from their seed on every platform:
//
// - Sobol': Boost.Random's `sobol` (Joe-Kuo direction numbers, Gray-code order),
//   preceded by the origin (point 0, which Boost's engine skips), with a Cranley-Patterson random shift: every
//   coordinate is (s + U_j) mod 1 with one U_j ~ U[0, 1) per dimension drawn by
//   boost::random::mt19937_64 and uniform_01 (Boost's, so the same on every
//   standard library). For n a power of 2 every elementary interval of width
//   1/n in one coordinate holds exactly one point, shifted or not.
// - random: independent uniform_01 draws of boost::random::mt19937_64.
// - Latin hypercube: one point per stratum in every dimension (LatinHypercubeUnitSamples).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace famvr {

struct UnitDesign {
  size_t rows = 0;
  int columns = 0;
  std::vector<double> values;  ///< row-major, rows x columns

  const double* row(size_t i) const { return values.data() + i * static_cast<size_t>(columns); }
  double at(size_t i, int j) const { return values[i * static_cast<size_t>(columns) + static_cast<size_t>(j)]; }
};

/// The largest dimension Boost's Sobol' tables support.
int MaxSobolDimension();

/// The first `rows` points of the `columns`-dimensional Sobol' sequence, shifted
/// by a random vector drawn from `seed` (Cranley-Patterson). Throws
/// std::invalid_argument for columns outside 1 ... MaxSobolDimension().
UnitDesign ShiftedSobolDesign(size_t rows, int columns, uint64_t seed);

/// Independent uniform points.
UnitDesign RandomUnitDesign(size_t rows, int columns, uint64_t seed);

/// Latin hypercube on the unit cube: result[i][j] in [0, 1) is sample i of
/// dimension j; each dimension has exactly one sample in every stratum
/// [k / samples, (k + 1) / samples). Deterministic from `seed` on every platform:
/// it uses only the raw 64-bit output of std::mt19937_64 (fully specified by the
/// C++ standard), not the implementation-defined std distributions. Per
/// dimension: a Fisher-Yates shuffle of the strata (unbiased bounded integers by
/// rejection), then one uniform offset per sample (top 53 bits of one draw).
/// (The sweeps' "lhs" space, issue 6; kept bit for bit.)
std::vector<std::vector<double>> LatinHypercubeUnitSamples(int samples, int dimensions, uint64_t seed);

/// LatinHypercubeUnitSamples as a UnitDesign.
UnitDesign LatinHypercubeDesign(size_t rows, int columns, uint64_t seed);

}  // namespace famvr
