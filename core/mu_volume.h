#pragma once
// The volume of one MU as the fluid and valve models need it (docs/model.md section 13):
// V(eps) of E7 with a floor, and dV/dt from E8.

#include <algorithm>

#include "core/actuator.h"

namespace famvr {

/// The MU volume V(eps) of E7 with the constants of E12 evaluated once, held at a
/// floor of 1 % of V(0) where a stretched MU passes its braid's geometric limit
/// (eps -> 1 - 1/cos(alpha0), where E7 reaches 0; a vented - bundle gets there on
/// Figure 10's lift). Below the floor the volume is constant (dV/dt = 0), so the
/// air masses stay consistent. Each MU of a listed bundle (section 16) has its own.
struct MuVolume {
  MuVolume() = default;
  explicit MuVolume(const ActuatorGeometry& g)
      : scale_m3(g.area_m2() * g.l0_m), a(g.a()), b(g.b()), floor_m3(0.01 * scale_m3 * (b - a / 3.0)) {}
  double Raw(double strain) const {
    const double s = 1.0 - strain;
    return scale_m3 * (s * b - s * s * s * (a / 3.0));  // E7
  }
  double Volume(double strain) const { return std::max(Raw(strain), floor_m3); }
  /// dV/dt = dV/deps (E8) deps/dt, 0 on the floor.
  double Rate(double strain, double strain_rate) const {
    if (Raw(strain) <= floor_m3) return 0.0;
    return VolumeStrainDerivative(scale_m3, a, b, strain) * strain_rate;
  }
  double scale_m3 = 0.0, a = 0.0, b = 0.0, floor_m3 = 0.0;
};

}  // namespace famvr
