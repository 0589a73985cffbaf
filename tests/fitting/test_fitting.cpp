// fitting/: Ceres fits of F_fit / eps_fit against an independent Eigen QR solve,
// robust losses with outliers, coverage of the 95 % bands, refit of the
// synthetic Latex set to the docs/model.md section 3 anchors, the CSV reader's errors.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>

#include "base/input_error.h"
#include "fitting/actuator_fit.h"
#include "fitting/characterization_csv.h"
#include "fitting/quantiles.h"
#include "fitting/synthetic_characterization.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::LatexActuator;

const std::string kCharacterizationFile = std::string(FAMVR_SOURCE_DIR) + "/data/latex_characterization.csv";

/// Student's t CDF by Simpson integration of the density (independent of the
/// incomplete-beta continued fraction in fitting/quantiles.cpp).
double SimpsonTCdf(double t, double dof) {
  const auto pdf = [dof](double x) {
    return std::exp(std::lgamma((dof + 1) / 2) - std::lgamma(dof / 2)) / std::sqrt(dof * std::numbers::pi) *
           std::pow(1 + x * x / dof, -(dof + 1) / 2);
  };
  constexpr int kSteps = 20000;
  const double h = t / kSteps;
  double sum = pdf(0.0) + pdf(t);
  for (int i = 1; i < kSteps; ++i) sum += (i % 2 ? 4.0 : 2.0) * pdf(i * h);
  return 0.5 + sum * h / 3.0;
}

TEST(Quantiles, MatchStatisticalTablesAndAnIndependentIntegration) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.025), -1.959963984540054, 1e-12);
  // Printed tables (R qt): t_{0.975} for 1, 10, 39 dof, t_{0.95} for 5 dof.
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.2281389, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 39), 2.0226909, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.95, 5), 2.0150484, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.025, 10), -StudentTQuantile(0.975, 10), 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), NormalQuantile(0.975), 1e-6);
  for (const double dof : {3.0, 11.0, 39.0, 200.0}) {
    for (const double p : {0.9, 0.975, 0.995}) {
      const double t = StudentTQuantile(p, dof);
      EXPECT_NEAR(SimpsonTCdf(t, dof), p, 1e-12) << dof << " " << p;
    }
  }
}

TEST(GaussianGenerator, IsDeterministicAndStandardNormal) {
  GaussianGenerator a(7), b(7), c(8);
  EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_NE(a.Normal(), c.Normal());
  GaussianGenerator g(12345);
  constexpr int kDraws = 200000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int beyond = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double z = g.Normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
    beyond += std::abs(z) > 1.959963984540054;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 0.01);    // se 0.0022
  EXPECT_NEAR(sum2 / kDraws, 1.0, 0.015);  // se 0.0032
  EXPECT_NEAR(sum4 / kDraws, 3.0, 0.1);    // kurtosis of the normal
  EXPECT_NEAR(double(beyond) / kDraws, 0.05, 0.003);
}

CharacterizationData LatexData(std::uint64_t seed, double outlier_fraction = 0.0, double outlier_sigmas = 0.0) {
  SyntheticOptions options;
  options.seed = seed;
  options.outlier_fraction = outlier_fraction;
  options.outlier_sigmas = outlier_sigmas;
  return SynthesizeCharacterization(LatexActuator(), options);
}

/// Direct linear least squares on the design matrix [P^k] in Pa (Eigen column-pivoting
/// QR; columns equilibrated to unit norm and unscaled after, the textbook remedy for
/// columns from 1 to 1e23, independent of the fitter's P / 1e5).
Eigen::VectorXd QrCoefficients(const std::vector<Measurement>& data, int order, bool with_constant) {
  const int first = with_constant ? 0 : 1;
  Eigen::MatrixXd x(data.size(), order + 1 - first);
  Eigen::VectorXd y(data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    for (int k = first; k <= order; ++k) x(i, k - first) = std::pow(data[i].pressure_pa, k);
    y[i] = data[i].value;
  }
  const Eigen::VectorXd norms = x.colwise().norm().transpose();
  const Eigen::MatrixXd equilibrated = x * norms.cwiseInverse().asDiagonal();
  return equilibrated.colPivHouseholderQr().solve(y).cwiseQuotient(norms);
}

