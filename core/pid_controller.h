#pragma once
// The discrete controller of docs/model.md section 6: PID (E17), gravity
// compensation (E18, E19) and the split of the control signal between the two
// bundles (E21).

#include <cmath>

#include "core/arm_plant.h"

namespace famvr {

/// PID gains of E17 (the study's values by default).
struct PidGains {
  double KP_N_per_rad = 1090.0;
  double KI_N_per_rad_s = 648.0;
  double KD_N_s_per_rad = 47.0;
};

/// U_c,k = K_P e_k + K_I sum_{i<=k} e_i Ts + K_D (e_k - e_{k-1}) / Ts   (E17),
/// derivative term 0 at the first sample k = 0; integrator starts at 0.
class PidController {
 public:
  PidController(const PidGains& gains, double sample_time_s)
      : gains_(gains), Ts_(sample_time_s), inverse_Ts_(1.0 / sample_time_s) {}

  /// U_c [N] for the error e_k = theta_des(t_k) - theta(t_k) [rad] of the next sample.
  double Update(double error_rad) {
    integral_rad_s_ += error_rad * Ts_;
    double derivative = first_ ? 0.0 : (error_rad - previous_error_rad_) * inverse_Ts_;
    if (derivative_filter_gain_ > 0.0) {  // X41: first-order low-pass of the derivative term
      filtered_derivative_ += derivative_filter_gain_ * (derivative - filtered_derivative_);
      derivative = filtered_derivative_;
    }
    first_ = false;
    previous_error_rad_ = error_rad;
    return gains_.KP_N_per_rad * error_rad + gains_.KI_N_per_rad_s * integral_rad_s_ +
           gains_.KD_N_s_per_rad * derivative;
  }
  /// X41: the derivative (e_k - e_{k-1}) / Ts through D_k = D_{k-1} + a (raw_k - D_{k-1}),
  /// a = 1 - exp(-2 pi f_D Ts) (a noisy encoder's usual remedy); f_D = 0: E17 exactly.
  void SetDerivativeFilter(double cutoff_hz) {
    derivative_filter_gain_ = cutoff_hz > 0.0 ? 1.0 - std::exp(-2.0 * 3.14159265358979323846 * cutoff_hz * Ts_) : 0.0;
  }
  void Reset() {
    filtered_derivative_ = 0.0;
    integral_rad_s_ = 0.0;
    previous_error_rad_ = 0.0;
    first_ = true;
  }
  double integral_rad_s() const { return integral_rad_s_; }

 private:
  PidGains gains_;
  double Ts_;
  double inverse_Ts_;                    // 1 / Ts: the derivative term as a product
  double derivative_filter_gain_ = 0.0;  // a of X41 (0: off)
  double filtered_derivative_ = 0.0;
  double integral_rad_s_ = 0.0;
  double previous_error_rad_ = 0.0;
  bool first_ = true;
};

/// U_g = (m_arm g L / 2 + M_ext g L) cos(theta) / r_pulley   (E18) [N]
inline double GravityCompensationForce(const ArmParameters& arm, double theta_rad) {
  return arm.gravity_torque_amplitude_N_m() * std::cos(theta_rad) / arm.r_pulley_m;
}

/// Desired forces and strains of the two bundles for one sample.
struct BundleDemand {
  double force_plus_n = 0.0;   ///< F_des_plus = F_tot
  double force_minus_n = 0.0;  ///< F_des_minus = -F_tot
  BundleStrains strains;       ///< eps_plus = r theta / l0, eps_minus = -r theta / l0
};

/// F_des_plus = F_tot, F_des_minus = -F_tot with F_tot = U_c + U_g (E19, E21).
/// A bundle whose desired force is <= 0 vents every MU (CommandBundle).
inline BundleDemand SplitBundleForce(double total_force_n, const BundleStrains& strains) {
  return BundleDemand{total_force_n, -total_force_n, strains};
}

}  // namespace famvr
