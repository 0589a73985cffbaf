#include "fitting/actuator_fit.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include "base/input_error.h"
#include "fitting/quantiles.h"

namespace famvr {

namespace {

constexpr int kMaxParameters = FitCurve::kMaxCoefficients;

/// r = (y - sum_k c_k x^k) / s for one measurement (polynomial models).
/// The free parameters are c_1..c_K (through the origin) or c_0..c_K.
struct PolynomialResidual {
  double x = 0.0;
  double y = 0.0;
  double inverse_scale = 1.0;
  int parameters = 0;
  bool with_constant = false;

  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    T coefficients[kMaxParameters];
    int count = 0;
    if (!with_constant) coefficients[count++] = T(0.0);
    for (int k = 0; k < parameters; ++k) coefficients[count++] = blocks[0][k];
    residual[0] = (y - EvaluatePolynomial(coefficients, count, x)) * inverse_scale;
    return true;
  }
};

/// r = (y - c1 ln(1 + x / c2)) / s for one measurement (log free-strain model).
struct LogarithmicResidual {
  double x = 0.0;
  double y = 0.0;
  double inverse_scale = 1.0;

  template <typename T>
  bool operator()(const T* const c, T* residual) const {
    residual[0] = (y - EvaluateLogarithmic(c[0], c[1], x)) * inverse_scale;
    return true;
  }
};

struct Problem {
  std::vector<double> x, y;
  FitModel model = FitModel::kPolynomial;
  int parameters = 0;
  bool with_constant = false;
};

struct Solution {
  std::vector<double> parameters;
  Eigen::MatrixXd covariance;  ///< (J^T J)^-1 of the residuals as posed
  ceres::Solver::Summary summary;
};

/// Model value at x for solver-unit parameters.
double Evaluate(const Problem& problem, const std::vector<double>& b, double x) {
  if (problem.model == FitModel::kLogarithmic) return EvaluateLogarithmic(b[0], b[1], x);
  double c[kMaxParameters];
  int count = 0;
  if (!problem.with_constant) c[count++] = 0.0;
  for (int k = 0; k < problem.parameters; ++k) c[count++] = b[k];
  return EvaluatePolynomial(c, count, x);
}

std::vector<double> InitialGuess(const Problem& problem) {
  std::vector<double> b(problem.parameters, 0.0);
  if (problem.model == FitModel::kLogarithmic) {
    // Profile over c2 on a log grid, c1 in closed form: a start inside the basin.
    const double x_max = *std::max_element(problem.x.begin(), problem.x.end());
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 60; ++i) {
      const double c2 = x_max * std::pow(10.0, -3.0 + 0.1 * i);
      double sly = 0.0, sll = 0.0;
      for (size_t j = 0; j < problem.x.size(); ++j) {
        const double l = std::log1p(problem.x[j] / c2);
        sly += l * problem.y[j];
        sll += l * l;
      }
      const double c1 = sll > 0.0 ? sly / sll : 0.0;
      double ssr = 0.0;
      for (size_t j = 0; j < problem.x.size(); ++j) {
        const double r = problem.y[j] - c1 * std::log1p(problem.x[j] / c2);
        ssr += r * r;
      }
      if (ssr < best) {
        best = ssr;
        b = {c1, c2};
      }
    }
    return b;
  }
  // The linear term's least-squares slope alone; every other coefficient 0.
  double sxy = 0.0, sxx = 0.0;
  for (size_t j = 0; j < problem.x.size(); ++j) {
    sxy += problem.x[j] * problem.y[j];
    sxx += problem.x[j] * problem.x[j];
  }
  b[problem.with_constant ? 1 : 0] = sxx > 0.0 ? sxy / sxx : 0.0;
  return b;
}

