// The fit distribution (docs/model.md section 14, X11): draws through the Cholesky factor recover
// the fit's mean and covariance, rejection keeps only increasing positive fits, draws do not
// depend on the thread count, and a fit file without covariance is refused naming the field;
// X24's t draws have the t's tails (closed-form CDF of t_3); a covariance far beyond the curve's
// scale (x 1e300) and draws that cannot fit in memory are refused; the rejection shift is the
// mean over the accepted draws against the nominal.

#include "studies/sampling/fit_distribution.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "base/input_error.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

ActuatorData LatexData() {
  ActuatorData d;
  d.name = "latex";
  d.actuator = testing::LatexActuator();
  d.pressure_min_pa = 0.0;
  // 500 kPa: the Latex eps_fit is nearly flat at 700 kPa (slope 0.07 % of its initial slope), so
  // there any perturbation of the fit would be rejected about half the time.
  d.pressure_max_pa = 500e3;
  return d;
}

// Coefficients [0, c1, c2] of F_fit, [0, d1, d2, d3] of eps_fit; c_0 fixed at 0 (zero row).
Eigen::MatrixXd ForceCovariance(double scale) {
  // Standard deviations 1 % of c1 and 5 % of c2, correlation -0.9 (as a polynomial fit's).
  const double s1 = 0.01 * 6.877e-4, s2 = 0.05 * 1.156e-10, rho = -0.9;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 3);
  c(1, 1) = s1 * s1;
  c(2, 2) = s2 * s2;
  c(1, 2) = c(2, 1) = rho * s1 * s2;
  return scale * scale * c;
}

Eigen::MatrixXd StrainCovariance(double scale) {
  const double s[3] = {0.003 * 1.0617e-6, 0.01 * 1.4624e-12, 0.015 * 6.71e-19};
  const double rho[3][3] = {{1.0, -0.8, 0.6}, {-0.8, 1.0, -0.9}, {0.6, -0.9, 1.0}};
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) c(i + 1, k + 1) = rho[i][k] * s[i] * s[k];
  }
  return scale * scale * c;
}

FitDistribution MakeDistribution(double scale) {
  const Actuator latex = testing::LatexActuator();
  return FitDistribution::FromCurves("test fit", LatexData(), latex.blocked_force_fit(), ForceCovariance(scale),
                                     latex.free_strain_fit(), StrainCovariance(scale));
}

TEST(FitDistribution, DrawsRecoverTheFitsMeanAndCovariance) {
  const FitDistribution fit = MakeDistribution(1.0);
  EXPECT_EQ(fit.dimension(), 5);  // c_0 = 0 is not free
  const long n = 20000;
  FitDrawStats stats;
  const std::vector<Actuator> draws = fit.DrawMany(7, n, 2, &stats);
  EXPECT_EQ(stats.accepted, n);
  EXPECT_LT(stats.rejected, n / 1000);  // small deviations: the truncation is negligible
  // Sample mean and covariance of each curve's coefficients.
  for (int curve = 0; curve < 2; ++curve) {
    const Eigen::MatrixXd expected = curve == 0 ? ForceCovariance(1.0) : StrainCovariance(1.0);
    const int p = static_cast<int>(expected.rows());
    Eigen::MatrixXd x(n, p);
    for (long i = 0; i < n; ++i) {
      const FitCurve& f = curve == 0 ? draws[i].blocked_force_fit() : draws[i].free_strain_fit();
      for (int k = 0; k < p; ++k) x(i, k) = f.coefficients()[k];
    }
    const Eigen::RowVectorXd mean = x.colwise().mean();
    const Eigen::MatrixXd centered = x.rowwise() - mean;
    const Eigen::MatrixXd covariance = centered.transpose() * centered / (n - 1);
    const FitCurve& nominal =
        curve == 0 ? fit.nominal().actuator.blocked_force_fit() : fit.nominal().actuator.free_strain_fit();
    for (int i = 0; i < p; ++i) {
      const double sd = std::sqrt(expected(i, i));
      if (sd == 0.0) {  // the fixed coefficient never moves
        EXPECT_EQ(mean(i), 0.0);
        continue;
      }
      // Mean within 4 standard errors; variance within 4 standard errors (2 sigma^4 / n).
      EXPECT_NEAR(mean(i), nominal.coefficients()[i], 4.0 * sd / std::sqrt(n)) << "curve " << curve << " c" << i;
      for (int k = 0; k < p; ++k) {
        if (expected(k, k) == 0.0) continue;
        const double scale = sd * std::sqrt(expected(k, k));
        // Correlations to 0.03 (the standard error of a sample correlation is < 1 / sqrt(n) = 0.007).
        EXPECT_NEAR(covariance(i, k) / scale, expected(i, k) / scale, 0.03)
            << "curve " << curve << " (" << i << "," << k << ")";
      }
    }
  }
}

