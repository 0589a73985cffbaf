#include "studies/commands/transition_output.h"

#include <string>

namespace famvr::commands {

nlohmann::json TransitionJson(const MapTransition& t) {
  return {{"from", t.from_state},
          {"to", t.to_state},
          {"control_signal_N", t.control_signal_n},
          {"force_before_N", t.force_before_n},
          {"force_after_N", t.force_after_n},
          {"jump_N", t.jump_n},
          {"dwell_width_N", t.dwell_width_n},
          {"pressure_after_Pa", t.pressure_after_pa},
          {"discontinuity_type", std::string(DiscontinuityTypeName(t.type))},
          {"direction", std::string(JumpDirectionName(t.direction))}};
}

nlohmann::json TransitionAnalysisJson(const TransitionAnalysis& a) {
  nlohmann::json transitions = nlohmann::json::array();
  for (const MapTransition& t : a.transitions) transitions.push_back(TransitionJson(t));
  return {{"discontinuity_type", std::string(DiscontinuityTypeName(a.type))},
          {"direction", std::string(JumpDirectionName(a.direction))},
          {"effect", a.effect},
          {"controller_unit_force_N", a.controller_unit_force_n},
          {"true_unit_force_N", a.true_unit_force_n},
          {"full_bundle_force_N", a.full_bundle_force_n},
          {"onset_force_N", a.onset_force_n},
          {"transitions", transitions}};
}

}  // namespace famvr::commands
