#pragma once
// Closed-loop simulation of the arm (docs/model.md sections 5, 6, 7, 10): discrete
// PID with gravity compensation, recruitment of both bundles with the
// controller's model, the arm with the true actuator integrated by RK4 between
// samples (sample-and-hold pressures), energetics, IAE and switching statistics.

#include <array>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/actuator.h"
#include "core/adaptive_estimator.h"
#include "core/arm_plant.h"
#include "core/controller_model.h"
#include "core/energetics.h"
#include "core/fluid_valve.h"
#include "core/mu_volume.h"
#include "core/pid_controller.h"
#include "core/recruitment.h"
#include "core/switching_rule.h"
#include "core/switching_stats.h"
#include "core/trajectory.h"
#include "core/valve_integrator.h"

namespace famvr {

struct SimulationConfig {
  Actuator truth;                        ///< the plant's ("true") actuator
  ControllerModelSpec controller_model;  ///< how the controller's model is built from `truth` (section 7)
  /// The actuator the controller's model is built from instead of `truth` (docs/model.md section 14,
  /// X11: the plant is a fit drawn from its uncertainty, the controller keeps the nominal fit).
  /// It applies to the bundles that do not list their MUs (listed MUs keep their own models).
  std::optional<Actuator> controller_nominal;
  ArmParameters arm;  ///< plant, P_sys, N
  PidGains gains;
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  LiftTrajectory trajectory;
  double Ts_s = 1e-3;       ///< controller sample time
  int substeps = 1;         ///< RK4 steps per sample (at least; valve models may take more, X8-X10)
  SwitchingRule switching;  ///< hysteresis and minimum dwell (X1-X4); defaults: E23 exactly
  /// Working fluid and valves (docs/model.md section 13); the defaults are the study's model.
  FluidValveParameters fluid_valve;
  /// The MUs of each bundle (docs/model.md section 16, X20-X23); not listed: arm.units_per_bundle
  /// identical MUs of `truth`. Every MU shares truth's l0 (the plant's strains, E4) and both
  /// bundles have the same N (the constructor throws std::invalid_argument otherwise).
  /// Each list's `mounting` (docs/model.md section 17) applies to that bundle, listed or not.
  BundleList bundle_plus, bundle_minus;
  /// Adaptive recruitment control (docs/model.md section 19, X32-X39); off: the study's controller.
  AdaptationConfig adaptation;
  /// The controller's angle measurement (X40); inactive: the true angle, bit for bit.
  AngleSensor sensor;
};

/// The true MUs of one bundle of `config` and the controller's models of them, in
/// recruitment order (listed or by size, docs/model.md section 16).
OrderedBundle SimulationBundle(const SimulationConfig& config, BundleSide side);
/// True when some true MU of `config` resists in compression (X25: a resistive block in a
/// fixed-end bundle, docs/model.md section 17).
bool SimulationHasResistance(const SimulationConfig& config);

/// RK4 steps for one sample of a fluid/valve model (X8-X10): at least `substeps`,
/// and enough that a step is at most half the fastest pressure time constant
/// (tau_v for X8; V dP_band / (R T C rho_0 (P_sys + P_atm)) at the smaller MU
/// volume of the two bundles' strains for X9-X10).
int FluidSubstepsFor(const FluidValveParameters& fluid_valve, const ActuatorGeometry& geometry, double p_sys_pa,
                     double Ts_s, int substeps, double strain_plus, double strain_minus);
/// The fixed-step integrator's limits for the fluid and valve models (docs/input_ranges.md; the
/// study files' parser refuses a run beyond them up front, with these numbers).
inline constexpr int kMaxFluidSubstepsPerSample = 200000;  ///< RK4 steps per controller sample
inline constexpr double kMaxFluidRk4StepsPerRun = 5e7;     ///< RK4 steps of one run (about 10 s)

/// Ts / h_max: the RK4 steps one sample needs so a step is at most half the fastest pressure
/// time constant (tau_v for X8; V dP_band / (R T C rho_0 (P_sys + P_atm)) at the MU volume V for
/// X9-X10; NaN volume: no MU connected, 1), unrounded and unclamped. 1 for ideal valves.
double FluidRk4StepsPerSample(const FluidValveParameters& fluid_valve, double p_sys_pa, double Ts_s,
                              double min_connected_volume_m3);

/// The shortest time an ISO 6358 valve (X9) can fill a MU of volume V from 0 to P_sys: the air
/// P_sys V / (R T) (X5) at the choked flow C rho_0 (P_sys + P_atm), its largest.
inline double Iso6358FillTimeS(const FluidValveParameters& v, double p_sys_pa, double volume_m3) {
  return (p_sys_pa * volume_m3 / kAirRT_J_per_kg) /
         (v.C_m3_per_s_Pa * kAirReferenceDensityKg_per_m3 * (p_sys_pa + kAtmosphericPressurePa));
}

/// The same with the smallest volume V_min of the MUs connected to the supply given
/// (NaN: none is connected; a venting MU is not stiff). For listed MUs (section 16) each
/// MU's own volume counts.
int FluidSubstepsForVolume(const FluidValveParameters& fluid_valve, double p_sys_pa, double Ts_s, int substeps,
                           double min_connected_volume_m3);

/// What the simulator reports of one sample t_k (the state at t_k and the
/// command held until t_k + Ts).
struct TraceSample {
  long k = 0;
  double t_s = 0.0;
  double theta_des_rad = 0.0;
  double theta_rad = 0.0;
  double omega_rad_per_s = 0.0;
  double F_tot_n = 0.0;  ///< U_c + U_g (E19)
  int units = 0;         ///< N (both bundles)
  int n_plus = 0;
  int n_minus = 0;
  std::array<double, kMaxUnitsPerBundle> P_plus_pa{};   ///< MU pressures of the + bundle (first `units`)
  std::array<double, kMaxUnitsPerBundle> P_minus_pa{};  ///< MU pressures of the - bundle
  /// Actual MU pressures at t_k where valves make them plant states (X8-X10);
  /// equal to the commands above otherwise.
  std::array<double, kMaxUnitsPerBundle> P_plus_actual_pa{};
  std::array<double, kMaxUnitsPerBundle> P_minus_actual_pa{};
  /// The adaptive law's estimates used for this sample's command (X38); 1 when not adaptive.
  double s_F_hat = 1.0;
  double s_eps_hat = 1.0;
};

/// Receives every sample when tracing (called once per sample, never in the integrator).
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void Record(const TraceSample& sample) = 0;
};

