#pragma once
// Point sets in the unit cube [0, 1)^dimension: the raw material of every design
// (Saltelli, Morris, sweeps), mapped to field values by the factors' inverse CDFs
// (factor_set.h). All are deterministic from their seed on every platform:
//
// - Sobol': Boost.Random's `sobol` (Joe-Kuo direction numbers, Gray-code order),
//   preceded by the origin (point 0, which Boost's engine skips), with a random digital shift
//   (X12): every coordinate's 64-bit fraction is XORed with one random word per dimension drawn
//   by boost::random::mt19937_64, then its top 53 bits taken. The shift keeps the sequence's
//   (t, m, d)-net property: for n = 2^m points every elementary interval of volume 2^(t - m)
//   holds exactly 2^t of them (the first two dimensions, t = 0: every box 2^-a x 2^-b with
//   a + b = m holds one point).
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

/// The first `rows` points of the `columns`-dimensional Sobol' sequence, digitally shifted
/// by random words drawn from `seed` (X12). Throws
/// std::invalid_argument for columns outside 1 ... MaxSobolDimension().
UnitDesign ShiftedSobolDesign(size_t rows, int columns, uint64_t seed);

/// Independent uniform points.
UnitDesign RandomUnitDesign(size_t rows, int columns, uint64_t seed);

/// Latin hypercube on the unit cube: result[i][j] in [0, 1) is sample i of
/// dimension j; each dimension has exactly one sample in every stratum
/// [k / samples, (k + 1) / samples). Deterministic from `seed` on every platform:
/// it uses only the raw 64-bit output of std::mt19937_64 (fully specified by the
/// C++ standard), not the implementation-defined std distributions. Per
/// dimension: a Fisher-Yates shuffle of the strata (boost::random::uniform_int_distribution on
/// the std engine: Boost's algorithm, so the same on every standard library), then one uniform
/// offset per sample (top 53 bits of one draw). (The sweeps' "lhs" space, issue 6.)
std::vector<std::vector<double>> LatinHypercubeUnitSamples(int samples, int dimensions, uint64_t seed);

/// LatinHypercubeUnitSamples as a UnitDesign.
UnitDesign LatinHypercubeDesign(size_t rows, int columns, uint64_t seed);

}  // namespace famvr
