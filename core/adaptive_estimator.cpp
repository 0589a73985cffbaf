#include "core/adaptive_estimator.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <limits>
#include <numbers>

namespace famvr {

std::string_view AdaptationPressuresName(AdaptationPressures p) {
  return p == AdaptationPressures::kMeasured ? "measured" : "commanded";
}

std::optional<AdaptationPressures> ParseAdaptationPressures(std::string_view name) {
  if (name == "commanded") return AdaptationPressures::kCommanded;
  if (name == "measured") return AdaptationPressures::kMeasured;
  return std::nullopt;
}

double CounterNormal(std::uint64_t seed, std::uint64_t k) {
  // splitmix64 (Steele, Lea, Flood 2014) of the pair: two independent 53-bit uniforms, Box-Muller.
  const auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  const std::uint64_t a = mix(seed ^ mix(2 * k));
  const std::uint64_t b = mix(seed ^ mix(2 * k + 1));
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double AngleSensor::Measure(double theta_rad, long k) const {
  double theta = theta_rad;
  if (sigma_theta_rad > 0.0) theta += sigma_theta_rad * CounterNormal(seed, static_cast<std::uint64_t>(k));
  if (resolution_rad > 0.0) theta = std::round(theta / resolution_rad) * resolution_rad;  // X40
  return theta;
}

AdaptiveEstimator::AdaptiveEstimator(const AdaptationParameters& parameters, const ArmPlant& plant, double Ts_s)
    : p_(parameters),
      inertia_(plant.inertia_kg_m2()),
      damping_(plant.rotational_damping_N_m_s()),
      gravity_(plant.gravity_torque_amplitude_N_m()),
      omega_f_(2.0 * std::numbers::pi * parameters.filter_bandwidth_hz),
      warmup_s_(4.0 / omega_f_) {
  // H(s) = w^2 / (s + w)^2 as x' = A x + B u, x = (y, y'): A = [0 1; -w^2 -2w], B = (0, w^2) (X33).
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -omega_f_ * omega_f_, -2.0 * omega_f_;
  const Eigen::Vector2d B(0.0, omega_f_ * omega_f_);
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d M = (I - 0.5 * Ts_s * A).inverse();
  Ad_ = M * (I + 0.5 * Ts_s * A);  // Tustin: x_{k+1} = Ad x_k + Bd (u_k + u_{k+1})
  Bd_ = M * B * (0.5 * Ts_s);
  estimate_ = ProjectOntoBox(Eigen::Vector2d(p_.s_F_initial, p_.s_eps_initial), Eigen::Matrix2d::Identity(), p_.s_min,
                             p_.s_max);
  covariance_ = p_.initial_covariance * Eigen::Matrix2d::Identity();
}

void AdaptiveEstimator::SetEstimate(double s_F, double s_eps) {
  estimate_ = ProjectOntoBox(Eigen::Vector2d(s_F, s_eps), Eigen::Matrix2d::Identity(), p_.s_min, p_.s_max);
}

Eigen::Vector2d AdaptiveEstimator::ProjectOntoBox(const Eigen::Vector2d& x, const Eigen::Matrix2d& P, double lo,
                                                  double hi) {
  const auto inside = [lo, hi](double v) { return v >= lo && v <= hi; };
  if (inside(x(0)) && inside(x(1))) return x;
  // The minimizer of (z - x)^T P^-1 (z - x) over the box lies on an edge or at a corner. On the
  // edge z_i = b the best z_j is the conditional mean x_j + P_ji / P_ii (b - x_i) (clamped: the
  // cost is convex in z_j along the edge). Candidates: both bounds of both coordinates.
  const Eigen::Matrix2d W = P.inverse();
  Eigen::Vector2d best = x.cwiseMax(lo).cwiseMin(hi);
  double best_cost = (best - x).dot(W * (best - x));
  for (int i = 0; i < 2; ++i) {
    const int j = 1 - i;
    for (double b : {lo, hi}) {
      Eigen::Vector2d z;
      z(i) = b;
      z(j) = std::clamp(x(j) + P(j, i) / P(i, i) * (b - x(i)), lo, hi);
      const double cost = (z - x).dot(W * (z - x));
      if (cost < best_cost) {
        best_cost = cost;
        best = z;
      }
    }
  }
  return best;
}

void AdaptiveEstimator::Update(double t_s, double theta_measured_rad, const TorquePrediction& prediction) {
  Eigen::Matrix<double, 1, kSignals> u;
  u(kTheta) = theta_measured_rad;
  u(kExternal) = -gravity_ * std::cos(theta_measured_rad);  // tau_ext (E3) at the measured angle
  u(kPrediction) = prediction.torque_N_m;
  u(kGradientF) = prediction.gradient(0);
  u(kGradientEps) = prediction.gradient(1);
  if (!started_) {  // the filters start at rest at the first inputs (no start-up transient)
    started_ = true;
    t_start_ = t_s;
    state_.row(0) = u;
    state_.row(1).setZero();
    previous_input_ = u;
  } else {
    state_ = Ad_ * state_ + Bd_ * (u + previous_input_);  // X33, every signal through the same H
    previous_input_ = u;
  }
  // X33: I theta_f'' + c theta_f' - tau_ext,f = r (F_plus - F_minus)_f, the left side measured.
  const double w = omega_f_;
  const double theta_ddot_f = w * w * (u(kTheta) - state_(0, kTheta)) - 2.0 * w * state_(1, kTheta);
  const double measured_torque = inertia_ * theta_ddot_f + damping_ * state_(1, kTheta) - state_(0, kExternal);
  const double error = measured_torque - state_(0, kPrediction);  // X34
  last_error_ = error;
  if (t_s - t_start_ < warmup_s_) return;             // four filter time constants before the first update
  if (!(std::abs(error) > p_.dead_zone_N_m)) return;  // X37: inside the dead zone nothing changes
  const Eigen::Vector2d phi(state_(0, kGradientF), state_(0, kGradientEps));
  const Eigen::Vector2d P_phi = covariance_ * phi;
  const double denominator = p_.forgetting + phi.dot(P_phi);
  const Eigen::Vector2d gain = P_phi / denominator;                      // X35
  const double shrunk = error - std::copysign(p_.dead_zone_N_m, error);  // X37: e - d0 sgn(e)
  const Eigen::Vector2d proposed = estimate_ + gain * shrunk;
  const Eigen::Vector2d next = ProjectOntoBox(proposed, covariance_, p_.s_min, p_.s_max);  // X36
  const Eigen::Vector2d step = next - estimate_;
  estimate_ = next;
  Eigen::Matrix2d P = (covariance_ - gain * P_phi.transpose()) / p_.forgetting;  // X35
  P = 0.5 * (P + P.transpose());
  const double trace = P.trace();
  if (trace > p_.max_covariance) P *= p_.max_covariance / trace;  // X36: bounded covariance
  covariance_ = P;
  // The filtered prediction follows the new estimate to first order (the filter is linear):
  // H[y(s + ds)] = H[y(s)] + H[dy/ds] ds, states and held input alike.
  state_.col(kPrediction) += state_.col(kGradientF) * step(0) + state_.col(kGradientEps) * step(1);
  previous_input_(kPrediction) += u(kGradientF) * step(0) + u(kGradientEps) * step(1);
  ++updates_;
}

AdaptiveRecruitment::AdaptiveRecruitment(const AdaptationParameters& parameters, const ArmPlant& plant, double Ts_s,
                                         double c_SF, const BundleModel& nominal_plus, const BundleModel& nominal_minus)
    : estimator_(parameters, plant, Ts_s), c_SF_(c_SF), nominal_plus_(nominal_plus), nominal_minus_(nominal_minus) {}

void AdaptiveRecruitment::Apply(BundleModel& plus, BundleModel& minus) const {
  const double f = 1.0 / estimator_.s_F(), e = 1.0 / estimator_.s_eps();
  for (int side = 0; side < 2; ++side) {
    const BundleModel& nominal = side == 0 ? nominal_plus_ : nominal_minus_;
    BundleModel& model = side == 0 ? plus : minus;
    for (int g = 0; g < nominal.units.group_count(); ++g) {
      const Actuator scaled = nominal.units.group(g).actuator.WithScaledFits(f, e);  // X38
      model.units.SetGroupActuator(g, scaled);
      model.at_supply[g] = scaled.AtPressure(model.spec.supply_pressure_pa);
      model.at_zero[g] = scaled.AtPressure(0.0);
    }
  }
}

}  // namespace famvr
