#pragma once
// Adaptive recruitment control (docs/model.md section 19, X32-X39): an online estimate of the
// controller model's error scales (s_F, s_eps) from the torque balance E1-E5, using only the
// measured angle, the controller's own pressure commands (or the measured MU pressures) and the
// arm parameters the controller already uses in U_g (E18). Recursive least squares (a recursive
// prediction-error method: the model is nonlinear in s_eps) with exponential forgetting, a
// state-variable filter instead of differentiating the angle twice, a dead zone on the
// prediction error, a bounded covariance and projection onto a box. The estimates rescale the
// controller's fits in the recruitment and pressure solves (E22-E25, X27, X28).
// Fixed-size state (Eigen), no allocation and no virtual call per sample.

#include <ceres/jet.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/actuator.h"
#include "core/arm_plant.h"
#include "core/bundle_units.h"
#include "core/recruitment.h"

namespace famvr {

/// Which MU pressures the estimator's torque model uses (X34): the commands held over the last
/// sample (what every controller has), or the measured MU pressures (pressure sensors; with valve
/// models the actual pressures, X8-X10; equal to the commands with ideal valves).
enum class AdaptationPressures { kCommanded, kMeasured };
std::string_view AdaptationPressuresName(AdaptationPressures p);  ///< "commanded", "measured"
std::optional<AdaptationPressures> ParseAdaptationPressures(std::string_view name);

/// The law's settings (docs/model.md section 19; defaults there and in docs/input_ranges.md).
struct AdaptationParameters {
  double forgetting = 0.9995;         ///< lambda per sample (X35): memory Ts / (1 - lambda) = 2 s at 1 ms
  double filter_bandwidth_hz = 10.0;  ///< the state-variable filter's double pole omega_f = 2 pi f (X33)
  double initial_covariance = 10.0;   ///< P_0 = p_0 I (X35) [per (N m)^2]
  double max_covariance = 100.0;      ///< bound on trace P (X36) [per (N m)^2]
  double dead_zone_N_m = 0.005;       ///< d_0 on the prediction error (X37) [N m]
  double s_min = 0.5;                 ///< projection box [s_min, s_max]^2 (X36)
  double s_max = 1.5;
  double s_F_initial = 1.0;  ///< initial estimates (the controller trusts its fits)
  double s_eps_initial = 1.0;
  AdaptationPressures pressures = AdaptationPressures::kCommanded;
  double convergence_tolerance = 0.02;  ///< relative band for the convergence time (X39)
};

/// The estimator's configuration of a run: off by default (the study's controller exactly).
struct AdaptationConfig {
  bool enabled = false;
  AdaptationParameters parameters;
};

/// The simulated angle measurement (docs/model.md section 19, X40): the true angle plus Gaussian
/// noise of standard deviation sigma, then quantized to the encoder's resolution. The noise of
/// sample k is a pure function of (seed, k) (a counter-based generator), so a run's bits do not
/// depend on threads or on other runs. Both 0: the true angle, bit for bit.
struct AngleSensor {
  double sigma_theta_rad = 0.0;
  double resolution_rad = 0.0;
  std::uint64_t seed = 1;
  /// The controller's derivative term E17 low-pass filtered at this cutoff (X41) [Hz]; 0: E17.
  double derivative_filter_hz = 0.0;
  bool active() const { return sigma_theta_rad > 0.0 || resolution_rad > 0.0; }
  /// theta_m,k = q(theta_k + sigma z_k), z_k ~ N(0, 1), q rounding to resolution (X40).
  double Measure(double theta_rad, long k) const;
};

/// The standard normal variate z_k of (seed, k): splitmix64 of the pair, Box-Muller.
double CounterNormal(std::uint64_t seed, std::uint64_t k);

/// The net force of one MU of the controller's model `model` at pressure P and strain eps when the
/// true fits are the model's divided by (s_F, s_eps c_SF) (X34): F_fit = F_fit,c / s_F,
/// eps_fit = eps_fit,c / (s_eps c_SF). Scalar-templated in the scales (Jets give dF/ds).
template <typename T>
T ScaledUnitForce(const Actuator& model, const PressureTerms<double>& terms, double strain, const T& s_F,
                  const T& s_eps_c_SF) {
  PressureTerms<T> t;
  t.pressure_pa = T(terms.pressure_pa);
  t.force_scale_n = terms.force_scale_n / s_F;
  t.kappa_eps = terms.kappa_eps * s_eps_c_SF;
  t.free_strain = terms.free_strain / s_eps_c_SF;
  return model.Force(t, T(strain));
}

/// The predicted actuator torque r (F_plus - F_minus) (E2) of the two bundles' MUs at their
/// pressures and strains, with its gradient in (s_F, s_eps) (X34).
struct TorquePrediction {
  double torque_N_m = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  ///< d torque / d (s_F, s_eps)
};

/// The estimator proper (X33-X38), one Update per controller sample.
class AdaptiveEstimator {
 public:
  AdaptiveEstimator(const AdaptationParameters& parameters, const ArmPlant& plant, double Ts_s);