Solution Solve(const Problem& problem, std::vector<double> start, double residual_scale, ceres::LossFunction* loss,
               int max_iterations, const std::string& what) {
  Solution solution;
  solution.parameters = std::move(start);
  double* block = solution.parameters.data();
  ceres::Problem::Options problem_options;
  ceres::Problem ceres_problem(problem_options);
  for (size_t j = 0; j < problem.x.size(); ++j) {
    ceres::CostFunction* cost = nullptr;
    if (problem.model == FitModel::kLogarithmic) {
      cost = new ceres::AutoDiffCostFunction<LogarithmicResidual, 1, 2>(
          new LogarithmicResidual{problem.x[j], problem.y[j], 1.0 / residual_scale});
    } else {
      auto* dynamic = new ceres::DynamicAutoDiffCostFunction<PolynomialResidual, kMaxParameters>(new PolynomialResidual{
          problem.x[j], problem.y[j], 1.0 / residual_scale, problem.parameters, problem.with_constant});
      dynamic->AddParameterBlock(problem.parameters);
      dynamic->SetNumResiduals(1);
      cost = dynamic;
    }
    ceres_problem.AddResidualBlock(cost, loss, block);
  }
  if (problem.model == FitModel::kLogarithmic) ceres_problem.SetParameterLowerBound(block, 1, 1e-9);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  // Nearly undamped (Gauss-Newton) steps: a linear problem is solved in one or two steps.
  options.max_trust_region_radius = 1e32;
  options.initial_trust_region_radius = 1e16;
  // The cost flattens quadratically near the minimum: a function tolerance would stop
  // with parameters good to only its square root, so convergence is on the step size.
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 1e-20;
  options.parameter_tolerance = 1e-15;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solve(options, &ceres_problem, &solution.summary);

  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{block, block}};
  if (!covariance.Compute(blocks, &ceres_problem)) {
    throw InputError(what + ": the parameter covariance is singular (the data do not determine all " +
                     std::to_string(problem.parameters) + " parameters)");
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(problem.parameters, problem.parameters);
  covariance.GetCovarianceBlock(block, block, c.data());
  solution.covariance = c;
  return solution;
}

/// Largest pressure a characterization row may hold [Pa] (as ranges::kPressurePa of studies/io).
constexpr double kMaxFitPressurePa = 1e8;
/// A polynomial whose design matrix is worse conditioned than this (ratio of its largest to
/// smallest singular value) leaves the covariance singular: refused before solving.
constexpr double kMaxDesignCondition = 1e7;

double DesignCondition(const Problem& problem, int parameters) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(problem.x.size()), parameters);
  for (size_t j = 0; j < problem.x.size(); ++j) {
    double power = problem.with_constant ? 1.0 : problem.x[j];
    for (int k = 0; k < parameters; ++k) {
      design(static_cast<Eigen::Index>(j), k) = power;
      power *= problem.x[j];
    }
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(design).singularValues();
  return sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1) : std::numeric_limits<double>::infinity();
}

/// Throws InputError naming the order and the largest order the pressures determine.
void RequireWellConditioned(const Problem& problem, int order, const std::string& what) {
  const double condition = DesignCondition(problem, problem.parameters);
  if (condition <= kMaxDesignCondition) return;
  int usable = 0;
  const int constant = problem.with_constant ? 1 : 0;
  for (int k = 1; k < order; ++k) {
    if (DesignCondition(problem, k + constant) <= kMaxDesignCondition) usable = k;
  }
  std::ostringstream message;
  message << what << ": a polynomial of order " << order << " is not determined by these pressures (design matrix "
          << "condition number " << condition << " > " << kMaxDesignCondition << "); use order "
          << (usable > 0 ? "<= " + std::to_string(usable) : std::string("1 with more distinct pressures"));
  throw InputError(message.str());
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string ModelDescription(FitModel model, int order, bool with_constant) {
  if (model == FitModel::kLogarithmic) return "log c1 ln(1 + P / c2)";
  return "polynomial of order " + std::to_string(order) + (with_constant ? " with constant" : " through the origin");
}

using Jet = ceres::Jet<double, kMaxParameters>;

}  // namespace

std::string_view FitLossName(FitLoss loss) {
  switch (loss) {
    case FitLoss::kNone:
      return "none";
    case FitLoss::kHuber:
      return "huber";
    case FitLoss::kCauchy:
      return "cauchy";
  }
  return "unknown";
}

