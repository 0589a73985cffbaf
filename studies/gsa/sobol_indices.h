#pragma once
// Variance-based sensitivity indices from the outputs of Saltelli's design
// (docs/model.md X12-X14; studies/sampling/saltelli_design.h). Every output is first centred,
// f <- f - mean(f) over all the design's outputs of the rows used (A, AB_i, [BA_i,] B: SALib's
// Y - Y.mean(); section 15, revised: the uncentred estimator's noise grows with mean / sd). Then
//
//   S_i  = mean_j f(B)_j (f(AB_i)_j - f(A)_j) / V          (X13, Saltelli et al. 2010)
//   ST_i = mean_j (f(A)_j - f(AB_i)_j)^2 / (2 V)           (X14, Jansen 1999)
//   V    = variance (1/(2N) sum, not 1/(2N - 1)) of the 2N outputs of A and B,
//   S_ik = mean_j (f(BA_i)_j f(AB_k)_j - f(A)_j f(B)_j) / V - S_i - S_k   (i < k; Saltelli 2002,
//          as SALib's calc_second_order=True: BA_i and AB_k share x_i from A and x_k from B),
//
// so the point estimates are SALib's sobol.analyze on the same table (to rounding), with 95 %
// bootstrap intervals in two forms: B resamples of the rows j with replacement (the same rows
// for A, B and every AB_i; the outputs centred once, as SALib does), the percentiles 2.5 and
// 97.5 (linear interpolation between order statistics, numpy's default) and SALib's normal form
// S1_conf = 1.959964 x the resamples' standard deviation (ddof 1). The resamples are
// drawn by boost::random::mt19937_64 seeded per resample (BootstrapRows), and each
// is summed by one thread as sum_j w_j t_j over per-row terms t_j (w_j: how often
// row j is drawn), so the intervals are the same for any thread count.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace famvr {

/// The outputs of one Saltelli design, split by matrix.
struct SaltelliOutputs {
  std::vector<double> f_A;                ///< f(A)_j, j = 0 ... N-1
  std::vector<double> f_B;                ///< f(B)_j
  std::vector<std::vector<double>> f_AB;  ///< f_AB[i][j] = f(AB_i)_j
  std::vector<std::vector<double>> f_BA;  ///< f_BA[i][j] = f(BA_i)_j (empty: a first-order design)

  size_t rows() const { return f_A.size(); }
  size_t factors() const { return f_AB.size(); }
};

/// Splits the outputs of a design in block order (A_j, AB_1,j ... AB_d,j, [BA_1,j ... BA_d,j,] B_j
/// per j). outputs.size() must be a multiple of d + 2 (second_order: 2d + 2).
SaltelliOutputs SplitSaltelliOutputs(const std::vector<double>& outputs, size_t factors, bool second_order = false);

/// The first `rows` rows j (0: all) of `outputs`, every output minus the mean of all of them
/// (A, every AB_i and BA_i, B): the centring of section 15 (SALib's Y - Y.mean()).
SaltelliOutputs CentredSaltelliOutputs(const SaltelliOutputs& outputs, size_t rows = 0);

/// Point estimates of X13, X14 on the rows rows[0 .. n-1] (indices into the design's j; may
/// repeat) of outputs as given: EstimateSobol centres them first (CentredSaltelliOutputs).
struct SobolPointEstimate {
  std::vector<double> S1;
  std::vector<double> ST;
  double variance = 0.0;
};
SobolPointEstimate SobolPointEstimates(const SaltelliOutputs& outputs, const size_t* rows, size_t n);

/// Bootstrap half-width in SALib's normal form: z_0.975 x the resamples' standard deviation.
inline constexpr double kNormalZ95 = 1.959963984540054;

struct SobolIndex {
  double S1 = 0.0, S1_low = 0.0, S1_high = 0.0;
  double ST = 0.0, ST_low = 0.0, ST_high = 0.0;
  double S1_conf = 0.0, ST_conf = 0.0;  ///< kNormalZ95 x sd (ddof 1) of the resamples (SALib's columns)
};

struct SobolOptions {
  size_t rows = 0;       ///< use the first `rows` rows j (0: all)
  int resamples = 1000;  ///< bootstrap resamples (0: no intervals: low = high = estimate, conf = 0)
  uint64_t seed = 1;     ///< bootstrap seed
  int threads = 1;       ///< OpenMP threads for the resamples
};

/// S_i, ST_i and their intervals for every factor. A non-finite output or a
/// zero variance gives NaN indices (the caller reports it).
std::vector<SobolIndex> EstimateSobolIndices(const SaltelliOutputs& outputs, const SobolOptions& options);

/// A second-order index S_ik (i < k) with its bootstrap interval.
struct SobolIndex2 {
  size_t i = 0, k = 0;
  double S2 = 0.0, S2_low = 0.0, S2_high = 0.0;
  double S2_conf = 0.0;  ///< kNormalZ95 x sd (ddof 1) of the resamples
};

struct SobolEstimates {
  std::vector<SobolIndex> first;    ///< per factor
  std::vector<SobolIndex2> second;  ///< pairs (0,1), (0,2) ... (d-2,d-1); empty without f_BA
};

/// EstimateSobolIndices plus, for a design with BA_i blocks, every S_ik on the same resamples.
SobolEstimates EstimateSobol(const SaltelliOutputs& outputs, const SobolOptions& options);

/// Percentile q in [0, 1] of sorted values, linear interpolation (numpy "linear").
double SortedPercentile(const std::vector<double>& sorted, double q);

/// kNormalZ95 x the standard deviation (1 / (n - 1)) of values: SALib's "_conf" half-width.
double NormalHalfWidth(const std::vector<double>& values);

/// The rows of bootstrap resample b of n rows: boost::random::mt19937_64 seeded by
/// splitmix64(seed, b); for n = 2^k (k <= 16) each 64-bit draw gives four rows (the top k bits
/// of its 16-bit quarters), for larger 2^k floor(64 / k) k-bit fields, otherwise
/// uniform_int_distribution(0, n - 1).
void BootstrapRows(uint64_t seed, int b, size_t n, size_t* rows);

}  // namespace famvr
