#include "fitting/plant_identification.h"

#include <ceres/ceres.h>

#include <Eigen/Sparse>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "base/input_error.h"
#include "core/units.h"

namespace famvr {

namespace identification_internal {

constexpr double kDefaultSigmaThetaDeg = 0.02;
/// sigma_c = sigma_theta / 10 (X31).
constexpr double kContinuityRatio = 10.0;
/// Largest number of Jet components: the eleven unknowns and two states of two segments.
constexpr int kStride = kUnknownCount + 4;

constexpr std::array<std::string_view, kUnknownCount> kNames = {
    "arm.M_ext_kg", "arm.m_arm_kg",   "arm.b_damping_N_s_per_m", "arm.tau_c_N_m",     "theta_offset_deg", "s_F",
    "s_eps",        "resistive.k0_N", "resistive.k1_N_per_Pa",   "resistive.delta_c", "resistive.kc_N"};

inline double ValueOf(double x) { return x; }
template <int N>
double ValueOf(const ceres::Jet<double, N>& x) {
  return x.a;
}

/// The residuals of one segment m (X31): (theta_model,k - theta_k) / sigma_theta at its samples
/// and, unless it is the last, the continuity gaps to segment m + 1's initial state / sigma_c
/// (the rate gap as an angle over the mean sample step).
struct SegmentResiduals {
  const ReplayPlant* plant;
  const Recording* recording;
  size_t k0, k1;
  bool has_next;
  double inverse_sigma_deg, inverse_sigma_c_deg, rate_gap_time_s;

  int residual_count() const { return static_cast<int>(k1 - k0) + (has_next ? 2 : 1); }

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const T* q = parameters[0];
    const T* x = parameters[1];
    std::vector<T> theta(k1 - k0 + 1);
    T end[2];
    ReplaySegment(*plant, *recording, k0, k1, q, x[0], x[1], theta.data(), end);
    const size_t last = has_next ? k1 - 1 : k1;
    int i = 0;
    for (size_t k = k0; k <= last; ++k, ++i) {
      residuals[i] = (theta[k - k0] - recording->theta_rad[k]) * (kRadToDeg * inverse_sigma_deg);
    }
    if (has_next) {
      const T* next = parameters[2];
      residuals[i++] = (end[0] - next[0]) * (kRadToDeg * inverse_sigma_c_deg);
      residuals[i++] = (end[1] - next[1]) * (kRadToDeg * rate_gap_time_s * inverse_sigma_c_deg);
    }
    for (int j = 0; j < i; ++j) {
      if (!std::isfinite(ValueOf(residuals[j]))) return false;
    }
    return true;
  }
};

struct Bounds {
  double low, high;
};
constexpr std::array<Bounds, kUnknownCount> kBounds = {{{0.0, 1e4},
                                                        {1e-6, 1e4},
                                                        {0.0, 1e6},
                                                        {0.0, 1e6},
                                                        {-90.0, 90.0},
                                                        {0.05, 20.0},
                                                        {0.05, 20.0},
                                                        {0.0, 1e7},      // k_0 >= 0 (X26)
                                                        {0.0, 1.0},      // k_1 >= 0
                                                        {1e-4, 0.9999},  // 0 < delta_c < 1
                                                        {0.0, 1e7}}};    // k_c >= 0

/// Sample boundaries b_0 = 0 < b_1 < ... < b_M = K - 1: segment m is [b_m, b_{m+1}], b_m the
/// first sample at or after t_0 + m T_seg; a last segment shorter than 3 samples joins the one before.
std::vector<size_t> SegmentBounds(const Recording& recording, double segment_s) {
  std::vector<size_t> bounds = {0};
  const size_t last = recording.samples() - 1;
  const double t0 = recording.t_s[0];
  int m = 1;
  for (size_t k = 1; k < last; ++k) {
    if (recording.t_s[k] >= t0 + m * segment_s) {
      if (k - bounds.back() >= 2) bounds.push_back(k);
      while (recording.t_s[k] >= t0 + m * segment_s) ++m;
    }
  }
  if (bounds.size() > 1 && last - bounds.back() < 2) bounds.pop_back();
  bounds.push_back(last);
  return bounds;
}

}  // namespace identification_internal