void ExpectMatchesQr(const CurveFit& fit, const std::vector<Measurement>& data, int order, bool with_constant,
                     double* worst) {
  const Eigen::VectorXd qr = QrCoefficients(data, order, with_constant);
  const auto c = fit.curve.coefficients();
  ASSERT_EQ(static_cast<int>(c.size()), order + 1);
  if (!with_constant) {
    EXPECT_EQ(c[0], 0.0);
  }
  const int first = with_constant ? 0 : 1;
  for (int k = first; k <= order; ++k) {
    const double relative = std::abs(c[k] - qr[k - first]) / std::abs(qr[k - first]);
    *worst = std::max(*worst, relative);
    EXPECT_LT(relative, 1e-8) << fit.name << " c" << k << " ceres " << c[k] << " qr " << qr[k - first];
  }
}

TEST(Fitting, PlainPolynomialEqualsEigenQrSolve) {
  double worst = 0.0;
  for (const bool with_constant : {false, true}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + (with_constant ? " with constant" : " through the origin"));
      const CharacterizationData data = LatexData(seed);
      FitOptions options;
      options.with_constant = with_constant;
      const FitSummary summary = FitCharacterization(data, options);
      ExpectMatchesQr(*summary.blocked_force, data.blocked_force, 2, with_constant, &worst);
      ExpectMatchesQr(*summary.free_strain, data.free_strain, 3, with_constant, &worst);
      options.force_order = 4;
      ExpectMatchesQr(FitOneCurve(data.blocked_force, "blocked_force", FitModel::kPolynomial, 4, options, "t"),
                      data.blocked_force, 4, with_constant, &worst);
    }
  }
  std::cout << "[ measured ] worst relative difference Ceres vs Eigen QR: " << worst << "\n";
}

TEST(Fitting, CovarianceEqualsTheLinearRegressionFormula) {
  // Independent check of ceres::Covariance and the Pa rescaling: s^2 (X^T X)^-1 in Pa.
  const CharacterizationData data = LatexData(4);
  const CurveFit fit = FitOneCurve(data.free_strain, "free_strain", FitModel::kPolynomial, 3, FitOptions{}, "t");
  Eigen::MatrixXd x(data.free_strain.size(), 3);
  for (size_t i = 0; i < data.free_strain.size(); ++i) {
    for (int k = 1; k <= 3; ++k) x(i, k - 1) = std::pow(data.free_strain[i].pressure_pa, k);
  }
  double ssr = 0.0;
  for (double r : fit.residuals) ssr += r * r;
  const int n = fit.n, p = 3;
  const Eigen::MatrixXd expected = ssr / (n - p) * (x.transpose() * x).inverse();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fit.covariance(0, i), 0.0);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(fit.covariance(i + 1, j + 1) / expected(i, j), 1.0, 1e-6) << i << "," << j;
    }
  }
  EXPECT_NEAR(fit.quantile, StudentTQuantile(0.975, n - p), 1e-14);
}

/// RMS distance of a fitted curve to the generating one over 50 ... 700 kPa.
double RmsDistance(const FitCurve& fit, const FitCurve& truth) {
  double sum = 0.0;
  constexpr int kGrid = 66;
  for (int i = 0; i < kGrid; ++i) {
    const double p = 50e3 + 650e3 * i / (kGrid - 1);
    sum += std::pow(fit(p) - truth(p), 2);
  }
  return std::sqrt(sum / kGrid);
}

