#pragma once
// Recruitment of motor units in a bundle: SEMU, batch and orderly schemes
// (docs/model.md section 6, E20, E22-E25) and the bundle force they produce (E27, E28),
// for a bundle that lists its MUs (section 16, X20-X23): N identical MUs are the bundle
// of one MU group, for which X20-X23 are E20, E23-E25 exactly (the same arithmetic).
// This is the one implementation used by the simulator and the studies.

#include <array>
#include <optional>
#include <string_view>

#include "core/actuator.h"
#include "core/bundle_units.h"
#include "core/pressure_inversion.h"

namespace famvr {

enum class RecruitmentScheme {
  kSemu,     ///< single equivalent motor unit of N times the area (E20)
  kBatch,    ///< n active MUs at one controlled pressure (E24)
  kOrderly,  ///< n-1 MUs at P_sys, the n-th at a controlled pressure (E25)
};

std::string_view SchemeName(RecruitmentScheme scheme);  ///< "semu", "batch", "orderly"
std::optional<RecruitmentScheme> ParseScheme(std::string_view name);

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

/// n = min(N, max(1, ceil(F_des / F_max))), n = N if F_max <= 0   (E23).
/// Counted as n = 1 + #{k = 1 ... N-1 : F_des / F_max > k} (ceil(q) > k exactly when q > k,
/// so the same n for every q): independent comparisons, where a ceil without SSE4.1 is a
/// chain of conversions on the simulation step's dependency chain (issue 12).
inline int RecruitmentState(double desired_force_n, double max_unit_force_n, int units) {
  if (!(max_unit_force_n > 0.0)) return units;
  const double ratio = desired_force_n / max_unit_force_n;
  int n = 1;
  for (int k = 1; k < units; ++k) n += ratio > k;
  return n;
}

/// The controller's model of one bundle, its MUs in recruitment order, with each group's
/// pressure-only terms at P_sys computed once: P_sys is constant for a run, so
/// F_max,i = F_c,i(P_sys, eps) (E22) at any strain costs a few multiplications. Built once
/// per simulation; fixed size (no allocation).
struct BundleModel {
  /// N = spec.units identical MUs of `controller_model` (E20-E25).
  BundleModel(const Actuator& controller_model, const BundleSpec& bundle_spec);
  /// The listed MUs (section 16); spec.units is taken from the list.
  BundleModel(const BundleUnits& controller_units, const BundleSpec& bundle_spec);

  /// F_max of the first group (every MU's for N identical MUs)   (E22)
  double MaxUnitForce(double strain) const { return MaxUnitForce(0, strain); }
  /// F_max,g = F_c,g(P_sys, eps) of group g   (E22)
  double MaxUnitForce(int group, double strain) const {
    return units.group(group).actuator.Force(at_supply[group], strain);
  }
  UnitCapacities Capacities(double strain) const;
  /// sum_{i<m} F_max,i: the capacity of the first m MUs (X20, X22). For one group (m MUs of
  /// F_max) it is m F_max, one product.
  /// With `scale` (1 - h of X2): sum_g (m_g scale) F_max,g, so one group gives (m scale) F_max.
  double CapacityOfFirst(int m, const UnitCapacities& capacities, double scale = 1.0) const;
  /// X20 with every capacity scaled by `scale` (1; 1 - h for the hysteresis band X2): the
  /// smallest n with scale sum_{i<=n} F_max,i >= F_des, at least 1; N if none. Walks the
  /// groups; within a group of capacity f the MUs needed are ceil(remainder / f), so for one
  /// group it is E23, min(N, max(1, ceil(F_des / F_max))), n = N if F_max <= 0. F_des > 0.
  int StateForDemand(double desired_force_n, const UnitCapacities& capacities, double scale = 1.0) const;
  /// The controller's model of MU i (0-based, recruitment order).
  const Actuator& UnitModel(int i) const { return units.UnitActuator(i); }
  /// sum_{i>n} F_c,i(0, eps) = -sum_{i>n} R_c,i(0, eps): the modelled net force of the MUs
  /// that stay vented in state n (X27, X28); 0 unless `resistive`.
  double VentedForceAfter(int n, const UnitCapacities& capacities) const;
  /// C_n(eps) = sum_{i<=n} F_c,i(P_sys, eps) - sum_{i>n} R_c,i(0, eps)   (X27), with the
  /// capacities scaled by `scale` (1 - h in the hysteresis band X2).
  double NetCapacityOfFirst(int n, const UnitCapacities& capacities, double scale = 1.0) const {
    return CapacityOfFirst(n, capacities, scale) + VentedForceAfter(n, capacities);
  }

