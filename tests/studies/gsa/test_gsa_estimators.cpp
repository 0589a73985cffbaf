// Sobol' (X13, X14) and Morris (X15) estimators and the Wilson interval (X17):
// a hand-made table computed directly, the Ishigami and G functions against their
// closed forms (X16) with interval coverage over the fixed seeds 1 ... 20 (second-order
// S_ij against Ishigami's closed form, itself checked by quadrature, and the G function's), Morris
// on a linear function and its ranking of the G function's factors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "studies/gsa/gsa_estimates.h"
#include "studies/gsa/morris_indices.h"
#include "studies/gsa/sobol_indices.h"
#include "studies/gsa/test_functions.h"
#include "studies/sampling/morris_design.h"
#include "studies/sampling/saltelli_design.h"
#include "studies/sampling/wilson_interval.h"

namespace famvr {
namespace {

using nlohmann::json;

// A hand table, N = 4, d = 2, second order (blocks A_j, AB_1,j, AB_2,j, BA_1,j, BA_2,j, B_j):
//   f(A) = 0 1 0 1,  f(AB_1) = 4 5 0 2,  f(AB_2) = 3 0 1 0,  f(BA_1) = 4 4 5 4,  f(BA_2) = 3 0 4 1,
//   f(B) = 0 1 1 4.
// Section 15: centre on the mean of all 24 outputs, 48 / 24 = 2:
//   A' = -2 -1 -2 -1,  B' = -2 -1 -1 2,  AB_1' = 2 3 -2 0,  AB_2' = 1 -2 -1 -2,  BA_1' = 2 2 3 2.
// V = 1/8 sum over {A, B} = {0 1 0 1 0 1 1 4} (mean 1) of squares 1 0 1 0 1 0 0 9 = 12 / 8 = 3/2.
// X13: S_1 = mean B' (AB_1 - A) = mean(-2*4, -1*4, -1*0, 2*1) = -10/4, / V = -5/3;
//      S_2 = mean B' (AB_2 - A) = mean(-2*3, -1*-1, -1*1, 2*-1) = -8/4, / V = -4/3.
// X14: ST_1 = mean (A - AB_1)^2 / (2V) = (16 + 16 + 0 + 1) / 4 / 3 = 11/4;
//      ST_2 = (9 + 1 + 1 + 1) / 4 / 3 = 1.
// S_12 = mean(BA_1' AB_2' - A' B') / V - S_1 - S_2 = ((2 - 4 - 3 - 4) - (4 + 1 + 2 - 2)) / 4 / (3/2) + 5/3 + 4/3
//      = -14/6 + 3 = 2/3.
// What wrong estimators give on the same table (each differs by more than 0.2):
//   uncentred X13: S_1 = mean B (AB_1 - A) / V = (0 + 4 + 0 + 4) / 4 / V = 4/3, S_2 = -2/3, and
//   S_12 = mean(BA_1 AB_2 - A B) / V - S_1 - S_2 = (17 - 5) / 4 / V - 4/3 + 2/3 = 4/3;
//   Sobol' 1993, mean B' AB_1' / V = (-4 - 3 + 2 + 0) / 4 / V = -5/6; V of f(A) only = 1/4 (ST_1 = 33/2);
//   V with 1 / (2N - 1) = 12/7 (S_1 = -35/24).
const std::vector<double> kHandA = {0, 1, 0, 1}, kHandAB1 = {4, 5, 0, 2}, kHandAB2 = {3, 0, 1, 0},
                          kHandBA1 = {4, 4, 5, 4}, kHandBA2 = {3, 0, 4, 1}, kHandB = {0, 1, 1, 4};

std::vector<double> HandTableBlocks(double add) {
  std::vector<double> y;
  for (size_t j = 0; j < 4; ++j) {
    for (double v : {kHandA[j], kHandAB1[j], kHandAB2[j], kHandBA1[j], kHandBA2[j], kHandB[j]}) y.push_back(v + add);
  }
  return y;
}

TEST(SobolEstimators, HandTableOfCentredS1STAndS12) {
  const SaltelliOutputs split = SplitSaltelliOutputs(HandTableBlocks(0.0), 2, /*second_order=*/true);
  EXPECT_EQ(split.f_A, kHandA);
  EXPECT_EQ(split.f_B, kHandB);
  EXPECT_EQ(split.f_BA[1], kHandBA2);
  SobolOptions options;
  options.resamples = 0;
  const SobolEstimates est = EstimateSobol(split, options);
  EXPECT_NEAR(est.first[0].S1, -5.0 / 3.0, 1e-14);
  EXPECT_NEAR(est.first[1].S1, -4.0 / 3.0, 1e-14);
  EXPECT_NEAR(est.first[0].ST, 11.0 / 4.0, 1e-14);
  EXPECT_NEAR(est.first[1].ST, 1.0, 1e-14);
  ASSERT_EQ(est.second.size(), 1u);
  EXPECT_NEAR(est.second[0].S2, 2.0 / 3.0, 1e-14);
  // Without resamples there is no interval: low = high = the estimate, no half-width.
  EXPECT_EQ(est.first[0].S1_low, est.first[0].S1);
  EXPECT_EQ(est.first[0].S1_conf, 0.0);
  // The first two rows only (a convergence subset) are centred on their own 12 outputs:
  // mean (0+4+3+4+3+0 + 1+5+0+4+0+1) / 12 = 25/12; {A, B} = {0 1 0 1}: V = 1/4;
  // S_1 = mean((B - 25/12) (AB_1 - A)) / V = ((-25/12) 4 + (-13/12) 4) / 2 / (1/4) = -76/3;
  // ST_2 = mean (A - AB_2)^2 / (2V) = (9 + 1) / 2 / (1/2) = 10.
  options.rows = 2;
  const SobolEstimates half = EstimateSobol(split, options);
  EXPECT_NEAR(half.first[0].S1, -76.0 / 3.0, 1e-12);
  EXPECT_NEAR(half.first[1].ST, 10.0, 1e-12);
}

TEST(SobolEstimators, PercentileIsNumpysLinear) {
  EXPECT_DOUBLE_EQ(SortedPercentile({1, 2, 3, 4}, 0.25), 1.75);  // numpy.percentile([1,2,3,4], 25)
  EXPECT_DOUBLE_EQ(SortedPercentile({1, 2, 3, 4}, 0.975), 3.925);
}

/// Ishigami evaluated here (not by the library) on a unit design mapped to [-pi, pi]^3.
std::vector<double> IshigamiOutputs(const UnitDesign& d) {
  std::vector<double> y(d.rows);
  const double pi = std::numbers::pi;
  for (size_t i = 0; i < d.rows; ++i) {
    const double x1 = -pi + 2 * pi * d.at(i, 0), x2 = -pi + 2 * pi * d.at(i, 1), x3 = -pi + 2 * pi * d.at(i, 2);
    y[i] = std::sin(x1) + 7.0 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
  }
  return y;
}

FactorSet UnitFactors(size_t d) {
  json spec = json::object();
  for (size_t i = 0; i < d; ++i) {
    std::string name = "x";  // (two steps: GCC 12 warns falsely on "x" + to_string)
    name += std::to_string(i + 1);
    spec[name] = {{"dist", "uniform"}, {"a", 0}, {"b", 1}};
  }
  FactorSet set = ParseFactorSet(spec, "test", "factors");
  std::sort(set.factors.begin(), set.factors.end(), [](const Factor& a, const Factor& b) {
    return std::stoi(a.field.substr(1)) < std::stoi(b.field.substr(1));
  });
  return MakeFactorSet(set.factors);
}

// Published closed form (docs/model.md X16, from Saltelli et al. 2008, a = 7, b = 0.1).
const std::vector<double> kIshigamiS1 = {0.3139, 0.4424, 0.0};
const std::vector<double> kIshigamiST = {0.5576, 0.4424, 0.2437};

TEST(ClosedForms, IshigamiAndGReproduceThePublishedNumbers) {
  const ClosedFormIndices c = IshigamiIndices();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(c.S1[i], kIshigamiS1[i], 1e-4);
    EXPECT_NEAR(c.ST[i], kIshigamiST[i], 1e-4);
  }
  // G with a = (0, 1): V_1 = 1/3, V_2 = 1/12, V = (4/3)(13/12) - 1 = 4/9; S = (3/4, 3/16), ST = (13/16, 1/4).
  const ClosedFormIndices g = SobolGIndices({0.0, 1.0});
  EXPECT_NEAR(g.S1[0], 0.75, 1e-15);
  EXPECT_NEAR(g.S1[1], 0.1875, 1e-15);
  EXPECT_NEAR(g.ST[0], 13.0 / 16.0, 1e-15);
  EXPECT_NEAR(g.ST[1], 0.25, 1e-15);
  const double pi = std::numbers::pi;
  EXPECT_NEAR(Ishigami(pi / 2, pi / 2, 1.0), 1 + 7 + 0.1, 1e-14);
  const double x[2] = {0.0, 0.75};
  EXPECT_NEAR(SobolG(x, {0.0, 1.0}), 2.0 * 2.0 / 2.0, 1e-15);
}

TEST(SobolEstimators, AConstantAddedToTheOutputChangesNoIndex) {
  // Centring (section 15): the indices of f + c are those of f. Without it S_i moves by
  // c mean(AB_i - A) / V (here by ~1e3 on the hand table, and by ~1e3 / sqrt(N) on Ishigami).
  SobolOptions options;
  options.resamples = 0;
  const SobolEstimates a = EstimateSobol(SplitSaltelliOutputs(HandTableBlocks(0.0), 2, true), options);
  const SobolEstimates b = EstimateSobol(SplitSaltelliOutputs(HandTableBlocks(1e3), 2, true), options);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.first[i].S1, b.first[i].S1, 1e-12 * 3);  // index scale ~ 3 on this table
    EXPECT_NEAR(a.first[i].ST, b.first[i].ST, 1e-12 * 3);
  }
  EXPECT_NEAR(a.second[0].S2, b.second[0].S2, 1e-12 * 3);
  const UnitDesign d = SaltelliDesign(UnitFactors(3), 256, BaseSampler::kSobol, 5, true);
  std::vector<double> y = IshigamiOutputs(d), shifted = y;
  for (double& v : shifted) v += 1e3;
  const SobolEstimates c = EstimateSobol(SplitSaltelliOutputs(y, 3, true), options);
  const SobolEstimates e = EstimateSobol(SplitSaltelliOutputs(shifted, 3, true), options);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(c.first[i].S1, e.first[i].S1, 1e-12);
    EXPECT_NEAR(c.first[i].ST, e.first[i].ST, 1e-12);
    EXPECT_NEAR(c.second[i].S2, e.second[i].S2, 1e-12);
  }
}

