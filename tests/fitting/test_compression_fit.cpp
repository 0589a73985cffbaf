// The fit of the resistive block X26 from compression tests (docs/model.md section 17):
// known parameters recovered from synthetic data, the intervals cover them, bad CSV rows named.

#include "fitting/compression_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

const ResistiveParameters kExample{200.0, 2e-4, 0.04, 50.0};  // MODEL.md section 17's EXAMPLE

std::array<double, 4> Values(const ResistiveParameters& r) { return {r.k0_N, r.k1_N_per_Pa, r.delta_c, r.kc_N}; }

TEST(CompressionFit, RecoversKnownParametersWithinFivePercent) {
  const Actuator truth = testing::LatexActuator().WithResistance(kExample);
  CompressionSynthesisOptions options;
  options.seed = 7;
  const std::vector<CompressionPoint> data = SynthesizeCompression(truth, options);
  const CompressionFit fit = FitCompression(data, testing::LatexActuator(), "synthetic");
  EXPECT_TRUE(fit.converged) << fit.solver_report;
  const std::array<double, 4> got = Values(fit.parameters), want = Values(kExample);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(got[k], want[k], 0.05 * want[k]) << k;
    EXPECT_GT(fit.standard_error[k], 0.0) << k;
  }
  EXPECT_NEAR(fit.sigma, options.force_sigma_n, 0.35 * options.force_sigma_n);  // noise recovered
  EXPECT_EQ(fit.residuals.size(), data.size());
}

TEST(CompressionFit, NoiselessDataGiveTheParametersExactly) {
  const Actuator truth = testing::LatexActuator().WithResistance(kExample);
  CompressionSynthesisOptions options;
  options.force_sigma_n = 0.0;
  const CompressionFit fit = FitCompression(SynthesizeCompression(truth, options), testing::LatexActuator(), "exact");
  const std::array<double, 4> got = Values(fit.parameters), want = Values(kExample);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], want[k], 1e-6 * want[k]) << k;
}

TEST(CompressionFit, IntervalsCoverTheTruthInMostReplicates) {
  // A small replicate count for ctest (the 50-replicate measurement is in the note): 10 replicates
  // x 4 parameters, each interval a 95 % one, so the misses are about Binomial(40, 0.05) (mean 2);
  // more than 6 misses has probability < 0.5 %, while intervals of the wrong width (e.g. without
  // the t quantile or the sigma^2 factor) miss far more often.
  const Actuator truth = testing::LatexActuator().WithResistance(kExample);
  const std::array<double, 4> want = Values(kExample);
  int covered = 0, total = 0;
  for (std::uint64_t seed = 101; seed < 111; ++seed) {
    CompressionSynthesisOptions options;
    options.seed = seed;
    const CompressionFit fit = FitCompression(SynthesizeCompression(truth, options), testing::LatexActuator(), "rep");
    const std::array<double, 4> got = Values(fit.parameters);
    for (int k = 0; k < 4; ++k) {
      covered += std::abs(got[k] - want[k]) <= fit.half_width[k];
      ++total;
    }
  }
  EXPECT_GE(covered, total - 6) << covered << " of " << total;
}

TEST(CompressionFit, DISABLED_CoverageOverFiftyReplicates) {
  // Measured once for the note (run with --gtest_also_run_disabled_tests): the acceptance's 50
  // replicates (seeds 1000-1049, the default design of SynthesizeCompression), each interval's
  // coverage and the distribution of the worst relative error of the four parameters.
  const Actuator truth = testing::LatexActuator().WithResistance(kExample);
  const std::array<double, 4> want = Values(kExample);
  std::array<int, 4> covered{};
  std::array<double, 4> worst{};
  std::vector<double> worst_of_four;
  int all = 0;
  for (std::uint64_t seed = 1000; seed < 1050; ++seed) {
    CompressionSynthesisOptions options;
    options.seed = seed;
    const CompressionFit fit = FitCompression(SynthesizeCompression(truth, options), testing::LatexActuator(), "rep");
    const std::array<double, 4> got = Values(fit.parameters);
    bool every = true;
    double w = 0.0;
    for (int k = 0; k < 4; ++k) {
      const bool in = std::abs(got[k] - want[k]) <= fit.half_width[k];
      covered[k] += in;
      every = every && in;
      const double e = std::abs(got[k] - want[k]) / want[k];
      worst[k] = std::max(worst[k], e);
      w = std::max(w, e);
    }
    worst_of_four.push_back(w);
    all += every;
  }
  std::sort(worst_of_four.begin(), worst_of_four.end());
  std::printf(
      "coverage k0 %d k1 %d delta_c %d kc %d of 50; all four %d; largest relative error k0 %.4f k1 %.4f delta_c "
      "%.4f kc %.4f; worst of four per replicate: median %.4f, 90th percentile %.4f, max %.4f, %d above 5 %%\n",
      covered[0], covered[1], covered[2], covered[3], all, worst[0], worst[1], worst[2], worst[3], worst_of_four[25],
      worst_of_four[45], worst_of_four[49],
      static_cast<int>(std::count_if(worst_of_four.begin(), worst_of_four.end(), [](double x) { return x > 0.05; })));
}

TEST(CompressionFit, CsvNamesBadRows) {
  const std::string good = "# test\npressure_kPa,strain,force_N\n0,0.1,-5\n100,0.2,-3\n";
  const std::vector<CompressionPoint> points = ParseCompressionCsv(good, "c.csv");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].pressure_pa, 1e5);
  EXPECT_EQ(ParseCompressionCsv("pressure_bar,strain,force_N\n2,0.2,-1\n", "b.csv")[0].pressure_pa, 2e5);
  try {
    ParseCompressionCsv("pressure_kPa,strain,force_N\n0,0.1,5\n", "c.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("force_N"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseCompressionCsv("pressure_kPa,strain\n0,0.1\n", "c.csv"), InputError);
  // A point short of its free strain is not a compression test.
  std::vector<CompressionPoint> short_of = ParseCompressionCsv(good, "c.csv");
  for (int i = 0; i < 6; ++i) short_of.push_back({5e5, 0.05, -1.0, 9 + i});
  EXPECT_THROW(FitCompression(short_of, testing::LatexActuator(), "c.csv"), InputError);
}

}  // namespace
}  // namespace famvr
