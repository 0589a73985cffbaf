#include "studies/gsa/sobol_indices.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "studies/sampling/splitmix64.h"

namespace famvr {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

SaltelliOutputs SplitSaltelliOutputs(const std::vector<double>& outputs, size_t factors, bool second_order) {
  const size_t block = second_order ? 2 * factors + 2 : factors + 2;
  if (outputs.size() % block != 0) {
    throw std::invalid_argument("Saltelli outputs: " + std::to_string(outputs.size()) + " values, not a multiple of " +
                                std::to_string(block));
  }
  const size_t n = outputs.size() / block;
  SaltelliOutputs s;
  s.f_A.resize(n);
  s.f_B.resize(n);
  s.f_AB.assign(factors, std::vector<double>(n));
  if (second_order) s.f_BA.assign(factors, std::vector<double>(n));
  for (size_t j = 0; j < n; ++j) {
    const double* y = outputs.data() + j * block;
    s.f_A[j] = y[0];
    for (size_t i = 0; i < factors; ++i) s.f_AB[i][j] = y[1 + i];
    for (size_t i = 0; second_order && i < factors; ++i) s.f_BA[i][j] = y[1 + factors + i];
    s.f_B[j] = y[block - 1];
  }
  return s;
}

SaltelliOutputs CentredSaltelliOutputs(const SaltelliOutputs& o, size_t rows) {
  const size_t n = rows == 0 ? o.rows() : std::min(rows, o.rows());
  SaltelliOutputs c;
  const auto head = [n](const std::vector<double>& v) { return std::vector<double>(v.begin(), v.begin() + n); };
  c.f_A = head(o.f_A);
  c.f_B = head(o.f_B);
  for (const auto& v : o.f_AB) c.f_AB.push_back(head(v));
  for (const auto& v : o.f_BA) c.f_BA.push_back(head(v));
  // The mean of every output of the rows (SALib's Y.mean()), then f <- f - mean.
  double sum = 0.0;
  size_t count = 0;
  const auto add = [&](const std::vector<double>& v) {
    for (double y : v) sum += y;
    count += v.size();
  };
  add(c.f_A);
  add(c.f_B);
  for (const auto& v : c.f_AB) add(v);
  for (const auto& v : c.f_BA) add(v);
  const double mean = count > 0 ? sum / static_cast<double>(count) : 0.0;
  const auto centre = [mean](std::vector<double>& v) {
    for (double& y : v) y -= mean;
  };
  centre(c.f_A);
  centre(c.f_B);
  for (auto& v : c.f_AB) centre(v);
  for (auto& v : c.f_BA) centre(v);
  return c;
}

SobolPointEstimate SobolPointEstimates(const SaltelliOutputs& o, const size_t* rows, size_t n) {
  SobolPointEstimate e;
  const size_t d = o.factors();
  // V: variance of the 2n values f(A)_j, f(B)_j (two passes for accuracy).
  double sum = 0.0;
  for (size_t k = 0; k < n; ++k) sum += o.f_A[rows[k]] + o.f_B[rows[k]];
  const double mean = sum / (2.0 * n);
  double squares = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double a = o.f_A[rows[k]] - mean, b = o.f_B[rows[k]] - mean;
    squares += a * a + b * b;
  }
  e.variance = squares / (2.0 * n);
  e.S1.assign(d, kNaN);
  e.ST.assign(d, kNaN);
  if (!(e.variance > 0.0) || !std::isfinite(e.variance)) return e;
  for (size_t i = 0; i < d; ++i) {
    const std::vector<double>& ab = o.f_AB[i];
    double first = 0.0, total = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const size_t j = rows[k];
      const double a = o.f_A[j], b = o.f_B[j], abij = ab[j];
      first += b * (abij - a);           // X13
      total += (a - abij) * (a - abij);  // X14
    }
    e.S1[i] = first / n / e.variance;
    e.ST[i] = total / n / (2.0 * e.variance);
  }
  return e;
}

double NormalHalfWidth(const std::vector<double>& values) {
  if (values.size() < 2) return kNaN;
  double mean = 0.0;
  for (double x : values) mean += x;
  mean /= static_cast<double>(values.size());
  double squares = 0.0;
  for (double x : values) squares += (x - mean) * (x - mean);
  return kNormalZ95 * std::sqrt(squares / static_cast<double>(values.size() - 1));
}

double SortedPercentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(lo);
  return sorted[lo] + t * (sorted[hi] - sorted[lo]);
}

