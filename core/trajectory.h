#pragma once
// Reference trajectory of the simulation studies (docs/model.md section 10): a hold,
// a cubic lift and a second hold.

#include <algorithm>

namespace famvr {

/// theta_des(t) = theta_start                                   for t < hold_before
///              = theta_start + (theta_end - theta_start)(3 s^2 - 2 s^3),
///                s = (t - hold_before) / duration             during the lift
///              = theta_end                                     afterwards
/// (docs/model.md section 10). Velocity is zero at both ends of the lift.
struct LiftTrajectory {
  double theta_start_rad = 0.0;
  double theta_end_rad = 0.0;
  double duration_s = 1.0;
  double hold_before_s = 0.5;
  double hold_after_s = 2.0;

  /// theta_des(t) [rad]
  double AngleRad(double t_s) const {
    const double s = std::clamp((t_s - hold_before_s) / duration_s, 0.0, 1.0);
    return theta_start_rad + (theta_end_rad - theta_start_rad) * (s * s * (3.0 - 2.0 * s));
  }
  /// dtheta_des/dt [rad/s]
  double RateRadPerS(double t_s) const {
    const double s = (t_s - hold_before_s) / duration_s;
    if (s <= 0.0 || s >= 1.0) return 0.0;
    return (theta_end_rad - theta_start_rad) * 6.0 * s * (1.0 - s) / duration_s;
  }
  /// hold_before + duration + hold_after [s]: the whole simulated time.
  double total_time_s() const { return hold_before_s + duration_s + hold_after_s; }
};

}  // namespace famvr
