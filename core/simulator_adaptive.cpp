// The adaptive law's hooks in the closed-loop run (docs/model.md section 19, X32-X39): kept apart
// from the study's step (core/simulator.cpp calls them only when "adaptive" is on).

#include <cmath>

#include "core/simulator.h"

namespace famvr {

void ClosedLoopSimulation::AdaptiveSample(double t_k, double theta_measured_rad) {
  if (k_ > 0) {  // the pressures held over [t_{k-1}, t_k] and the angle they produced
    const bool measured = config_.adaptation.parameters.pressures == AdaptationPressures::kMeasured &&
                          config_.fluid_valve.PressureStates();
    const auto pressure = [this, measured](int side, int i) {
      if (measured) return pressure_pa_[side * kMaxUnitsPerBundle + i];
      return (side == 0 ? command_plus_ : command_minus_).UnitPressure(i);
    };
    adaptive_->Observe(t_k, theta_measured_rad, plant_, pressure);
    adaptive_->Apply(controller_plus_, controller_minus_);  // X38
  }
  estimate_history_.push_back({adaptive_->estimator().s_F(), adaptive_->estimator().s_eps()});
}

void ClosedLoopSimulation::AdaptiveResult(SimulationResult& r) const {
  const AdaptiveEstimator& e = adaptive_->estimator();
  r.s_F_hat_final = e.s_F();
  r.s_eps_hat_final = e.s_eps();
  r.estimator_updates = e.updates();
  // X39: the first sample from which both estimates stay within tol of their final values.
  const double tol = config_.adaptation.parameters.convergence_tolerance;
  long first = 0;
  for (long k = static_cast<long>(estimate_history_.size()); k-- > 0;) {
    const auto& s = estimate_history_[static_cast<size_t>(k)];
    if (std::abs(s[0] - r.s_F_hat_final) > tol * r.s_F_hat_final ||
        std::abs(s[1] - r.s_eps_hat_final) > tol * r.s_eps_hat_final) {
      first = k + 1;
      break;
    }
  }
  r.estimate_convergence_time_s = static_cast<double>(first) * config_.Ts_s;
}

void ClosedLoopSimulation::ScalePlantFits(double blocked_factor, double free_strain_factor) {
  for (BundleTruth* truth : {&truth_plus_, &truth_minus_}) {
    for (int g = 0; g < truth->units.group_count(); ++g) {
      const Actuator scaled = truth->units.group(g).actuator.WithScaledFits(blocked_factor, free_strain_factor);
      truth->units.SetGroupActuator(g, scaled);
      truth->at_supply[g] = scaled.AtPressure(p_sys_);
      truth->at_zero[g] = scaled.AtPressure(0.0);
    }
  }
}

}  // namespace famvr