TEST(FitDistribution, StudentTDrawsHaveTheTailsOfTThreeDegreesOfFreedom) {
  // nu = 3 for both curves: each free coefficient is mu + sd t_3 (the correlation does not change a
  // marginal). P(|t_3| > 1.96) = 2 (1 - F(1.96)) with F(t) = 1/2 + (t / (sqrt 3 (1 + t^2/3)) +
  // atan(t / sqrt 3)) / pi = 0.1449; a normal gives 0.05.
  FitDistribution fit = MakeDistribution(0.3);  // small deviations: no draw rejected (no truncation)
  fit.set_degrees_of_freedom(3, 3);
  const long n = 4000;
  FitDrawStats stats;
  const std::vector<Actuator> draws = fit.DrawMany(5, n, 2, &stats);
  EXPECT_EQ(stats.rejected, 0);
  const double t = 1.96, r3 = std::sqrt(3.0);
  const double tail = 2.0 * (0.5 - (t / (r3 * (1.0 + t * t / 3.0)) + std::atan(t / r3)) / M_PI);
  const double se = std::sqrt(tail * (1.0 - tail) / n);
  const double force_sd = std::sqrt(ForceCovariance(0.3)(1, 1));
  const double strain_sd = std::sqrt(StrainCovariance(0.3)(3, 3));
  long force_out = 0, strain_out = 0;
  for (const Actuator& a : draws) {
    force_out += std::abs(a.blocked_force_fit().coefficients()[1] -
                          testing::LatexActuator().blocked_force_fit().coefficients()[1]) > t * force_sd;
    strain_out += std::abs(a.free_strain_fit().coefficients()[3] -
                           testing::LatexActuator().free_strain_fit().coefficients()[3]) > t * strain_sd;
  }
  EXPECT_NEAR(static_cast<double>(force_out) / n, tail, 4.0 * se);
  EXPECT_NEAR(static_cast<double>(strain_out) / n, tail, 4.0 * se);
  // 0 degrees of freedom is the normal again: the same draws as a distribution never given a nu.
  fit.set_degrees_of_freedom(0, 0);
  EXPECT_EQ(fit.Draw(5, 17).free_strain_fit().coefficients()[3],
            MakeDistribution(0.3).Draw(5, 17).free_strain_fit().coefficients()[3]);
}

