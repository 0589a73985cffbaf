#include "studies/gsa/sobol_indices.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace famvr {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// splitmix64: independent seeds for the resamples from one study seed.
uint64_t MixSeed(uint64_t seed, uint64_t b) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

SaltelliOutputs SplitSaltelliOutputs(const std::vector<double>& outputs, size_t factors) {
  const size_t block = factors + 2;
  if (outputs.size() % block != 0) {
    throw std::invalid_argument("Saltelli outputs: " + std::to_string(outputs.size()) + " values, not a multiple of " +
                                std::to_string(block));
  }
  const size_t n = outputs.size() / block;
  SaltelliOutputs s;
  s.f_A.resize(n);
  s.f_B.resize(n);
  s.f_AB.assign(factors, std::vector<double>(n));
  for (size_t j = 0; j < n; ++j) {
    const double* y = outputs.data() + j * block;
    s.f_A[j] = y[0];
    for (size_t i = 0; i < factors; ++i) s.f_AB[i][j] = y[1 + i];
    s.f_B[j] = y[block - 1];
  }
  return s;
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

double SortedPercentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(lo);
  return sorted[lo] + t * (sorted[hi] - sorted[lo]);
}

void BootstrapRows(uint64_t seed, int b, size_t n, size_t* rows) {
  boost::random::mt19937_64 rng(MixSeed(seed, static_cast<uint64_t>(b)));
  if (n >= 2 && (n & (n - 1)) == 0) {
    // n = 2^k (every Sobol' design and its convergence subsets): Boost's uniform_int_distribution
    // divides the engine's 2^64 - 1 range into buckets of (2^64 - 1) / n + 1 = 2^(64-k) values
    // (the remainder is n - 1), i.e. x / 2^(64-k) = x >> (64 - k): the same rows, no division.
    const int shift = 64 - std::countr_zero(n);
    for (size_t k = 0; k < n; ++k) rows[k] = static_cast<size_t>(rng() >> shift);
    return;
  }
  boost::random::uniform_int_distribution<size_t> pick(0, n - 1);
  for (size_t k = 0; k < n; ++k) rows[k] = pick(rng);
}

std::vector<SobolIndex> EstimateSobolIndices(const SaltelliOutputs& o, const SobolOptions& options) {
  const size_t n = options.rows == 0 ? o.rows() : std::min(options.rows, o.rows());
  const size_t d = o.factors();
  std::vector<size_t> all(n);
  std::iota(all.begin(), all.end(), size_t{0});
  const SobolPointEstimate point = SobolPointEstimates(o, all.data(), n);
  std::vector<SobolIndex> result(d);
  for (size_t i = 0; i < d; ++i) {
    result[i] = {point.S1[i], point.S1[i], point.S1[i], point.ST[i], point.ST[i], point.ST[i]};
  }
  if (options.resamples <= 0 || !std::isfinite(point.variance) || !(point.variance > 0.0)) return result;

  // The resamples sum per-row terms computed once: f(A)_j + f(B)_j, and per factor the summands
  // of X13 and X14, f(B)_j (f(AB_i)_j - f(A)_j) and (f(A)_j - f(AB_i)_j)^2, each the same double
  // SobolPointEstimates forms and summed in the same order, so the bits are its bits.
  // A row's terms on as few cache lines as possible (stride a multiple of 8 doubles when d <= 3,
  // 64-byte aligned): the resamples gather rows at random.
  const size_t stride = 2 + 2 * d <= 8 ? 8 : 2 + 2 * d;
  std::vector<double> sums(n), storage(n * stride + 8);
  double* const terms = storage.data() + ((64 - reinterpret_cast<std::uintptr_t>(storage.data()) % 64) % 64) / 8;
  for (size_t j = 0; j < n; ++j) {
    const double a = o.f_A[j], b = o.f_B[j];
    sums[j] = a + b;
    double* t = terms + j * stride;
    t[0] = a;
    t[1] = b;
    for (size_t i = 0; i < d; ++i) {
      const double abij = o.f_AB[i][j];
      t[2 + 2 * i] = b * (abij - a);
      t[3 + 2 * i] = (a - abij) * (a - abij);
    }
  }
  const int resamples = options.resamples;
  std::vector<double> s1(static_cast<size_t>(resamples) * d), st(static_cast<size_t>(resamples) * d);
#pragma omp parallel num_threads(std::max(1, options.threads))
  {
    std::vector<size_t> rows(n);
    std::vector<double> first(d), total(d);
#pragma omp for schedule(static)
    for (int b = 0; b < resamples; ++b) {
      BootstrapRows(options.seed, b, n, rows.data());
      constexpr size_t kAhead = 16;  // prefetch distance (rows are known in advance)
      double sum = 0.0;
      for (size_t k = 0; k < n; ++k) {
        if (k + kAhead < n) __builtin_prefetch(sums.data() + rows[k + kAhead]);
        sum += sums[rows[k]];
      }
      const double mean = sum / (2.0 * n);
      double squares = 0.0;
      std::fill(first.begin(), first.end(), 0.0);
      std::fill(total.begin(), total.end(), 0.0);
      for (size_t k = 0; k < n; ++k) {
        if (k + kAhead < n) __builtin_prefetch(terms + rows[k + kAhead] * stride);
        const double* t = terms + rows[k] * stride;
        const double a = t[0] - mean, bb = t[1] - mean;
        squares += a * a + bb * bb;
        for (size_t i = 0; i < d; ++i) {
          first[i] += t[2 + 2 * i];
          total[i] += t[3 + 2 * i];
        }
      }
      const double variance = squares / (2.0 * n);
      const bool usable = variance > 0.0 && std::isfinite(variance);
      for (size_t i = 0; i < d; ++i) {
        s1[i * resamples + b] = usable ? first[i] / n / variance : kNaN;
        st[i * resamples + b] = usable ? total[i] / n / (2.0 * variance) : kNaN;
      }
    }
  }
  for (size_t i = 0; i < d; ++i) {
    std::vector<double> a(s1.begin() + i * resamples, s1.begin() + (i + 1) * resamples);
    std::vector<double> t(st.begin() + i * resamples, st.begin() + (i + 1) * resamples);
    // A resample whose variance is 0 gives NaN; drop such resamples (rare: few distinct rows).
    a.erase(std::remove_if(a.begin(), a.end(), [](double x) { return !std::isfinite(x); }), a.end());
    t.erase(std::remove_if(t.begin(), t.end(), [](double x) { return !std::isfinite(x); }), t.end());
    std::sort(a.begin(), a.end());
    std::sort(t.begin(), t.end());
    result[i].S1_low = SortedPercentile(a, 0.025);
    result[i].S1_high = SortedPercentile(a, 0.975);
    result[i].ST_low = SortedPercentile(t, 0.025);
    result[i].ST_high = SortedPercentile(t, 0.975);
  }
  return result;
}

}  // namespace famvr