namespace {

/// Calls row(r) for the n rows of bootstrap resample b, drawn with replacement from 0 ... n-1 by
/// boost::random::mt19937_64 seeded with splitmix64(seed, b).
template <typename RowFunction>
void ForEachBootstrapRow(uint64_t seed, int b, size_t n, const RowFunction& row) {
  boost::random::mt19937_64 rng(SplitMix64At(seed, static_cast<uint64_t>(b)));
  if (n >= 2 && (n & (n - 1)) == 0) {
    // n = 2^k (every Sobol' design and its convergence subsets): the bits of a 64-bit draw are
    // independent fair coins, so any k of them make a uniform row. k <= 16: four rows per draw,
    // the top k bits of each 16-bit quarter (from the top); k > 16: floor(64 / k) k-bit fields.
    const int bits = std::countr_zero(n);
    size_t k = 0;
    if (bits <= 16) {
      const int shift = 16 - bits;
      for (; k + 4 <= n; k += 4) {
        const uint64_t x = rng();
        row(static_cast<size_t>(x >> 48) >> shift);
        row(static_cast<size_t>((x >> 32) & 0xFFFF) >> shift);
        row(static_cast<size_t>((x >> 16) & 0xFFFF) >> shift);
        row(static_cast<size_t>(x & 0xFFFF) >> shift);
      }
      if (k < n) {  // n = 2
        const uint64_t x = rng();
        for (; k < n; ++k) row(static_cast<size_t>((x >> (48 - 16 * (k % 4))) & 0xFFFF) >> shift);
      }
      return;
    }
    const int per_draw = 64 / bits;
    const uint64_t mask = n - 1;
    while (k < n) {
      const uint64_t x = rng();
      for (int f = 1; f <= per_draw && k < n; ++f, ++k) row(static_cast<size_t>((x >> (64 - f * bits)) & mask));
    }
    return;
  }
  boost::random::uniform_int_distribution<size_t> pick(0, n - 1);
  for (size_t k = 0; k < n; ++k) row(pick(rng));
}

}  // namespace

void BootstrapRows(uint64_t seed, int b, size_t n, size_t* rows) {
  size_t k = 0;
  ForEachBootstrapRow(seed, b, n, [&](size_t r) { rows[k++] = r; });
}

namespace {

constexpr size_t kLanes = 8;  ///< terms per row in one block (a multiple of the vector width)

/// out[c] = sum_j w[j] x[j * kLanes + c], c < kLanes: one pass over a block of row terms, rows in
/// order, lanes in pairs (GCC/Clang vector extension: SSE2 or NEON); the same order whatever the thread.
void WeightedSums(const double* __restrict w, const double* __restrict x, size_t n, double* __restrict out) {
  typedef double Pair __attribute__((vector_size(16)));
  static_assert(kLanes == 8);
  Pair s0 = {0.0, 0.0}, s1 = s0, s2 = s0, s3 = s0;
  for (size_t j = 0; j < n; ++j) {
    const Pair wj = {w[j], w[j]};
    Pair x0, x1, x2, x3;
    std::memcpy(&x0, x + j * kLanes, sizeof x0);
    std::memcpy(&x1, x + j * kLanes + 2, sizeof x1);
    std::memcpy(&x2, x + j * kLanes + 4, sizeof x2);
    std::memcpy(&x3, x + j * kLanes + 6, sizeof x3);
    s0 += wj * x0;
    s1 += wj * x1;
    s2 += wj * x2;
    s3 += wj * x3;
  }
  const Pair all[4] = {s0, s1, s2, s3};
  for (size_t c = 0; c < kLanes; ++c) out[c] = all[c / 2][c % 2];
}

/// Adds 1 to w[row] for each of the n rows of bootstrap resample b (BootstrapRows' rows).
void AddBootstrapRows(uint64_t seed, int b, size_t n, double* w) {
  ForEachBootstrapRow(seed, b, n, [w](size_t row) { w[row] += 1.0; });
}

}  // namespace

std::vector<SobolIndex> EstimateSobolIndices(const SaltelliOutputs& o, const SobolOptions& options) {
  return EstimateSobol(o, options).first;
}

