#include "studies/maps/control_map.h"

#include <stdexcept>

namespace famvr {

std::vector<ControlMapCurve> ComputeControlMap(const Actuator& truth, const ControlMapOptions& o) {
  if (o.points < 2 || !(o.range_factor > 0.0)) throw std::invalid_argument("control map: need points >= 2, range > 0");
  std::vector<ControlMapCurve> curves;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    for (ModelScenario scenario : kAllScenarios) {
      ControllerModelSpec model_spec = SpecForScenario(scenario, o.c_SF);
      model_spec.model_resistance = o.model_resistance;
      const OrderedBundle b = MapBundle(truth, o.units, o.bundle, model_spec, o.supply_pressure_pa);
      const BundleSpec spec{scheme, b.model.units(), o.supply_pressure_pa};
      const BundleModel model(b.model, spec);
      const BundleModel plant(b.truth, spec);  // the plant's F_i(P_sys, eps)
      const int units = spec.units;
      ControlMapCurve curve;
      curve.scheme = scheme;
      curve.scenario = scenario;
      curve.controller_full_bundle_force_n = model.CapacityOfFirst(units, model.Capacities(o.strain));
      // A controller that sees no force at P_sys still gets a range: the plant's full bundle.
      const double full = curve.controller_full_bundle_force_n > 0.0
                              ? curve.controller_full_bundle_force_n
                              : plant.CapacityOfFirst(units, plant.Capacities(o.strain));
      curve.control_signal_n.reserve(o.points);
      curve.output_force_n.reserve(o.points);
      curve.state.reserve(o.points);
      BundleCommand previous;
      for (int i = 0; i < o.points; ++i) {
        const double f_tot = o.range_factor * full * i / (o.points - 1);
        const BundleCommand command = CommandBundle(model, f_tot, o.strain, i > 0 ? &previous : nullptr);
        curve.control_signal_n.push_back(f_tot);
        curve.output_force_n.push_back(BundleForce(b.truth, command, o.strain));
        curve.state.push_back(command.active_units);
        previous = command;
      }
      curve.transitions = AnalyzeTransitions(b.truth, model, o.strain, o.relative_tolerance);
      if (o.hysteresis > 0.0) {
        ControlMapCurve falling = curve;
        falling.branch = MapBranch::kFalling;
        for (int i = 0; i < o.points; ++i) {
          falling.output_force_n[i] = FallingOutputForce(b.truth, model, falling.control_signal_n[i], o.strain,
                                                         o.hysteresis, &falling.state[i]);
        }
        falling.transitions = AnalyzeFallingTransitions(b.truth, model, o.strain, o.hysteresis, o.relative_tolerance);
        curves.push_back(std::move(curve));
        curves.push_back(std::move(falling));
        continue;
      }
      curves.push_back(std::move(curve));
    }
  }
  return curves;
}

}  // namespace famvr
