#include "core/actuator.h"

#include <ceres/jet.h>

#include <array>
#include <span>

#include "core/root_finding.h"

namespace famvr {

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

namespace {

/// y(P) and dy/dP of a fit in one pass. For a polynomial the value is Horner's
/// y = (...(c_{n-1} p + c_{n-2}) p + ...) + c_0, the same arithmetic as FitCurve's
/// operator(), with the derivative carried along (dy = dy p + y before each step).
double ValueAndSlope(const FitCurve& fit, double p, double* slope) {
  if (fit.model() != FitModel::kPolynomial) {
    *slope = fit.Derivative(p);
    return fit(p);
  }
  const std::span<const double> c = fit.coefficients();
  double y = c[c.size() - 1];
  double dy = 0.0;
  for (size_t k = c.size() - 1; k-- > 0;) {
    dy = dy * p + y;
    y = y * p + c[k];
  }
  *slope = dy;
  return y;
}

}  // namespace

double Actuator::ForceAndPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const {
  if (dforce_dpressure != nullptr) *dforce_dpressure = 0.0;
  if (!(pressure_pa > 0.0)) return 0.0;  // E26: not pressurized
  double dfree_strain_dp = 0.0, dblocked_force_dp = 0.0;
  const double free_strain = ValueAndSlope(free_strain_, pressure_pa, &dfree_strain_dp);        // eps_fit(P)
  if (!(strain < free_strain)) return 0.0;                                                      // E26: buckled
  const double blocked_force = ValueAndSlope(blocked_force_, pressure_pa, &dblocked_force_dp);  // F_fit(P)
  // E15 with the arithmetic of AtPressure and Force (so F equals Force(P, eps) bit for bit).
  const double force_scale_n = blocked_force * inverse_a_minus_b_;
  const double kappa_eps = ideal_free_strain_ / free_strain;
  const double s = strain < 0.0 ? 1.0 - strain : 1.0 - kappa_eps * strain;
  const double shape = a_ * s * s - b_;
  if (dforce_dpressure != nullptr) {
    const double ds_dp =
        strain < 0.0 ? 0.0 : ideal_free_strain_ * strain * dfree_strain_dp / (free_strain * free_strain);
    *dforce_dpressure = dblocked_force_dp * inverse_a_minus_b_ * shape + force_scale_n * 2.0 * a_ * s * ds_dp;
  }
  return force_scale_n * shape;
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

}  // namespace famvr