TEST(Fitting, RobustLossesResistOutliers) {
  const Actuator truth = LatexActuator();
  // One row in 8 carries a gross one-sided error of +25 sigma in both measurements.
  const CharacterizationData data = LatexData(5, 1.0 / 8.0, 25.0);
  FitOptions plain;
  const FitSummary none = FitCharacterization(data, plain);
  for (const FitLoss loss : {FitLoss::kHuber, FitLoss::kCauchy}) {
    FitOptions robust;
    robust.loss = loss;
    const FitSummary fit = FitCharacterization(data, robust);
    const double force_plain = RmsDistance(none.blocked_force->curve, truth.blocked_force_fit());
    const double force_robust = RmsDistance(fit.blocked_force->curve, truth.blocked_force_fit());
    const double strain_plain = RmsDistance(none.free_strain->curve, truth.free_strain_fit());
    const double strain_robust = RmsDistance(fit.free_strain->curve, truth.free_strain_fit());
    std::cout << "[ measured ] " << FitLossName(loss) << ": RMS error of F_fit " << force_robust << " N (plain "
              << force_plain << " N), of eps_fit " << strain_robust << " (plain " << strain_plain << ")\n";
    EXPECT_LT(force_robust, 0.5 * force_plain);
    EXPECT_LT(strain_robust, 0.5 * strain_plain);
    EXPECT_TRUE(fit.blocked_force->converged);
  }
}

TEST(Fitting, RobustSigmaIsTheMadTimes14826OnAHandTable) {
  // y = 100 N/(100 kPa) x P + 0.5 N r_j at P = 100 .. 800 kPa with r = (+1, +1, -1, -1, -1, -1, +1, +1):
  // sum_j P_j r_j = 0 (1 + 2 + 7 + 8 = 3 + 4 + 5 + 6), so the least-squares line through the origin is
  // exactly 100 x P/100 kPa with residuals 0.5 r_j; their median is 0 and the MAD 0.5, so
  // sigma_hat = 1.4826 x 0.5 (the MAD of a normal is 0.6745 sigma). Every residual lies inside
  // Huber's quadratic zone (1.345 sigma_hat = 0.997 N > 0.5 N) and has the same Cauchy weight, so the
  // robust fits keep that line, sigma and covariance sigma_hat^2 / sum P_j^2.
  const double r[8] = {1, 1, -1, -1, -1, -1, 1, 1};
  std::vector<Measurement> data;
  double sum_p2 = 0.0;
  for (int j = 0; j < 8; ++j) {
    const double p = 100e3 * (j + 1);
    data.push_back({p, 100.0 * p / 100e3 + 0.5 * r[j], j + 2});
    sum_p2 += p * p;
  }
  const double sigma_hat = 1.4826 * 0.5;
  for (const FitLoss loss : {FitLoss::kHuber, FitLoss::kCauchy}) {
    FitOptions options;
    options.loss = loss;
    const CurveFit fit = FitOneCurve(data, "blocked_force", FitModel::kPolynomial, 1, options, "hand");
    SCOPED_TRACE(FitLossName(loss));
    EXPECT_NEAR(fit.curve.coefficients()[1], 100.0 / 100e3, 1e-12);
    EXPECT_NEAR(fit.sigma, sigma_hat, 1e-12);
    EXPECT_NEAR(fit.loss_scale, (loss == FitLoss::kHuber ? 1.345 : 2.385) * sigma_hat, 1e-12);
    if (loss == FitLoss::kHuber) {
      EXPECT_NEAR(fit.covariance(1, 1) / (sigma_hat * sigma_hat / sum_p2), 1.0, 1e-6);
    }
  }
  // The plain fit's sigma is sqrt(SSR / (n - p)) = 0.5 sqrt(8 / 7), not the MAD's.
  const CurveFit plain = FitOneCurve(data, "blocked_force", FitModel::kPolynomial, 1, FitOptions{}, "hand");
  EXPECT_NEAR(plain.sigma, 0.5 * std::sqrt(8.0 / 7.0), 1e-12);
}

