#include "studies/maps/sensitivity.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/recruitment.h"

namespace famvr {

double DerivativeEstimates::MaxRelativeDisagreement() const {
  // Non-finite estimates agree on nothing: NaN, never a small number (issue 13).
  if (!std::isfinite(analytic) || !std::isfinite(autodiff) || !std::isfinite(finite_difference)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double scale = std::max({std::abs(analytic), std::abs(autodiff), std::abs(finite_difference)});
  if (scale == 0.0) return 0.0;
  const double spread = std::max(
      {std::abs(analytic - autodiff), std::abs(analytic - finite_difference), std::abs(autodiff - finite_difference)});
  return spread / scale;
}

double ClosedFormDForceDKappaF(const ActuatorGeometry& g, double p, double eps, double kappa_eps) {
  const double s = 1.0 - kappa_eps * eps;
  return p * g.area_m2() * (g.a() * s * s - g.b());
}

double ClosedFormDForceDKappaEps(const ActuatorGeometry& g, double p, double eps, double kappa_F, double kappa_eps) {
  return -2.0 * g.a() * eps * kappa_F * p * g.area_m2() * (1.0 - kappa_eps * eps);
}

double ClosedFormDKappaFDFFit(const ActuatorGeometry& g, double p) { return 1.0 / (p * g.area_m2() * (g.a() - g.b())); }

double ClosedFormDKappaEpsDEpsFit(const ActuatorGeometry& g, double free_strain) {
  return -g.ideal_free_strain() / (free_strain * free_strain);
}

double ClosedFormDForceDFFit(const ActuatorGeometry& g, double eps, double kappa_eps) {
  const double s = 1.0 - kappa_eps * eps;
  return (g.a() * s * s - g.b()) / (g.a() - g.b());
}

double ClosedFormDForceDEpsFit(const ActuatorGeometry& g, double p, double eps, double kappa_F, double kappa_eps,
                               double free_strain) {
  return 2.0 * g.a() * eps * kappa_F * p * g.area_m2() * (1.0 - kappa_eps * eps) * g.ideal_free_strain() /
         (free_strain * free_strain);
}

double ClosedFormDForceDPressure(const Actuator& actuator, double p, double eps) {
  if (actuator.Buckled(p, eps)) return 0.0;
  const ActuatorGeometry& g = actuator.geometry();
  const double a = g.a();
  const double b = g.b();
  const double f_fit = actuator.BlockedForce(p);
  const double df_fit = actuator.blocked_force_fit().Derivative(p);
  const double e_fit = actuator.FreeStrain(p);
  const double de_fit = actuator.free_strain_fit().Derivative(p);
  const double e_ideal = g.ideal_free_strain();
  if (eps < 0.0) {  // extension rule: kappa_eps = 1, F = F_fit/(a-b) (a (1-eps)^2 - b)
    const double s = 1.0 - eps;
    return df_fit / (a - b) * (a * s * s - b);
  }
  const double s = 1.0 - e_ideal * eps / e_fit;
  return df_fit / (a - b) * (a * s * s - b) + f_fit / (a - b) * 2.0 * a * s * e_ideal * eps * de_fit / (e_fit * e_fit);
}

bool InSensitivityDomain(const Actuator& actuator, double p, double eps, double p_sys) {
  return std::isfinite(p) && std::isfinite(eps) && p > 0.0 && p <= p_sys && eps >= 0.0 && !actuator.Buckled(p, eps);
}

namespace {

using Jet2 = ceres::Jet<double, 2>;

// Central difference (f(x + h) - f(x - h)) / 2h with h = step * |x|.
template <typename Fn>
double CentralDifference(Fn&& f, double x, double relative_step) {
  const double h = relative_step * std::max(std::abs(x), 1e-300);
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

// Bundle of n MUs (batch: n at P_act; orderly: n-1 at P_sys, one at P_act), E27/E28.
BundleCommand BundleAt(RecruitmentScheme scheme, int n, double p_act, double p_sys) {
  BundleCommand c;
  c.active_units = n;
  c.controlled_units = scheme == RecruitmentScheme::kBatch ? n : 1;
  c.supply_units = scheme == RecruitmentScheme::kBatch ? 0 : n - 1;
  c.controlled_pressure_pa = p_act;
  c.supply_pressure_pa = p_sys;
  return c;
}

BundlePressureSensitivity BundleSensitivity(const Actuator& actuator, RecruitmentScheme scheme, double p, double eps,
                                            const SensitivityOptions& o) {
  const int n = o.units;
  const double p_sys = o.supply_pressure_pa;
  const BundleCommand command = BundleAt(scheme, n, p, p_sys);
  BundlePressureSensitivity s;
  // Closed forms E29-E32: batch n dF/dP, 0; orderly dF/dP, (n-1) dF/dP(P_sys).
  s.dF_dP_act.analytic = command.controlled_units * ClosedFormDForceDPressure(actuator, p, eps);
  s.dF_dP_sys.analytic = command.supply_units * ClosedFormDForceDPressure(actuator, p_sys, eps);
  // Automatic differentiation of n_c F(P_act) + n_s F(P_sys) (templated Actuator::Force).
  const Jet2 p_act_jet(p, 0);
  const Jet2 p_sys_jet(p_sys, 1);
  const Jet2 eps_jet(eps);
  Jet2 bundle = double(command.controlled_units) * actuator.Force(p_act_jet, eps_jet);
  if (command.supply_units > 0) bundle += double(command.supply_units) * actuator.Force(p_sys_jet, eps_jet);
  s.dF_dP_act.autodiff = bundle.v[0];
  s.dF_dP_sys.autodiff = bundle.v[1];
  // Central differences of the core bundle force (BundleForce, E27/E28).
  s.dF_dP_act.finite_difference = CentralDifference(
      [&](double x) { return BundleForce(actuator, BundleAt(scheme, n, x, p_sys), eps); }, p, o.fd_relative_step);
  s.dF_dP_sys.finite_difference = CentralDifference(
      [&](double x) { return BundleForce(actuator, BundleAt(scheme, n, p, x), eps); }, p_sys, o.fd_relative_step);
  return s;
}

}  // namespace

SensitivitySummary ComputeSensitivities(const Actuator& actuator, double p, double eps, const SensitivityOptions& o) {
  if (!InSensitivityDomain(actuator, p, eps, o.supply_pressure_pa)) {
    throw std::invalid_argument(
        "sensitivities need 0 < P <= P_sys and 0 <= eps < eps_fit(P) (unbuckled); got P = " + std::to_string(p) +
        " Pa, eps = " + std::to_string(eps) + ", eps_fit(P) = " + std::to_string(actuator.FreeStrain(p)));
  }
  if (o.units < 1) throw std::invalid_argument("units must be >= 1");
  const ActuatorGeometry& g = actuator.geometry();
  SensitivitySummary s;
  s.pressure_pa = p;
  s.strain = eps;
  s.force_n = actuator.Force(p, eps);
  s.blocked_force_n = actuator.BlockedForce(p);
  s.free_strain = actuator.FreeStrain(p);
  s.kappa_F = actuator.KappaF(p);
  s.kappa_eps = actuator.KappaEps(p);
  s.units = o.units;
  s.supply_pressure_pa = o.supply_pressure_pa;
  const double kF = s.kappa_F;
  const double kE = s.kappa_eps;
  const double h = o.fd_relative_step;

  // Closed forms E33, E34, E37 (= E33 E35), E38 (= E34 E36).
  s.dF_dkappa_F.analytic = ClosedFormDForceDKappaF(g, p, eps, kE);
  s.dF_dkappa_eps.analytic = ClosedFormDForceDKappaEps(g, p, eps, kF, kE);
  s.dF_dF_fit.analytic = ClosedFormDForceDFFit(g, eps, kE);
  s.dF_deps_fit.analytic = ClosedFormDForceDEpsFit(g, p, eps, kF, kE, s.free_strain);
  s.dF_dP.analytic = ClosedFormDForceDPressure(actuator, p, eps);

  // ceres::Jet through the templated E15 (CorrectedForce) and its fit-value form (ForceFromFitValues).
  const Jet2 p_jet(p);
  const Jet2 eps_jet(eps);
  const Jet2 by_kappa = CorrectedForce(g, p_jet, eps_jet, Jet2(kF, 0), Jet2(kE, 1));
  s.dF_dkappa_F.autodiff = by_kappa.v[0];
  s.dF_dkappa_eps.autodiff = by_kappa.v[1];
  const Jet2 by_fit = ForceFromFitValues(g, p_jet, eps_jet, Jet2(s.blocked_force_n, 0), Jet2(s.free_strain, 1));
  s.dF_dF_fit.autodiff = by_fit.v[0];
  s.dF_deps_fit.autodiff = by_fit.v[1];
  double dFdP = 0.0;
  actuator.ForceWithPressureDerivative(p, eps, &dFdP);
  s.dF_dP.autodiff = dFdP;

  // Central differences of the same double-valued models.
  s.dF_dkappa_F.finite_difference =
      CentralDifference([&](double x) { return CorrectedForce(g, p, eps, x, kE); }, kF, h);
  s.dF_dkappa_eps.finite_difference =
      CentralDifference([&](double x) { return CorrectedForce(g, p, eps, kF, x); }, kE, h);
  s.dF_dF_fit.finite_difference = CentralDifference(
      [&](double x) { return ForceFromFitValues(g, p, eps, x, s.free_strain); }, s.blocked_force_n, h);
  s.dF_deps_fit.finite_difference = CentralDifference(
      [&](double x) { return ForceFromFitValues(g, p, eps, s.blocked_force_n, x); }, s.free_strain, h);
  s.dF_dP.finite_difference = CentralDifference([&](double x) { return actuator.Force(x, eps); }, p, h);

  s.batch = BundleSensitivity(actuator, RecruitmentScheme::kBatch, p, eps, o);
  s.orderly = BundleSensitivity(actuator, RecruitmentScheme::kOrderly, p, eps, o);

  const double df_change = 0.1 * s.blocked_force_n * s.dF_dF_fit.analytic;
  const double deps_change = 0.1 * s.free_strain * s.dF_deps_fit.analytic;
  s.ratio_eps_to_F_10pct = deps_change / df_change;

  for (const DerivativeEstimates* d :
       {&s.dF_dkappa_F, &s.dF_dkappa_eps, &s.dF_dF_fit, &s.dF_deps_fit, &s.dF_dP, &s.batch.dF_dP_act,
        &s.batch.dF_dP_sys, &s.orderly.dF_dP_act, &s.orderly.dF_dP_sys}) {
    const double disagreement = d->MaxRelativeDisagreement();
    s.max_relative_disagreement = std::isnan(disagreement) || std::isnan(s.max_relative_disagreement)
                                      ? std::numeric_limits<double>::quiet_NaN()
                                      : std::max(s.max_relative_disagreement, disagreement);
  }
  return s;
}

SensitivityGridResult ComputeSensitivityGrid(const Actuator& actuator, const SensitivityGridOptions& o) {
  if (o.pressure_points < 1 || o.strain_points < 2 || !(o.pressure_min_pa > 0.0) ||
      !(o.pressure_max_pa >= o.pressure_min_pa)) {
    throw std::invalid_argument("sensitivity grid: need pressure_points >= 1, strain_points >= 2, 0 < p_min <= p_max");
  }
  SensitivityGridResult result;
  double strain_max = 0.0;
  auto pressure_at = [&](int i) {
    return o.pressure_points == 1
               ? o.pressure_min_pa
               : o.pressure_min_pa + (o.pressure_max_pa - o.pressure_min_pa) * i / (o.pressure_points - 1);
  };
  for (int i = 0; i < o.pressure_points; ++i) strain_max = std::max(strain_max, actuator.FreeStrain(pressure_at(i)));
  for (int i = 0; i < o.pressure_points; ++i) {
    const double p = pressure_at(i);
    for (int j = 0; j < o.strain_points; ++j) {
      const double eps = strain_max * j / (o.strain_points - 1);
      // Skip buckled points and those whose difference stencil would cross the buckling boundary.
      if (!InSensitivityDomain(actuator, p, eps, o.point.supply_pressure_pa) ||
          actuator.Buckled(p * (1.0 - 2.0 * o.point.fd_relative_step), eps)) {
        ++result.skipped_buckled;
        continue;
      }
      SensitivitySummary s = ComputeSensitivities(actuator, p, eps, o.point);
      if (!(s.max_relative_disagreement <= result.max_relative_disagreement) || result.points.empty()) {
        result.max_relative_disagreement = s.max_relative_disagreement;
        result.worst_pressure_pa = p;
        result.worst_strain = eps;
      }
      result.points.push_back(s);
    }
  }
  return result;
}

}  // namespace famvr
