#pragma once
// JSON of a transition analysis (docs/model.md section 9), shared by the transition-map
// and control-map commands.

#include <nlohmann/json.hpp>

#include "studies/maps/transition_map.h"

namespace famvr::commands {

/// {"from", "to", "control_signal_N", "force_before_N", "force_after_N", "jump_N", "dwell_width_N",
///  "pressure_after_Pa", "discontinuity_type", "direction"}
nlohmann::json TransitionJson(const MapTransition& t);

/// {"discontinuity_type", "direction", "effect", "controller_unit_force_N", "true_unit_force_N",
///  "full_bundle_force_N", "onset_force_N", "transitions": [...]}
nlohmann::json TransitionAnalysisJson(const TransitionAnalysis& a);

}  // namespace famvr::commands
