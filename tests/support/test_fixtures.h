#pragma once
// The default Latex actuator of docs/model.md section 3, built in code so core tests
// do not depend on file loading.

#include <array>
#include <nlohmann/json.hpp>

#include "core/actuator.h"

namespace famvr::testing {

inline Actuator LatexActuator() {
  const std::array<double, 3> force{0.0, 6.877e-4, -1.156e-10};
  const std::array<double, 4> strain{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19};
  return Actuator(ActuatorGeometry{}, FitCurve::Polynomial(force), FitCurve::Polynomial(strain));
}

/// A short lift 0 -> 42 deg (crosses two recruitment transitions, docs/model.md
/// section 10) with the under_eps controller, which chatters at c_SF = 1: the
/// base study of the tuning tests.
inline nlohmann::json ShortUnderEpsLiftStudy() {
  return {{"scheme", "batch"},
          {"controller", {{"scenario", "under_eps"}, {"c_SF", 1.0}}},
          {"trajectory",
           {{"theta_start_deg", 0},
            {"theta_end_deg", 42},
            {"duration_s", 2},
            {"hold_before_s", 0.2},
            {"hold_after_s", 0.5}}}};
}

inline constexpr double kSupplyPressurePa = 600e3;
inline constexpr double kPulleyRadiusM = 0.05;

}  // namespace famvr::testing
