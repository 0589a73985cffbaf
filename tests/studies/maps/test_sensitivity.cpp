// Sensitivities E29-E38 (docs/model.md sections 6, 8): closed form, ceres::Jet and central
// differences agree over the unbuckled grid; chain rules E37 = E33 E35, E38 = E34 E36;
// the fit derivatives match perturbing the Actuator's own fits (a separate code path).

#include "studies/maps/sensitivity.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "core/controller_model.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::kSupplyPressurePa;
using testing::LatexActuator;

Actuator LogStrainActuator() {  // a second fit family: eps_fit = c1 ln(1 + P / c2)
  const std::array<double, 3> force{0.0, 6.0e-4, -8.0e-11};
  return Actuator(ActuatorGeometry{}, FitCurve::Polynomial(force), FitCurve::Logarithmic(0.12, 1.5e5));
}

TEST(Sensitivity, ThreeMethodsAgreeOverTheUnbuckledGrid) {
  for (const Actuator& actuator :
       {LatexActuator(), LogStrainActuator(),
        BuildControllerModel(LatexActuator(), SpecForScenario(ModelScenario::kUncorrected))}) {
    SensitivityGridOptions grid;
    grid.pressure_min_pa = 25e3;
    grid.pressure_max_pa = kSupplyPressurePa;
    grid.pressure_points = 24;
    grid.strain_points = 40;
    const SensitivityGridResult result = ComputeSensitivityGrid(actuator, grid);
    ASSERT_GT(result.points.size(), 300u);
    EXPECT_GT(result.skipped_buckled, 0);  // the grid reaches into the buckled region and skips it
    EXPECT_LT(result.max_relative_disagreement, 1e-6)
        << "at P = " << result.worst_pressure_pa << " eps = " << result.worst_strain;
    for (const SensitivitySummary& s : result.points) {
      ASSERT_LT(s.strain, actuator.FreeStrain(s.pressure_pa));
      // Section 8: both fit sensitivities are positive (over-estimated fits over-predict force).
      EXPECT_GE(s.dF_dF_fit.analytic, 0.0);
      EXPECT_GE(s.dF_deps_fit.analytic, 0.0);
    }
  }
}

TEST(Sensitivity, ChainRulesE35E36) {
  const Actuator actuator = LatexActuator();
  const ActuatorGeometry& g = actuator.geometry();
  for (double p : {100e3, 300e3, 550e3}) {
    for (double eps : {0.0, 0.05, 0.08}) {
      const SensitivitySummary s = ComputeSensitivities(actuator, p, eps);
      EXPECT_NEAR(s.dF_dF_fit.analytic, s.dF_dkappa_F.analytic * ClosedFormDKappaFDFFit(g, p),
                  1e-12 * std::abs(s.dF_dF_fit.analytic) + 1e-15);
      EXPECT_NEAR(s.dF_deps_fit.analytic, s.dF_dkappa_eps.analytic * ClosedFormDKappaEpsDEpsFit(g, s.free_strain),
                  1e-10 * std::abs(s.dF_deps_fit.analytic) + 1e-12);
      EXPECT_NEAR(s.force_n, actuator.Force(p, eps), 1e-12 * s.force_n + 1e-12);
    }
  }
}

// dF/dF_fit and dF/deps_fit predict how the force of the Actuator itself changes when its
// fit is scaled (FitCurve::Scaled, Actuator::Force), a code path the sensitivity does not use.
TEST(Sensitivity, FitDerivativesPredictScaledFits) {
  const Actuator truth = LatexActuator();
  const double p = 300e3;
  const double eps = 0.15;
  const SensitivitySummary s = ComputeSensitivities(truth, p, eps);
  const double h = 1e-4;
  auto scaled = [&](double sF, double sEps) {
    return Actuator(truth.geometry(), truth.blocked_force_fit().Scaled(sF), truth.free_strain_fit().Scaled(sEps))
        .Force(p, eps);
  };
  const double dF_by_F = (scaled(1 + h, 1) - scaled(1 - h, 1)) / (2 * h);    // = F_fit dF/dF_fit
  const double dF_by_eps = (scaled(1, 1 + h) - scaled(1, 1 - h)) / (2 * h);  // = eps_fit dF/deps_fit
  EXPECT_NEAR(dF_by_F, s.blocked_force_n * s.dF_dF_fit.analytic, 1e-6 * std::abs(dF_by_F));
  EXPECT_NEAR(dF_by_eps, s.free_strain * s.dF_deps_fit.analytic, 1e-6 * std::abs(dF_by_eps));
  EXPECT_NEAR(s.ratio_eps_to_F_10pct, dF_by_eps / dF_by_F, 1e-6 * s.ratio_eps_to_F_10pct);
  // Section 8: the free-strain fit matters more than the force fit at this point.
  EXPECT_GT(s.ratio_eps_to_F_10pct, 1.0);
}

TEST(Sensitivity, BundlePressureSensitivitiesE29ToE32) {
  const Actuator actuator = LatexActuator();
  SensitivityOptions o;
  for (int n : {1, 2, 3}) {
    o.units = n;
    const SensitivitySummary s = ComputeSensitivities(actuator, 250e3, 0.1, o);
    const double dFdP = s.dF_dP.analytic;
    const double dFdPsys = ComputeSensitivities(actuator, kSupplyPressurePa, 0.1, o).dF_dP.analytic;
    EXPECT_NEAR(s.batch.dF_dP_act.analytic, n * dFdP, 1e-15);                               // E29
    EXPECT_EQ(s.batch.dF_dP_sys.finite_difference, 0.0);                                    // E30
    EXPECT_NEAR(s.orderly.dF_dP_act.autodiff, dFdP, 1e-12 * dFdP);                          // E31
    EXPECT_NEAR(s.orderly.dF_dP_sys.finite_difference, (n - 1) * dFdPsys, 1e-6 * dFdPsys);  // E32
    EXPECT_LT(s.max_relative_disagreement, 1e-6);
  }
}

TEST(Sensitivity, RejectsPointsOutsideTheDomain) {
  const Actuator actuator = LatexActuator();
  EXPECT_FALSE(InSensitivityDomain(actuator, 100e3, 0.2, kSupplyPressurePa));  // eps_fit(100 kPa) ~ 0.092: buckled
  EXPECT_THROW(ComputeSensitivities(actuator, 100e3, 0.2), std::invalid_argument);
  EXPECT_THROW(ComputeSensitivities(actuator, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeSensitivities(actuator, 300e3, -0.01), std::invalid_argument);
  EXPECT_THROW(ComputeSensitivities(actuator, 700e3, 0.1), std::invalid_argument);  // above P_sys
  EXPECT_THROW(ComputeSensitivities(actuator, std::nan(""), 0.1), std::invalid_argument);
}

TEST(Sensitivity, DisagreementMeasure) {
  EXPECT_EQ((DerivativeEstimates{0.0, 0.0, 0.0}).MaxRelativeDisagreement(), 0.0);
  EXPECT_NEAR((DerivativeEstimates{1.0, 1.0, 1.1}).MaxRelativeDisagreement(), 0.1 / 1.1, 1e-15);
  EXPECT_NEAR((DerivativeEstimates{-2.0, -2.0, 0.0}).MaxRelativeDisagreement(), 1.0, 1e-15);
}

}  // namespace
}  // namespace famvr
