#pragma once
// Force sensitivities of the FAM model (docs/model.md section 8, E33-E38) and of the
// bundle force to its pressures (section 6, E29-E32), each computed three ways:
// closed form, forward-mode automatic differentiation (ceres::Jet) of the templated
// force model of core/actuator.h, and central finite differences.

#include <string>
#include <vector>

#include "core/actuator.h"

namespace famvr {

/// One derivative by three independent methods.
struct DerivativeEstimates {
  double analytic = 0.0;
  double autodiff = 0.0;
  double finite_difference = 0.0;
  /// max over pairs |x - y| / max(|analytic|, |autodiff|, |finite_difference|); 0 when all are 0.
  double MaxRelativeDisagreement() const;
};

/// dF/dkappa_F = P pi r0^2 (a (1 - kappa_eps eps)^2 - b)   (E33)
double ClosedFormDForceDKappaF(const ActuatorGeometry& g, double pressure_pa, double strain, double kappa_eps);
/// dF/dkappa_eps = -2 a eps kappa_F P pi r0^2 (1 - kappa_eps eps)   (E34)
double ClosedFormDForceDKappaEps(const ActuatorGeometry& g, double pressure_pa, double strain, double kappa_F,
                                 double kappa_eps);
/// dkappa_F/dF_fit = 1 / (P pi r0^2 (a - b))   (E35)
double ClosedFormDKappaFDFFit(const ActuatorGeometry& g, double pressure_pa);
/// dkappa_eps/deps_fit = -eps_ideal / eps_fit^2   (E36)
double ClosedFormDKappaEpsDEpsFit(const ActuatorGeometry& g, double free_strain);
/// dF/dF_fit = (a (1 - kappa_eps eps)^2 - b) / (a - b)   (E37) = E33 * E35
double ClosedFormDForceDFFit(const ActuatorGeometry& g, double strain, double kappa_eps);
/// dF/deps_fit = 2 a eps kappa_F P pi r0^2 (1 - kappa_eps eps) eps_ideal / eps_fit^2   (E38) = E34 * E36
double ClosedFormDForceDEpsFit(const ActuatorGeometry& g, double pressure_pa, double strain, double kappa_F,
                               double kappa_eps, double free_strain);
/// dF/dP of E15 with kappa_F(P), kappa_eps(P) from the fits (E13, E14), unbuckled, eps >= 0:
/// F = F_fit/(a-b) (a s^2 - b), s = 1 - eps_ideal eps / eps_fit, so
/// dF/dP = F_fit'/(a-b) (a s^2 - b) + F_fit/(a-b) 2 a s eps_ideal eps eps_fit' / eps_fit^2.
double ClosedFormDForceDPressure(const Actuator& actuator, double pressure_pa, double strain);

struct SensitivityOptions {
  double supply_pressure_pa = 600e3;  ///< P_sys, for the orderly dF/dP_sys (E32)
  int units = 3;                      ///< n, active MUs of the bundle (E29-E32)
  double fd_relative_step = 1e-5;     ///< central-difference step, relative to the parameter
};

/// Bundle pressure sensitivities (E29-E32) of one scheme, n MUs active at P_act = P.
struct BundlePressureSensitivity {
  DerivativeEstimates dF_dP_act;  ///< [N/Pa]
  DerivativeEstimates dF_dP_sys;  ///< [N/Pa]
};

/// Everything `famvr sensitivity` reports at one (P, eps).
struct SensitivitySummary {
  double pressure_pa = 0.0;
  double strain = 0.0;
  double force_n = 0.0;          ///< F(P, eps)
  double blocked_force_n = 0.0;  ///< F_fit(P)
  double free_strain = 0.0;      ///< eps_fit(P)
  double kappa_F = 0.0;
  double kappa_eps = 0.0;
  DerivativeEstimates dF_dkappa_F;    ///< [N]      E33
  DerivativeEstimates dF_dkappa_eps;  ///< [N]      E34
  DerivativeEstimates dF_dF_fit;      ///< [N/N]    E37
  DerivativeEstimates dF_deps_fit;    ///< [N]      E38
  DerivativeEstimates dF_dP;          ///< [N/Pa]   one FAM
  int units = 0;
  double supply_pressure_pa = 0.0;
  BundlePressureSensitivity batch;    ///< E29, E30
  BundlePressureSensitivity orderly;  ///< E31, E32
  /// (0.1 eps_fit dF/deps_fit) / (0.1 F_fit dF/dF_fit), closed forms (section 8).
  double ratio_eps_to_F_10pct = 0.0;
  /// Largest MaxRelativeDisagreement of all the derivatives above.
  double max_relative_disagreement = 0.0;
};

/// The sensitivities are defined for 0 < P <= P_sys and 0 <= eps < eps_fit(P) (unbuckled,
/// contraction: E33-E38 are derivatives of E15, which the extension rule replaces for eps < 0).
bool InSensitivityDomain(const Actuator& actuator, double pressure_pa, double strain, double supply_pressure_pa);

/// Throws std::invalid_argument outside InSensitivityDomain.
SensitivitySummary ComputeSensitivities(const Actuator& actuator, double pressure_pa, double strain,
                                        const SensitivityOptions& options = {});

/// Grid study: every (P, eps) of the grid inside the domain.
struct SensitivityGridOptions {
  SensitivityOptions point;
  double pressure_min_pa = 50e3;
  double pressure_max_pa = 600e3;
  int pressure_points = 23;
  int strain_points = 41;  ///< eps from 0 to max eps_fit over the pressures, buckled points skipped
};

struct SensitivityGridResult {
  std::vector<SensitivitySummary> points;
  double max_relative_disagreement = 0.0;
  double worst_pressure_pa = 0.0;  ///< where the disagreement is largest
  double worst_strain = 0.0;
  int skipped_buckled = 0;  ///< grid points outside the domain (or whose difference stencil leaves it)
};

SensitivityGridResult ComputeSensitivityGrid(const Actuator& actuator, const SensitivityGridOptions& options);

}  // namespace famvr
