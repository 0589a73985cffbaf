#include "studies/sampling/morris_design.h"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <numeric>

namespace famvr {

double MorrisDelta(int levels) { return levels / (2.0 * (levels - 1)); }

UnitDesign MorrisDesign(const FactorSet& factors, int trajectories, int levels, uint64_t seed) {
  const int k = factors.unit_dimension;
  const size_t d = factors.size();
  const int half = levels / 2;  // grid steps in Delta
  boost::random::mt19937_64 rng(seed);
  boost::random::uniform_int_distribution<int> level_draw(0, levels - 1);
  UnitDesign design;
  design.rows = static_cast<size_t>(trajectories) * (d + 1);
  design.columns = k;
  design.values.reserve(design.rows * static_cast<size_t>(k));
  std::vector<int> level(k);
  std::vector<size_t> order(d);
  for (int t = 0; t < trajectories; ++t) {
    for (int& l : level) l = level_draw(rng);
    std::iota(order.begin(), order.end(), size_t{0});
    for (size_t i = d; i > 1; --i) {  // Fisher-Yates
      boost::random::uniform_int_distribution<size_t> pick(0, i - 1);
      std::swap(order[i - 1], order[pick(rng)]);
    }
    const auto push_row = [&] {
      for (int c = 0; c < k; ++c) design.values.push_back(static_cast<double>(level[c]) / (levels - 1));
    };
    push_row();
    for (size_t m = 0; m < d; ++m) {
      const Factor& f = factors.factors[order[m]];
      for (int c = f.first_column; c < f.first_column + f.distribution.dimension; ++c) {
        level[c] += level[c] < half ? half : -half;
      }
      push_row();
    }
  }
  return design;
}

}  // namespace famvr