  /// Sample t_k: the measured angle theta_m,k and the predicted torque of the pressures held over
  /// [t_{k-1}, t_k] at the measured strains. Filters both sides of the torque balance (X33), and
  /// updates the estimates unless the prediction error is inside the dead zone (X35-X37).
  void Update(double t_s, double theta_measured_rad, const TorquePrediction& prediction);

  double s_F() const { return estimate_(0); }
  double s_eps() const { return estimate_(1); }
  const Eigen::Matrix2d& covariance() const { return covariance_; }
  double last_prediction_error_N_m() const { return last_error_; }
  long updates() const { return updates_; }
  /// Overrides the estimate (tests; projected onto the box).
  void SetEstimate(double s_F, double s_eps);

  /// The orthogonal projection of x onto the box [lo, hi]^2 in the metric of P^-1 (X36): the
  /// point of the box closest to x in (z - x)^T P^-1 (z - x). x inside: x.
  static Eigen::Vector2d ProjectOntoBox(const Eigen::Vector2d& x, const Eigen::Matrix2d& P, double lo, double hi);

 private:
  // Signals filtered by the same H(s) = omega_f^2 / (s + omega_f)^2 (X33), one column each.
  enum Signal { kTheta = 0, kExternal = 1, kPrediction = 2, kGradientF = 3, kGradientEps = 4, kSignals = 5 };
  AdaptationParameters p_;
  double inertia_, damping_, gravity_;
  double omega_f_;
  double warmup_s_;
  Eigen::Matrix2d Ad_;  ///< Tustin discretization of the filter (X33)
  Eigen::Vector2d Bd_;
  Eigen::Matrix<double, 2, kSignals> state_ = Eigen::Matrix<double, 2, kSignals>::Zero();
  Eigen::Matrix<double, 1, kSignals> previous_input_ = Eigen::Matrix<double, 1, kSignals>::Zero();
  bool started_ = false;
  double t_start_ = 0.0;
  Eigen::Vector2d estimate_;
  Eigen::Matrix2d covariance_;
  double last_error_ = 0.0;
  long updates_ = 0;
};

/// The adaptive law wired to a closed-loop run (docs/model.md section 19): the estimator, the
/// controller's nominal models of both bundles (as built from the fits, with c_SF) and the
/// rescaling of those models by the estimates (X38). Built once per run; Observe and Apply do
/// not allocate.
class AdaptiveRecruitment {
 public:
  AdaptiveRecruitment(const AdaptationParameters& parameters, const ArmPlant& plant, double Ts_s, double c_SF,
                      const BundleModel& nominal_plus, const BundleModel& nominal_minus);

  /// The torque model (X34) of the MUs at `pressure(side, i)` (side 0: + bundle, 1: - bundle; MU i
  /// in recruitment order) at the strains of the measured angle, with the current estimates.
  template <typename PressureOfUnit>
  TorquePrediction Predict(double theta_measured_rad, const ArmPlant& plant, PressureOfUnit pressure) const;

  /// X33-X37 at sample t_k with the MU pressures held over the last sample.
  template <typename PressureOfUnit>
  void Observe(double t_s, double theta_measured_rad, const ArmPlant& plant, PressureOfUnit pressure) {
    estimator_.Update(t_s, theta_measured_rad, Predict(theta_measured_rad, plant, pressure));
  }

  /// X38: the controller's models with F_fit,c / s_F_hat and eps_fit,c / s_eps_hat (c_SF kept).
  void Apply(BundleModel& plus, BundleModel& minus) const;

  const AdaptiveEstimator& estimator() const { return estimator_; }
  AdaptiveEstimator& estimator() { return estimator_; }

 private:
  AdaptiveEstimator estimator_;
  double c_SF_;
  BundleModel nominal_plus_, nominal_minus_;
};

template <typename PressureOfUnit>
TorquePrediction AdaptiveRecruitment::Predict(double theta_measured_rad, const ArmPlant& plant,
                                              PressureOfUnit pressure) const {
  using Jet = ceres::Jet<double, 2>;
  const Jet s_F(estimator_.s_F(), 0);
  const Jet s_eps_c_SF = Jet(estimator_.s_eps(), 1) * c_SF_;
  const BundleStrains strains = plant.Strains(theta_measured_rad);
  Jet force[2] = {Jet(0.0), Jet(0.0)};
  for (int side = 0; side < 2; ++side) {
    const BundleModel& model = side == 0 ? nominal_plus_ : nominal_minus_;
    const double strain = side == 0 ? strains.plus : strains.minus;
    for (int i = 0; i < model.spec.units; ++i) {
      const double p = pressure(side, i);
      const Actuator& unit = model.UnitModel(i);
      if (!(p > 0.0) && !unit.resistive()) continue;  // E26: a vented MU without X25 gives nothing
      const PressureTerms<double> terms = p > 0.0 ? unit.AtPressure(p) : model.at_zero[model.units.GroupOfUnit(i)];
      force[side] += ScaledUnitForce(unit, terms, strain, s_F, s_eps_c_SF);
    }
  }
  const Jet torque = plant.ActuatorTorque(force[0], force[1]);  // E2
  TorquePrediction out;
  out.torque_N_m = torque.a;
  out.gradient = torque.v;
  return out;
}

}  // namespace famvr
