#pragma once
// The controller's model of the actuator: modeling-error scenarios and the
// chatter-prevention safety factor c_SF (docs/model.md section 7).

#include <array>
#include <optional>
#include <string_view>

#include "core/actuator.h"

namespace famvr {

/// The eight scenarios of the study (Figures 6, 7).
enum class ModelScenario { kCorrected, kUncorrected, kOverBoth, kOverEps, kOverF, kUnderBoth, kUnderEps, kUnderF };

inline constexpr std::array<ModelScenario, 8> kAllScenarios = {
    ModelScenario::kCorrected, ModelScenario::kUncorrected, ModelScenario::kOverBoth, ModelScenario::kOverEps,
    ModelScenario::kOverF,     ModelScenario::kUnderBoth,   ModelScenario::kUnderEps, ModelScenario::kUnderF};

std::string_view ScenarioKey(ModelScenario scenario);  ///< "corrected", "over_eps", ...
std::optional<ModelScenario> ParseScenario(std::string_view key);

/// How the controller's model is built from the true actuator:
/// F_fit_c = s_F F_fit, eps_fit_c = s_eps c_SF eps_fit; `uncorrected` starts
/// from the ideal model E11 instead (its fits then take the same scales).
struct ControllerModelSpec {
  bool uncorrected = false;
  double s_F = 1.0;
  double s_eps = 1.0;
  double c_SF = 1.0;
  /// The controller's "resistance" (docs/model.md section 17): true ("modelled") keeps the
  /// actuator's resistive block in the model (X27, X28), false ("ignored") drops it (E23-E25).
  bool model_resistance = true;
};

/// The scales of a scenario's row in the table of docs/model.md section 7, with c_SF.
ControllerModelSpec SpecForScenario(ModelScenario scenario, double c_SF = 1.0);

/// The actuator the controller inverts.
Actuator BuildControllerModel(const Actuator& truth, const ControllerModelSpec& spec);

}  // namespace famvr