using namespace identification_internal;

std::string_view UnknownName(Unknown u) { return kNames[static_cast<size_t>(u)]; }

Unknown ParseUnknown(std::string_view name) {
  for (int i = 0; i < kUnknownCount; ++i) {
    if (kNames[i] == name) return static_cast<Unknown>(i);
  }
  std::string list;
  for (std::string_view n : kNames) list += (list.empty() ? "" : ", ") + std::string(n);
  throw InputError("unknown parameter \"" + std::string(name) + "\" to estimate (one of: " + list + ")");
}

PlantUnknowns ReplayPlant::Nominal() const {
  ResistiveParameters r;
  r.delta_c = 0.5;
  const BundleUnits* first = fixed_end[0] ? &plus : (fixed_end[1] ? &minus : nullptr);
  if (first != nullptr && first->units() > 0 && first->UnitActuator(0).resistive()) {
    r = first->UnitActuator(0).resistive_parameters();
  }
  return {arm.M_ext_kg, arm.m_arm_kg, arm.b_damping_N_s_per_m, arm.tau_c_N_m, 0.0,   1.0,
          1.0,          r.k0_N,       r.k1_N_per_Pa,           r.delta_c,     r.kc_N};
}

double InitialRateEstimate(const Recording& recording, size_t k0, size_t count) {
  count = std::min(count, recording.samples() - k0);
  if (count < 2) return 0.0;
  double mean_t = 0.0, mean_y = 0.0;
  for (size_t k = k0; k < k0 + count; ++k) {
    mean_t += recording.t_s[k];
    mean_y += recording.theta_rad[k];
  }
  mean_t /= static_cast<double>(count);
  mean_y /= static_cast<double>(count);
  double sty = 0.0, stt = 0.0;
  for (size_t k = k0; k < k0 + count; ++k) {
    const double dt = recording.t_s[k] - mean_t;
    sty += dt * (recording.theta_rad[k] - mean_y);
    stt += dt * dt;
  }
  return stt > 0.0 ? sty / stt : 0.0;
}

namespace identification_internal {
size_t SamplesWithin(const Recording& recording, size_t k0, double window_s) {
  size_t n = 0;
  while (k0 + n < recording.samples() && recording.t_s[k0 + n] - recording.t_s[k0] <= window_s) ++n;
  return std::max<size_t>(n, 3);
}
}  // namespace identification_internal
using namespace identification_internal;

