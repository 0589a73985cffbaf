#pragma once
// Static feasibility of a lift: can the bundles hold the arm still against gravity
// (E18) at every angle of the trajectory with the true actuator at P_sys?
// Checked before a run so a lift that cannot be held is an input error, not a
// silently saturated simulation.

#include <optional>

#include "core/simulator.h"

namespace famvr {

/// Where the trajectory needs more static force than the bundle gives at P_sys.
struct StaticHoldShortfall {
  double theta_rad = 0.0;                 ///< first such angle along the trajectory
  BundleSide bundle = BundleSide::kPlus;  ///< the bundle that must pull there
  double required_force_n = 0.0;          ///< |U_g| (E18)
  double available_force_n = 0.0;  ///< sum_i F_true,i(P_sys, eps) of the pulling bundle (N F for N identical MUs)
};

/// Checks the angles theta_start .. theta_end (a fine grid and both ends):
/// holding theta still needs the gravity force U_g (E18) from the + bundle
/// (U_g > 0) or the - bundle (U_g < 0), fully recruited at P_sys on the true
/// actuator. Returns the first angle from theta_start where that falls short.
std::optional<StaticHoldShortfall> FindStaticHoldShortfall(const SimulationConfig& config);

}  // namespace famvr