TEST(Fitting, NinetyFivePercentBandsCoverTheGeneratingCurve) {
  const Actuator truth = LatexActuator();
  const ActuatorGeometry geometry;
  constexpr int kRepeats = 200;
  constexpr int kGrid = 20;
  int covered_force = 0, covered_strain = 0, covered_kappa_f = 0, covered_kappa_eps = 0;
  for (int r = 0; r < kRepeats; ++r) {
    const FitSummary fit = FitCharacterization(LatexData(1000 + r), FitOptions{});
    for (int i = 0; i < kGrid; ++i) {
      const double p = 50e3 + 650e3 * i / (kGrid - 1);
      const BandPoint f = fit.blocked_force->Band(p);
      const BandPoint e = fit.free_strain->Band(p);
      const BandPoint kf = KappaFBand(geometry, *fit.blocked_force, p);
      const BandPoint ke = KappaEpsBand(geometry, *fit.free_strain, p);
      covered_force += std::abs(f.value - truth.BlockedForce(p)) <= f.half_width;
      covered_strain += std::abs(e.value - truth.FreeStrain(p)) <= e.half_width;
      covered_kappa_f += std::abs(kf.value - truth.KappaF(p)) <= kf.half_width;
      covered_kappa_eps += std::abs(ke.value - truth.KappaEps(p)) <= ke.half_width;
    }
  }
  const double total = kRepeats * kGrid;
  std::cout << "[ measured ] 95 % band coverage over " << kRepeats << " repeats x " << kGrid << " pressures: F_fit "
            << covered_force / total << ", eps_fit " << covered_strain / total << ", kappa_F "
            << covered_kappa_f / total << ", kappa_eps " << covered_kappa_eps / total << "\n";
  for (const int covered : {covered_force, covered_strain, covered_kappa_f, covered_kappa_eps}) {
    EXPECT_GE(covered / total, 0.90);
    EXPECT_LE(covered / total, 0.99);  // a band too wide to be a 95 % band fails too
  }
}

TEST(Fitting, RefitOfTheSyntheticLatexSetGivesTheAnchors) {
  const CharacterizationData data = ReadCharacterizationCsv(kCharacterizationFile);
  ASSERT_GE(data.blocked_force.size(), 40u);
  const FitSummary fit = FitCharacterization(data, FitOptions{});
  EXPECT_TRUE(fit.warnings.empty()) << fit.BriefReport();
  const Actuator refit(ActuatorGeometry{}, fit.blocked_force->curve, fit.free_strain->curve);
  const double blocked = refit.BlockedForce(600e3);
  const double rotation_deg =
      refit.FreeStrain(600e3) * refit.geometry().l0_m / testing::kPulleyRadiusM * 180.0 / std::numbers::pi;
  const double bundle = 3.0 * refit.Force(600e3, 0.15);
  std::cout << "[ measured ] refit anchors: " << blocked << " N, " << rotation_deg << " deg, " << bundle << " N\n";
  EXPECT_NEAR(blocked, 371.0, 0.01 * 371.0);
  EXPECT_NEAR(rotation_deg, 46.84, 0.01 * 46.84);
  EXPECT_NEAR(bundle, 403.9, 0.01 * 403.9);
  EXPECT_GT(fit.blocked_force->r2, 0.999);
  EXPECT_GT(fit.free_strain->r2, 0.99);
}

