// Distributions of uncertain inputs (docs/model.md section 14): inverse CDFs
// against closed forms and Boost-independent references, moments over a Sobol'
// design, and every bad input naming its field.

#include "studies/sampling/distribution.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/input_error.h"
#include "studies/sampling/factor_set.h"
#include "studies/sampling/unit_design.h"

namespace famvr {
namespace {

using nlohmann::json;

FactorDistribution Parse(const json& spec) { return ParseDistribution(spec, "study.json", "gsa.factors.x"); }
double At(const FactorDistribution& d, double u) { return d.value(&u).get<double>(); }

std::string ErrorOf(const json& spec) {
  try {
    Parse(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Distribution, UniformAndLogUniformQuantiles) {
  const auto u = Parse({{"dist", "uniform"}, {"a", 0.85}, {"b", 1.15}});
  EXPECT_DOUBLE_EQ(At(u, 0.0), 0.85);
  EXPECT_DOUBLE_EQ(At(u, 1.0), 1.15);
  EXPECT_NEAR(At(u, 0.25), 0.925, 1e-15);
  const auto l = Parse({{"dist", "loguniform"}, {"a", 1e-3}, {"b", 1e-1}});
  EXPECT_NEAR(At(l, 0.5), 1e-2, 1e-15);  // geometric mean
  EXPECT_DOUBLE_EQ(At(l, 0.0), 1e-3);
  EXPECT_DOUBLE_EQ(At(l, 1.0), 1e-1);
}

TEST(Distribution, NormalQuantileMatchesTabulatedValues) {
  // Phi^-1(0.975) = 1.959963984540054, Phi^-1(0.8413447460685429) = 1 (tables).
  const auto n = Parse({{"dist", "normal"}, {"mu", 2.0}, {"sigma", 0.5}});
  EXPECT_NEAR(At(n, 0.975), 2.0 + 0.5 * 1.959963984540054, 1e-12);
  EXPECT_NEAR(At(n, 0.8413447460685429), 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(At(n, 0.5), 2.0);
  EXPECT_TRUE(std::isfinite(At(n, 0.0)));  // ends of a design stay finite
  EXPECT_TRUE(std::isfinite(At(n, 1.0)));
  EXPECT_FALSE(n.bounded);
  const auto ln = Parse({{"dist", "lognormal"}, {"mu", 0.1}, {"sigma", 0.2}});
  EXPECT_NEAR(At(ln, 0.5), std::exp(0.1), 1e-14);
  EXPECT_NEAR(At(ln, 0.975), std::exp(0.1 + 0.2 * 1.959963984540054), 1e-12);
}

TEST(Distribution, TruncatedNormalStaysInsideAndIsSymmetric) {
  const auto t = Parse({{"dist", "truncnormal"}, {"mu", 1.0}, {"sigma", 0.1}, {"a", 0.9}, {"b", 1.1}});
  EXPECT_DOUBLE_EQ(At(t, 0.0), 0.9);
  EXPECT_DOUBLE_EQ(At(t, 1.0), 1.1);
  EXPECT_NEAR(At(t, 0.5), 1.0, 1e-12);  // symmetric truncation: the median is mu
  EXPECT_NEAR(At(t, 0.2) + At(t, 0.8), 2.0, 1e-12);
  // CDF of the truncated normal at x: (Phi((x-mu)/s) - Phi(-1)) / (Phi(1) - Phi(-1)), Phi(1) = 0.8413447460685429.
  const double x = At(t, 0.3);
  const double phi = 0.5 * std::erfc(-(x - 1.0) / 0.1 / std::sqrt(2.0));
  EXPECT_NEAR((phi - (1 - 0.8413447460685429)) / (2 * 0.8413447460685429 - 1), 0.3, 1e-10);
}

TEST(Distribution, DiscreteFollowsItsWeights) {
  const auto d = Parse({{"dist", "discrete"}, {"values", {"batch", "orderly", "semu"}}, {"weights", {1, 1, 2}}});
  EXPECT_EQ(d.value(std::array<double, 1>{0.1}.data()), "batch");
  EXPECT_EQ(d.value(std::array<double, 1>{0.3}.data()), "orderly");
  EXPECT_EQ(d.value(std::array<double, 1>{0.5}.data()), "semu");
  EXPECT_EQ(d.value(std::array<double, 1>{1.0}.data()), "semu");
  EXPECT_EQ(d.check_values.size(), 3u);
}

TEST(Distribution, MomentsOverASobolDesign) {
  const FactorSet set = ParseFactorSet(
      {{"a", {{"dist", "uniform"}, {"a", 1.0}, {"b", 1.2}}}, {"b", {{"dist", "normal"}, {"mu", 3.0}, {"sigma", 0.2}}}},
      "study.json", "gsa.factors");
  ASSERT_EQ(set.fields(), (std::vector<std::string>{"a", "b"}));
  const UnitDesign design = ShiftedSobolDesign(4096, set.unit_dimension, 5);
  double sa = 0, sb = 0, sbb = 0;
  for (size_t i = 0; i < design.rows; ++i) {
    const auto v = set.Values(std::vector<double>(design.row(i), design.row(i) + design.columns));
    sa += v[0].get<double>();
    sb += v[1].get<double>();
    sbb += v[1].get<double>() * v[1].get<double>();
  }
  const double n = static_cast<double>(design.rows);
  EXPECT_NEAR(sa / n, 1.1, 1e-4);
  EXPECT_NEAR(sb / n, 3.0, 1e-3);
  EXPECT_NEAR(std::sqrt(sbb / n - (sb / n) * (sb / n)), 0.2, 2e-3);
}

TEST(Distribution, BadInputNamesTheField) {
  EXPECT_NE(ErrorOf({{"dist", "gamma"}, {"a", 1}}).find("\"gsa.factors.x.dist\": unknown distribution \"gamma\""),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "uniform"}, {"a", 2}, {"b", 1}}).find("\"gsa.factors.x.b\": must be > a"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "normal"}, {"mu", 1}, {"sigma", 0}}).find("\"gsa.factors.x.sigma\": must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "lognormal"}, {"mu", 1}, {"sigma", -1}}).find("gsa.factors.x.sigma"), std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "loguniform"}, {"a", 0}, {"b", 1}}).find("gsa.factors.x.a"), std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "uniform"}, {"a", 0}}).find("gsa.factors.x.b\": missing"), std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "uniform"}, {"a", 0}, {"b", 1}, {"c", 1}}).find("gsa.factors.x.c\": unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "discrete"}, {"values", {1, 2}}, {"weights", {1, -1}}}).find("weights[1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"dist", "fit"}}).find("gsa.factors.x"), std::string::npos);  // before and after issue 15
  EXPECT_NE(ErrorOf({{"dist", "truncnormal"}, {"mu", 0}, {"sigma", 1}, {"a", 50}, {"b", 60}}).find("no probability"),
            std::string::npos);
}

}  // namespace
}  // namespace famvr