TEST(SobolEstimators, IshigamiWithin002AtN8192) {
  const FactorSet f = UnitFactors(3);
  const UnitDesign d = SaltelliDesign(f, 8192, BaseSampler::kSobol, 1);
  SobolOptions options;
  options.resamples = 200;
  const auto est = EstimateSobolIndices(SplitSaltelliOutputs(IshigamiOutputs(d), 3), options);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(est[i].S1, kIshigamiS1[i], 0.02) << "S1 x" << i + 1;
    EXPECT_NEAR(est[i].ST, kIshigamiST[i], 0.02) << "ST x" << i + 1;
    EXPECT_LE(est[i].S1_low, est[i].S1);
    EXPECT_GE(est[i].S1_high, est[i].S1);
  }
}

/// Fraction of (index, seed) pairs, seeds 1 ... 20, whose 95 % interval holds the closed form.
double Coverage(const std::function<std::vector<double>(const UnitDesign&)>& model, const FactorSet& f, size_t n,
                const ClosedFormIndices& truth, BaseSampler sampler) {
  int inside = 0, pairs = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const UnitDesign d = SaltelliDesign(f, n, sampler, seed);
    SobolOptions options;
    options.resamples = 1000;
    options.seed = seed;
    options.threads = 2;
    const auto est = EstimateSobolIndices(SplitSaltelliOutputs(model(d), f.size()), options);
    for (size_t i = 0; i < f.size(); ++i) {
      inside += est[i].S1_low <= truth.S1[i] && truth.S1[i] <= est[i].S1_high;
      inside += est[i].ST_low <= truth.ST[i] && truth.ST[i] <= est[i].ST_high;
      pairs += 2;
    }
  }
  return static_cast<double>(inside) / pairs;
}