TEST(Fitting, LogModelRecoversItsGeneratingParameters) {
  const FitCurve log_truth = FitCurve::Logarithmic(0.12, 2.5e5);
  const Actuator truth(ActuatorGeometry{}, LatexActuator().blocked_force_fit(), log_truth);
  SyntheticOptions synthetic;
  synthetic.seed = 99;
  synthetic.repeats = 5;
  const CharacterizationData data = SynthesizeCharacterization(truth, synthetic);
  FitOptions options;
  options.strain_model = FitModel::kLogarithmic;
  const FitSummary fit = FitCharacterization(data, options);
  const CurveFit& e = *fit.free_strain;
  ASSERT_EQ(e.curve.model(), FitModel::kLogarithmic);
  EXPECT_TRUE(e.converged);
  for (int k = 0; k < 2; ++k) {
    const double se = std::sqrt(e.covariance(k, k));
    EXPECT_GT(se, 0.0);
    EXPECT_LT(std::abs(e.curve.coefficients()[k] - log_truth.coefficients()[k]), 4.0 * se) << k;
  }
  EXPECT_LT(RmsDistance(e.curve, log_truth), 0.001);
  // The band of the log fit, by the delta method through the Jet gradient, matches
  // the gradient written out: d/dc1 = ln(1 + P/c2), d/dc2 = -c1 P / (c2 (c2 + P)).
  const double p = 300e3, c1 = e.curve.coefficients()[0], c2 = e.curve.coefficients()[1];
  const Eigen::Vector2d g(std::log1p(p / c2), -c1 * p / (c2 * (c2 + p)));
  EXPECT_NEAR(e.Band(p).half_width, e.quantile * std::sqrt(g.dot(e.covariance * g)), 1e-9);
}

TEST(Fitting, WarnsWhenAFitIsNotIncreasing) {
  CharacterizationData data;
  data.source = "falling.csv";
  data.has_blocked_force_column = true;
  for (int i = 1; i <= 10; ++i) {
    const double p = i * 50e3;
    data.blocked_force.push_back({p, 300.0 * std::sin(p / 500e3 * 2.5), i});
  }
  const FitSummary fit = FitCharacterization(data, FitOptions{});
  ASSERT_EQ(fit.warnings.size(), 1u) << fit.BriefReport();
  EXPECT_NE(fit.warnings[0].find("not increasing"), std::string::npos) << fit.warnings[0];
  EXPECT_NE(fit.BriefReport().find("warning: blocked_force"), std::string::npos);
  EXPECT_NE(fit.FullReport().find("+-"), std::string::npos);
  EXPECT_FALSE(fit.free_strain.has_value());
}

/// Expects ParseCharacterizationCsv(text) to fail with a message containing every part.
void ExpectCsvError(const std::string& text, std::initializer_list<std::string> parts) {
  try {
    ParseCharacterizationCsv(text, "lab.csv");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const std::string& part : parts) EXPECT_NE(message.find(part), std::string::npos) << message << " / " << part;
  }
}

TEST(CharacterizationCsv, ReadsUnitsCommentsAndEmptyCells) {
  const CharacterizationData data = ParseCharacterizationCsv(
      "# a comment\n"
      "pressure_bar, free_strain ,blocked_force_N\r\n"
      "\n"
      "1.5,0.1,100\n"
      "  # indented comment\n"
      "1.5,,101\n"
      "3,0.2,\n",
      "lab.csv");
  ASSERT_EQ(data.blocked_force.size(), 2u);
  ASSERT_EQ(data.free_strain.size(), 2u);
  EXPECT_EQ(data.blocked_force[1].pressure_pa, 1.5e5);
  EXPECT_EQ(data.blocked_force[1].value, 101.0);
  EXPECT_EQ(data.blocked_force[1].line, 6);
  EXPECT_EQ(data.free_strain[1].pressure_pa, 3e5);
  EXPECT_EQ(data.free_strain[1].line, 7);
  EXPECT_EQ(ParseCharacterizationCsv("pressure_kPa,free_strain\n50,0.05\n", "x").free_strain[0].pressure_pa, 50e3);
  EXPECT_EQ(ParseCharacterizationCsv("pressure_Pa,free_strain\n50,0.05\n", "x").free_strain[0].pressure_pa, 50.0);
  const CharacterizationData only_force = ParseCharacterizationCsv("pressure_kPa,blocked_force_N\n50,30\n", "x");
  EXPECT_TRUE(only_force.has_blocked_force_column);
  EXPECT_FALSE(only_force.has_free_strain_column);
}

