#pragma once
// Closed-loop simulation of the arm (docs/model.md sections 5, 6, 7, 10): discrete
// PID with gravity compensation, recruitment of both bundles with the
// controller's model, the arm with the true actuator integrated by RK4 between
// samples (sample-and-hold pressures), energetics, IAE and switching statistics.

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/actuator.h"
#include "core/arm_plant.h"
#include "core/controller_model.h"
#include "core/energetics.h"
#include "core/pid_controller.h"
#include "core/recruitment.h"
#include "core/switching_rule.h"
#include "core/switching_stats.h"
#include "core/trajectory.h"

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
  int substeps = 1;         ///< RK4 steps per sample
  SwitchingRule switching;  ///< hysteresis and minimum dwell (X1-X4); defaults: E23 exactly
  /// The MUs of each bundle (docs/model.md section 16, X20-X23); not listed: arm.units_per_bundle
  /// identical MUs of `truth`. Every MU shares truth's l0 (the plant's strains, E4) and both
  /// bundles have the same N (the constructor throws std::invalid_argument otherwise).
  BundleList bundle_plus, bundle_minus;
};

/// The true MUs of one bundle of `config` and the controller's models of them, in
/// recruitment order (listed or by size, docs/model.md section 16).
OrderedBundle SimulationBundle(const SimulationConfig& config, BundleSide side);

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

 private:
  // Integrated alongside the arm state: W_out, E_in and IAE quadratures.
  struct OdeState {
    double theta, omega, work_out, energy_in, iae;
  };
  /// The right-hand side at (t, y); cos_theta = cos(y.theta) (E3), which the first
  /// RK4 stage shares with the gravity compensation of the same sample (E18).
  OdeState Derivative(double t_s, const OdeState& y, double cos_theta) const;

  ClosedLoopSimulation(const SimulationConfig& config, const OrderedBundle& plus, const OrderedBundle& minus);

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
};

SimulationResult Simulate(const SimulationConfig& config, TraceSink* trace = nullptr);

}  // namespace famvr