TEST(FitDistribution, ACovarianceBeyondTheCurvesScaleIsRefusedNamingTheField) {
  const Actuator latex = testing::LatexActuator();
  try {
    FitDistribution::FromCurves("huge_fit.json", LatexData(), latex.blocked_force_fit(), ForceCovariance(1.0) * 1e300,
                                latex.free_strain_fit(), StrainCovariance(1.0));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("huge_fit.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("blocked_force.covariance"), std::string::npos) << e.what();
  }
  // The boundary: a standard deviation of the curve just above its full scale is refused, below it is not.
  // eps_fit's sd at 500 kPa from StrainCovariance(s) grows as s; find s where it equals max eps_fit.
  EXPECT_NO_THROW(MakeDistribution(30.0));
  EXPECT_THROW(FitDistribution::FromCurves("wide.json", LatexData(), latex.blocked_force_fit(), ForceCovariance(1.0),
                                           latex.free_strain_fit(), StrainCovariance(1e4)),
               InputError);
}

TEST(FitDistribution, DrawsThatCannotFitInMemoryAreRefusedWithAnEstimate) {
  try {
    RefuseUnaffordableDraws("--draws", 1'000'000'000);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--draws 1000000000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(RefuseUnaffordableDraws("--draws", 100000));
  EXPECT_THROW(MakeDistribution(1.0).DrawMany(1, 1'000'000'000, 1, nullptr), InputError);
}

TEST(FitDistribution, RejectionShiftIsTheAcceptedDrawsMeanAgainstTheNominal) {
  const Actuator latex = testing::LatexActuator();
  std::vector<Actuator> draws;
  for (double s : {0.9, 1.0, 1.4}) {  // F_fit scaled: mean 1.1 x nominal; eps_fit x 1 and 1.2
    draws.emplace_back(latex.geometry(), latex.blocked_force_fit().Scaled(s),
                       latex.free_strain_fit().Scaled(s == 1.4 ? 1.2 : 1.0));
  }
  const FitDrawShift shift = DrawShift(latex, draws, 600e3);
  const double f = latex.BlockedForce(600e3), e = latex.FreeStrain(600e3);
  EXPECT_DOUBLE_EQ(shift.nominal_force_n, f);
  EXPECT_NEAR(shift.force_shift_n(), 0.1 * f, 1e-12 * f);
  EXPECT_NEAR(shift.strain_shift(), 0.2 * e / 3.0, 1e-14);
  // Standard error of the mean: sd (n - 1 denominator) / sqrt(n); F values 0.9, 1, 1.4 (x f): sd = f sqrt(0.07).
  EXPECT_NEAR(shift.force_standard_error_n, f * std::sqrt(0.07) / std::sqrt(3.0), 1e-9 * f);
}

TEST(FitDistribution, DrawsDoNotDependOnTheThreadCount) {
  const FitDistribution fit = MakeDistribution(1.0);
  const std::vector<Actuator> one = fit.DrawMany(11, 257, 1, nullptr);
  const std::vector<Actuator> two = fit.DrawMany(11, 257, 2, nullptr);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(one[i].free_strain_fit().coefficients()[k], two[i].free_strain_fit().coefficients()[k]);
    }
    EXPECT_EQ(one[i].blocked_force_fit().coefficients()[2], two[i].blocked_force_fit().coefficients()[2]);
  }
  // Draw i alone is the i-th of the batch (per-index seeding).
  EXPECT_EQ(fit.Draw(11, 100).free_strain_fit().coefficients()[3], one[100].free_strain_fit().coefficients()[3]);
  // Another seed gives other draws.
  EXPECT_NE(fit.Draw(12, 100).free_strain_fit().coefficients()[3], one[100].free_strain_fit().coefficients()[3]);
}

TEST(FitDistribution, RejectsDrawsThatAreNotIncreasingAndCountsThem) {
  // 30x the deviations: the cubic free-strain fit often turns down within 500 kPa.
  const FitDistribution fit = MakeDistribution(30.0);
  FitDrawStats stats;
  const std::vector<Actuator> draws = fit.DrawMany(3, 500, 2, &stats);
  EXPECT_EQ(stats.accepted, 500);
  EXPECT_GT(stats.rejected, 0);
  for (const Actuator& a : draws) {
    EXPECT_TRUE(FitIncreasingOnRange(a.blocked_force_fit(), 500e3, INFINITY));
    EXPECT_TRUE(FitIncreasingOnRange(a.free_strain_fit(), 500e3, 1.0));
  }
  // The warning appears above 50 % rejected and names the fit.
  FitDrawStats many{100, 101};
  EXPECT_NE(many.Warning("my_fit.json").find("my_fit.json"), std::string::npos);
  FitDrawStats few{100, 99};
  EXPECT_EQ(few.Warning("my_fit.json"), "");
}

TEST(FitDistribution, ZeroCovarianceDrawsTheNominalFit) {
  const Actuator latex = testing::LatexActuator();
  const FitDistribution fit =
      FitDistribution::FromCurves("exact", LatexData(), latex.blocked_force_fit(), Eigen::MatrixXd::Zero(3, 3),
                                  latex.free_strain_fit(), Eigen::MatrixXd::Zero(4, 4));
  EXPECT_EQ(fit.dimension(), 0);
  const Actuator a = fit.Draw(1, 5);
  EXPECT_EQ(a.FreeStrain(300e3), latex.FreeStrain(300e3));
  EXPECT_EQ(a.BlockedForce(300e3), latex.BlockedForce(300e3));
}

TEST(FitDistribution, FitFileWithoutCovarianceIsRefusedNamingTheField) {
  const nlohmann::json fit = {
      {"blocked_force",
       {{"model", "polynomial"},
        {"coefficients", {0, 6.877e-4, -1.156e-10}},
        {"covariance", {{0, 0, 0}, {0, 1e-12, 0}, {0, 0, 1e-24}}}}},
      {"free_strain", {{"model", "polynomial"}, {"coefficients", {0, 1.0617e-6, -1.4624e-12, 6.71e-19}}}}};
  try {
    FitDistribution::Parse(fit, "nocov.json", LatexData());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nocov.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("free_strain.covariance"), std::string::npos) << e.what();
  }
  nlohmann::json indefinite = fit;
  indefinite["free_strain"]["covariance"] = {{0, 0, 0, 0}, {0, 1, 2, 0}, {0, 2, 1, 0}, {0, 0, 0, 1}};
  EXPECT_THROW(FitDistribution::Parse(indefinite, "bad.json", LatexData()), InputError);
}

}  // namespace
}  // namespace famvr