IdentificationResult IdentifyPlant(const ReplayPlant& given_plant, const Recording& recording,
                                   const IdentificationOptions& options) {
  ReplayPlant plant = given_plant;
  for (Unknown u : options.unknowns) {
    if (static_cast<int>(u) < kFirstResistiveUnknown) continue;
    if (!plant.fixed_end[0] && !plant.fixed_end[1]) {
      throw InputError("identify: " + std::string(UnknownName(u)) +
                       " needs a fixed-end bundle (docs/model.md section 17); both bundles are \"tendon\" (R = 0)");
    }
    plant.resistive_from_unknowns = true;
  }
  if (options.unknowns.empty()) throw InputError("identify: nothing to estimate (--estimate lists no parameter)");
  if (recording.units != plant.plus.units()) {
    throw InputError(recording.source + ": wrong MU count: the recording has " + std::to_string(recording.units) +
                     " MUs per bundle, the study's plant " + std::to_string(plant.plus.units()));
  }
  if (!(options.segment_s > 0.0)) throw InputError("identify: the segment length must be > 0");
  std::array<bool, kUnknownCount> free{};
  for (Unknown u : options.unknowns) {
    if (free[static_cast<size_t>(u)]) throw InputError("identify: " + std::string(UnknownName(u)) + " listed twice");
    free[static_cast<size_t>(u)] = true;
  }
  const double sigma_deg = options.sigma_theta_deg > 0.0 ? options.sigma_theta_deg : kDefaultSigmaThetaDeg;
  const std::vector<size_t> bounds = SegmentBounds(recording, options.segment_s);
  const int segments = static_cast<int>(bounds.size()) - 1;
  const double mean_step_s =
      (recording.t_s.back() - recording.t_s.front()) / static_cast<double>(recording.samples() - 1);

  PlantUnknowns q = plant.Nominal();
  std::vector<double> states(2 * static_cast<size_t>(segments));
  const double offset0_rad = q[static_cast<int>(Unknown::kThetaOffset)] / kRadToDeg;
  for (int m = 0; m < segments; ++m) {
    const size_t k = bounds[m];
    const size_t window = SamplesWithin(recording, k, 0.02);
    states[2 * m] = recording.theta_rad[k] - offset0_rad;
    states[2 * m + 1] = InitialRateEstimate(recording, k, window);
  }

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddParameterBlock(q.data(), kUnknownCount);
  std::vector<int> held;
  for (int i = 0; i < kUnknownCount; ++i) {
    if (!free[i]) held.push_back(i);
  }
  if (!held.empty()) problem.SetManifold(q.data(), new ceres::SubsetManifold(kUnknownCount, held));
  for (int i = 0; i < kUnknownCount; ++i) {
    problem.SetParameterLowerBound(q.data(), i, std::min(kBounds[i].low, q[i]));
    problem.SetParameterUpperBound(q.data(), i, std::max(kBounds[i].high, q[i]));
  }
  std::vector<ceres::ResidualBlockId> blocks;
  std::vector<SegmentResiduals> functors;
  std::vector<Eigen::Index> continuity_rows;  // rows of the continuity gaps in the residual vector
  Eigen::Index residual_rows = 0;
  for (int m = 0; m < segments; ++m) {
    const bool has_next = m + 1 < segments;
    auto* functor = new SegmentResiduals{
        &plant,     &recording, bounds[m], bounds[m + 1], has_next, 1.0 / sigma_deg, kContinuityRatio / sigma_deg,
        mean_step_s};
    auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentResiduals, kStride>(functor);
    cost->AddParameterBlock(kUnknownCount);
    cost->AddParameterBlock(2);
    if (has_next) cost->AddParameterBlock(2);
    cost->SetNumResiduals(functor->residual_count());
    std::vector<double*> parameter_blocks = {q.data(), &states[2 * m]};
    if (has_next) parameter_blocks.push_back(&states[2 * m + 2]);
    blocks.push_back(problem.AddResidualBlock(cost, nullptr, parameter_blocks));
    functors.push_back(*functor);
    residual_rows += functor->residual_count();
    if (has_next) {
      continuity_rows.push_back(residual_rows - 2);
      continuity_rows.push_back(residual_rows - 1);
    }
  }

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;  // the same bits for any thread count
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  IdentificationResult result;
  result.unknowns = options.unknowns;
  result.all = q;
  result.resistive_from_unknowns = plant.resistive_from_unknowns;
  result.segments = segments;
  result.iterations = static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = summary.message;
  result.segment_theta0_rad.resize(segments);
  result.segment_omega0_rad_per_s.resize(segments);
  for (int m = 0; m < segments; ++m) {
    result.segment_theta0_rad[m] = states[2 * m];
    result.segment_omega0_rad_per_s[m] = states[2 * m + 1];
  }

  // Model angles and residual statistics at the solution.
  result.model_theta_deg.assign(recording.samples(), 0.0);
  double sum_sq = 0.0, gap_sq = 0.0;
  for (int m = 0; m < segments; ++m) {
    std::vector<double> theta(bounds[m + 1] - bounds[m] + 1);
    double end[2];
    ReplaySegment(plant, recording, bounds[m], bounds[m + 1], q.data(), states[2 * m], states[2 * m + 1], theta.data(),
                  end);
    const size_t last = m + 1 < segments ? bounds[m + 1] - 1 : bounds[m + 1];
    for (size_t k = bounds[m]; k <= last; ++k) {
      result.model_theta_deg[k] = theta[k - bounds[m]] * kRadToDeg;
      const double r = (theta[k - bounds[m]] - recording.theta_rad[k]) * kRadToDeg;
      sum_sq += r * r;
    }
    if (m + 1 < segments) gap_sq += std::pow((end[0] - states[2 * m + 2]) * kRadToDeg, 2);
  }
  const double n = static_cast<double>(recording.samples());
  result.residual_rms_deg = std::sqrt(sum_sq / n);
  result.continuity_gap_rms_deg = segments > 1 ? std::sqrt(gap_sq / (segments - 1)) : 0.0;
  const int nq = static_cast<int>(options.unknowns.size());
  result.free_parameters = nq + 2 * segments;
  const double dof = n - result.free_parameters;
  const double s2 = dof > 0 ? sum_sq / dof / (sigma_deg * sigma_deg) : std::nan("");
  result.sigma_theta_estimate_deg = sigma_deg * std::sqrt(s2);

  // Covariance of q (X31): s2 (J^T J)^-1 restricted to q (white angle noise), J the weighted
  // residuals' Jacobian in the free coordinates (the held unknowns' columns are dropped by the
  // subset manifold), plus the measured pressures' noise propagated to q.
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks.push_back(q.data());
  for (int m = 0; m < segments; ++m) evaluate.parameter_blocks.push_back(&states[2 * m]);
  evaluate.num_threads = 1;
  ceres::CRSMatrix jacobian;
  std::vector<double> weighted_residuals;
  problem.Evaluate(evaluate, nullptr, &weighted_residuals, nullptr, &jacobian);
  Eigen::SparseMatrix<double, Eigen::RowMajor> J(jacobian.num_rows, jacobian.num_cols);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(jacobian.values.size());
  for (int row = 0; row < jacobian.num_rows; ++row) {
    for (int at = jacobian.rows[row]; at < jacobian.rows[row + 1]; ++at) {
      entries.emplace_back(row, jacobian.cols[at], jacobian.values[at]);
    }
  }
  J.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> normal = Eigen::SparseMatrix<double>(J.transpose() * J);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(normal);
  result.covariance = Eigen::MatrixXd::Constant(nq, nq, std::nan(""));
  result.covariance_white = result.covariance;
  // Free coordinates of q in the fixed order; options.unknowns may list them in another.
  std::vector<int> column_of(kUnknownCount, -1);
  for (int i = 0, c = 0; i < kUnknownCount; ++i) {
    if (free[i]) column_of[i] = c++;
  }
  if (ldlt.info() == Eigen::Success) {
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(normal.rows(), nq);
    for (int i = 0; i < nq; ++i) rhs(column_of[static_cast<int>(options.unknowns[i])], i) = 1.0;
    const Eigen::MatrixXd solved = ldlt.solve(rhs);  // columns of (J^T J)^-1 for q
    // delta q = -A r with A = [(J^T J)^-1 J^T]_q: the angle rows carry the white noise (s2 each,
    // weighted), the continuity rows none (the true state is continuous: sigma_c weights a soft
    // constraint, it is not a measurement), so Cov = s2 sum over the angle rows of a_k a_k^T.
    // (s2 (J^T J)^-1 would count sigma_c as noise at every cut: intervals too wide, the damping's most.)
    Eigen::MatrixXd influence = J * solved;  // R x nq: A^T
    for (const Eigen::Index row : continuity_rows) influence.row(row).setZero();
    result.covariance_white = s2 * (influence.transpose() * influence);
    // The pressures' noise (errors in the inputs): delta q = -[(J^T J)^-1 J^T]_q delta r, delta r
    // the change of the weighted residuals when the raw readings get noise of sigma_P (the floor
    // re-applied), over pressure_noise_draws draws of a fixed seed (a parametric bootstrap
    // linearized in q: one Gauss-Newton step instead of a re-fit).
    const double sigma_p = options.sigma_p_pa >= 0.0 ? options.sigma_p_pa : recording.pressure_noise_estimate_pa;
    result.sigma_p_pa = sigma_p;
    result.covariance_pressure = Eigen::MatrixXd::Zero(nq, nq);
    if (sigma_p > 0.0 && options.pressure_noise_draws > 0) {
      Recording noisy = recording;
      std::mt19937_64 rng(kPressureNoiseSeed);
      std::normal_distribution<double> normal(0.0, 1.0);
      const Eigen::Map<const Eigen::VectorXd> base(weighted_residuals.data(),
                                                   static_cast<Eigen::Index>(weighted_residuals.size()));
      Eigen::VectorXd perturbed(base.size());
      std::vector<double> noise(recording.pressure_pa.size());
      Eigen::VectorXd minus(base.size());
      // The weighted residuals with the readings + sign x noise (the floor re-applied by Pressure()).
      const auto residuals_with = [&](double sign, Eigen::VectorXd& out) {
        for (size_t j = 0; j < noise.size(); ++j) noisy.pressure_pa[j] = recording.pressure_pa[j] + sign * noise[j];
        Eigen::Index row = 0;
        for (int m = 0; m < segments; ++m) {
          SegmentResiduals f = functors[m];
          f.recording = &noisy;
          const double* parameters[3] = {q.data(), &states[2 * m], m + 1 < segments ? &states[2 * m + 2] : nullptr};
          f(parameters, out.data() + row);
          row += f.residual_count();
        }
      };
      for (int draw = 0; draw < options.pressure_noise_draws; ++draw) {
        for (double& e : noise) e = sigma_p * normal(rng);
        // Antithetic pair: the central difference (r(P + e) - r(P - e)) / 2 is the first-order
        // change (no second-order bias from the mean of r's curvature in P).
        residuals_with(1.0, perturbed);
        residuals_with(-1.0, minus);
        const Eigen::VectorXd delta_q = solved.transpose() * (J.transpose() * (0.5 * (perturbed - minus)));
        result.covariance_pressure += delta_q * delta_q.transpose();
      }
      result.covariance_pressure /= static_cast<double>(options.pressure_noise_draws);
    }
    result.covariance = result.covariance_white + result.covariance_pressure;
  }
  result.correlation = Eigen::MatrixXd(nq, nq);
  for (int i = 0; i < nq; ++i) {
    const Unknown u = options.unknowns[i];
    result.value.push_back(q[static_cast<int>(u)]);
    result.std_error.push_back(std::sqrt(result.covariance(i, i)));
    for (int j = 0; j < nq; ++j) {
      result.correlation(i, j) = result.covariance(i, j) / std::sqrt(result.covariance(i, i) * result.covariance(j, j));
    }
  }
  result.warnings = IdentifiabilityWarnings(result);
  return result;
}

