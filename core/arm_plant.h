#pragma once
// One-degree-of-freedom arm driven by two antagonistic bundles over a pulley
// (MODEL.md section 5, Table 3, E1-E4).

#include <cmath>

namespace famvr {

/// Plant parameters (Table 3) and the bundle configuration shared by both sides.
struct ArmParameters {
  double r_pulley_m = 0.05;
  double m_pulley_kg = 0.01;
  double m_arm_kg = 0.5;
  double L_arm_m = 1.0;
  double M_ext_kg = 0.25;               ///< tip mass
  double b_damping_N_s_per_m = 5.0;     ///< braid/bearing damping at the FAM
  double g_m_per_s2 = 9.81;
  double P_sys_Pa = 600e3;              ///< supply pressure
  int units_per_bundle = 3;             ///< N

  /// I = m_arm L^2 / 3 + M_ext L^2 + m_pulley r^2 / 2   [kg m^2]
  double inertia_kg_m2() const {
    return m_arm_kg * L_arm_m * L_arm_m / 3.0 + M_ext_kg * L_arm_m * L_arm_m + 0.5 * m_pulley_kg * r_pulley_m * r_pulley_m;
  }
  /// c = b r_pulley^2 [N m s / rad] (b acts on the FAM length rate r theta')
  double rotational_damping_N_m_s() const { return b_damping_N_s_per_m * r_pulley_m * r_pulley_m; }
  /// m_arm g L / 2 + M_ext g L [N m]: gravity torque amplitude of E3 and E18.
  double gravity_torque_amplitude_N_m() const { return (0.5 * m_arm_kg + M_ext_kg) * g_m_per_s2 * L_arm_m; }
  /// tau_ext = -(m_arm g L/2 + M_ext g L) cos(theta)   (E3)
  double external_torque_N_m(double theta_rad) const { return -gravity_torque_amplitude_N_m() * std::cos(theta_rad); }
};

/// PID gains of E17 (the study's values by default).
struct PidGains {
  double KP_N_per_rad = 1090.0;
  double KI_N_per_rad_s = 648.0;
  double KD_N_s_per_rad = 47.0;
};

}  // namespace famvr
