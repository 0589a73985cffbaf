#include "studies/sampling/unit_design.h"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/sobol.hpp>
#include <boost/random/uniform_01.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

namespace famvr {

int MaxSobolDimension() { return static_cast<int>(boost::random::detail::qrng_tables::sobol::max_dimension); }

UnitDesign ShiftedSobolDesign(size_t rows, int columns, uint64_t seed) {
  if (columns < 1 || columns > MaxSobolDimension()) {
    throw std::invalid_argument("Sobol' design: dimension " + std::to_string(columns) + " outside 1 ... " +
                                std::to_string(MaxSobolDimension()));
  }
  // X12: a random digital shift, one 64-bit word per dimension XORed with the point's 64-bit
  // fraction (Boost's sobol yields the fraction times 2^64). Each coordinate's binary digits are
  // flipped alike for every point, so every elementary interval keeps its count (the (t, m, d)-net
  // property of the first 2^m points) while each point is uniform on [0, 1)^d.
  boost::random::mt19937_64 rng(seed);
  std::vector<std::uint64_t> shift(static_cast<size_t>(columns));
  for (std::uint64_t& s : shift) s = rng();

  boost::random::sobol sequence(static_cast<unsigned>(columns));
  UnitDesign design;
  design.rows = rows;
  design.columns = columns;
  design.values.resize(rows * static_cast<size_t>(columns));
  // Boost's engine starts at point 1 of the sequence; point 0 is the origin. Taking
  // it first gives points 0 ... n-1, balanced for n a power of 2 (points 1 ... n are not).
  for (size_t i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      const std::uint64_t fraction = i == 0 ? 0 : static_cast<std::uint64_t>(sequence());
      const std::uint64_t shifted = fraction ^ shift[static_cast<size_t>(j)];
      // The top 53 bits: exactly representable, in [0, 1) (a 64-bit value rounded to double could reach 1).
      design.values[i * static_cast<size_t>(columns) + static_cast<size_t>(j)] =
          static_cast<double>(shifted >> 11) * 0x1.0p-53;
    }
  }
  return design;
}

UnitDesign RandomUnitDesign(size_t rows, int columns, uint64_t seed) {
  boost::random::mt19937_64 rng(seed);
  boost::random::uniform_01<double> uniform;
  UnitDesign design;
  design.rows = rows;
  design.columns = columns;
  design.values.resize(rows * static_cast<size_t>(columns));
  for (double& u : design.values) u = uniform(rng);
  return design;
}

std::vector<std::vector<double>> LatinHypercubeUnitSamples(int samples, int dimensions, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> unit(samples, std::vector<double>(dimensions));
  std::vector<uint64_t> strata(samples);
  for (int d = 0; d < dimensions; ++d) {
    for (int k = 0; k < samples; ++k) strata[k] = static_cast<uint64_t>(k);
    for (int k = samples - 1; k > 0; --k) {
      // Boost's bounded integers (unbiased, the same on every standard library).
      boost::random::uniform_int_distribution<uint64_t> pick(0, static_cast<uint64_t>(k));
      std::swap(strata[k], strata[pick(rng)]);
    }
    for (int i = 0; i < samples; ++i) {
      const double offset = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
      unit[i][d] = (static_cast<double>(strata[i]) + offset) / samples;
    }
  }
  return unit;
}

UnitDesign LatinHypercubeDesign(size_t rows, int columns, uint64_t seed) {
  const auto samples = LatinHypercubeUnitSamples(static_cast<int>(rows), columns, seed);
  UnitDesign design;
  design.rows = rows;
  design.columns = columns;
  design.values.reserve(rows * static_cast<size_t>(columns));
  for (const auto& row : samples) design.values.insert(design.values.end(), row.begin(), row.end());
  return design;
}

}  // namespace famvr
