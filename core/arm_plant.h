#pragma once
// One-degree-of-freedom arm driven by two antagonistic bundles over a pulley
// (docs/model.md section 5, Table 3, E1-E4), with the optional Coulomb friction torque (X30).

#include <cmath>

namespace famvr {

/// Plant parameters (Table 3) and the bundle configuration shared by both sides.
struct ArmParameters {
  double r_pulley_m = 0.05;
  double m_pulley_kg = 0.01;
  double m_arm_kg = 0.5;
  double L_arm_m = 1.0;
  double M_ext_kg = 0.25;            ///< tip mass
  double b_damping_N_s_per_m = 5.0;  ///< braid/bearing damping at the FAM
  double tau_c_N_m = 0.0;            ///< Coulomb friction torque amplitude (X30; 0 in the study)
  double g_m_per_s2 = 9.81;
  double P_sys_Pa = 600e3;   ///< supply pressure
  int units_per_bundle = 3;  ///< N

  /// I = m_arm L^2 / 3 + M_ext L^2 + m_pulley r^2 / 2   [kg m^2]
  double inertia_kg_m2() const {
    return m_arm_kg * L_arm_m * L_arm_m / 3.0 + M_ext_kg * L_arm_m * L_arm_m +
           0.5 * m_pulley_kg * r_pulley_m * r_pulley_m;
  }
  /// c = b r_pulley^2 [N m s / rad] (b acts on the FAM length rate r theta')
  double rotational_damping_N_m_s() const { return b_damping_N_s_per_m * r_pulley_m * r_pulley_m; }
  /// m_arm g L / 2 + M_ext g L [N m]: gravity torque amplitude of E3 and E18.
  double gravity_torque_amplitude_N_m() const { return (0.5 * m_arm_kg + M_ext_kg) * g_m_per_s2 * L_arm_m; }
  /// tau_ext = -(m_arm g L/2 + M_ext g L) cos(theta)   (E3)
  double external_torque_N_m(double theta_rad) const { return -gravity_torque_amplitude_N_m() * std::cos(theta_rad); }
};

/// omega_s of X30: the rate over which the Coulomb torque changes sign [rad/s].
inline constexpr double kCoulombSmoothingRadPerS = 0.01;

/// tau_f = -tau_c tanh(omega / omega_s), omega_s = 0.01 rad/s   (X30)
template <typename T, typename W>
auto CoulombFrictionTorque(const T& tau_c_n_m, const W& omega_rad_per_s) {
  using std::tanh;
  return -tau_c_n_m * tanh(omega_rad_per_s * (1.0 / kCoulombSmoothingRadPerS));
}

/// The constants of E1-E3 as any scalar type (the identification of docs/model.md section 18
/// differentiates them with respect to m_arm, M_ext, b and tau_c): I, c = b r^2, the gravity
/// amplitude m_arm g L / 2 + M_ext g L and tau_c, from the parameters given and the rest of `arm`.
template <typename T>
struct ArmCoefficients {
  T inverse_inertia;  ///< 1 / I, I = m_arm L^2 / 3 + M_ext L^2 + m_pulley r^2 / 2
  T damping;          ///< c = b r_pulley^2
  T gravity;          ///< m_arm g L / 2 + M_ext g L
  T coulomb;          ///< tau_c (X30)
};
template <typename T>
ArmCoefficients<T> MakeArmCoefficients(const ArmParameters& arm, const T& m_arm_kg, const T& M_ext_kg,
                                       const T& b_damping_N_s_per_m, const T& tau_c_N_m) {
  // The arithmetic of ArmParameters' inertia, damping and gravity amplitude (the same doubles).
  const double L = arm.L_arm_m, r = arm.r_pulley_m;
  const T inertia = m_arm_kg * L * L / 3.0 + M_ext_kg * L * L + 0.5 * arm.m_pulley_kg * r * r;
  return {1.0 / inertia, b_damping_N_s_per_m * r * r, (0.5 * m_arm_kg + M_ext_kg) * arm.g_m_per_s2 * L, tau_c_N_m};
}
/// theta'' = (tau_actuators + tau_ext - c theta' + tau_f) / I   (E1, E3, X30), any scalar type.
template <typename T, typename S>
T ArmAngularAcceleration(const ArmCoefficients<T>& c, const S& theta_rad, const S& omega_rad_per_s,
                         const S& actuator_torque_n_m) {
  using std::cos;
  return (actuator_torque_n_m + -c.gravity * cos(theta_rad) - c.damping * omega_rad_per_s +
          CoulombFrictionTorque(c.coulomb, omega_rad_per_s)) *
         c.inverse_inertia;
}

/// Angle and angular velocity of the arm; theta = 0 is horizontal.
struct ArmState {
  double theta_rad = 0.0;
  double omega_rad_per_s = 0.0;
};

/// Strains of the two bundles at arm angle theta (E4 with eps = (l0 - l) / l0):
/// eps_plus = r_pulley theta / l0, eps_minus = -r_pulley theta / l0.
struct BundleStrains {
  double plus = 0.0;
  double minus = 0.0;
};

/// The arm dynamics E1-E4 with the constants I, c, r and the gravity amplitude
/// computed once, so the integrator's right-hand side is a few multiplications.
class ArmPlant {
 public:
  /// `fam_rest_length_m` is l0 of the FAMs (both bundles).
  ArmPlant(const ArmParameters& arm, double fam_rest_length_m)
      : r_(arm.r_pulley_m),
        l0_(fam_rest_length_m),
        inertia_(arm.inertia_kg_m2()),
        damping_(arm.rotational_damping_N_m_s()),
        gravity_(arm.gravity_torque_amplitude_N_m()),
        coulomb_(arm.tau_c_N_m),
        strain_per_rad_(r_ / l0_),
        inverse_inertia_(1.0 / inertia_),
        gravity_per_radius_(gravity_ / r_) {}