Eigen::VectorXd CurveFit::ScaledGradient(double pressure_pa) const {
  const int p = static_cast<int>(scaled_parameters.size());
  const double x = pressure_pa / pressure_scale_pa;
  Jet b[kMaxParameters];
  for (int k = 0; k < p; ++k) b[k] = Jet(scaled_parameters[k], k);
  Jet y;
  if (curve.model() == FitModel::kLogarithmic) {
    y = EvaluateLogarithmic(b[0], b[1], x);
  } else {
    Jet c[kMaxParameters];
    int count = 0;
    if (!with_constant) c[count++] = Jet(0.0);
    for (int k = 0; k < p; ++k) c[count++] = b[k];
    y = EvaluatePolynomial(c, count, x);
  }
  return y.v.head(p);
}

BandPoint CurveFit::Band(double pressure_pa) const {
  const Eigen::VectorXd g = ScaledGradient(pressure_pa);
  const double variance = std::max(0.0, g.dot(scaled_covariance * g));
  return {curve(pressure_pa), quantile * std::sqrt(variance)};
}

CurveFit FitOneCurve(std::span<const Measurement> data, std::string name, FitModel model, int order,
                     const FitOptions& options, const std::string& source) {
  const std::string what = source + ": " + name;
  const bool with_constant = model == FitModel::kPolynomial && options.with_constant;
  Problem problem;
  problem.model = model;
  problem.with_constant = with_constant;
  if (model == FitModel::kLogarithmic) {
    problem.parameters = 2;
  } else {
    if (order < 1 || order + 1 > FitCurve::kMaxCoefficients) {
      throw InputError(what + ": polynomial order " + std::to_string(order) + " is outside 1 to " +
                       std::to_string(FitCurve::kMaxCoefficients - 1));
    }
    problem.parameters = order + (with_constant ? 1 : 0);
  }
  const int p = problem.parameters;
  const int n = static_cast<int>(data.size());
  const std::string model_text = ModelDescription(model, order, with_constant);
  if (n <= p) {
    throw InputError(what + ": " + std::to_string(n) + " points, fewer than needed for the " + model_text + " (" +
                     std::to_string(p) + " parameters; need at least " + std::to_string(p + 1) +
                     " points, more than parameters, for the uncertainty)");
  }
  // Pressures beyond 100 MPa (1e200 kPa ...) would overflow the polynomial's powers in the solver.
  for (const Measurement& m : data) {
    if (!(std::isfinite(m.pressure_pa) && m.pressure_pa >= 0.0 && m.pressure_pa <= kMaxFitPressurePa) ||
        !std::isfinite(m.value)) {
      std::ostringstream message;
      message << what << ": line " << m.line << ": pressure " << m.pressure_pa << " Pa and value " << m.value
              << " must be finite with 0 <= P <= " << kMaxFitPressurePa << " Pa";
      throw InputError(message.str());
    }
  }
  std::set<double> distinct;
  for (const Measurement& m : data) {
    if (with_constant || m.pressure_pa > 0.0) distinct.insert(m.pressure_pa);
  }
  if (static_cast<int>(distinct.size()) < p) {
    throw InputError(what + ": only " + std::to_string(distinct.size()) + " distinct " +
                     (with_constant ? "" : "positive ") + "pressures, fewer than the " + std::to_string(p) +
                     " parameters of the " + model_text);
  }
  for (const Measurement& m : data) {
    problem.x.push_back(m.pressure_pa / options.pressure_scale_pa);
    problem.y.push_back(m.value);
  }

  CurveFit fit;
  fit.name = std::move(name);
  fit.n = n;
  fit.parameters = p;
  fit.data.assign(data.begin(), data.end());
  fit.pressure_scale_pa = options.pressure_scale_pa;
  fit.with_constant = with_constant;
  fit.loss = options.loss;
  fit.pressure_min_pa = std::min_element(data.begin(), data.end(), [](auto& a, auto& b) {
                          return a.pressure_pa < b.pressure_pa;
                        })->pressure_pa;
  fit.pressure_max_pa = std::max_element(data.begin(), data.end(), [](auto& a, auto& b) {
                          return a.pressure_pa < b.pressure_pa;
                        })->pressure_pa;

  if (model == FitModel::kPolynomial) RequireWellConditioned(problem, order, what);

  // Plain least squares first; a robust fit starts from it and whitens with its MAD.
  Solution solution = Solve(problem, InitialGuess(problem), 1.0, nullptr, options.max_num_iterations, what);
  double ssr = 0.0;
  std::vector<double> residuals(n);
  for (int j = 0; j < n; ++j) {
    residuals[j] = problem.y[j] - Evaluate(problem, solution.parameters, problem.x[j]);
    ssr += residuals[j] * residuals[j];
  }
  Eigen::MatrixXd covariance = solution.covariance * (ssr / (n - p));
  fit.sigma = std::sqrt(ssr / (n - p));
  if (options.loss != FitLoss::kNone) {
    const double center = Median(residuals);
    std::vector<double> deviations(n);
    for (int j = 0; j < n; ++j) deviations[j] = std::abs(residuals[j] - center);
    double sigma_hat = 1.4826 * Median(deviations);
    if (!(sigma_hat > 0.0)) sigma_hat = fit.sigma > 0.0 ? fit.sigma : 1.0;
    const double scale = options.loss_scale > 0.0          ? options.loss_scale
                         : options.loss == FitLoss::kHuber ? 1.345
                                                           : 2.385;
    ceres::LossFunction* loss = options.loss == FitLoss::kHuber
                                    ? static_cast<ceres::LossFunction*>(new ceres::HuberLoss(scale))
                                    : static_cast<ceres::LossFunction*>(new ceres::CauchyLoss(scale));
    solution = Solve(problem, solution.parameters, sigma_hat, loss, options.max_num_iterations, what);
    covariance = solution.covariance;  // residuals already in units of sigma_hat
    fit.sigma = sigma_hat;
    fit.loss_scale = scale * sigma_hat;
    ssr = 0.0;
    for (int j = 0; j < n; ++j) {
      residuals[j] = problem.y[j] - Evaluate(problem, solution.parameters, problem.x[j]);
      ssr += residuals[j] * residuals[j];
    }
  }
  fit.converged = solution.summary.termination_type == ceres::CONVERGENCE;
  fit.iterations = static_cast<int>(solution.summary.iterations.size());
  fit.solver_report = solution.summary.BriefReport();
  fit.scaled_parameters = Eigen::Map<const Eigen::VectorXd>(solution.parameters.data(), p);
  fit.scaled_covariance = covariance;
  fit.residuals = residuals;
  fit.quantile = StudentTQuantile(0.5 + 0.5 * options.confidence, n - p);

  double mean = 0.0;
  for (double y : problem.y) mean += y / n;
  double sst = 0.0;
  for (double y : problem.y) sst += (y - mean) * (y - mean);
  fit.rmse = std::sqrt(ssr / n);
  fit.r2 = sst > 0.0 ? 1.0 - ssr / sst : 0.0;

  // Back to P in Pa: c_j = b_j / scale^j (polynomial), c2 = b2 scale (log); C_pa = D C D.
  const double s = options.pressure_scale_pa;
  if (model == FitModel::kLogarithmic) {
    const Eigen::Vector2d d(1.0, s);
    fit.curve = FitCurve::Logarithmic(solution.parameters[0], solution.parameters[1] * s);
    fit.covariance = d.asDiagonal() * covariance * d.asDiagonal();
  } else {
    const int count = order + 1;
    const int first_power = with_constant ? 0 : 1;
    std::vector<double> c(count, 0.0);
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(count, p);  // coefficient j <- parameter k
    for (int k = 0; k < p; ++k) {
      const int power = first_power + k;
      const double factor = std::pow(s, -power);
      c[power] = solution.parameters[k] * factor;
      e(power, k) = factor;
    }
    fit.curve = FitCurve::Polynomial(c);
    fit.covariance = e * covariance * e.transpose();
  }
  return fit;
}

