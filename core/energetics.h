#pragma once
// Fluid energy drawn from the supply and mechanical work on the arm
// (docs/model.md sections 4 and 5, E5-E10).

#include <limits>

#include "core/actuator.h"
#include "core/bundle_units.h"
#include "core/recruitment.h"

namespace famvr {

/// dV/deps (E8) with the constants of E12 computed once for the run
/// (ActuatorGeometry::VolumeStrainDerivative evaluates tan and sin per call).
class FamVolumeRate {
 public:
  FamVolumeRate() = default;
  explicit FamVolumeRate(const ActuatorGeometry& geometry)
      : scale_m3_(geometry.area_m2() * geometry.l0_m), a_(geometry.a()), b_(geometry.b()) {}
  template <typename T>
  T VolumeStrainDerivative(const T& strain) const {
    return famvr::VolumeStrainDerivative(scale_m3_, a_, b_, strain);
  }

 private:
  double scale_m3_ = 0.0;
  double a_ = 0.0;
  double b_ = 0.0;
};

/// Supply power of one bundle (the integrand of E6):
///   P_sys * n_connected * max(dV/dt, 0),  dV/dt = dV/deps (E8) * deps/dt,
/// counting only inflow into the MUs connected to the supply (commanded
/// pressure > 0); vented MUs exchange fluid with the reservoir at no cost.
/// An SEMU counts as N connected units (N times the volume of one MU).
template <typename T>
T SupplyPowerW(const FamVolumeRate& volume, double p_sys_pa, double connected_units, const T& strain,
               const T& strain_rate_per_s) {
  const T volume_rate = volume.VolumeStrainDerivative(strain) * strain_rate_per_s;  // E7, E8
  return volume_rate > 0.0 ? T(p_sys_pa * connected_units * volume_rate) : T(0.0);
}

/// dV/deps (E8) of each MU group of a bundle, with its own r0 and alpha0 (docs/model.md
/// section 16), built once per run.
struct BundleVolumes {
  BundleVolumes() = default;
  explicit BundleVolumes(const BundleUnits& units) : group_count(units.group_count()) {
    for (int g = 0; g < group_count; ++g) group[g] = FamVolumeRate(units.group(g).actuator.geometry());
  }
  std::array<FamVolumeRate, kMaxUnitsPerBundle> group{};
  int group_count = 0;
};

/// Supply power of a bundle of MU groups (E6 with each MU's own volume, section 16): the sum
/// over the groups of SupplyPowerW with the group's connected MUs of `terms`. For one group
/// it is SupplyPowerW(volume, P_sys, n_connected, ...). A group with no MU connected draws
/// nothing (SupplyPowerW is +0 then) and is skipped.
inline double BundleSupplyPowerW(const BundleVolumes& volumes, double p_sys_pa, const BundleForceTerms& terms,
                                 double strain, double strain_rate_per_s) {
  if (volumes.group_count == 1) {  // N identical MUs: E6 as one product
    const double connected = terms.groups[0].connected_units;
    return connected > 0.0 ? SupplyPowerW(volumes.group[0], p_sys_pa, connected, strain, strain_rate_per_s) : 0.0;
  }
  double power = 0.0;
  for (int g = 0; g < volumes.group_count; ++g) {
    const double connected = terms.groups[g].connected_units;
    if (connected > 0.0) power += SupplyPowerW(volumes.group[g], p_sys_pa, connected, strain, strain_rate_per_s);
  }
  return power;
}

/// Mechanical power delivered to the arm without the damping loss (E9, E10):
///   (tau_actuators - c theta') theta'
template <typename T>
T MechanicalPowerW(const T& actuator_torque_n_m, double rotational_damping_n_m_s, const T& omega_rad_per_s) {
  return (actuator_torque_n_m - rotational_damping_n_m_s * omega_rad_per_s) * omega_rad_per_s;
}

/// eta = W_out / E_in   (E5); NaN when no energy was drawn (E_in <= 0).
inline double Efficiency(double work_out_j, double energy_in_j) {
  return energy_in_j > 0.0 ? work_out_j / energy_in_j : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace famvr