std::vector<std::string> IdentifiabilityWarnings(const IdentificationResult& r) {
  std::vector<std::string> warnings;
  const int nq = static_cast<int>(r.unknowns.size());
  const auto name = [&](int i) { return std::string(UnknownName(r.unknowns[i])); };
  const auto percent = [](double x) {
    std::ostringstream s;
    s.precision(3);
    s << 100.0 * x;
    return s.str();
  };
  for (int i = 0; i < nq; ++i) {
    const double v = r.value[i], se = r.std_error[i];
    const Unknown u = r.unknowns[i];
    const Bounds b = kBounds[static_cast<int>(u)];
    if (!std::isfinite(se)) {
      warnings.push_back(name(i) + ": not identifiable: the covariance is singular (the recording carries no " +
                         "information on it)");
      continue;
    }
    if (u == Unknown::kThetaOffset) {
      if (se > kOffsetIdentifiableDeg) {
        std::ostringstream s;
        s << name(i) << ": not identifiable: standard error " << se << " deg (> " << kOffsetIdentifiableDeg << " deg)";
        warnings.push_back(s.str());
      }
    } else if (se > kRelativeErrorIdentifiable * std::abs(v)) {
      warnings.push_back(name(i) + ": not identifiable: relative standard error " + percent(se / std::abs(v)) +
                         " % (> " + percent(kRelativeErrorIdentifiable) + " %)");
    }
    if (v <= b.low + 1e-9 * (1.0 + std::abs(b.low)) || v >= b.high - 1e-9 * (1.0 + std::abs(b.high))) {
      std::ostringstream s;
      s << name(i) << " = " << v << " is at its bound [" << b.low << ", " << b.high
        << "]: the estimate is not an interior optimum and its interval is not valid";
      warnings.push_back(s.str());
    }
  }
  for (int i = 0; i < nq; ++i) {
    for (int j = i + 1; j < nq; ++j) {
      const double rho = r.correlation(i, j);
      if (std::abs(rho) > kCorrelationIdentifiable) {
        std::ostringstream s;
        s.precision(6);
        s << name(i) << " and " << name(j) << ": correlation " << rho << " (|rho| > " << kCorrelationIdentifiable
          << "): the recording cannot tell them apart (e.g. damping and load on a slow, quasi-static lift); "
          << "hold one of them or record a faster lift";
        warnings.push_back(s.str());
      }
    }
  }
  return warnings;
}

