#include "studies/sampling/saltelli_design.h"

#include "base/input_error.h"

namespace famvr {

BaseSampler ParseBaseSampler(const std::string& name, const std::string& where) {
  if (name == "sobol") return BaseSampler::kSobol;
  if (name == "random") return BaseSampler::kRandom;
  if (name == "lhs") return BaseSampler::kLatinHypercube;
  throw InputError(where + ": expected \"sobol\", \"random\" or \"lhs\", got \"" + name + "\"");
}

std::string BaseSamplerName(BaseSampler sampler) {
  switch (sampler) {
    case BaseSampler::kSobol:
      return "sobol";
    case BaseSampler::kRandom:
      return "random";
    case BaseSampler::kLatinHypercube:
      return "lhs";
  }
  return "?";
}

UnitDesign SaltelliBase(size_t n, int unit_dimension, BaseSampler sampler, uint64_t seed) {
  switch (sampler) {
    case BaseSampler::kSobol:
      return ShiftedSobolDesign(n, 2 * unit_dimension, seed);
    case BaseSampler::kRandom:
      return RandomUnitDesign(n, 2 * unit_dimension, seed);
    case BaseSampler::kLatinHypercube:
      return LatinHypercubeDesign(n, 2 * unit_dimension, seed);
  }
  return {};
}

UnitDesign SaltelliDesign(const FactorSet& factors, size_t n, BaseSampler sampler, uint64_t seed, bool second_order) {
  const int k = factors.unit_dimension;
  const size_t d = factors.size();
  const UnitDesign base = SaltelliBase(n, k, sampler, seed);
  UnitDesign design;
  design.rows = n * SaltelliBlockSize(d, second_order);
  design.columns = k;
  design.values.reserve(design.rows * static_cast<size_t>(k));
  for (size_t j = 0; j < n; ++j) {
    const double* a = base.row(j);
    const double* b = a + k;
    design.values.insert(design.values.end(), a, a + k);  // A_j
    for (size_t i = 0; i < d; ++i) {                      // AB_i,j
      const Factor& f = factors.factors[i];
      for (int c = 0; c < k; ++c) {
        const bool from_b = c >= f.first_column && c < f.first_column + f.distribution.dimension;
        design.values.push_back(from_b ? b[c] : a[c]);
      }
    }
    for (size_t i = 0; second_order && i < d; ++i) {  // BA_i,j
      const Factor& f = factors.factors[i];
      for (int c = 0; c < k; ++c) {
        const bool from_a = c >= f.first_column && c < f.first_column + f.distribution.dimension;
        design.values.push_back(from_a ? a[c] : b[c]);
      }
    }
    design.values.insert(design.values.end(), b, b + k);  // B_j
  }
  return design;
}

}  // namespace famvr