std::string MonotonicityWarning(const CurveFit& fit, double p_max_pa) {
  constexpr int kGrid = 1024;
  double previous = fit.curve(0.0);
  for (int i = 1; i <= kGrid; ++i) {
    const double p = p_max_pa * i / kGrid;
    const double y = fit.curve(p);
    std::ostringstream message;
    if (!(y > 0.0)) {
      message << fit.name << ": the fit is not positive on (0, " << p_max_pa / 1e3 << " kPa]: " << y << " at "
              << p / 1e3 << " kPa";
    } else if (!(y > previous)) {
      message << fit.name << ": the fit is not increasing on [0, " << p_max_pa / 1e3 << " kPa]: it falls at " << p / 1e3
              << " kPa";
    }
    if (!message.str().empty()) return message.str();
    previous = y;
  }
  return "";
}

FitSummary FitCharacterization(const CharacterizationData& data, const FitOptions& options) {
  FitSummary summary;
  summary.source = data.source;
  if (data.has_blocked_force_column) {
    summary.blocked_force = FitOneCurve(data.blocked_force, "blocked_force", FitModel::kPolynomial, options.force_order,
                                        options, data.source);
  }
  if (data.has_free_strain_column) {
    summary.free_strain =
        FitOneCurve(data.free_strain, "free_strain", options.strain_model, options.strain_order, options, data.source);
    if (options.strain_model == FitModel::kLogarithmic && options.with_constant) {
      summary.warnings.push_back(
          "free_strain: --with-constant applies to polynomials only; the log model passes "
          "through the origin");
    }
  }
  for (const std::optional<CurveFit>* fit : {&summary.blocked_force, &summary.free_strain}) {
    if (!fit->has_value()) continue;
    const std::string warning = MonotonicityWarning(**fit, (*fit)->pressure_max_pa);
    if (!warning.empty()) summary.warnings.push_back(warning);
    if (!(*fit)->converged)
      summary.warnings.push_back((*fit)->name + ": the solver did not converge: " + (*fit)->solver_report);
  }
  return summary;
}