ValidationResult PredictRecording(const ReplayPlant& plant, const Recording& recording, const PlantUnknowns& q,
                                  double initial_window_s) {
  if (recording.units != plant.plus.units()) {
    throw InputError(recording.source + ": wrong MU count: the recording has " + std::to_string(recording.units) +
                     " MUs per bundle, the study's plant " + std::to_string(plant.plus.units()));
  }
  const size_t K = recording.samples();
  const double offset_rad = q[static_cast<int>(Unknown::kThetaOffset)] / kRadToDeg;
  std::array<double, 2> x0 = {recording.theta_rad[0] - offset_rad,
                              InitialRateEstimate(recording, 0, SamplesWithin(recording, 0, 0.02))};
  if (initial_window_s > 0.0) {
    // The initial state (theta_0, omega_0) by least squares over the first window with q held
    // (a velocity is not measured; MATLAB's compare estimates it too).
    size_t k1 = 0;
    while (k1 + 1 < K && recording.t_s[k1 + 1] - recording.t_s[0] <= initial_window_s) ++k1;
    if (k1 >= 2) {
      PlantUnknowns held = q;
      ceres::Problem problem;
      auto* functor = new SegmentResiduals{&plant, &recording, 0, k1, false, 1.0, 1.0, 0.0};
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentResiduals, kStride>(functor);
      cost->AddParameterBlock(kUnknownCount);
      cost->AddParameterBlock(2);
      cost->SetNumResiduals(functor->residual_count());
      problem.AddResidualBlock(cost, nullptr, {held.data(), x0.data()});
      problem.SetParameterBlockConstant(held.data());
      ceres::Solver::Options solver;
      solver.linear_solver_type = ceres::DENSE_QR;
      solver.logging_type = ceres::SILENT;
      solver.num_threads = 1;
      ceres::Solver::Summary summary;
      ceres::Solve(solver, &problem, &summary);
    }
  }
  const double theta0 = x0[0], omega0 = x0[1];
  std::vector<double> theta(K);
  double end[2];
  ReplaySegment(plant, recording, 0, K - 1, q.data(), theta0, omega0, theta.data(), end);
  ValidationResult v;
  v.model_theta_deg.resize(K);
  double mean = 0.0;
  for (size_t k = 0; k < K; ++k) mean += recording.theta_rad[k];
  mean /= static_cast<double>(K);
  double err = 0.0, spread = 0.0;
  for (size_t k = 0; k < K; ++k) {
    v.model_theta_deg[k] = theta[k] * kRadToDeg;
    const double e = (recording.theta_rad[k] - theta[k]) * kRadToDeg;
    const double d = (recording.theta_rad[k] - mean) * kRadToDeg;
    err += e * e;
    spread += d * d;
  }
  v.rmse_deg = std::sqrt(err / static_cast<double>(K));
  v.fit_percent = spread > 0.0 ? 100.0 * (1.0 - std::sqrt(err) / std::sqrt(spread)) : std::nan("");
  return v;
}

}  // namespace famvr
