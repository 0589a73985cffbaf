#include "core/simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/units.h"

namespace famvr {

namespace {

long SampleCount(const LiftTrajectory& trajectory, double Ts_s) {
  // Samples k = 0 .. K-1 cover [0, K Ts]; K Ts >= total time (1e-9 slack for round-off).
  return static_cast<long>(std::ceil(trajectory.total_time_s() / Ts_s - 1e-9));
}
constexpr double kMaxAngleRad = 0.5 * std::numbers::pi;

/// The physical domain of a simulated state (E1-E4): finite, |theta| < 90 deg and
/// both bundle strains +-r theta / l0 inside the actuator's strain range.
bool InDomain(double theta, double omega, double work_out, double energy_in, double iae, double strain_plus) {
  const double strain = std::abs(strain_plus);
  return std::isfinite(theta) && std::isfinite(omega) && std::isfinite(work_out) && std::isfinite(energy_in) &&
         std::isfinite(iae) && std::abs(theta) < kMaxAngleRad && strain < ActuatorGeometry::kMaxStrain &&
         -strain > ActuatorGeometry::kMinStrain;
}

/// Builds the message only on failure (never in a normal step).
[[noreturn]] void ThrowOutOfDomain(double t_s, double theta, double omega, double work_out, double energy_in,
                                   double iae, double strain_plus) {
  std::ostringstream m;
  m << "the simulated state left the physical domain at t = " << t_s << " s: ";
  const double strain = strain_plus;
  if (!std::isfinite(theta) || !std::isfinite(omega)) {
    m << "theta = " << theta * kRadToDeg << " deg, omega = " << omega << " rad/s (not finite)";
  } else if (!(std::abs(theta) < kMaxAngleRad)) {
    m << "|theta| = " << std::abs(theta) * kRadToDeg << " deg >= 90 deg";
  } else if (!(std::abs(strain) < ActuatorGeometry::kMaxStrain && -std::abs(strain) > ActuatorGeometry::kMinStrain)) {
    m << "bundle strains +-" << std::abs(strain) << " outside the actuator's strain range ("
      << ActuatorGeometry::kMinStrain << ", " << ActuatorGeometry::kMaxStrain << ") at theta = " << theta * kRadToDeg
      << " deg";
  } else {
    m << "W_out = " << work_out << " J, E_in = " << energy_in << " J, IAE = " << iae << " rad s (not finite)";
  }
  m << " (gains, masses or model scales too large for a stable run?)";
  throw SimulationDomainError(m.str(), t_s);
}
}  // namespace

OrderedBundle SimulationBundle(const SimulationConfig& config, BundleSide side) {
  const BundleList& list = side == BundleSide::kPlus ? config.bundle_plus : config.bundle_minus;
  // Section 17: a tendon mounting has R = 0 for the plant and the controller (the study's model).
  const bool tendon = list.mounting == BundleMounting::kTendon;
  if (list.listed()) {
    return OrderBundle(tendon ? WithoutResistance(list.units) : list.units, config.controller_model, list.order,
                       config.arm.P_sys_Pa);
  }
  // N identical MUs of `truth`; the controller's model from the nominal actuator when given.
  const int units = config.arm.units_per_bundle;
  const Actuator& nominal = config.controller_nominal ? *config.controller_nominal : config.truth;
  if (tendon) {
    return OrderedBundle{BundleUnits(config.truth.WithoutResistance(), units),
                         ControllerModels(BundleUnits(nominal.WithoutResistance(), units), config.controller_model)};
  }
  return OrderedBundle{BundleUnits(config.truth, units),
                       ControllerModels(BundleUnits(nominal, units), config.controller_model)};
}

bool SimulationHasResistance(const SimulationConfig& config) {
  for (BundleSide side : {BundleSide::kPlus, BundleSide::kMinus}) {
    const OrderedBundle b = SimulationBundle(config, side);
    for (int i = 0; i < b.truth.units(); ++i) {
      if (b.truth.UnitActuator(i).resistive()) return true;
    }
  }
  return false;
}

double ClosedLoopSimulation::SampleBulgeM(double strain_plus, double strain_minus) const {
  double bulge = 0.0;
  for (int side = 0; side < 2; ++side) {
    const BundleUnits& units = side == 0 ? truth_plus_.units : truth_minus_.units;
    const BundleCommand& command = side == 0 ? command_plus_ : command_minus_;
    const double strain = side == 0 ? strain_plus : strain_minus;
    const bool states = config_.fluid_valve.PressureStates();
    for (int i = 0; i < units.units(); ++i) {
      const Actuator& actuator = units.UnitActuator(i);
      if (!actuator.resistive()) continue;
      const double p = states ? pressure_pa_[side * kMaxUnitsPerBundle + i] : command.UnitPressure(i);
      bulge = std::max(bulge, BulgeM(actuator.geometry().l0_m, actuator.Compression(p, strain)));  // X29
    }
  }
  return bulge;
}

ClosedLoopSimulation::ClosedLoopSimulation(const SimulationConfig& config)
    : ClosedLoopSimulation(config, SimulationBundle(config, BundleSide::kPlus),
                           SimulationBundle(config, BundleSide::kMinus)) {}

ClosedLoopSimulation::ClosedLoopSimulation(const SimulationConfig& config, const OrderedBundle& plus,
                                           const OrderedBundle& minus)
    : config_(config),
      controller_plus_(plus.model, BundleSpec{config.scheme, plus.model.units(), config.arm.P_sys_Pa}),
      controller_minus_(minus.model, BundleSpec{config.scheme, minus.model.units(), config.arm.P_sys_Pa}),
      truth_plus_(plus.truth, config.arm.P_sys_Pa),
      truth_minus_(minus.truth, config.arm.P_sys_Pa),
      plant_(config.arm, config.truth.geometry().l0_m),
      volumes_plus_(plus.truth),
      volumes_minus_(minus.truth),
      pid_(config.gains, config.Ts_s),
      p_sys_(config.arm.P_sys_Pa),
      total_steps_(SampleCount(config.trajectory, config.Ts_s)),
      switching_rule_plus_(config.switching),
      switching_rule_minus_(config.switching) {
  if (plus.truth.units() != minus.truth.units()) {
    throw std::invalid_argument("the + and - bundles must have the same number of MUs (" +
                                std::to_string(plus.truth.units()) + " and " + std::to_string(minus.truth.units()) +
                                ")");
  }
  state_.theta_rad = config.trajectory.AngleRad(0.0);  // theta_start, at rest (docs/model.md section 10)
  state_.omega_rad_per_s = 0.0;
  initial_state_ = state_;
  // Recruitment changes are rare except in chatter; reserve so a normal run
  // never allocates while stepping.
  switching_.transitions.reserve(256);
  for (int i = 0; i < plus.truth.units(); ++i) {
    for (int side = 0; side < 2; ++side) {
      const BundleUnits& units = side == 0 ? plus.truth : minus.truth;
      const int u = side * kMaxUnitsPerBundle + i;
      unit_group_[u] = units.GroupOfUnit(i);
      unit_volume_[u] = MuVolume(units.group(unit_group_[u]).actuator.geometry());
    }
  }
  if (!config.fluid_valve.StudyModel()) initial_air_kg_ = TotalAirMassKg(pressure_pa_, state_.theta_rad);
  if (config.sensor.derivative_filter_hz > 0.0) pid_.SetDerivativeFilter(config.sensor.derivative_filter_hz);  // X41
  if (config.adaptation.enabled) {  // docs/model.md section 19
    adaptive_.emplace(config.adaptation.parameters, plant_, config.Ts_s, config.controller_model.c_SF, controller_plus_,
                      controller_minus_);
    estimate_history_.reserve(static_cast<size_t>(total_steps_) + 1);
  }
  for (int i = 0; i < plus.truth.units(); ++i) {
    plant_resistive_ =
        plant_resistive_ || plus.truth.UnitActuator(i).resistive() || minus.truth.UnitActuator(i).resistive();
  }
}

// Inlined into the RK4 stages of Step (GCC otherwise keeps one out-of-line copy for its five
// call sites): a call per stage and a returned OdeState in memory on the step's dependency
// chain (issue 12: fig11 ~18 % faster with it inlined, the same bits).
[[gnu::always_inline]] inline ClosedLoopSimulation::OdeState ClosedLoopSimulation::Derivative(double theta_des_rad,
                                                                                              const OdeState& y,
                                                                                              double cos_theta) const {
  const BundleStrains strains = plant_.Strains(y.theta);
  const double force_plus = BundleForce(truth_plus_.units, terms_plus_, strains.plus);      // E27, E28
  const double force_minus = BundleForce(truth_minus_.units, terms_minus_, strains.minus);  // E27, E28
  const double torque = plant_.ActuatorTorque(force_plus, force_minus);                     // E2
  const double strain_rate_plus = plant_.StrainRatePlus(y.omega);
  OdeState dy;
  dy.theta = y.omega;
  dy.omega = plant_.AngularAccelerationFromCos(cos_theta, y.omega, torque);            // E1, E3
  dy.work_out = MechanicalPowerW(torque, plant_.rotational_damping_N_m_s(), y.omega);  // E9, E10
  // E6 with each MU group's own volume; a vented group draws nothing.
  dy.energy_in = BundleSupplyPowerW(volumes_plus_, p_sys_, terms_plus_, strains.plus, strain_rate_plus) +
                 BundleSupplyPowerW(volumes_minus_, p_sys_, terms_minus_, strains.minus, -strain_rate_plus);
  dy.iae = std::abs(theta_des_rad - y.theta);
  return dy;
}

void ClosedLoopSimulation::Step(TraceSink* trace) {
  const double Ts = config_.Ts_s;
  const double t_k = static_cast<double>(k_) * Ts;
  const double theta_des = config_.trajectory.AngleRad(t_k);
  // The controller sees the measured angle (X40; the true one without a sensor model).
  const double theta_measured =
      config_.sensor.active() ? config_.sensor.Measure(state_.theta_rad, k_) : state_.theta_rad;
  const double error = theta_des - theta_measured;
  max_abs_error_ = std::max(max_abs_error_, std::abs(theta_des - state_.theta_rad));
  if (adaptive_) AdaptiveSample(t_k, theta_measured);  // X33-X38: estimate, then rescale the models

  // Controller (E17-E19, E21) and recruitment with the controller's model (E20, E22-E25).
  // cos(theta_k) serves U_g (E18) and the first RK4 stage's tau_ext (E3).
  const double cos_theta_k = std::cos(state_.theta_rad);
  const double cos_measured = config_.sensor.active() ? std::cos(theta_measured) : cos_theta_k;
  const double total_force = pid_.Update(error) + plant_.GravityCompensationForceFromCos(cos_measured);
  const BundleDemand demand = SplitBundleForce(total_force, plant_.Strains(theta_measured));
  if (config_.switching.active()) {
    // The switching rule (X1-X4), warm-started like CommandBundle below (which it is with its defaults).
    command_plus_ =
        switching_rule_plus_.Command(controller_plus_, demand.force_plus_n, demand.strains.plus, t_k, warm_plus_);
    command_minus_ =
        switching_rule_minus_.Command(controller_minus_, demand.force_minus_n, demand.strains.minus, t_k, warm_minus_);
  } else {
    // Pressure solves warm-started from each bundle's previous samples.
    command_plus_ = CommandBundle(controller_plus_, demand.force_plus_n, demand.strains.plus, warm_plus_);
    command_minus_ = CommandBundle(controller_minus_, demand.force_minus_n, demand.strains.minus, warm_minus_);
  }
  solves_ += (demand.force_plus_n > 0.0) + (demand.force_minus_n > 0.0);
  unreachable_ += !command_plus_.reachable || !command_minus_.reachable;

  // Sample-and-hold: the pressure-only factors of the true actuator's force are
  // computed once per sample, outside the RK4 stages.
  SetBundleForceTerms(truth_plus_, command_plus_, terms_plus_);
  SetBundleForceTerms(truth_minus_, command_minus_, terms_minus_);
  switching_.Observe(t_k, command_plus_.active_units, command_minus_.active_units);
  if (plant_resistive_) {  // X29 at the sample
    const BundleStrains strains = config_.sensor.active() ? plant_.Strains(state_.theta_rad) : demand.strains;
    max_bulge_m_ = std::max(max_bulge_m_, SampleBulgeM(strains.plus, strains.minus));
  }

  if (trace != nullptr) {
    TraceSample sample;
    sample.k = k_;
    sample.t_s = t_k;
    sample.theta_des_rad = theta_des;
    sample.theta_rad = state_.theta_rad;
    sample.omega_rad_per_s = state_.omega_rad_per_s;
    sample.F_tot_n = total_force;
    sample.units = controller_plus_.spec.units;
    sample.n_plus = command_plus_.active_units;
    sample.n_minus = command_minus_.active_units;
    if (adaptive_) {
      sample.s_F_hat = adaptive_->estimator().s_F();
      sample.s_eps_hat = adaptive_->estimator().s_eps();
    }
    for (int i = 0; i < sample.units; ++i) {
      sample.P_plus_pa[i] = command_plus_.UnitPressure(i);
      sample.P_minus_pa[i] = command_minus_.UnitPressure(i);
      const bool states = config_.fluid_valve.PressureStates();
      sample.P_plus_actual_pa[i] = states ? pressure_pa_[i] : sample.P_plus_pa[i];
      sample.P_minus_actual_pa[i] = states ? pressure_pa_[kMaxUnitsPerBundle + i] : sample.P_minus_pa[i];
    }
    trace->Record(sample);
  }

  if (!config_.fluid_valve.StudyModel()) {  // air and/or valve dynamics (X5-X10)
    StepFluid(t_k);
    ++k_;
    return;
  }

  // Classical RK4 over [t_k, t_k + Ts] in `substeps` steps.
  OdeState y{state_.theta_rad, state_.omega_rad_per_s, work_out_, energy_in_, iae_};
  const double h = Ts / config_.substeps;
  for (int s = 0; s < config_.substeps; ++s) {
    const double t = t_k + s * h;
    const auto axpy = [&y](const OdeState& d, double a) {
      return OdeState{y.theta + a * d.theta, y.omega + a * d.omega, y.work_out + a * d.work_out,
                      y.energy_in + a * d.energy_in, y.iae + a * d.iae};
    };
    const auto at = [this](double theta_des_rad, const OdeState& y_s) {
      return Derivative(theta_des_rad, y_s, std::cos(y_s.theta));
    };
    const LiftTrajectory& trajectory = config_.trajectory;
    // At s = 0: t = t_k and y = theta_k, the controller's sample (theta_des, cos_theta_k).
    const OdeState k1 = s == 0 ? Derivative(theta_des, y, cos_theta_k) : at(trajectory.AngleRad(t), y);
    const double theta_des_mid = trajectory.AngleRad(t + 0.5 * h);
    const OdeState k2 = at(theta_des_mid, axpy(k1, 0.5 * h));
    const OdeState k3 = at(theta_des_mid, axpy(k2, 0.5 * h));
    const OdeState k4 = at(trajectory.AngleRad(t + h), axpy(k3, h));
    const double w = h / 6.0;
    y.theta += w * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta);
    y.omega += w * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega);
    y.work_out += w * (k1.work_out + 2.0 * k2.work_out + 2.0 * k3.work_out + k4.work_out);
    y.energy_in += w * (k1.energy_in + 2.0 * k2.energy_in + 2.0 * k3.energy_in + k4.energy_in);
    y.iae += w * (k1.iae + 2.0 * k2.iae + 2.0 * k3.iae + k4.iae);
  }
  GuardDomain(t_k + Ts, y.theta, y.omega, y.work_out, y.energy_in, y.iae);
  state_ = {y.theta, y.omega};
  work_out_ = y.work_out;
  energy_in_ = y.energy_in;
  iae_ = y.iae;
  ++k_;
}

