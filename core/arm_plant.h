#pragma once
// One-degree-of-freedom arm driven by two antagonistic bundles over a pulley
// (docs/model.md section 5, Table 3, E1-E4).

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
        strain_per_rad_(r_ / l0_),
        inverse_inertia_(1.0 / inertia_),
        gravity_per_radius_(gravity_ / r_) {}

  double pulley_radius_m() const { return r_; }
  double fam_rest_length_m() const { return l0_; }
  double inertia_kg_m2() const { return inertia_; }
  double rotational_damping_N_m_s() const { return damping_; }
  double gravity_torque_amplitude_N_m() const { return gravity_; }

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
  /// theta'' = (tau_actuators + tau_ext - c theta') / I   (E1)
  template <typename T>
  T AngularAcceleration(const T& theta_rad, const T& omega_rad_per_s, const T& actuator_torque_n_m) const {
    return (actuator_torque_n_m + ExternalTorque(theta_rad) - damping_ * omega_rad_per_s) * inverse_inertia_;
  }
  /// E1 with cos(theta) given (evaluated once and shared, see the simulator).
  double AngularAccelerationFromCos(double cos_theta, double omega_rad_per_s, double actuator_torque_n_m) const {
    return (actuator_torque_n_m + -gravity_ * cos_theta - damping_ * omega_rad_per_s) * inverse_inertia_;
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
  // Divisions of the integrator's right-hand side as products: a division is a long
  // latency on the step's one dependency chain (issue 12).
  double strain_per_rad_;      // r / l0
  double inverse_inertia_;     // 1 / I
  double gravity_per_radius_;  // (m_arm g L / 2 + M_ext g L) / r_pulley, of U_g (E18)
};

}  // namespace famvr
