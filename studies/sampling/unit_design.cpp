#include "studies/sampling/unit_design.h"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/sobol.hpp>
#include <boost/random/uniform_01.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace famvr {

namespace {

/// Unbiased integer in [0, n) from raw 64-bit draws (rejection of the top remainder).
uint64_t BoundedDraw(std::mt19937_64& rng, uint64_t n) {
  const uint64_t limit = UINT64_MAX - (UINT64_MAX % n + 1) % n;  // largest multiple of n, minus 1
  while (true) {
    const uint64_t x = rng();
    if (x <= limit) return x % n;
  }
}

}  // namespace

int MaxSobolDimension() { return static_cast<int>(boost::random::detail::qrng_tables::sobol::max_dimension); }

UnitDesign ShiftedSobolDesign(size_t rows, int columns, uint64_t seed) {
  if (columns < 1 || columns > MaxSobolDimension()) {
    throw std::invalid_argument("Sobol' design: dimension " + std::to_string(columns) + " outside 1 ... " +
                                std::to_string(MaxSobolDimension()));
  }
  boost::random::mt19937_64 rng(seed);
  boost::random::uniform_01<double> uniform;
  std::vector<double> shift(columns);
  for (double& s : shift) s = uniform(rng);

  boost::random::sobol sequence(static_cast<unsigned>(columns));
  UnitDesign design;
  design.rows = rows;
  design.columns = columns;
  design.values.resize(rows * static_cast<size_t>(columns));
  // Boost's engine starts at point 1 of the sequence; point 0 is the origin. Taking
  // it first gives points 0 ... n-1, balanced for n a power of 2 (points 1 ... n are not).
  for (size_t i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      const double s = i == 0 ? 0.0 : std::ldexp(static_cast<double>(sequence()), -64);  // [0, 1)
      double u = s + shift[j];
      if (u >= 1.0) u -= 1.0;
      design.values[i * static_cast<size_t>(columns) + static_cast<size_t>(j)] = u;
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
    for (int k = samples - 1; k > 0; --k) std::swap(strata[k], strata[BoundedDraw(rng, k + 1)]);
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
