#pragma once
// The volume of one MU as the fluid and valve models need it (docs/model.md section 13):
// V(eps) of E7 with a floor, and dV/dt from E8.

#include <algorithm>

#include "core/actuator.h"

namespace famvr {

/// The MU volume V(eps) of E7 with the constants of E12 evaluated once. A MU stretched to
/// eps <= eps_e (ActuatorGeometry::EmptyStrain, where E7 falls to 1 % of V(0) just before the
/// braid's geometric limit 1 - 1/cos(alpha0); a vented - bundle gets there on Figure 10's lift)
/// is empty: its volume stays at that floor and dV/dt = 0, so the air masses stay consistent;
/// the fluid path gives it no force and refuses a pulling (connected) MU there, so no path gets
/// work it does not pay for (docs/model.md section 4). Each MU of a listed bundle (section 16)
/// has its own.
struct MuVolume {
  MuVolume() = default;
  explicit MuVolume(const ActuatorGeometry& g)
      : scale_m3(g.area_m2() * g.l0_m),
        a(g.a()),
        b(g.b()),
        floor_m3(ActuatorGeometry::kEmptyVolumeFraction * scale_m3 * (b - a / 3.0)),
        empty_strain(g.EmptyStrain()) {}
  double Raw(double strain) const {
    const double s = 1.0 - strain;
    return scale_m3 * (s * b - s * s * s * (a / 3.0));  // E7
  }
  double Volume(double strain) const { return strain > empty_strain ? std::max(Raw(strain), floor_m3) : floor_m3; }
  /// dV/dt = dV/deps (E8) deps/dt, 0 when empty.
  double Rate(double strain, double strain_rate) const {
    if (!(strain > empty_strain)) return 0.0;
    return VolumeStrainDerivative(scale_m3, a, b, strain) * strain_rate;
  }
  double scale_m3 = 0.0, a = 0.0, b = 0.0, floor_m3 = 0.0, empty_strain = -1.0;
};

}  // namespace famvr