TEST(SobolEstimators, IshigamiIntervalsCoverTheTruthOverSeeds1To20) {
  const FactorSet f = UnitFactors(3);
  for (BaseSampler sampler : {BaseSampler::kSobol, BaseSampler::kRandom}) {
    const double coverage = Coverage(IshigamiOutputs, f, 1024, IshigamiIndices(), sampler);
    EXPECT_GE(coverage, 0.85) << BaseSamplerName(sampler);
    // Both bounds for the random design, where the row bootstrap is the right model: intervals
    // too wide (e.g. correlated resample rows) fail the upper one. A Sobol' design's errors are
    // smaller than i.i.d. rows' (QMC), so its bootstrap intervals over-cover (~1, docs/model.md).
    if (sampler == BaseSampler::kRandom) {
      EXPECT_LE(coverage, 0.995) << BaseSamplerName(sampler);
    }
  }
}

std::function<std::vector<double>(const UnitDesign&)> GOutputs(const std::vector<double>& a) {
  return [a](const UnitDesign& d) {
    std::vector<double> y(d.rows);
    for (size_t r = 0; r < d.rows; ++r) {
      double p = 1.0;
      for (size_t i = 0; i < a.size(); ++i) p *= (std::fabs(4 * d.at(r, static_cast<int>(i)) - 2) + a[i]) / (1 + a[i]);
      y[r] = p;
    }
    return y;
  };
}

