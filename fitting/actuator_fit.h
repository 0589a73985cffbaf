#pragma once
// Fitting F_fit(P) and eps_fit(P) (docs/model.md section 2-3, use 1 of section 11)
// to characterization data with Ceres Solver, with the parameter covariance and
// 95 % confidence bands of the curves and of kappa_F (E13) and kappa_eps (E14).
//
// Models (P in Pa, fitted internally in x = P / pressure_scale_pa):
//   polynomial  y = sum_{k=k0}^{K} c_k P^k,   k0 = 1 (through the origin) or 0 (with_constant)
//   log         y = c1 ln(1 + P / c2),        c2 > 0 (free strain only)
// Residuals r_i = (y_i - y(P_i)) / s with s = 1 for the plain fit and, for the
// robust losses, s = sigma_hat = 1.4826 MAD of the plain fit's residuals, so the
// loss scale is in noise standard deviations.
// Covariance: ceres::Covariance gives (J^T J)^-1 of the residuals (with the robust
// loss's reweighting); the plain fit multiplies it by s^2 = SSR / (n - p).
// Bands: delta method, y(P) +- t_{0.975, n - p} sqrt(g^T C g), g = dy/dc.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/actuator.h"
#include "fitting/characterization_csv.h"

namespace famvr {

enum class FitLoss { kNone, kHuber, kCauchy };
std::string_view FitLossName(FitLoss loss);

struct FitOptions {
  int force_order = 2;   ///< degree of the blocked-force polynomial
  int strain_order = 3;  ///< degree of the free-strain polynomial
  FitModel strain_model = FitModel::kPolynomial;
  bool with_constant = false;  ///< polynomials get a constant term c_0 (else c_0 = 0)
  FitLoss loss = FitLoss::kNone;
  /// Robust loss scale in units of sigma_hat; <= 0 picks 1.345 (Huber) or 2.385 (Cauchy),
  /// the 95 %-efficiency constants.
  double loss_scale = 0.0;
  double pressure_scale_pa = 1e5;  ///< x = P / pressure_scale_pa inside the solver
  double confidence = 0.95;        ///< two-sided level of the bands
  int max_num_iterations = 200;
};

/// y(P) and its confidence band [lower, upper].
struct BandPoint {
  double value = 0.0;
  double half_width = 0.0;
  double lower() const { return value - half_width; }
  double upper() const { return value + half_width; }
};

/// The fit of one curve.
class CurveFit {
 public:
  std::string name;  ///< "blocked_force" or "free_strain"
  FitCurve curve;    ///< coefficients for P in Pa (polynomial: ascending from P^0)
  /// Covariance of curve.coefficients() (Pa units); rows/columns of a fixed c_0 = 0 are zero.
  Eigen::MatrixXd covariance;
  int n = 0;              ///< points
  int parameters = 0;     ///< free parameters p
  double rmse = 0.0;      ///< sqrt(SSR / n)
  double r2 = 0.0;        ///< 1 - SSR / SST
  double sigma = 0.0;     ///< residual standard deviation used for the covariance
  double quantile = 0.0;  ///< t_{(1 + confidence) / 2, n - p}
  std::vector<Measurement> data;
  std::vector<double> residuals;  ///< y_i - y(P_i), in data order
  double pressure_min_pa = 0.0;   ///< data range
  double pressure_max_pa = 0.0;
  FitLoss loss = FitLoss::kNone;
  double loss_scale = 0.0;  ///< in residual units actually used (sigma_hat * scale), 0 for none
  bool converged = false;
  int iterations = 0;
  std::string solver_report;  ///< ceres::Solver::Summary::BriefReport()

  /// y(P) with its confidence band (delta method on the covariance).
  BandPoint Band(double pressure_pa) const;
  /// Gradient dy/dc at P with respect to the free parameters in solver units.
  Eigen::VectorXd ScaledGradient(double pressure_pa) const;

  // Solver-unit parameters and covariance (x = P / pressure_scale); set by the fitter.
  double pressure_scale_pa = 1e5;
  bool with_constant = false;
  Eigen::VectorXd scaled_parameters;
  Eigen::MatrixXd scaled_covariance;
};

/// Fits a polynomial of degree `order` (or the log form) to `data`. Throws InputError
/// naming `source` for fewer points (or distinct pressures) than parameters + 1.
CurveFit FitOneCurve(std::span<const Measurement> data, std::string name, FitModel model, int order,
                     const FitOptions& options, const std::string& source);

struct FitSummary {
  std::optional<CurveFit> blocked_force;
  std::optional<CurveFit> free_strain;
  std::vector<std::string> warnings;
  std::string source;

  /// One line per curve: points, RMSE, R^2, warnings count.
  std::string BriefReport() const;
  /// Coefficients with standard errors, solver reports, warnings.
  std::string FullReport() const;
};

/// Fits every curve that has a column in `data`. Warnings: a fit that is not
/// increasing (or not positive) on (0, max pressure of its data].
FitSummary FitCharacterization(const CharacterizationData& data, const FitOptions& options);

/// Warning text if `fit` is not positive and strictly increasing on (0, p_max_pa], else "".
std::string MonotonicityWarning(const CurveFit& fit, double p_max_pa);

/// kappa_F(P) = F_fit(P) / (P pi r0^2 (a - b)) (E13) and its band: linear in F_fit, so the
/// half width is that of F_fit divided by P pi r0^2 (a - b). P > 0.
BandPoint KappaFBand(const ActuatorGeometry& geometry, const CurveFit& blocked_force, double pressure_pa);
/// kappa_eps(P) = eps_ideal / eps_fit(P) (E14); delta method with E36:
/// half width = eps_ideal / eps_fit^2 * (half width of eps_fit). P > 0.
BandPoint KappaEpsBand(const ActuatorGeometry& geometry, const CurveFit& free_strain, double pressure_pa);

}  // namespace famvr