struct SimulationResult {
  double efficiency = 0.0;         ///< eta = W_out / E_in (E5); NaN if E_in = 0
  double W_out_J = 0.0;            ///< E9, E10 (without the damping loss)
  double E_in_J = 0.0;             ///< E6
  double IAE_rad_s = 0.0;          ///< integral |theta_des - theta| dt over the whole time
  double max_abs_error_deg = 0.0;  ///< max over samples of |e_k|
  int switches_plus = 0;
  int switches_minus = 0;
  int reversals_plus = 0;
  int reversals_minus = 0;
  int max_units_plus = 0;
  bool chatter = false;
  long steps = 0;  ///< control samples simulated
  std::vector<Transition> transitions;

  double simulated_time_s = 0.0;  ///< steps * Ts
  ArmState initial_state;
  ArmState final_state;
  double mechanical_energy_change_J = 0.0;  ///< change of I theta'^2 / 2 + potential energy
  long unreachable_samples = 0;             ///< samples where a bundle's desired force exceeded P_sys
  long pressure_solves = 0;                 ///< CommandBundle calls with a positive desired force

  // Compressible air and valves (docs/model.md section 13, X5-X10); NaN where they do not apply.
  double air_mass_drawn_kg = std::numeric_limits<double>::quiet_NaN();         ///< from the supply (air)
  double air_mass_vented_kg = std::numeric_limits<double>::quiet_NaN();        ///< net to the atmosphere (air)
  double air_mass_change_kg = std::numeric_limits<double>::quiet_NaN();        ///< change of the air in all MUs (X5)
  double peak_valve_flow_kg_per_s = std::numeric_limits<double>::quiet_NaN();  ///< largest |mdot_i| (air)
  double pressure_error_rms_Pa = 0.0;  ///< RMS over time and MUs of P_cmd,i - P_i (0 for ideal valves)
  double pressure_error_max_Pa = 0.0;  ///< largest |P_cmd,i - P_i| at a sample time
  int max_substeps_per_sample = 0;     ///< RK4 steps of the busiest sample
  /// Largest bulge w = (2 l0 / pi) sqrt(delta) of any compressed MU at a sample (X29) [mm];
  /// 0 when no MU resists (no resistive block, or a tendon mounting).
  double max_bulge_mm = 0.0;
  /// Adaptive control (docs/model.md section 19): the final estimates and the convergence time X39
  /// (the first sample time from which both estimates stay within the tolerance of their final
  /// values; NaN when not adaptive).
  double s_F_hat_final = std::numeric_limits<double>::quiet_NaN();
  double s_eps_hat_final = std::numeric_limits<double>::quiet_NaN();
  double estimate_convergence_time_s = std::numeric_limits<double>::quiet_NaN();
  long estimator_updates = 0;  ///< samples where the estimates moved (outside the dead zone, X37)
};