TEST(SobolEstimators, GFunctionForSeveralAVectors) {
  for (const std::vector<double>& a : {std::vector<double>{0, 1, 4.5, 9, 99, 99}, std::vector<double>{0.5, 0.5, 3},
                                       std::vector<double>{0, 2, 6, 12}}) {
    const FactorSet f = UnitFactors(a.size());
    const ClosedFormIndices truth = SobolGIndices(a);
    const UnitDesign d = SaltelliDesign(f, 8192, BaseSampler::kSobol, 1);
    SobolOptions options;
    options.resamples = 0;
    const auto est = EstimateSobolIndices(SplitSaltelliOutputs(GOutputs(a)(d), a.size()), options);
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(est[i].S1, truth.S1[i], 0.02) << "a_" << i << " = " << a[i];
      EXPECT_NEAR(est[i].ST, truth.ST[i], 0.02) << "a_" << i << " = " << a[i];
    }
    EXPECT_GE(Coverage(GOutputs(a), f, 1024, truth, BaseSampler::kSobol), 0.85) << a.size() << " factors";
    if (a.size() != 3) continue;  // both bounds on one a vector (the random design; cost)
    const double random = Coverage(GOutputs(a), f, 1024, truth, BaseSampler::kRandom);
    EXPECT_GE(random, 0.85) << a.size() << " factors " << random;
    EXPECT_LE(random, 0.995) << a.size() << " factors " << random;
  }
}

TEST(SobolEstimators, BootstrapIsTheSameForOneAndTwoThreads) {
  const FactorSet f = UnitFactors(3);
  const UnitDesign d = SaltelliDesign(f, 512, BaseSampler::kSobol, 4);
  const SaltelliOutputs split = SplitSaltelliOutputs(IshigamiOutputs(d), 3);
  SobolOptions one;
  one.threads = 1;
  SobolOptions two = one;
  two.threads = 2;
  const auto a = EstimateSobolIndices(split, one), b = EstimateSobolIndices(split, two);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a[i].S1_low, b[i].S1_low);
    EXPECT_EQ(a[i].ST_high, b[i].ST_high);
    EXPECT_LT(a[i].S1_low, a[i].S1_high);
  }
}

TEST(SobolEstimators, BootstrapIntervalsArePercentilesOfDirectlyComputedResamples) {
  // The estimator sums per-row terms weighted by how often each row is drawn; here every
  // resample is recomputed from its drawn rows by SobolPointEstimates (gathered, two-pass V) on
  // the outputs centred once (as SALib's bootstrap of its standardised Y).
  const FactorSet f = UnitFactors(3);
  for (size_t n : {size_t{256}, size_t{300}}) {  // a power of 2 (fields of one draw) and not
    const UnitDesign d = SaltelliDesign(f, n, BaseSampler::kRandom, 7);
    const SaltelliOutputs split = SplitSaltelliOutputs(IshigamiOutputs(d), 3);
    const SaltelliOutputs centred = CentredSaltelliOutputs(split);
    SobolOptions options;
    options.resamples = 200;
    options.seed = 11;
    const auto est = EstimateSobolIndices(split, options);
    std::vector<std::vector<double>> s1(3), st(3);
    std::vector<size_t> rows(n);
    for (int b = 0; b < options.resamples; ++b) {
      BootstrapRows(options.seed, b, n, rows.data());
      const SobolPointEstimate e = SobolPointEstimates(centred, rows.data(), n);
      for (int i = 0; i < 3; ++i) {
        s1[i].push_back(e.S1[i]);
        st[i].push_back(e.ST[i]);
      }
    }
    for (int i = 0; i < 3; ++i) {
      // SALib's normal form: 1.96 x the sample standard deviation (1 / (B - 1)) of the resamples.
      double mean = 0.0, squares = 0.0;
      for (double x : s1[i]) mean += x / s1[i].size();
      for (double x : s1[i]) squares += (x - mean) * (x - mean);
      EXPECT_NEAR(est[i].S1_conf, 1.959963984540054 * std::sqrt(squares / (s1[i].size() - 1)), 1e-12) << n;
      std::sort(s1[i].begin(), s1[i].end());
      std::sort(st[i].begin(), st[i].end());
      EXPECT_NEAR(est[i].S1_low, SortedPercentile(s1[i], 0.025), 1e-12) << n;
      EXPECT_NEAR(est[i].S1_high, SortedPercentile(s1[i], 0.975), 1e-12) << n;
      EXPECT_NEAR(est[i].ST_low, SortedPercentile(st[i], 0.025), 1e-12) << n;
      EXPECT_NEAR(est[i].ST_high, SortedPercentile(st[i], 0.975), 1e-12) << n;
    }
  }
}

