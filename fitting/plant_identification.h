#pragma once
// Identification of the plant from recorded lifts (docs/model.md section 18, X30, X31): the
// replay model (measured pressures, linearly interpolated, drive E1-E5 with the bundle forces
// of the actuator model, RK4 steps <= 1 ms), the multiple-shooting least-squares estimate with
// Ceres (X31) with the covariance of the unknowns, and the held-out single-shooting prediction
// (RMSE, NRMSE fit %).

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "core/arm_plant.h"
#include "core/bundle_units.h"
#include "core/units.h"
#include "fitting/recording_csv.h"

namespace famvr {

/// The unknowns q of section 18, in this fixed order (the vector PlantUnknowns holds).
/// The last four are the section-17 resistive parameters k_0, k_1, delta_c, k_c (X26), common to
/// every MU of the fixed-end bundles.
enum class Unknown {
  kMExt = 0,
  kMArm,
  kDamping,
  kCoulomb,
  kThetaOffset,
  kScaleF,
  kScaleEps,
  kResistiveK0,
  kResistiveK1,
  kResistiveDeltaC,
  kResistiveKc
};
inline constexpr int kUnknownCount = 11;
inline constexpr int kFirstResistiveUnknown = static_cast<int>(Unknown::kResistiveK0);
/// "arm.M_ext_kg", "arm.m_arm_kg", "arm.b_damping_N_s_per_m", "arm.tau_c_N_m",
/// "theta_offset_deg", "s_F", "s_eps", "resistive.k0_N", "resistive.k1_N_per_Pa",
/// "resistive.delta_c", "resistive.kc_N".
std::string_view UnknownName(Unknown u);
/// The unknown with that name; InputError listing the names otherwise.
Unknown ParseUnknown(std::string_view name);

/// Values of all eleven (the estimated ones and the held ones): kg, kg, N s/m, N m, deg, -, -,
/// N, N/Pa, -, N.
using PlantUnknowns = std::array<double, kUnknownCount>;

/// The plant to replay: the nominal arm (its other fields are held) and the true MUs of both
/// bundles (the actuator model; fluid and valves are not replayed: the pressures are measured).
struct ReplayPlant {
  ArmParameters arm;
  BundleUnits plus, minus;
  double fam_rest_length_m = 0.16;
  /// Per bundle (+, -): true for a fixed-end mounting (section 17: its MUs may resist).
  std::array<bool, 2> fixed_end = {true, true};
  /// True: the fixed-end bundles' MUs resist with q's resistive parameters (X25, X26) instead of
  /// their actuators' own blocks (set by IdentifyPlant when a resistive parameter is estimated).
  bool resistive_from_unknowns = false;
  /// The unknowns' nominal values (M_ext, m_arm, b, tau_c of `arm`; offset 0; scales 1; the
  /// resistive block of the first MU of the first fixed-end bundle, zeros without one).
  PlantUnknowns Nominal() const;
};

/// The largest RK4 step of the replay [s] (section 18).
inline constexpr double kMaxReplayStepS = 1e-3;

/// Force of one MU at gauge pressure P (>= 0) and strain, with the plant's fits scaled
/// (F_fit x s_F, eps_fit x s_eps): the actuator model's Force (E15, E26 and the extension rule;
/// any further term of Actuator::Force, e.g. section 17, with it) on PressureTerms built from
/// the scaled fits. With s_F = s_eps = 1 it is Actuator::Force(P, eps) bit for bit.
/// `resistive` (k_0, k_1, delta_c, k_c; nullptr: the actuator's own block) replaces the
/// actuator's resistive block where E15 does not apply (X25, X26).
template <typename T>
T ScaledUnitForce(const Actuator& actuator, double pressure_pa, const T& strain, const T& s_F, const T& s_eps,
                  const T* resistive = nullptr) {
  const ActuatorGeometry& g = actuator.geometry();
  PressureTerms<T> terms;
  terms.pressure_pa = T(pressure_pa);
  terms.free_strain = s_eps * actuator.FreeStrain(pressure_pa);
  if (pressure_pa > 0.0) {
    terms.force_scale_n = s_F * (actuator.BlockedForce(pressure_pa) * (1.0 / (g.a() - g.b())));
    terms.kappa_eps = g.ideal_free_strain() / terms.free_strain;
  }
  if (resistive != nullptr && !(pressure_pa > 0.0 && strain < terms.free_strain)) {
    // X25: -R(P, delta), delta = eps - eps_fit(P) (eps_fit = 0 vented); a stretched vented MU: 0.
    const bool pressurized = pressure_pa > 0.0;
    const T compression = pressurized ? T(strain - terms.free_strain) : strain;
    if (compression < 0.0) return T(0.0);
    return -ResistiveForceOf(resistive[0], resistive[1], resistive[2], resistive[3], T(pressurized ? pressure_pa : 0.0),
                             compression);
  }
  return actuator.Force(terms, strain);
}

/// The replay of samples [k0, k1] of `recording` from the state (theta0, omega0) at t_k0 with
/// the unknowns q (all seven, any scalar type): theta_out[k - k0] = theta(t_k) + offset [rad]
/// for k0 <= k <= k1 (the model's measured angle) and the state at t_k1 in end_state.
/// Pressures are Recording::Pressure (negative readings as 0), linear between samples; each
/// sample interval takes ceil(dt / 1 ms) RK4 steps.
template <typename T>
void ReplaySegment(const ReplayPlant& plant, const Recording& recording, size_t k0, size_t k1, const T* q,
                   const T& theta0, const T& omega0, T* theta_out, T* end_state);

/// Options of the estimate X31.
struct IdentificationOptions {
  std::vector<Unknown> unknowns;  ///< q (at least one, no repeats)
  double segment_s = 0.5;         ///< T_seg
  /// sigma_theta [deg] of the residuals' weights (<= 0: 0.02 deg); the covariance uses the
  /// estimate from the residuals either way (the weights' common scale does not change q).
  double sigma_theta_deg = 0.0;
  int max_iterations = 200;
  /// sigma_P [Pa] of the pressure readings' noise propagated to the covariance; < 0: the
  /// recording's estimate (the RMS of its negative readings), 0: none.
  double sigma_p_pa = -1.0;
  /// Monte Carlo draws of that propagation (0: none); the Monte Carlo error of a standard error
  /// is about 1 / sqrt(2 draws) of its pressure part (7 % at 100).
  int pressure_noise_draws = 100;
};
/// The fixed seed of the pressure-noise draws (results repeat bit for bit).
inline constexpr unsigned kPressureNoiseSeed = 20261218u;

struct IdentificationResult {
  std::vector<Unknown> unknowns;
  std::vector<double> value, std_error;  ///< per unknown, in the units of UnknownName
  /// The reported covariance of q (X31, docs/model.md section 18) = covariance_white +
  /// covariance_pressure; its standard errors, intervals and correlation. covariance_white:
  /// s^2 (J^T J)^-1 (the angle noise); covariance_pressure: the measured pressures' noise
  /// propagated to q (errors in the inputs of the replay).
  Eigen::MatrixXd covariance, correlation, covariance_white, covariance_pressure;
  double sigma_p_pa = 0.0;                ///< the pressure noise propagated [Pa]
  PlantUnknowns all;                      ///< the estimated values and the held nominal ones
  bool resistive_from_unknowns = false;   ///< a resistive parameter estimated: replay with all's
  double residual_rms_deg = 0.0;          ///< RMS of theta_model - theta over the samples
  double sigma_theta_estimate_deg = 0.0;  ///< sqrt(sum r^2 / (samples - free parameters))
  double continuity_gap_rms_deg = 0.0;    ///< RMS of the theta continuity gaps at the solution
  int segments = 0, iterations = 0, free_parameters = 0;
  bool converged = false;
  std::string termination;              ///< Ceres's message
  std::vector<double> model_theta_deg;  ///< multiple-shooting model at every sample
  std::vector<double> segment_theta0_rad, segment_omega0_rad_per_s;
  /// IdentifiabilityWarnings of this result (empty: every unknown is determined by the recording).
  std::vector<std::string> warnings;
};

/// Thresholds of the identifiability warnings (docs/model.md section 18).
inline constexpr double kRelativeErrorIdentifiable = 0.5;  ///< std_error / |value| above it
inline constexpr double kOffsetIdentifiableDeg = 1.0;      ///< std_error of theta_offset_deg above it
inline constexpr double kCorrelationIdentifiable = 0.99;   ///< |correlation| of two unknowns above it

/// One sentence per unknown (or pair) the recording does not determine, naming it and why: a
/// singular covariance, a relative standard error above kRelativeErrorIdentifiable (the offset:
/// above kOffsetIdentifiableDeg), an estimate at its bound, or |correlation| above
/// kCorrelationIdentifiable with another unknown.
std::vector<std::string> IdentifiabilityWarnings(const IdentificationResult& result);

/// The estimate X31 on `recording` from the nominal unknowns of `plant`. Throws InputError for a
/// recording with a different MU count than the plant, a segment with fewer than 3 samples or no
/// unknown.
IdentificationResult IdentifyPlant(const ReplayPlant& plant, const Recording& recording,
                                   const IdentificationOptions& options);

/// Held-out prediction: single shooting over the whole recording from its first sample with q;
/// the initial state fitted (least squares, q held) to the samples of the first
/// `initial_window_s` (0: theta_0 - offset and the slope of a line through the first 0.02 s).
struct ValidationResult {
  double rmse_deg = 0.0;
  double fit_percent = 0.0;  ///< 100 (1 - ||theta - theta_model|| / ||theta - mean theta||)
  std::vector<double> model_theta_deg;
};
ValidationResult PredictRecording(const ReplayPlant& plant, const Recording& recording, const PlantUnknowns& q,
                                  double initial_window_s = 0.5);

/// Slope [rad/s] of the least-squares line through samples [k0, k0 + count) of theta.
double InitialRateEstimate(const Recording& recording, size_t k0, size_t count);

template <typename T>
void ReplaySegment(const ReplayPlant& plant, const Recording& recording, size_t k0, size_t k1, const T* q,
                   const T& theta0, const T& omega0, T* theta_out, T* end_state) {
  const T& s_F = q[static_cast<int>(Unknown::kScaleF)];
  const T& s_eps = q[static_cast<int>(Unknown::kScaleEps)];
  const ArmCoefficients<T> c =
      MakeArmCoefficients(plant.arm, q[static_cast<int>(Unknown::kMArm)], q[static_cast<int>(Unknown::kMExt)],
                          q[static_cast<int>(Unknown::kDamping)], q[static_cast<int>(Unknown::kCoulomb)]);
  const T offset_rad = q[static_cast<int>(Unknown::kThetaOffset)] * kDegToRad;
  const double r = plant.arm.r_pulley_m;
  const double strain_per_rad = r / plant.fam_rest_length_m;  // E4: eps_plus = r theta / l0
  const int units = recording.units;
  const T* resistive = q + kFirstResistiveUnknown;
  const T* plus_resistive = plant.resistive_from_unknowns && plant.fixed_end[0] ? resistive : nullptr;
  const T* minus_resistive = plant.resistive_from_unknowns && plant.fixed_end[1] ? resistive : nullptr;
  std::array<double, 2 * kMaxUnitsPerBundle> p_begin{}, p_change{};
  // theta'' of E1 (X30) with the bundle forces at pressures p_begin + a p_change (E2, E4, E27-E28 per MU).
  const auto acceleration = [&](double a, const T& theta, const T& omega) {
    const T strain = strain_per_rad * theta;
    const T minus_strain = -strain;
    T force_plus = T(0.0), force_minus = T(0.0);
    for (int i = 0; i < units; ++i) {
      force_plus +=
          ScaledUnitForce(plant.plus.UnitActuator(i), p_begin[i] + a * p_change[i], strain, s_F, s_eps, plus_resistive);
      force_minus += ScaledUnitForce(plant.minus.UnitActuator(i), p_begin[units + i] + a * p_change[units + i],
                                     minus_strain, s_F, s_eps, minus_resistive);
    }
    return ArmAngularAcceleration(c, theta, omega, T((force_plus - force_minus) * r));
  };
  T theta = theta0, omega = omega0;
  theta_out[0] = theta + offset_rad;
  for (size_t k = k0; k < k1; ++k) {
    for (int j = 0; j < 2 * units; ++j) {
      p_begin[j] = recording.Pressure(k, j);
      p_change[j] = recording.Pressure(k + 1, j) - p_begin[j];
    }
    const double dt = recording.t_s[k + 1] - recording.t_s[k];
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / kMaxReplayStepS - 1e-9)));
    const double h = dt / steps;
    for (int s = 0; s < steps; ++s) {  // classical RK4
      const double a0 = static_cast<double>(s) / steps, am = (s + 0.5) / steps, a1 = (s + 1.0) / steps;
      const T k1_theta = omega;
      const T k1_omega = acceleration(a0, theta, omega);
      const T k2_theta = omega + 0.5 * h * k1_omega;
      const T k2_omega = acceleration(am, theta + 0.5 * h * k1_theta, k2_theta);
      const T k3_theta = omega + 0.5 * h * k2_omega;
      const T k3_omega = acceleration(am, theta + 0.5 * h * k2_theta, k3_theta);
      const T k4_theta = omega + h * k3_omega;
      const T k4_omega = acceleration(a1, theta + h * k3_theta, k4_theta);
      theta += (h / 6.0) * (k1_theta + 2.0 * k2_theta + 2.0 * k3_theta + k4_theta);
      omega += (h / 6.0) * (k1_omega + 2.0 * k2_omega + 2.0 * k3_omega + k4_omega);
    }
    theta_out[k + 1 - k0] = theta + offset_rad;
  }
  end_state[0] = theta;
  end_state[1] = omega;
}

}  // namespace famvr
