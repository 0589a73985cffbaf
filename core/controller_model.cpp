#include "core/controller_model.h"

namespace famvr {

namespace {
struct ScenarioRow {
  ModelScenario scenario;
  std::string_view key;
  bool uncorrected;
  double s_F;
  double s_eps;
};
// docs/model.md section 7.
constexpr std::array<ScenarioRow, 8> kScenarioTable = {{
    {ModelScenario::kCorrected, "corrected", false, 1.0, 1.0},
    {ModelScenario::kUncorrected, "uncorrected", true, 1.0, 1.0},
    {ModelScenario::kOverBoth, "over_both", false, 1.1, 1.1},
    {ModelScenario::kOverEps, "over_eps", false, 1.0, 1.1},
    {ModelScenario::kOverF, "over_F", false, 1.1, 1.0},
    {ModelScenario::kUnderBoth, "under_both", false, 0.9, 0.9},
    {ModelScenario::kUnderEps, "under_eps", false, 1.0, 0.9},
    {ModelScenario::kUnderF, "under_F", false, 0.9, 1.0},
}};

const ScenarioRow& Row(ModelScenario scenario) {
  for (const ScenarioRow& row : kScenarioTable) {
    if (row.scenario == scenario) return row;
  }
  return kScenarioTable[0];
}
}  // namespace

std::string_view ScenarioKey(ModelScenario scenario) { return Row(scenario).key; }

std::optional<ModelScenario> ParseScenario(std::string_view key) {
  for (const ScenarioRow& row : kScenarioTable) {
    if (row.key == key) return row.scenario;
  }
  return std::nullopt;
}

ControllerModelSpec SpecForScenario(ModelScenario scenario, double c_SF) {
  const ScenarioRow& row = Row(scenario);
  return ControllerModelSpec{row.uncorrected, row.s_F, row.s_eps, c_SF};
}

Actuator BuildControllerModel(const Actuator& truth, const ControllerModelSpec& spec) {
  const Actuator base = spec.uncorrected ? Actuator::Uncorrected(truth.geometry()) : truth;
  const Actuator model(base.geometry(), base.blocked_force_fit().Scaled(spec.s_F),
                       base.free_strain_fit().Scaled(spec.s_eps * spec.c_SF));
  // Section 17: the modelled resistance R_c uses the model's own free strain (X27, X28).
  if (spec.model_resistance && truth.resistive()) return model.WithResistance(truth.resistive_parameters());
  return model;
}

}  // namespace famvr