TEST(SobolEstimators, BootstrapRowsAreUniform) {
  // n = 2^k rows come from bit fields of the draws, other n from uniform_int_distribution:
  // each row's share over 4000 resamples is 1/n within 5 standard errors.
  for (size_t n : {size_t{2}, size_t{8}, size_t{1} << 17, size_t{12}}) {
    const size_t resamples = n > 1000 ? 4 : 4000;
    std::vector<double> count(n, 0.0);
    std::vector<size_t> rows(n);
    for (size_t b = 0; b < resamples; ++b) {
      BootstrapRows(3, static_cast<int>(b), n, rows.data());
      for (size_t r : rows) count[r] += 1.0;
    }
    const double draws = static_cast<double>(resamples * n), p = 1.0 / n;
    const double se = std::sqrt(p * (1 - p) / draws);
    double worst = 0.0;
    if (n > 1000) {  // many rows: the mean and variance of the counts (Poisson(1) per draw of n)
      double mean = 0.0, var = 0.0;
      for (double c : count) mean += c / resamples;
      mean /= n;
      for (double c : count) var += (c / resamples - mean) * (c / resamples - mean);
      var /= n;
      EXPECT_NEAR(mean, 1.0, 1e-12) << n;
      EXPECT_NEAR(var, (1.0 - p) / resamples, 0.05 / resamples) << n;
      continue;
    }
    for (double c : count) worst = std::max(worst, std::fabs(c / draws - p) / se);
    EXPECT_LT(worst, 5.0) << n;
  }
}

TEST(SobolEstimators, BootstrapRowsOfOneResampleAreIndependent) {
  // For n = 2^k one 64-bit draw gives four rows: each of them must be independent of the one
  // before it (a field reused for two rows would make P(row k = row k-1) = 1 at that position).
  // Per position k mod 4, P(row k = row k-1) = 1/n and the pair (row k-1, row k) uniform on n^2:
  // counts within 5 standard errors over 4000 resamples.
  for (size_t n : {size_t{8}, size_t{16}, size_t{64}}) {
    const int resamples = 4000;
    std::vector<size_t> rows(n);
    std::vector<double> equal(4, 0.0), trials(4, 0.0);
    std::vector<double> pairs(n * n, 0.0);
    double pair_count = 0.0;
    for (int b = 0; b < resamples; ++b) {
      BootstrapRows(5, b, n, rows.data());
      for (size_t k = 1; k < n; ++k) {
        equal[k % 4] += rows[k] == rows[k - 1];
        trials[k % 4] += 1.0;
        if (k % 4 != 0) {  // within one draw
          pairs[rows[k - 1] * n + rows[k]] += 1.0;
          pair_count += 1.0;
        }
      }
    }
    const double p = 1.0 / n;
    for (int position = 0; position < 4; ++position) {
      const double se = std::sqrt(p * (1 - p) / trials[position]);
      EXPECT_NEAR(equal[position] / trials[position], p, 5 * se) << "n " << n << ", position " << position;
    }
    // Chi-square of the within-draw pairs against uniform, n^2 - 1 degrees of freedom: mean
    // n^2 - 1, sd sqrt(2 (n^2 - 1)); 6 sd above the mean fails.
    const double expected = pair_count / (n * n);
    double chi2 = 0.0;
    for (double c : pairs) chi2 += (c - expected) * (c - expected) / expected;
    const double dof = static_cast<double>(n * n - 1);
    EXPECT_LT(chi2, dof + 6 * std::sqrt(2 * dof)) << n;
  }
}

// Ishigami (a = 7, b = 0.1) second order: f_13 = b (x3^4 - E x3^4) sin x1, so
// V_13 = b^2 Var(x3^4) E sin^2 x1 = b^2 (pi^8/9 - pi^8/25) / 2 = b^2 pi^8 (1/18 - 1/50), V_12 = V_23 = 0,
// with V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2.
double IshigamiS13() {
  const double a = 7.0, b = 0.1, p4 = std::pow(std::numbers::pi, 4), p8 = p4 * p4;
  return b * b * p8 * (1.0 / 18 - 1.0 / 50) / (a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5);
}

