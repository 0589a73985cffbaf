// The closed loop with a compressible working fluid and/or valve dynamics
// (docs/model.md section 13, X5-X10). The controller is unchanged (its commands
// P_cmd,i are held over each sample); what changes is the plant: with a valve
// model the MU pressures P_i are states integrated with the arm, the force of
// each MU uses its own P_i (E15, E26), and with air the energy drawn is the
// exergy of the supply air (X6, X7) instead of P_sys times the volume (E6).
//
// Integration: classical RK4 on the extended state, with the substeps of each
// sample chosen from the stiffness of the pressure dynamics (half the fastest
// valve time constant: tau_v for X8; for X9-X10 the closing band's linear time
// constant V dP_band / (R T C rho_0 p_u) at the smallest MU volume of the
// sample). See docs/decisions.md for why this and not an error-controlled stepper.

#include <algorithm>
#include <cmath>

#include "core/simulator.h"

namespace famvr {

double FluidRk4StepsPerSample(const FluidValveParameters& v, double p_sys_pa, double Ts_s,
                              double min_connected_volume_m3) {
  double h_max = Ts_s;
  if (v.valve == ValveModel::kFirstOrder) h_max = 0.5 * v.tau_s;
  // NaN volume: no MU is connected to the supply (a venting MU is not stiff).
  if (v.valve == ValveModel::kIso6358 && !std::isnan(min_connected_volume_m3)) {
    const double rate = kAirRT_J_per_kg * v.C_m3_per_s_Pa * kAirReferenceDensityKg_per_m3 *
                        (p_sys_pa + kAtmosphericPressurePa) /
                        (v.dP_band_Pa * min_connected_volume_m3);  // 1 / tau of X10 near P_cmd
    h_max = 0.5 / rate;
  }
  return Ts_s / h_max;
}

int FluidSubstepsForVolume(const FluidValveParameters& v, double p_sys_pa, double Ts_s, int substeps,
                           double min_connected_volume_m3) {
  const double needed = std::ceil(FluidRk4StepsPerSample(v, p_sys_pa, Ts_s, min_connected_volume_m3) - 1e-9);
  // Never fewer than asked (the reference runs of bench/valve_reference.cpp ask for more than the limit).
  return static_cast<int>(
      std::max(static_cast<double>(substeps), std::min(needed, static_cast<double>(kMaxFluidSubstepsPerSample))));
}

int FluidSubstepsFor(const FluidValveParameters& v, const ActuatorGeometry& geometry, double p_sys_pa, double Ts_s,
                     int substeps, double strain_plus, double strain_minus) {
  // NaN strain: that bundle has no MU connected to the supply.
  const MuVolume mu(geometry);
  const double volume = std::min(std::isnan(strain_plus) ? INFINITY : mu.Volume(strain_plus),
                                 std::isnan(strain_minus) ? INFINITY : mu.Volume(strain_minus));
  return FluidSubstepsForVolume(v, p_sys_pa, Ts_s, substeps, std::isinf(volume) ? NAN : volume);
}

int ClosedLoopSimulation::FluidSubsteps() const {
  // The filling valves set the stiffness: only MUs connected to the supply count, each
  // with its own volume (section 16).
  const std::array<double, kMaxUnits> volume = UnitVolumes(state_.theta_rad);
  const int units = controller_plus_.spec.units;
  double min_volume = INFINITY;
  for (int side = 0; side < 2; ++side) {
    const BundleCommand& command = side == 0 ? command_plus_ : command_minus_;
    for (int i = 0; i < units; ++i) {
      if (command.UnitPressure(i) > 0.0) min_volume = std::min(min_volume, volume[side * kMaxUnitsPerBundle + i]);
    }
  }
  return FluidSubstepsForVolume(config_.fluid_valve, p_sys_, config_.Ts_s, config_.substeps,
                                std::isinf(min_volume) ? NAN : min_volume);
}

std::array<double, ClosedLoopSimulation::kMaxUnits> ClosedLoopSimulation::UnitVolumes(double theta_rad) const {
  const BundleStrains strains = plant_.Strains(theta_rad);
  std::array<double, kMaxUnits> volume{};
  for (int i = 0; i < controller_plus_.spec.units; ++i) {
    volume[i] = unit_volume_[i].Volume(strains.plus);                                             // E7
    volume[kMaxUnitsPerBundle + i] = unit_volume_[kMaxUnitsPerBundle + i].Volume(strains.minus);  // E7
  }
  return volume;
}

double ClosedLoopSimulation::TotalAirMassKg(const std::array<double, kMaxUnits>& pressure_pa, double theta_rad) const {
  const std::array<double, kMaxUnits> volume = UnitVolumes(theta_rad);
  double mass = 0.0;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < controller_plus_.spec.units; ++i) {
      const int u = side * kMaxUnitsPerBundle + i;
      mass += AirMassKg(pressure_pa[u], volume[u]);
    }
  }
  return mass;
}