  BundleUnits units;                                                  ///< F_c,i per MU group, recruitment order
  BundleSpec spec;                                                    ///< scheme, N, P_sys
  std::array<PressureTerms<double>, kMaxUnitsPerBundle> at_supply{};  ///< each group's terms at P_sys
  std::array<PressureTerms<double>, kMaxUnitsPerBundle> at_zero{};    ///< each group's terms at P = 0
  /// True when some MU's controller model has a resistive block (section 17, "modelled"):
  /// recruitment X27 and the net pressure solves X28; false: E23-E25 / X20-X22 exactly.
  bool resistive = false;
};

/// CommandBundle of the simulation step: E22 once, the pressure solve
/// warm-started from `warm_start` (this bundle's previous samples), which is
/// updated with this sample's outcome.
BundleCommand CommandBundle(const BundleModel& bundle, double desired_force_n, double strain,
                            PressureWarmStart& warm_start);

/// CommandBundleInState of the simulation step: state n (1..N; SEMU: N) given, the
/// capacities F_max,i = F_c,i(P_sys, eps) at this strain (E22) given, the pressure solve
/// warm-started from `warm_start`, which is updated with this sample's outcome (the
/// switching rules' path, X3, X4).
BundleCommand CommandBundleInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                   const UnitCapacities& capacities, PressureWarmStart& warm_start);

/// Turns a desired bundle force into MU pressures with the controller's model
/// (E20, E22-E25; X20-X23 for listed MUs). desired_force_n <= 0 (or NaN) vents every MU.
/// The pressure solve is warm-started from `previous` when it had the same state n.
BundleCommand CommandBundle(const BundleModel& bundle, double desired_force_n, double strain,
                            const BundleCommand* previous = nullptr);
/// The same for N = spec.units identical MUs of `controller_model`.
BundleCommand CommandBundle(const Actuator& controller_model, const BundleSpec& spec, double desired_force_n,
                            double strain, const BundleCommand* previous = nullptr);

/// CommandBundle with the recruitment state n (1..N) given instead of taken from X20 (E23)
/// (batch X21/E24, orderly X22/E25; SEMU ignores n and uses N). CommandBundle is this with
/// n = StateForDemand(...). Used for the one-sided limits at a transition. Orderly's n-th
/// MU gets F_des - sum_{i<n} F_max,i, which may be <= 0 for an n above X20's (it is vented
/// then; CommandBundleInBand clamps it at the threshold instead).
BundleCommand CommandBundleInState(const BundleModel& bundle, double desired_force_n, double strain, int active_units,
                                   const BundleCommand* previous = nullptr);
BundleCommand CommandBundleInState(const Actuator& controller_model, const BundleSpec& spec, double desired_force_n,
                                   double strain, int active_units, const BundleCommand* previous = nullptr);

/// The commands on both sides of the recruitment transition k -> k+1 of batch or
/// orderly recruitment, at the control signal F_des = C_k = sum_{i<=k} F_max,i (X20;
/// k F_max for identical MUs, E22, E23), as exact one-sided limits of CommandBundle
/// (docs/model.md sections 9, 16):
/// - before (F_des -> C_k from below, state k): batch k MUs at P_sys; orderly k-1 at
///   P_sys and the k-th at P_sys (X21, X22 with the controlled force at its F_max).
/// - after (F_des -> C_k from above, state k+1): batch k+1 MUs at the P with
///   sum_{i<=k+1} F_c,i(P) = C_k; orderly k MUs at P_sys and MU k+1 at the limit of
///   F_c,k+1(P) = 0+, its controller model's threshold pressure P_th(eps).
struct TransitionCommands {
  int from_state = 0;
  int to_state = 0;
  double control_signal_n = 0.0;  ///< C_k [N]
  BundleCommand before;
  BundleCommand after;
};