TEST(CharacterizationCsv, EveryInputErrorNamesFileLineAndText) {
  ExpectCsvError("", {"lab.csv:0", "empty file"});
  ExpectCsvError("# only a comment\n\n", {"lab.csv:2", "empty file"});
  ExpectCsvError("50,30,0.1\n", {"lab.csv:1", "missing header", "50,30,0.1"});
  ExpectCsvError("pressure_kPa,force\n50,30\n", {"lab.csv:1", "column \"force\"", "known unit", "pressure_kPa,force"});
  ExpectCsvError("# c\nblocked_force_N,free_strain\n30,0.1\n", {"lab.csv:2", "no pressure column"});
  ExpectCsvError("pressure_kPa\n50\n", {"lab.csv:1", "no measurement column"});
  ExpectCsvError("pressure_kPa,pressure_bar,free_strain\n", {"lab.csv:1", "more than one pressure column"});
  ExpectCsvError("pressure_kPa,free_strain,free_strain\n", {"lab.csv:1", "duplicate column"});
  ExpectCsvError("pressure_kPa,blocked_force_N\n50,30\n100,thirty\n",
                 {"lab.csv:3", "\"thirty\" is not a number", "100,thirty"});
  ExpectCsvError("pressure_kPa,blocked_force_N\n50,30\n100,nan\n", {"lab.csv:3", "not a finite number", "100,nan"});
  ExpectCsvError("pressure_kPa,blocked_force_N\n1e2x,30\n", {"lab.csv:2", "\"1e2x\" is not a number"});
  ExpectCsvError("pressure_kPa,blocked_force_N\n-50,30\n", {"lab.csv:2", "negative pressure \"-50\"", "-50,30"});
  ExpectCsvError("pressure_kPa,free_strain\n50,1.0\n", {"lab.csv:2", "outside [0, 1)", "50,1.0"});
  ExpectCsvError("pressure_kPa,free_strain\n50,-0.01\n", {"lab.csv:2", "outside [0, 1)", "50,-0.01"});
  ExpectCsvError("pressure_kPa,free_strain,blocked_force_N\n50,,\n", {"lab.csv:2", "no measurement"});
  ExpectCsvError("pressure_kPa,free_strain\n50,0.1,3\n", {"lab.csv:2", "expected 2 cells, got 3"});
  ExpectCsvError("pressure_kPa,free_strain\n,0.1\n", {"lab.csv:2", "pressure cell is empty"});
}

TEST(CharacterizationCsv, FewerPointsThanParametersIsAnError) {
  const CharacterizationData data = ParseCharacterizationCsv(
      "pressure_kPa,free_strain,blocked_force_N\n100,0.1,60\n200,0.18,\n300,,200\n", "lab.csv");
  try {
    FitCharacterization(data, FitOptions{});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("lab.csv: blocked_force: 2 points"), std::string::npos) << message;
    EXPECT_NE(message.find("2 parameters"), std::string::npos) << message;
  }
  // Enough rows but too few distinct pressures for a cubic.
  const CharacterizationData repeated =
      ParseCharacterizationCsv("pressure_kPa,free_strain\n100,0.1\n100,0.11\n200,0.18\n200,0.19\n200,0.2\n", "lab.csv");
  try {
    FitCharacterization(repeated, FitOptions{});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only 2 distinct positive pressures"), std::string::npos) << e.what();
  }
}

TEST(CharacterizationCsv, WriterRoundTrips) {
  const CharacterizationData data = LatexData(3);
  const CharacterizationData again = ParseCharacterizationCsv(CharacterizationCsvText(data, {"c"}), "x");
  ASSERT_EQ(again.blocked_force.size(), data.blocked_force.size());
  for (size_t i = 0; i < data.blocked_force.size(); ++i) {
    EXPECT_NEAR(again.blocked_force[i].value, data.blocked_force[i].value, 0.005 + 1e-12);
    EXPECT_NEAR(again.free_strain[i].value, data.free_strain[i].value, 0.000005 + 1e-12);
    EXPECT_EQ(again.free_strain[i].pressure_pa, data.free_strain[i].pressure_pa);
  }
}

}  // namespace
}  // namespace famvr
