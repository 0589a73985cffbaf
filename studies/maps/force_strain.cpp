#include "studies/maps/force_strain.h"

#include <algorithm>
#include <stdexcept>

#include "studies/maps/transition_map.h"

namespace famvr {

ForceStrainPoint ForceStrainAt(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double strain,
                               double relative_tolerance) {
  return ForceStrainAt(BundleUnits(truth, spec.units), BundleModel(model, spec), strain, relative_tolerance);
}

ForceStrainPoint ForceStrainAt(const BundleUnits& truth, const BundleModel& model, double strain,
                               double relative_tolerance) {
  const TransitionAnalysis a = AnalyzeTransitions(truth, model, strain, relative_tolerance);
  ForceStrainPoint point;
  point.strain = strain;
  const int n_units = model.spec.units;
  point.states.resize(n_units);
  for (int n = 1; n <= n_units; ++n) {
    StateForceInterval& s = point.states[n - 1];
    s.state = n;
    s.highest_force_n = a.state_end_force_n[n - 1];  // state n ends with its MUs at P_sys
  }
  if (a.transitions.empty()) {  // F_max <= 0: only state N, every MU at P_sys
    StateForceInterval& last = point.states.back();
    last.produced = true;
    last.lowest_force_n = a.onset_force_n;
    last.highest_force_n = a.onset_force_n;
    return point;
  }
  point.states[0].produced = true;
  point.states[0].lowest_force_n = a.onset_force_n;
  for (const MapTransition& t : a.transitions) {
    StateForceInterval& s = point.states[t.to_state - 1];
    s.produced = true;
    s.lowest_force_n = t.force_after_n;
    StateBoundary b;
    b.from_state = t.from_state;
    b.to_state = t.to_state;
    b.gap_n = std::max(0.0, t.type == DiscontinuityType::kNone || t.type == DiscontinuityType::kDwell ? 0.0 : t.jump_n);
    b.overlap_n =
        std::max(0.0, t.type == DiscontinuityType::kNone || t.type == DiscontinuityType::kDwell ? 0.0 : -t.jump_n);
    b.dwell_width_n = t.dwell_width_n;
    point.boundaries.push_back(b);
  }
  return point;
}

double BundleFreeStrain(const BundleUnits& truth, int n, double supply_pressure_pa) {
  const auto state_end = [&](double strain) {
    double force = 0.0;
    for (int i = 0; i < truth.units(); ++i) {
      force += truth.UnitActuator(i).Force(i < n ? supply_pressure_pa : 0.0, strain);
    }
    return force;
  };
  // Positive at eps = 0 (the n MUs pull), and 0 or below once every active MU is past its free strain.
  double lo = 0.0, hi = 0.0;
  for (int g = 0; g < truth.group_count(); ++g) {
    hi = std::max(hi, truth.group(g).actuator.FreeStrain(supply_pressure_pa));
  }
  if (!(state_end(lo) > 0.0)) return 0.0;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (state_end(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<ForceStrainCurve> ComputeForceStrainSpace(const Actuator& truth, const ForceStrainOptions& o) {
  if (o.strain_points < 2) throw std::invalid_argument("force-strain: need strain_points >= 2");
  const BundleUnits units = o.bundle.listed() ? o.bundle.units : BundleUnits(truth, o.units);
  double strain_max = units.group(0).actuator.FreeStrain(o.supply_pressure_pa);
  for (int g = 1; g < units.group_count(); ++g) {
    strain_max = std::max(strain_max, units.group(g).actuator.FreeStrain(o.supply_pressure_pa));
  }
  std::vector<ForceStrainCurve> curves;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    for (ModelScenario scenario : o.scenarios) {
      ControllerModelSpec spec = SpecForScenario(scenario, o.c_SF);
      spec.model_resistance = o.model_resistance;
      const OrderedBundle b = MapBundle(truth, o.units, o.bundle, spec, o.supply_pressure_pa);
      const BundleModel model(b.model, BundleSpec{scheme, b.model.units(), o.supply_pressure_pa});
      ForceStrainCurve curve;
      curve.scheme = scheme;
      curve.scenario = scenario;
      for (int n = 1; n <= b.truth.units(); ++n) {
        curve.state_free_strain.push_back(BundleFreeStrain(b.truth, n, o.supply_pressure_pa));
      }
      for (int i = 0; i < o.strain_points; ++i) {
        const double strain = strain_max * i / (o.strain_points - 1);
        ForceStrainPoint point = ForceStrainAt(b.truth, model, strain, o.relative_tolerance);
        for (const StateBoundary& b : point.boundaries) {
          curve.max_gap_n = std::max(curve.max_gap_n, b.gap_n);
          curve.max_overlap_n = std::max(curve.max_overlap_n, b.overlap_n);
          curve.max_dwell_width_n = std::max(curve.max_dwell_width_n, b.dwell_width_n);
        }
        curve.points.push_back(std::move(point));
      }
      curves.push_back(std::move(curve));
    }
  }
  return curves;
}

}  // namespace famvr