BandPoint KappaFBand(const ActuatorGeometry& geometry, const CurveFit& blocked_force, double pressure_pa) {
  const double scale = pressure_pa * geometry.area_m2() * (geometry.a() - geometry.b());
  const BandPoint f = blocked_force.Band(pressure_pa);
  return {f.value / scale, f.half_width / scale};
}

BandPoint KappaEpsBand(const ActuatorGeometry& geometry, const CurveFit& free_strain, double pressure_pa) {
  const BandPoint e = free_strain.Band(pressure_pa);
  const double ideal = geometry.ideal_free_strain();
  return {ideal / e.value, ideal / (e.value * e.value) * e.half_width};
}

namespace {
std::string CurveLines(const CurveFit& fit, bool full) {
  std::ostringstream s;
  s.precision(6);
  s << fit.name << ": " << FitModelName(fit.curve.model()) << ", " << fit.n << " points, RMSE " << fit.rmse
    << (fit.name == "blocked_force" ? " N" : "") << ", R^2 " << fit.r2;
  if (fit.loss != FitLoss::kNone) s << ", loss " << FitLossName(fit.loss) << " (scale " << fit.loss_scale << ")";
  s << "\n";
  if (!full) return s.str();
  const auto c = fit.curve.coefficients();
  for (size_t k = 0; k < c.size(); ++k) {
    const double se = std::sqrt(std::max(0.0, fit.covariance(k, k)));
    s << "  c" << k << " = " << c[k] << " +- " << se << " (1 sigma)\n";
  }
  s << "  residual sigma " << fit.sigma << ", t quantile " << fit.quantile << " (" << fit.n - fit.parameters
    << " dof), data " << fit.pressure_min_pa / 1e3 << " to " << fit.pressure_max_pa / 1e3 << " kPa\n";
  s << "  " << fit.solver_report << "\n";
  return s.str();
}
}  // namespace

std::string FitSummary::BriefReport() const {
  std::string out;
  if (blocked_force) out += CurveLines(*blocked_force, false);
  if (free_strain) out += CurveLines(*free_strain, false);
  for (const std::string& w : warnings) out += "warning: " + w + "\n";
  return out;
}

std::string FitSummary::FullReport() const {
  std::string out = "fit of " + source + "\n";
  if (blocked_force) out += CurveLines(*blocked_force, true);
  if (free_strain) out += CurveLines(*free_strain, true);
  for (const std::string& w : warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace famvr
