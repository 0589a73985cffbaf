#pragma once
// Recruitment of motor units in a bundle: SEMU, batch and orderly schemes
// (docs/model.md section 6, E20, E22-E25) and the bundle force they produce (E27, E28).
// This is the one implementation used by the simulator and the studies.

#include <optional>
#include <string_view>

#include "core/actuator.h"
#include "core/pressure_inversion.h"

namespace famvr {

enum class RecruitmentScheme {
  kSemu,     ///< single equivalent motor unit of N times the area (E20)
  kBatch,    ///< n active MUs at one controlled pressure (E24)
  kOrderly,  ///< n-1 MUs at P_sys, the n-th at a controlled pressure (E25)
};

std::string_view SchemeName(RecruitmentScheme scheme);  ///< "semu", "batch", "orderly"
std::optional<RecruitmentScheme> ParseScheme(std::string_view name);

/// Largest number of MUs per bundle the engine supports.
constexpr int kMaxUnitsPerBundle = 16;

/// What one bundle is commanded to do during one sample.
struct BundleCommand {
  int active_units = 0;               ///< recruitment state n (0: every MU vented)
  int controlled_units = 0;           ///< MUs at the controlled pressure (batch n, orderly 1, SEMU N)
  int supply_units = 0;               ///< MUs at P_sys (orderly n-1)
  double controlled_pressure_pa = 0;  ///< P_act
  double supply_pressure_pa = 0;      ///< P_sys
  bool reachable = true;              ///< false when the desired force needs more than P_sys

  /// Pressure of MU i (0-based): orderly fills MUs 1 .. n-1 at P_sys, then the
  /// controlled one; batch and SEMU put the first `controlled_units` at P_act.
  double UnitPressure(int i) const {
    if (i < supply_units) return supply_pressure_pa;
    if (i < supply_units + controlled_units) return controlled_pressure_pa;
    return 0.0;
  }
  /// MUs connected to the supply (commanded pressure > 0), for E6.
  int ConnectedUnits() const { return supply_units + (controlled_pressure_pa > 0.0 ? controlled_units : 0); }
};

/// Bundle configuration shared by every sample.
struct BundleSpec {
  RecruitmentScheme scheme = RecruitmentScheme::kBatch;
  int units = 3;                      ///< N
  double supply_pressure_pa = 600e3;  ///< P_sys
};

/// n = min(N, max(1, ceil(F_des / F_max))), n = N if F_max <= 0   (E23)
int RecruitmentState(double desired_force_n, double max_unit_force_n, int units);

/// The controller's model of one bundle with its pressure-only terms at P_sys
/// computed once: P_sys is constant for a run, so F_max = F_c(P_sys, eps) (E22)
/// at any strain costs a few multiplications. Built once per simulation.
struct BundleModel {
  BundleModel(const Actuator& controller_model, const BundleSpec& bundle_spec)
      : model(controller_model),
        spec(bundle_spec),
        at_supply(controller_model.AtPressure(bundle_spec.supply_pressure_pa)) {}
  /// F_max = F_c(P_sys, eps)   (E22)
  double MaxUnitForce(double strain) const { return model.Force(at_supply, strain); }

  Actuator model;                   ///< F_c
  BundleSpec spec;                  ///< scheme, N, P_sys
  PressureTerms<double> at_supply;  ///< F_c's pressure-only terms at P_sys
};

/// CommandBundle of the simulation step: E22 once, the pressure solve
/// warm-started from `warm_start` (this bundle's previous samples), which is
/// updated with this sample's outcome.
BundleCommand CommandBundle(const BundleModel& bundle, double desired_force_n, double strain,
                            PressureWarmStart& warm_start);

/// CommandBundleInState of the simulation step: state n (1..N; SEMU: N) given, F_max =
/// F_c(P_sys, eps) at this strain (E22) given, the pressure solve warm-started from
/// `warm_start`, which is updated with this sample's outcome (the switching rules' path, X3, X4).
BundleCommand CommandBundleInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                   double max_unit_force_n, PressureWarmStart& warm_start);

/// Turns a desired bundle force into MU pressures with the controller's model
/// (E20, E22-E25). desired_force_n <= 0 (or NaN) vents every MU. The pressure
/// solve is warm-started from `previous` when it had the same state n.
BundleCommand CommandBundle(const Actuator& controller_model, const BundleSpec& spec, double desired_force_n,
                            double strain, const BundleCommand* previous = nullptr);

/// CommandBundle with the recruitment state n (1..N) given instead of taken from E23
/// (batch E24, orderly E25; SEMU ignores n and uses N). CommandBundle is this with
/// n = RecruitmentState(...). Used for the one-sided limits at a transition.
BundleCommand CommandBundleInState(const Actuator& controller_model, const BundleSpec& spec, double desired_force_n,
                                   double strain, int active_units, const BundleCommand* previous = nullptr);

/// The commands on both sides of the recruitment transition k -> k+1 of batch or
/// orderly recruitment, at the control signal F_des = k F_max (E22, E23), as exact
/// one-sided limits of CommandBundle (docs/model.md section 9):
/// - before (F_des -> k F_max from below, state k): batch k MUs at P_sys; orderly k-1 at
///   P_sys and the k-th at P_sys (E24, E25 with F_c(P) = F_max).
/// - after (F_des -> k F_max from above, state k+1): batch k+1 MUs at the P with
///   (k+1) F_c(P) = k F_max; orderly k MUs at P_sys and the new one at the limit of
///   F_c(P) = 0+, the controller model's threshold pressure P_th(eps).
struct TransitionCommands {
  int from_state = 0;
  int to_state = 0;
  double control_signal_n = 0.0;  ///< k F_max [N]
  BundleCommand before;
  BundleCommand after;
};

/// Limits at k -> k+1 (1 <= k < N) for batch or orderly; requires F_max = F_c(P_sys, eps) > 0
/// (otherwise E23 gives n = N for every signal and there is no transition). Throws
/// std::invalid_argument for SEMU, k out of range or F_max <= 0.
TransitionCommands CommandsAtTransition(const Actuator& controller_model, const BundleSpec& spec, double strain,
                                        int from_state);

/// The per-sample part of the bundle force on the true actuator (E27, E28),
/// hoisted out of the integrator: pressures are held over the sample.
struct BundleForceTerms {
  PressureTerms<double> controlled;
  PressureTerms<double> supply;
  double controlled_units = 0.0;
  double supply_units = 0.0;
};

BundleForceTerms MakeBundleForceTerms(const Actuator& actuator, const BundleCommand& command);
/// The same with the actuator's terms at P_sys given (computed once per run):
/// a MU at P_sys (orderly's n-1, or a saturated command) takes them as they are.
BundleForceTerms MakeBundleForceTerms(const Actuator& actuator, const BundleCommand& command,
                                      const PressureTerms<double>& at_supply);

/// F_bundle = n_c F(P_act, eps) + n_s F(P_sys, eps)   (E27 batch/SEMU, E28 orderly)
inline double BundleForce(const Actuator& actuator, const BundleForceTerms& terms, double strain) {
  double force = 0.0;
  if (terms.controlled_units > 0.0) force += terms.controlled_units * actuator.Force(terms.controlled, strain);
  if (terms.supply_units > 0.0) force += terms.supply_units * actuator.Force(terms.supply, strain);
  return force;
}

/// Convenience: force of a commanded bundle on `actuator` at a strain.
inline double BundleForce(const Actuator& actuator, const BundleCommand& command, double strain) {
  return BundleForce(actuator, MakeBundleForceTerms(actuator, command), strain);
}

}  // namespace famvr