TEST(ClosedForms, IshigamiSecondOrderMatchesBruteForceQuadrature) {
  // Composite Simpson on m + 1 nodes per axis over [-pi, pi]^3: the conditional means
  // E[f | x_i, x_k] and E[f | x_i] by integrating f itself, V_ik = Var E[f | x_i, x_k] - V_i - V_k.
  const int m = 120;
  const double pi = std::numbers::pi, h = 2 * pi / m;
  std::vector<double> x(m + 1), w(m + 1);
  for (int i = 0; i <= m; ++i) {
    x[i] = -pi + i * h;
    w[i] = (i == 0 || i == m ? 1.0 : i % 2 ? 4.0 : 2.0) / (3.0 * m);  // weights of the mean (sum 1)
  }
  std::vector<double> f((m + 1) * (m + 1) * (m + 1));
  const auto at = [&](int i, int j, int k) -> double& {
    return f[(static_cast<size_t>(i) * (m + 1) + j) * (m + 1) + k];
  };
  for (int i = 0; i <= m; ++i) {
    for (int j = 0; j <= m; ++j) {
      for (int k = 0; k <= m; ++k) {
        at(i, j, k) = std::sin(x[i]) + 7.0 * std::sin(x[j]) * std::sin(x[j]) + 0.1 * std::pow(x[k], 4) * std::sin(x[i]);
      }
    }
  }
  double f0 = 0.0, f2 = 0.0;
  for (int i = 0; i <= m; ++i) {
    for (int j = 0; j <= m; ++j) {
      for (int k = 0; k <= m; ++k) {
        f0 += w[i] * w[j] * w[k] * at(i, j, k);
        f2 += w[i] * w[j] * w[k] * at(i, j, k) * at(i, j, k);
      }
    }
  }
  const double V = f2 - f0 * f0;
  // Variance of the conditional mean given the axes in `keep` (0, 1, 2).
  const auto closed = [&](std::vector<int> keep) {
    std::vector<double> g((m + 1) * (m + 1), 0.0);  // indexed by the kept coordinates
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; j <= m; ++j) {
        for (int k = 0; k <= m; ++k) {
          const int idx[3] = {i, j, k};
          double weight = 1.0;
          for (int axis = 0; axis < 3; ++axis) {
            if (std::find(keep.begin(), keep.end(), axis) == keep.end()) weight *= w[idx[axis]];
          }
          const size_t cell =
              keep.size() == 1 ? idx[keep[0]] : static_cast<size_t>(idx[keep[0]]) * (m + 1) + idx[keep[1]];
          g[cell] += weight * at(i, j, k);
        }
      }
    }
    double v = 0.0;
    for (int p = 0; p <= m; ++p) {
      if (keep.size() == 1) {
        v += w[p] * (g[p] - f0) * (g[p] - f0);
        continue;
      }
      for (int q = 0; q <= m; ++q) v += w[p] * w[q] * (g[p * (m + 1) + q] - f0) * (g[p * (m + 1) + q] - f0);
    }
    return v;
  };
  const double V1 = closed({0}), V2 = closed({1}), V3 = closed({2});
  EXPECT_NEAR(V1 / V, kIshigamiS1[0], 1e-4);
  EXPECT_NEAR((closed({0, 2}) - V1 - V3) / V, IshigamiS13(), 1e-4);
  EXPECT_NEAR((closed({0, 1}) - V1 - V2) / V, 0.0, 1e-6);
  EXPECT_NEAR((closed({1, 2}) - V2 - V3) / V, 0.0, 1e-6);
  EXPECT_NEAR(IshigamiS13(), kIshigamiST[2] - kIshigamiS1[2], 1e-4);  // S_3 = 0: ST_3 is all interaction with x1
}

TEST(SobolEstimators, SecondOrderIshigamiAndGMatchTheClosedForms) {
  // Ishigami at N = 2^13 and 2^14: S_13 by the closed form above, S_12 = S_23 = 0.
  const FactorSet f3 = UnitFactors(3);
  for (size_t n : {size_t{8192}, size_t{16384}}) {
    const UnitDesign d = SaltelliDesign(f3, n, BaseSampler::kSobol, 1, /*second_order=*/true);
    ASSERT_EQ(d.rows, n * 8);
    SobolOptions options;
    options.resamples = 200;
    const SobolEstimates est = EstimateSobol(SplitSaltelliOutputs(IshigamiOutputs(d), 3, true), options);
    ASSERT_EQ(est.second.size(), 3u);
    const double truth[3] = {0.0, IshigamiS13(), 0.0};  // pairs (1,2), (1,3), (2,3)
    for (int q = 0; q < 3; ++q) {
      EXPECT_NEAR(est.second[q].S2, truth[q], 0.02) << "pair " << q << " N " << n;
      EXPECT_LE(est.second[q].S2_low, est.second[q].S2);
      EXPECT_GE(est.second[q].S2_high, est.second[q].S2);
    }
    EXPECT_EQ(est.second[1].i, 0u);
    EXPECT_EQ(est.second[1].k, 2u);
    // The first-order indices are those of the plain design's estimator on the same rows.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(est.first[i].S1, kIshigamiS1[i], 0.02);
  }
  // G: f_ik = prod-terms, V_ik = V_i V_k, S_ik = V_i V_k / V (X16).
  const std::vector<double> a = {0, 1, 4.5, 9};
  const FactorSet f4 = UnitFactors(a.size());
  const UnitDesign d = SaltelliDesign(f4, 8192, BaseSampler::kSobol, 3, true);
  SobolOptions options;
  options.resamples = 0;
  const SobolEstimates est = EstimateSobol(SplitSaltelliOutputs(GOutputs(a)(d), a.size(), true), options);
  std::vector<double> Vi;
  double V = 1.0;
  for (double ai : a) {
    Vi.push_back(1.0 / (3.0 * (1 + ai) * (1 + ai)));
    V *= 1 + Vi.back();
  }
  V -= 1.0;
  ASSERT_EQ(est.second.size(), 6u);
  for (const SobolIndex2& x : est.second) {
    EXPECT_NEAR(x.S2, Vi[x.i] * Vi[x.k] / V, 0.02) << x.i << "," << x.k;
  }
}

