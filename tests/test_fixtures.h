#pragma once
// The default Latex actuator of MODEL.md section 3, built in code so core tests
// do not depend on file loading.

#include <array>

#include "core/actuator.h"

namespace famvr::testing {

inline Actuator LatexActuator() {
  const std::array<double, 3> force{0.0, 6.877e-4, -1.156e-10};
  const std::array<double, 4> strain{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19};
  return Actuator(ActuatorGeometry{}, FitCurve::Polynomial(force), FitCurve::Polynomial(strain));
}

inline constexpr double kSupplyPressurePa = 600e3;
inline constexpr double kPulleyRadiusM = 0.05;

}  // namespace famvr::testing