SobolEstimates EstimateSobol(const SaltelliOutputs& outputs, const SobolOptions& options) {
  const size_t n = options.rows == 0 ? outputs.rows() : std::min(options.rows, outputs.rows());
  const size_t d = outputs.factors();
  const bool second = !outputs.f_BA.empty();
  // Section 15: every estimate on the centred outputs (the first n rows).
  const SaltelliOutputs c = CentredSaltelliOutputs(outputs, n);
  std::vector<size_t> all(n);
  std::iota(all.begin(), all.end(), size_t{0});
  const SobolPointEstimate point = SobolPointEstimates(c, all.data(), n);
  SobolEstimates result;
  result.first.resize(d);
  for (size_t i = 0; i < d; ++i) {
    result.first[i] = {point.S1[i], point.S1[i], point.S1[i], point.ST[i], point.ST[i], point.ST[i], 0.0, 0.0};
  }
  const bool usable_point = std::isfinite(point.variance) && point.variance > 0.0;
  // Pairs (i, k), i < k: the point estimate mean_j (f(BA_i) f(AB_k) - f(A) f(B)) / V - S_i - S_k.
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; second && i < d; ++i) {
    for (size_t k = i + 1; k < d; ++k) pairs.emplace_back(i, k);
  }
  for (const auto& [i, k] : pairs) {
    double sum = 0.0;
    for (size_t j = 0; j < n; ++j) sum += c.f_BA[i][j] * c.f_AB[k][j] - c.f_A[j] * c.f_B[j];
    const double s2 = usable_point ? sum / n / point.variance - point.S1[i] - point.S1[k] : kNaN;
    result.second.push_back({i, k, s2, s2, s2, 0.0});
  }
  if (options.resamples <= 0 || !usable_point) return result;

  // A resample is the multiset of its rows: w_j = how often row j is drawn, and every sum over
  // the resample is sum_j w_j t_j over per-row terms computed once, read in order (no gathers),
  // on the outputs centred once (as SALib's bootstrap of its standardised Y):
  //   p_j = f(A)_j + f(B)_j,  q_j = f(A)_j^2 + f(B)_j^2  (the resample's V = Q/(2n) - (P/(2n))^2;
  //   the centring keeps P small, so nothing cancels),
  //   per factor the summands of X13 and X14, f(B)_j (f(AB_i)_j - f(A)_j) and (f(A)_j - f(AB_i)_j)^2,
  //   per pair f(BA_i)_j f(AB_k)_j - f(A)_j f(B)_j.
  // Each resample is summed by one thread in a fixed order: the same bits for any thread count.
  const size_t p = pairs.size();
  const size_t columns = 2 + 2 * d + p, blocks = (columns + kLanes - 1) / kLanes;
  // Column c of row j at terms[(c / kLanes) n kLanes + j kLanes + c % kLanes] (unused lanes 0).
  std::vector<double> terms(blocks * n * kLanes, 0.0);
  const auto term = [&](size_t col, size_t j) -> double& {
    return terms[((col / kLanes) * n + j) * kLanes + col % kLanes];
  };
  for (size_t j = 0; j < n; ++j) {
    const double a = c.f_A[j], b = c.f_B[j];
    term(0, j) = a + b;
    term(1, j) = a * a + b * b;
    for (size_t i = 0; i < d; ++i) {
      const double abij = c.f_AB[i][j];
      term(2 + i, j) = b * (abij - a);               // X13
      term(2 + d + i, j) = (a - abij) * (a - abij);  // X14
    }
    for (size_t q = 0; q < p; ++q)
      term(2 + 2 * d + q, j) = c.f_BA[pairs[q].first][j] * c.f_AB[pairs[q].second][j] - a * b;
  }
  const int resamples = options.resamples;
  const size_t per = d + d + p;  // S1, ST, S2 of one resample
  std::vector<double> boot(static_cast<size_t>(resamples) * per);
#pragma omp parallel num_threads(std::max(1, options.threads))
  {
    std::vector<double> weight(n), sums(blocks * kLanes);
#pragma omp for schedule(static)
    for (int b = 0; b < resamples; ++b) {
      std::fill(weight.begin(), weight.end(), 0.0);
      AddBootstrapRows(options.seed, b, n, weight.data());
      for (size_t k = 0; k < blocks; ++k) {
        WeightedSums(weight.data(), terms.data() + k * n * kLanes, n, sums.data() + k * kLanes);
      }
      const double shift = sums[0] / (2.0 * n);
      const double variance = sums[1] / (2.0 * n) - shift * shift;
      const bool usable = variance > 0.0 && std::isfinite(variance);
      double* out = boot.data() + static_cast<size_t>(b) * per;
      for (size_t i = 0; i < d; ++i) {
        out[i] = usable ? sums[2 + i] / n / variance : kNaN;
        out[d + i] = usable ? sums[2 + d + i] / n / (2.0 * variance) : kNaN;
      }
      for (size_t q = 0; q < p; ++q) {
        out[2 * d + q] =
            usable ? sums[2 + 2 * d + q] / n / variance - out[pairs[q].first] - out[pairs[q].second] : kNaN;
      }
    }
  }
  // Percentile interval and normal half-width of column col of the resamples; a resample whose
  // variance is 0 gives NaN and is dropped (rare: few distinct rows).
  const auto interval = [&](size_t col, double* low, double* high, double* conf) {
    std::vector<double> v;
    v.reserve(static_cast<size_t>(resamples));
    for (int b = 0; b < resamples; ++b) {
      const double x = boot[static_cast<size_t>(b) * per + col];
      if (std::isfinite(x)) v.push_back(x);
    }
    *conf = NormalHalfWidth(v);
    std::sort(v.begin(), v.end());
    *low = SortedPercentile(v, 0.025);
    *high = SortedPercentile(v, 0.975);
  };
  for (size_t i = 0; i < d; ++i) {
    SobolIndex& x = result.first[i];
    interval(i, &x.S1_low, &x.S1_high, &x.S1_conf);
    interval(d + i, &x.ST_low, &x.ST_high, &x.ST_conf);
  }
  for (size_t q = 0; q < p; ++q) {
    SobolIndex2& x = result.second[q];
    interval(2 * d + q, &x.S2_low, &x.S2_high, &x.S2_conf);
  }
  return result;
}

}  // namespace famvr