TEST(SobolEstimators, SecondOrderIntervalsCoverTheTruthOverSeeds1To20) {
  const FactorSet f = UnitFactors(3);
  const double truth[3] = {0.0, IshigamiS13(), 0.0};
  int inside = 0, pairs = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const UnitDesign d = SaltelliDesign(f, 1024, BaseSampler::kRandom, seed, true);
    SobolOptions options;
    options.resamples = 1000;
    options.seed = seed;
    options.threads = 2;
    const SobolEstimates est = EstimateSobol(SplitSaltelliOutputs(IshigamiOutputs(d), 3, true), options);
    for (int q = 0; q < 3; ++q) {
      inside += est.second[q].S2_low <= truth[q] && truth[q] <= est.second[q].S2_high;
      ++pairs;
    }
  }
  EXPECT_GE(static_cast<double>(inside) / pairs, 0.85);
  EXPECT_LE(static_cast<double>(inside) / pairs, 0.995);
}

TEST(SobolEstimators, SecondOrderBootstrapIsTheSameForOneAndTwoThreads) {
  const UnitDesign d = SaltelliDesign(UnitFactors(3), 512, BaseSampler::kSobol, 4, true);
  const SaltelliOutputs split = SplitSaltelliOutputs(IshigamiOutputs(d), 3, true);
  SobolOptions one;
  one.threads = 1;
  SobolOptions two = one;
  two.threads = 2;
  const SobolEstimates a = EstimateSobol(split, one), b = EstimateSobol(split, two);
  for (int q = 0; q < 3; ++q) {
    EXPECT_EQ(a.second[q].S2_low, b.second[q].S2_low);
    EXPECT_EQ(a.second[q].S2_high, b.second[q].S2_high);
    EXPECT_LT(a.second[q].S2_low, a.second[q].S2_high);
  }
}