ClosedLoopSimulation::FluidState ClosedLoopSimulation::FluidDerivative(double t_s, const FluidState& y,
                                                                       double* peak_flow) const {
  const FluidValveParameters& v = config_.fluid_valve;
  const bool air = v.fluid == FluidModel::kAir;
  const BundleStrains strains = plant_.Strains(y.theta);
  const double strain_rate_plus = plant_.StrainRatePlus(y.omega);
  const double strain[2] = {strains.plus, strains.minus};
  const double strain_rate[2] = {strain_rate_plus, -strain_rate_plus};

  FluidState dy{};
  double force[2] = {0.0, 0.0};
  double error_sq = 0.0;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < controller_plus_.spec.units; ++i) {
      const int u = side * kMaxUnitsPerBundle + i;
      // Each MU's own volume (section 16; one value for identical MUs).
      const double volume = unit_volume_[u].Volume(strain[side]);                        // E7
      const double volume_rate = unit_volume_[u].Rate(strain[side], strain_rate[side]);  // E8
      const double p_cmd = command_pa_[u];
      // Ideal valves: the MU is at its command. Otherwise the state is its pressure
      // (incompressible) or its air mass (air: P = m R T / V - P_atm, X5).
      const double p = !v.PressureStates() ? p_cmd
                       : air               ? y.unit[u] * kAirRT_J_per_kg / volume - kAtmosphericPressurePa
                                           : y.unit[u];
      // E15, E26 at the MU's own pressure; an empty MU (eps <= eps_e, its volume on the floor,
      // dV/dt = 0) pulls nothing: no work without the fluid that pays for it (section 4).
      if (strain[side] > unit_volume_[u].empty_strain) force[side] += UnitTruth(u).Force(p, strain[side]);
      error_sq += (p_cmd - p) * (p_cmd - p);
      const bool connected = p_cmd > 0.0;  // to the supply (E6)
      double dp = 0.0;
      if (v.valve == ValveModel::kFirstOrder) dp = (p_cmd - p) / v.tau_s;  // X8
      double dstate = 0.0;
      if (v.valve == ValveModel::kIso6358) {  // X9; X10 is dm/dt = mdot in the mass state
        const double mdot = Iso6358MuInflowKg_per_s(v, p_sys_, p_cmd, p);
        dstate = mdot;
        const bool from_supply = p_cmd > p && p_cmd > 0.0;
        if (from_supply)
          dy.supply += mdot;
        else
          dy.vented -= mdot;
        if (peak_flow != nullptr) *peak_flow = std::max(*peak_flow, std::abs(mdot));
      } else if (air && v.PressureStates()) {
        // dm/dt of X5 with the pressure held (ideal) or lagging (X8); a connected MU
        // draws its inflow from the supply, everything else goes to the atmosphere.
        const double mdot = AirMassRateKg_per_s(p, dp, volume, volume_rate);
        const double inflow = connected ? std::max(mdot, 0.0) : 0.0;
        dy.supply += inflow;
        dy.vented += inflow - mdot;
        dstate = mdot;
        if (peak_flow != nullptr) *peak_flow = std::max(*peak_flow, std::abs(mdot));
      } else if (!air) {
        if (connected && volume_rate > 0.0) dy.supply += p_sys_ * volume_rate;  // E6: incompressible inflow at P_sys
        dstate = dp;
      }
      dy.unit[u] = dstate;
    }
  }
  const double torque = plant_.ActuatorTorque(force[0], force[1]);  // E2
  dy.theta = y.omega;
  dy.omega = plant_.AngularAcceleration(y.theta, y.omega, torque);                     // E1, E3
  dy.work_out = MechanicalPowerW(torque, plant_.rotational_damping_N_m_s(), y.omega);  // E9, E10
  dy.iae = std::abs(config_.trajectory.AngleRad(t_s) - y.theta);
  dy.error_sq = error_sq / (2.0 * controller_plus_.spec.units);
  return dy;
}