/// Thrown by ClosedLoopSimulation::Step when the state leaves the physical domain:
/// |theta| >= 90 deg, a bundle strain outside ActuatorGeometry's strain range, or a
/// non-finite angle, rate, energy or IAE. what() names the time and the quantity; the
/// caller adds the run's name. A run never continues (or reports results) past it.
class SimulationDomainError : public std::runtime_error {
 public:
  SimulationDomainError(const std::string& message, double t_s) : std::runtime_error(message), t_s_(t_s) {}
  double t_s() const { return t_s_; }  ///< simulated time at which the state left the domain

 private:
  double t_s_;
};

/// One simulation, advanced sample by sample (Simulate runs it to the end).
/// The constructor builds the controller model and everything that allocates;
/// Step() does not allocate except when a recruitment state changes (the
/// transitions list, reserved ahead).
class ClosedLoopSimulation {
 public:
  explicit ClosedLoopSimulation(const SimulationConfig& config);

  bool done() const { return k_ >= total_steps_; }
  long total_steps() const { return total_steps_; }
  /// Samples theta, runs the controller, holds the pressures and integrates
  /// the arm to the next sample time. Throws SimulationDomainError when the new
  /// state leaves the physical domain (one comparison chain per sample, no allocation).
  void Step(TraceSink* trace = nullptr);
  /// The result so far (complete once done()).
  SimulationResult Result() const;
  const ArmState& state() const { return state_; }
  /// The adaptive law of the run (docs/model.md section 19), or null when it is off.
  const AdaptiveRecruitment* adaptive() const { return adaptive_ ? &*adaptive_ : nullptr; }
  /// Multiplies the plant's fits of every MU, F_fit by `blocked_factor` and eps_fit by
  /// `free_strain_factor`, from the next sample on (a mid-run change of the plant, for tests of the
  /// adaptive law's forgetting; core-level only).
  void ScalePlantFits(double blocked_factor, double free_strain_factor);

 private:
  // Integrated alongside the arm state: W_out, E_in and IAE quadratures.
  struct OdeState {
    double theta, omega, work_out, energy_in, iae;
  };
  /// The right-hand side at (t, y) with theta_des(t) and cos_theta = cos(y.theta) (E3)
  /// given: the first RK4 stage shares both with the controller's sample (E17, E18),
  /// and the two midpoint stages share theta_des(t + h/2).
  OdeState Derivative(double theta_des_rad, const OdeState& y, double cos_theta) const;

  ClosedLoopSimulation(const SimulationConfig& config, const OrderedBundle& plus, const OrderedBundle& minus);
  /// The one domain guard of every integrator (the study's RK4 and the fluid/valve path):
  /// throws SimulationDomainError when the state at t_s (before it is committed) leaves the
  /// physical domain (E1-E4: finite, |theta| < 90 deg, strains in range; E_in finite).
  void GuardDomain(double t_s, double theta, double omega, double work_out, double energy_in, double iae) const;

  SimulationConfig config_;
  BundleModel controller_plus_, controller_minus_;  ///< the controller's models F_c,i with their terms at P_sys (E22)
  BundleTruth truth_plus_, truth_minus_;            ///< the true MUs with their terms at P_sys (orderly's n-1 MUs)
  ArmPlant plant_;
  BundleVolumes volumes_plus_, volumes_minus_;  ///< each MU group's dV/deps (E8)
  PidController pid_;
  double p_sys_;
  long total_steps_;
  long k_ = 0;
  ArmState state_;
  ArmState initial_state_;
  double work_out_ = 0.0, energy_in_ = 0.0, iae_ = 0.0, max_abs_error_ = 0.0;
  // Held over the current sample.
  BundleCommand command_plus_, command_minus_;
  PressureWarmStart warm_plus_, warm_minus_;  ///< each bundle's previous solved pressures
  BundleForceTerms terms_plus_, terms_minus_;
  BundleSwitching switching_rule_plus_, switching_rule_minus_;  // X1-X4 state per bundle
  SwitchingStats switching_;
  long unreachable_ = 0, solves_ = 0;
  int max_substeps_ = 0;
  bool plant_resistive_ = false;  ///< some true MU resists (X25): track the bulge (X29)
  double max_bulge_m_ = 0.0;
  // Adaptive control (core/simulator_adaptive.cpp, docs/model.md section 19).
  std::optional<AdaptiveRecruitment> adaptive_;
  std::vector<std::array<double, 2>> estimate_history_;  ///< (s_F_hat, s_eps_hat) per sample, reserved
  void AdaptiveSample(double t_k, double theta_measured_rad);
  void AdaptiveResult(SimulationResult& r) const;
  /// Largest X29 bulge of this sample's MUs at their held commands (allocation-free).
  double SampleBulgeM(double strain_plus, double strain_minus) const;