/// Limits at k -> k+1 (1 <= k < N) for batch or orderly; requires every MU's
/// F_max,i = F_c,i(P_sys, eps) > 0 (otherwise the signal C_k does not separate the states;
/// for identical MUs E23 gives n = N for every signal and there is no transition). Throws
/// std::invalid_argument for SEMU, k out of range or a capacity <= 0.
TransitionCommands CommandsAtTransition(const BundleModel& bundle, double strain, int from_state);
TransitionCommands CommandsAtTransition(const Actuator& controller_model, const BundleSpec& spec, double strain,
                                        int from_state);

/// The plant's side of a bundle: the true MUs (recruitment order) with each group's
/// terms at P_sys computed once per run.
struct BundleTruth {
  BundleTruth() = default;
  BundleTruth(const BundleUnits& true_units, double supply_pressure_pa);
  BundleUnits units;
  std::array<PressureTerms<double>, kMaxUnitsPerBundle> at_supply{};
  std::array<PressureTerms<double>, kMaxUnitsPerBundle> at_zero{};  ///< P = 0: the vented MUs' X25
};

/// The per-sample part of the bundle force on the true actuators (E27, E28; X21-X23),
/// hoisted out of the integrator: pressures are held over the sample. Per MU group, the
/// MUs at the controlled pressure and at P_sys, and those connected to the supply (E6).
struct BundleForceTerms {
  struct Group {
    PressureTerms<double> controlled;
    PressureTerms<double> supply;
    PressureTerms<double> vented;  ///< at P = 0 (X25: -R(0, eps) of a fixed-end MU)
    double controlled_units = 0.0;
    double supply_units = 0.0;
    double connected_units = 0.0;  ///< commanded pressure > 0 (E6)
    /// The group's vented MUs whose resistance counts (X25; 0 unless the actuator is resistive).
    double vented_units = 0.0;
  };
  std::array<Group, kMaxUnitsPerBundle> groups{};
  int group_count = 0;
};

/// Fills `terms` (only its first truth.units.group_count() groups) for `command`; a MU at
/// P_sys (orderly's n-1, or a saturated command) takes the cached terms as they are.
/// Writes in place: the simulation step calls it once per sample and bundle.
void SetBundleForceTerms(const BundleTruth& truth, const BundleCommand& command, BundleForceTerms& terms);

/// F_bundle = sum_g (n_c,g F_g(P_act, eps) + n_s,g F_g(P_sys, eps))   (E27 batch/SEMU, E28
/// orderly; X21-X23). For one group: n_c F(P_act, eps) + n_s F(P_sys, eps). A resistive
/// (fixed-end) MU adds its net force X25 at any pressure, vented ones n_v F(0, eps) = -n_v R(0, eps).
inline double BundleForce(const BundleUnits& truth, const BundleForceTerms& terms, double strain) {
  if (terms.group_count == 1) {  // N identical MUs (E27, E28): the simulation step's common case
    const BundleForceTerms::Group& t = terms.groups[0];
    const Actuator& actuator = truth.group(0).actuator;
    double force = 0.0;
    if (t.controlled_units > 0.0) force += t.controlled_units * actuator.Force(t.controlled, strain);
    if (t.supply_units > 0.0) force += t.supply_units * actuator.Force(t.supply, strain);
    if (t.vented_units > 0.0) force += t.vented_units * actuator.Force(t.vented, strain);  // X25
    return force;
  }
  double force = 0.0;
  for (int g = 0; g < terms.group_count; ++g) {
    const BundleForceTerms::Group& t = terms.groups[g];
    const Actuator& actuator = truth.group(g).actuator;
    if (t.controlled_units > 0.0) force += t.controlled_units * actuator.Force(t.controlled, strain);
    if (t.supply_units > 0.0) force += t.supply_units * actuator.Force(t.supply, strain);
    if (t.vented_units > 0.0) force += t.vented_units * actuator.Force(t.vented, strain);  // X25
  }
  return force;
}

/// Convenience: force of a commanded bundle on its true MUs at a strain.
double BundleForce(const BundleUnits& truth, const BundleCommand& command, double strain);
/// Convenience for identical MUs of `actuator` (as many as the command uses).
double BundleForce(const Actuator& actuator, const BundleCommand& command, double strain);

}  // namespace famvr
