#include "core/actuator.h"

#include <ceres/jet.h>

#include <array>

#include "core/root_finding.h"

namespace famvr {

const Actuator& Actuator::Default() {
  static const Actuator actuator(ActuatorGeometry{}, FitCurve(), FitCurve());
  return actuator;
}

Actuator Actuator::Uncorrected(const ActuatorGeometry& g) {
  // F_fit = P pi r0^2 (a - b) gives kappa_F = 1 (E13); eps_fit = eps_ideal gives kappa_eps = 1 (E14).
  const std::array<double, 2> force{0.0, g.area_m2() * (g.a() - g.b())};
  const std::array<double, 1> strain{g.ideal_free_strain()};
  return Actuator(g, FitCurve::Polynomial(force), FitCurve::Polynomial(strain));
}

double Actuator::ForceWithPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const {
  using Jet = ceres::Jet<double, 1>;
  const Jet force = Force(Jet(pressure_pa, 0), Jet(strain));
  if (dforce_dpressure != nullptr) *dforce_dpressure = force.v[0];
  return force.a;
}

double Actuator::ThresholdPressure(double strain, double p_max_pa) const {
  if (strain <= 0.0 || FreeStrain(0.0) > strain) return 0.0;
  if (!(FreeStrain(p_max_pa) > strain)) return std::numeric_limits<double>::infinity();
  // eps_fit(P) - eps is increasing, negative at 0 and positive at p_max.
  RootOptions options;
  options.x_relative_tolerance = 1e-14;
  const RootResult root = SafeguardedNewton(
      [&](double p, double* dfdp) {
        *dfdp = free_strain_.Derivative(p);
        return FreeStrain(p) - strain;
      },
      0.0, p_max_pa, 0.5 * p_max_pa, options);
  return root.x;
}

std::optional<MonotoneViolation> NetForceMonotoneViolation(const Actuator& actuator, double p_sys_pa, double strain_min,
                                                           double strain_max) {
  constexpr int kPressures = 200, kStrains = 101;
  const double dp = p_sys_pa / kPressures;
  for (int j = 0; j < kStrains; ++j) {
    const double strain = strain_min + (strain_max - strain_min) * j / (kStrains - 1);
    double previous = actuator.Force(0.0, strain);
    for (int i = 1; i <= kPressures; ++i) {
      const double p = i * dp;
      const double force = actuator.Force(p, strain);
      // Relative slack for round-off of equal forces.
      if (force < previous - 1e-12 * std::max(1.0, std::abs(previous))) return MonotoneViolation{p, strain, dp};
      previous = force;
    }
  }
  return std::nullopt;
}

}  // namespace famvr