  double pulley_radius_m() const { return r_; }
  double fam_rest_length_m() const { return l0_; }
  double inertia_kg_m2() const { return inertia_; }
  double rotational_damping_N_m_s() const { return damping_; }
  double gravity_torque_amplitude_N_m() const { return gravity_; }
  double coulomb_torque_N_m() const { return coulomb_; }  ///< tau_c (X30)

  /// l_plus = l0 - r theta, l_minus = l0 + r theta   (E4), as strains.
  BundleStrains Strains(double theta_rad) const {
    const double eps = strain_per_rad_ * theta_rad;
    return {eps, -eps};
  }
  /// d eps_plus / dt = r theta' / l0 (and d eps_minus / dt = -r theta' / l0).
  double StrainRatePlus(double omega_rad_per_s) const { return strain_per_rad_ * omega_rad_per_s; }

  /// tau_actuators = (F_plus - F_minus) r_pulley   (E2)
  template <typename T>
  T ActuatorTorque(const T& force_plus_n, const T& force_minus_n) const {
    return (force_plus_n - force_minus_n) * r_;
  }
  /// tau_ext = -(m_arm g L / 2 + M_ext g L) cos(theta)   (E3)
  template <typename T>
  T ExternalTorque(const T& theta_rad) const {
    using std::cos;
    return -gravity_ * cos(theta_rad);
  }
  /// theta'' = (tau_actuators + tau_ext - c theta' + tau_f) / I   (E1, X30; tau_f = 0 when tau_c = 0,
  /// so the study's arithmetic is unchanged bit for bit)
  template <typename T>
  T AngularAcceleration(const T& theta_rad, const T& omega_rad_per_s, const T& actuator_torque_n_m) const {
    T net = actuator_torque_n_m + ExternalTorque(theta_rad) - damping_ * omega_rad_per_s;
    if (coulomb_ != 0.0) net += CoulombFrictionTorque(coulomb_, omega_rad_per_s);  // X30
    return net * inverse_inertia_;
  }
  /// E1 (and X30) with cos(theta) given (evaluated once and shared, see the simulator).
  double AngularAccelerationFromCos(double cos_theta, double omega_rad_per_s, double actuator_torque_n_m) const {
    double net = actuator_torque_n_m + -gravity_ * cos_theta - damping_ * omega_rad_per_s;
    if (coulomb_ != 0.0) net += CoulombFrictionTorque(coulomb_, omega_rad_per_s);  // X30
    return net * inverse_inertia_;
  }
  /// U_g = (m_arm g L / 2 + M_ext g L) cos(theta) / r_pulley   (E18) [N], cos(theta) given.
  double GravityCompensationForceFromCos(double cos_theta) const { return gravity_per_radius_ * cos_theta; }
  /// Kinetic plus gravitational potential energy, I theta'^2 / 2 + A sin(theta)
  /// with A the amplitude of E3 (tau_ext = -dU/dtheta) [J].
  double MechanicalEnergyJ(const ArmState& state) const {
    return 0.5 * inertia_ * state.omega_rad_per_s * state.omega_rad_per_s + gravity_ * std::sin(state.theta_rad);
  }

 private:
  double r_;
  double l0_;
  double inertia_;
  double damping_;
  double gravity_;
  double coulomb_;  // tau_c (X30)
  // Divisions of the integrator's right-hand side as products: a division is a long
  // latency on the step's one dependency chain (issue 12).
  double strain_per_rad_;      // r / l0
  double inverse_inertia_;     // 1 / I
  double gravity_per_radius_;  // (m_arm g L / 2 + M_ext g L) / r_pulley, of U_g (E18)
};

}  // namespace famvr