void ClosedLoopSimulation::GuardDomain(double t_s, double theta, double omega, double work_out, double energy_in,
                                       double iae) const {
  const double strain_plus = plant_.Strains(theta).plus;  // E4; the - bundle's is its negative
  if (!InDomain(theta, omega, work_out, energy_in, iae, strain_plus)) [[unlikely]] {
    ThrowOutOfDomain(t_s, theta, omega, work_out, energy_in, iae, strain_plus);
  }
}

SimulationResult ClosedLoopSimulation::Result() const {
  SimulationResult r;
  r.W_out_J = work_out_;
  r.E_in_J = energy_in_;
  r.efficiency = Efficiency(work_out_, energy_in_);
  r.IAE_rad_s = iae_;
  r.max_abs_error_deg = max_abs_error_ * kRadToDeg;
  r.switches_plus = switching_.plus.switches();
  r.switches_minus = switching_.minus.switches();
  r.reversals_plus = switching_.plus.reversals();
  r.reversals_minus = switching_.minus.reversals();
  r.max_units_plus = switching_.plus.max_state();
  r.chatter = switching_.chatter();
  r.steps = k_;
  r.transitions = switching_.transitions;
  r.simulated_time_s = static_cast<double>(k_) * config_.Ts_s;
  r.initial_state = initial_state_;
  r.final_state = state_;
  r.mechanical_energy_change_J = plant_.MechanicalEnergyJ(state_) - plant_.MechanicalEnergyJ(initial_state_);
  r.unreachable_samples = unreachable_;
  r.pressure_solves = solves_;
  r.max_bulge_mm = max_bulge_m_ * 1e3;
  if (adaptive_) AdaptiveResult(r);
  r.max_substeps_per_sample = config_.fluid_valve.StudyModel() ? config_.substeps : max_substeps_;
  if (!config_.fluid_valve.StudyModel()) {
    const double time = r.simulated_time_s;
    r.pressure_error_rms_Pa = time > 0.0 ? std::sqrt(error_sq_ / time) : 0.0;
    r.pressure_error_max_Pa = error_max_;
    if (config_.fluid_valve.fluid == FluidModel::kAir) {
      r.air_mass_drawn_kg = supply_;
      r.air_mass_vented_kg = vented_kg_;
      r.air_mass_change_kg = TotalAirMassKg(pressure_pa_, state_.theta_rad) - initial_air_kg_;
      r.peak_valve_flow_kg_per_s = peak_flow_;
      r.E_in_J = SupplyAirExergyJ_per_kg(p_sys_) * supply_;  // X7
    } else {
      r.E_in_J = supply_;  // E6 with the valves' MU pressures
    }
    r.efficiency = Efficiency(r.W_out_J, r.E_in_J);
  }
  return r;
}

SimulationResult Simulate(const SimulationConfig& config, TraceSink* trace) {
  ClosedLoopSimulation simulation(config);
  while (!simulation.done()) simulation.Step(trace);
  return simulation.Result();
}

}  // namespace famvr
