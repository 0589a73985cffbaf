// Prints the blocked force of the default Latex FAM at 600 kPa (docs/model.md section 3: 371 N)
// through the installed famvr::core.
#include <array>
#include <cstdio>

#include "core/actuator.h"

int main() {
  const std::array<double, 3> force{0.0, 6.877e-4, -1.156e-10};
  const std::array<double, 4> strain{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19};
  const famvr::Actuator fam(famvr::ActuatorGeometry{}, famvr::FitCurve::Polynomial(force),
                            famvr::FitCurve::Polynomial(strain));
  std::printf("%.3f\n", fam.Force(600e3, 0.0));
  return 0;
}