  // Fluid and valve models (core/simulator_fluid.cpp, X5-X10): MU pressures as
  // states, air masses, pressure tracking error. Unused for the study's model.
  static constexpr int kMaxUnits = 2 * kMaxUnitsPerBundle;  ///< + bundle MUs, then - bundle MUs
  struct FluidState {
    double theta, omega, work_out, iae, supply, vented, error_sq;
    std::array<double, kMaxUnits> unit;  ///< per MU: pressure [Pa] (incompressible) or air mass [kg] (air)
  };
  void StepFluid(double t_k);
  // The stiff valve integration (core/valve_integrator.cpp, issue 33): the arm by RK4, each
  // MU's valve by X8's exact solution or by SDIRK along the arm's path.
  void StepValves(double t_k);
  struct ArmRates {
    double theta, omega, work_out, iae, supply;
  };
  /// The arm's rates at (t, theta, omega) with the MU pressures p; with air and the first-order
  /// valve also each MU's dm/dt (X5 differentiated with X8) in *mass_rate.
  /// p_force: the stage pressures the forces use (moment-matched); p: the MUs' pressures.
  ArmRates ValveArmRates(double t_s, double theta, double omega, const std::array<double, kMaxUnits>& p_force,
                         const std::array<double, kMaxUnits>& p, std::array<double, kMaxUnits>* mass_rate) const;
  /// The air a connected first-order MU u draws over an RK4 step whose dm/dt changes sign:
  /// the positive part of its mass change along the arm's Hermite path, bisected at the sign changes.
  double FirstOrderPositiveInflowKg(int u, int side, const ArmAnglePath& path, double h, double p0_pa) const;
  std::array<double, kMaxUnits> valve_step_s_{};  ///< each MU's next internal SDIRK step (X9-X10)
  /// Each MU's supply and vented air and squared pressure error of the current RK4 step (X9-X10).
  std::array<double, kMaxUnits> supply_part_{}, vented_part_{}, error_part_{};
  FluidState FluidDerivative(double t_s, const FluidState& y, double* peak_flow) const;
  int FluidSubsteps() const;
  double TotalAirMassKg(const std::array<double, kMaxUnits>& pressure_pa, double theta_rad) const;
  /// Each MU's volume at the arm angle (E7 with its own geometry, section 16).
  std::array<double, kMaxUnits> UnitVolumes(double theta_rad) const;
  /// The true actuator of MU u (+ bundle's MUs 0 .. N-1, then the - bundle's from kMaxUnitsPerBundle).
  const Actuator& UnitTruth(int u) const {
    const BundleTruth& truth = u < kMaxUnitsPerBundle ? truth_plus_ : truth_minus_;
    return truth.units.group(unit_group_[u]).actuator;
  }
  std::array<MuVolume, kMaxUnits> unit_volume_{};  ///< each MU's V(eps), built once (E7)
  std::array<int, kMaxUnits> unit_group_{};        ///< each MU's group in its bundle's truth
  std::array<double, kMaxUnits> command_pa_{};     ///< P_cmd,i held over the sample
  std::array<double, kMaxUnits> pressure_pa_{};    ///< P_i (valve models) at t_k
  double supply_ = 0.0;                            ///< air: kg drawn from the supply; incompressible: E_in [J]
  double vented_kg_ = 0.0;                         ///< air: net kg to the atmosphere
  double error_sq_ = 0.0;                          ///< integral of the mean squared pressure error [Pa^2 s]
  double error_max_ = 0.0;
  double peak_flow_ = 0.0;
  double initial_air_kg_ = 0.0;
};

SimulationResult Simulate(const SimulationConfig& config, TraceSink* trace = nullptr);

}  // namespace famvr