void ClosedLoopSimulation::StepFluid(double t_k) {
  const FluidValveParameters& v = config_.fluid_valve;
  const int units = controller_plus_.spec.units;
  // The commands held over this sample, MU by MU (+ bundle first).
  std::array<double, kMaxUnits> previous_command = command_pa_;
  for (int i = 0; i < units; ++i) {
    command_pa_[i] = command_plus_.UnitPressure(i);
    command_pa_[kMaxUnitsPerBundle + i] = command_minus_.UnitPressure(i);
  }
  if (v.PressureStates()) {
    // Over the bundles' MUs only: the unused slots of the fixed arrays hold no valve.
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < units; ++i) {
        const int u = side * kMaxUnitsPerBundle + i;
        error_max_ = std::max(error_max_, std::abs(command_pa_[u] - pressure_pa_[u]));
      }
    }
  } else if (v.fluid == FluidModel::kAir) {
    // Ideal valves and air: a pressure step at the sample moves the air at once (X5):
    // filling from the supply, venting to the atmosphere.
    const std::array<double, kMaxUnits> volume = UnitVolumes(state_.theta_rad);
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < units; ++i) {
        const int u = side * kMaxUnitsPerBundle + i;
        const double step = (command_pa_[u] - previous_command[u]) * volume[u] / kAirRT_J_per_kg;
        if (step > 0.0)
          supply_ += step;
        else
          vented_kg_ -= step;
      }
    }
    pressure_pa_ = command_pa_;
  }

  if (v.StiffIntegrator()) {
    StepValves(t_k);  // the stiff valve integrator (core/valve_integrator.cpp)
    return;
  }

  const int substeps = FluidSubsteps();
  max_substeps_ = std::max(max_substeps_, substeps);
  // Air with valve dynamics integrates the MU masses (a linear invariant RK4 keeps:
  // drawn - vented - sum of the masses is constant to rounding); P_i = m_i R T / V_i - P_atm.
  const bool mass_states = v.PressureStates() && v.fluid == FluidModel::kAir;
  FluidState y{state_.theta_rad, state_.omega_rad_per_s, work_out_, iae_, supply_, vented_kg_, error_sq_, pressure_pa_};
  if (mass_states) {
    const std::array<double, kMaxUnits> volume = UnitVolumes(state_.theta_rad);
    for (int u = 0; u < kMaxUnits; ++u) {
      if (u % kMaxUnitsPerBundle < units) y.unit[u] = AirMassKg(pressure_pa_[u], volume[u]);  // X5
    }
  }
  const int n = v.PressureStates() ? kMaxUnits : 0;
  const double h = config_.Ts_s / substeps;
  const auto axpy = [n](const FluidState& base, const FluidState& d, double a) {
    FluidState r{
        base.theta + a * d.theta,   base.omega + a * d.omega,   base.work_out + a * d.work_out, base.iae + a * d.iae,
        base.supply + a * d.supply, base.vented + a * d.vented, base.error_sq + a * d.error_sq, base.unit};
    for (int u = 0; u < n; ++u) r.unit[u] += a * d.unit[u];
    return r;
  };
  for (int s = 0; s < substeps; ++s) {
    const double t = t_k + s * h;
    const FluidState k1 = FluidDerivative(t, y, &peak_flow_);
    const FluidState k2 = FluidDerivative(t + 0.5 * h, axpy(y, k1, 0.5 * h), nullptr);
    const FluidState k3 = FluidDerivative(t + 0.5 * h, axpy(y, k2, 0.5 * h), nullptr);
    const FluidState k4 = FluidDerivative(t + h, axpy(y, k3, h), nullptr);
    FluidState sum = axpy(axpy(axpy(k1, k2, 2.0), k3, 2.0), k4, 1.0);
    y = axpy(y, sum, h / 6.0);
  }
  if (v.fluid == FluidModel::kAir && !v.PressureStates()) {
    // Air with ideal valves: each MU holds P_cmd over the sample, so the air it takes
    // in is exactly (P + P_atm) (V(t_k+1) - V(t_k)) / RT (X5): from the supply when a
    // connected MU grows, to the atmosphere otherwise.
    const std::array<double, kMaxUnits> v0 = UnitVolumes(state_.theta_rad), v1 = UnitVolumes(y.theta);
    for (int u = 0; u < kMaxUnits; ++u) {
      if (u % kMaxUnitsPerBundle >= units) continue;
      const double dm = AirMassKg(command_pa_[u], v1[u]) - AirMassKg(command_pa_[u], v0[u]);
      if (command_pa_[u] > 0.0 && dm > 0.0)
        y.supply += dm;
      else
        y.vented -= dm;
    }
  }
  // The same guard as the study's path, before anything is committed. A non-finite MU
  // pressure or mass (or vented mass) counts as a non-finite E_in.
  double fluid_states = y.vented;
  for (int u = 0; u < n; ++u) fluid_states += u % kMaxUnitsPerBundle < units ? y.unit[u] : 0.0;
  GuardDomain(t_k + config_.Ts_s, y.theta, y.omega, y.work_out, std::isfinite(fluid_states) ? y.supply : NAN, y.iae);
  state_ = {y.theta, y.omega};
  work_out_ = y.work_out;
  iae_ = y.iae;
  supply_ = y.supply;
  vented_kg_ = y.vented;
  error_sq_ = y.error_sq;
  if (mass_states) {
    const std::array<double, kMaxUnits> volume = UnitVolumes(state_.theta_rad);
    for (int u = 0; u < kMaxUnits; ++u) {
      if (u % kMaxUnitsPerBundle < units)
        pressure_pa_[u] = y.unit[u] * kAirRT_J_per_kg / volume[u] - kAtmosphericPressurePa;
    }
  } else if (v.PressureStates()) {
    pressure_pa_ = y.unit;
  }
}

}  // namespace famvr