TEST(MorrisEstimators, HandTableOfMuMuStarAndSigma) {
  // d = 2, r = 3 trajectories of 3 rows, p = 4 levels: Delta = 4 / (2 * 3) = 2/3 (X15).
  //   trajectory 1: y = 1, 3, 2, moves (x1 up, x2 down): EE_1 = (3 - 1) / Delta = 3, EE_2 = (3 - 2) / Delta = 1.5
  //   trajectory 2: y = 0, -1, 1, moves (x2 up, x1 up):  EE_2 = -1 / Delta = -1.5, EE_1 = 2 / Delta = 3
  //   trajectory 3: y = 2, 2, 4, moves (x1 down, x2 up): EE_1 = 0, EE_2 = 2 / Delta = 3
  // x1: EE 3, 3, 0: mu = 2, mu* = 2, sigma = sqrt((1 + 1 + 4) / (3 - 1)) = sqrt 3 (sqrt 2 with 1 / r);
  // x2: EE 1.5, -1.5, 3: mu = 1, mu* = 2, sigma = sqrt((0.25 + 6.25 + 4) / 2) = sqrt 5.25.
  const std::vector<double> y = {1, 3, 2, 0, -1, 1, 2, 2, 4};
  const std::vector<MorrisStep> steps = {{0, 1.0}, {1, -1.0}, {1, 1.0}, {0, 1.0}, {0, -1.0}, {1, 1.0}};
  MorrisOptions options;
  options.delta = MorrisDelta(4);
  EXPECT_DOUBLE_EQ(options.delta, 2.0 / 3.0);
  options.resamples = 0;
  const auto est = EstimateMorrisIndices(y, steps, 2, options);
  EXPECT_NEAR(est[0].mu, 2.0, 1e-14);
  EXPECT_NEAR(est[0].mu_star, 2.0, 1e-14);
  EXPECT_NEAR(est[0].sigma, std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(est[1].mu, 1.0, 1e-14);
  EXPECT_NEAR(est[1].mu_star, 2.0, 1e-14);
  EXPECT_NEAR(est[1].sigma, std::sqrt(5.25), 1e-14);
  // The same moves read from the factor values (a table of another tool).
  const std::vector<std::vector<json>> values = {{0, 0}, {1, 0}, {1, -1}, {0, 0}, {0, 1},
                                                 {1, 1}, {1, 0}, {0, 0},  {0, 1}};
  const auto read = EstimateMorrisIndices(y, MorrisStepsFromValues(values, 2, "t"), 2, options);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(read[i].sigma, est[i].sigma);
}

TEST(MorrisEstimators, LinearFunctionHasExactEffects) {
  // y = 3 a - 2 b + 0.5 c with a in [0, 1], b in [10, 20], c in [0, 4]: a unit step Delta moves b by 10 Delta,
  // so EE = (3, -20, 2), sigma = 0.
  const FactorSet f = ParseFactorSet({{"a", {{"dist", "uniform"}, {"a", 0}, {"b", 1}}},
                                      {"b", {{"dist", "uniform"}, {"a", 10}, {"b", 20}}},
                                      {"c", {{"dist", "uniform"}, {"a", 0}, {"b", 4}}}},
                                     "t", "factors");
  const UnitDesign d = MorrisDesign(f, 12, 4, 2);
  std::vector<double> y;
  std::vector<std::vector<json>> values;
  for (size_t r = 0; r < d.rows; ++r) {
    const auto v = f.Values(std::vector<double>(d.row(r), d.row(r) + 3));
    y.push_back(3 * v[0].get<double>() - 2 * v[1].get<double>() + 0.5 * v[2].get<double>());
    values.push_back(v);
  }
  MorrisOptions options;
  options.delta = MorrisDelta(4);
  const auto from_unit = EstimateMorrisIndices(y, MorrisStepsFromUnitDesign(d, f), 3, options);
  const auto from_values = EstimateMorrisIndices(y, MorrisStepsFromValues(values, 3, "t"), 3, options);
  const double expected[3] = {3, -20, 2};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(from_unit[i].mu, expected[i], 1e-9);
    EXPECT_NEAR(from_unit[i].mu_star, std::fabs(expected[i]), 1e-9);
    EXPECT_NEAR(from_unit[i].sigma, 0.0, 1e-9);
    EXPECT_NEAR(from_values[i].mu, expected[i], 1e-9);
    EXPECT_NEAR(from_unit[i].mu_star_low, std::fabs(expected[i]), 1e-9);
  }
}

TEST(MorrisEstimators, MuStarRanksGFactorsAsOneOverOnePlusA) {
  const std::vector<double> a = {0, 1, 4.5, 9, 30};
  const FactorSet f = UnitFactors(a.size());
  const UnitDesign d = MorrisDesign(f, 100, 4, 1);
  MorrisOptions options;
  options.delta = MorrisDelta(4);
  const auto est = EstimateMorrisIndices(GOutputs(a)(d), MorrisStepsFromUnitDesign(d, f), a.size(), options);
  for (size_t i = 0; i + 1 < a.size(); ++i) {
    EXPECT_GT(est[i].mu_star, est[i + 1].mu_star) << "a = " << a[i] << " vs " << a[i + 1];
  }
}

TEST(WilsonInterval, MatchesTheScoreFormula) {
  // 0 of 10: [0, 0.2775]; 5 of 10: [0.2366, 0.7634] (Wilson 1927, z = 1.96).
  const ProportionInterval none = WilsonInterval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.27754, 1e-5);
  const ProportionInterval half = WilsonInterval(5, 10);
  EXPECT_NEAR(half.low, 0.23659, 1e-5);
  EXPECT_NEAR(half.high, 0.76341, 1e-5);
  const ProportionInterval all = WilsonInterval(10, 10);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 1 - 0.27754, 1e-5);
}

TEST(ClopperPearson, MatchesTheBetaQuantiles) {
  // Exact interval of k in n: [Beta^-1(0.025; k, n - k + 1), Beta^-1(0.975; k + 1, n - k)]
  // (scipy.stats.beta.ppf): 3 of 8 -> [0.0852334141, 0.7551367836]; 0 of 200 -> [0, 0.0182753404].
  double low = 0, high = 0;
  ClopperPearsonInterval(3, 8, 0.05, &low, &high);
  EXPECT_NEAR(low, 0.0852334141, 1e-9);
  EXPECT_NEAR(high, 0.7551367836, 1e-9);
  ClopperPearsonInterval(0, 200, 0.05, &low, &high);
  EXPECT_EQ(low, 0.0);
  EXPECT_NEAR(high, 0.0182753404, 1e-9);
}

}  // namespace
}  // namespace famvr
