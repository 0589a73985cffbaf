#include "core/static_hold.h"

#include <cmath>

namespace famvr {

std::optional<StaticHoldShortfall> FindStaticHoldShortfall(const SimulationConfig& config) {
  const ArmPlant plant(config.arm, config.truth.geometry().l0_m);
  const LiftTrajectory& trajectory = config.trajectory;
  constexpr int kGrid = 2000;
  // Each bundle's true MUs with their terms at P_sys, once (not per angle); all at P_sys.
  const double p_sys = config.arm.P_sys_Pa;
  const BundleTruth plus(SimulationBundle(config, BundleSide::kPlus).truth, p_sys);
  const BundleTruth minus(SimulationBundle(config, BundleSide::kMinus).truth, p_sys);
  BundleCommand full;
  full.supply_pressure_pa = p_sys;
  full.controlled_pressure_pa = p_sys;
  BundleForceTerms plus_terms, minus_terms;
  full.controlled_units = plus.units.units();
  SetBundleForceTerms(plus, full, plus_terms);
  full.controlled_units = minus.units.units();
  SetBundleForceTerms(minus, full, minus_terms);
  for (int i = 0; i <= kGrid; ++i) {
    const double theta =
        trajectory.theta_start_rad + (trajectory.theta_end_rad - trajectory.theta_start_rad) * i / kGrid;
    const double required = GravityCompensationForce(config.arm, theta);  // E18
    const BundleStrains strains = plant.Strains(theta);
    const double strain = required >= 0.0 ? strains.plus : strains.minus;
    const double available = required >= 0.0 ? BundleForce(plus.units, plus_terms, strain)
                                             : BundleForce(minus.units, minus_terms, strain);  // E22
    if (std::abs(required) > available) {
      return StaticHoldShortfall{theta, required >= 0.0 ? BundleSide::kPlus : BundleSide::kMinus, std::abs(required),
                                 available};
    }
  }
  return std::nullopt;
}

}  // namespace famvr
