#include "core/static_hold.h"

#include <cmath>

namespace famvr {

std::optional<StaticHoldShortfall> FindStaticHoldShortfall(const SimulationConfig& config) {
  const ArmPlant plant(config.arm, config.truth.geometry().l0_m);
  const LiftTrajectory& trajectory = config.trajectory;
  constexpr int kGrid = 2000;
  const int units = config.arm.units_per_bundle;
  const PressureTerms<double> at_supply = config.truth.AtPressure(config.arm.P_sys_Pa);  // once, not per angle
  for (int i = 0; i <= kGrid; ++i) {
    const double theta =
        trajectory.theta_start_rad + (trajectory.theta_end_rad - trajectory.theta_start_rad) * i / kGrid;
    const double required = GravityCompensationForce(config.arm, theta);  // E18
    const BundleStrains strains = plant.Strains(theta);
    const double strain = required >= 0.0 ? strains.plus : strains.minus;
    const double available = units * config.truth.Force(at_supply, strain);  // E22
    if (std::abs(required) > available) {
      return StaticHoldShortfall{theta, required >= 0.0 ? BundleSide::kPlus : BundleSide::kMinus, std::abs(required),
                                 available};
    }
  }
  return std::nullopt;
}

}  // namespace famvr
