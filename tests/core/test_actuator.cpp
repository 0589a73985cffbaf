// Actuator model: docs/model.md section 2-4 anchors and invariants.

#include "core/actuator.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/pressure_inversion.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::kPulleyRadiusM;
using testing::kSupplyPressurePa;
using testing::LatexActuator;

TEST(Geometry, IdealFreeStrainMatchesModel) {
  const ActuatorGeometry g;
  EXPECT_NEAR(g.ideal_free_strain(), 0.34179, 1e-5);
  // E11 vanishes at eps_ideal.
  EXPECT_NEAR(IdealForce(g, 500e3, g.ideal_free_strain()), 0.0, 1e-9);
}

TEST(Geometry, VolumeAtRestIsCylinder) {
  const ActuatorGeometry g;
  const double cylinder = std::numbers::pi * g.r0_m * g.r0_m * g.l0_m;
  EXPECT_NEAR(g.Volume(0.0), cylinder, 1e-15 * cylinder);
}

TEST(Geometry, VirtualWorkPdVEqualsIdealForceTimesLength) {
  const ActuatorGeometry g;
  for (double p = 0.0; p <= 700e3; p += 50e3) {
    for (double eps = -0.2; eps <= 0.45; eps += 0.01) {
      const double lhs = p * g.VolumeStrainDerivative(eps);
      const double rhs = IdealForce(g, p, eps) * g.l0_m;
      EXPECT_NEAR(lhs, rhs, 1e-12 * std::max(1.0, std::abs(rhs))) << "P=" << p << " eps=" << eps;
    }
  }
}

TEST(Geometry, VolumeDerivativeMatchesVolumeByAutodiff) {
  const ActuatorGeometry g;
  using Jet = ceres::Jet<double, 1>;
  for (double eps = -0.2; eps <= 0.45; eps += 0.05) {
    const Jet v = g.Volume(Jet(eps, 0));
    EXPECT_NEAR(v.v[0], g.VolumeStrainDerivative(eps), 1e-15) << eps;
  }
}

TEST(Anchors, BlockedForceAt600kPa) { EXPECT_NEAR(LatexActuator().Force(kSupplyPressurePa, 0.0), 371.0, 0.1); }

TEST(Anchors, MaximumNoLoadRotationAt600kPa) {
  const Actuator actuator = LatexActuator();
  const double rotation_deg =
      actuator.FreeStrain(kSupplyPressurePa) * actuator.geometry().l0_m / kPulleyRadiusM * 180.0 / std::numbers::pi;
  EXPECT_NEAR(rotation_deg, 46.84, 0.02);
}

TEST(Anchors, FullThreeUnitBundleAt600kPaAndStrain015) {
  EXPECT_NEAR(3.0 * LatexActuator().Force(kSupplyPressurePa, 0.15), 403.9, 0.3);
}

TEST(CorrectedModel, BlockedForceAndFreeStrainAreReproduced) {
  const Actuator actuator = LatexActuator();
  for (double p = 10e3; p <= 700e3; p += 10e3) {
    EXPECT_NEAR(actuator.Force(p, 0.0), actuator.BlockedForce(p), 1e-9) << p;
    const ActuatorGeometry& g = actuator.geometry();
    const double at_free = CorrectedForce(g, p, actuator.FreeStrain(p), actuator.KappaF(p), actuator.KappaEps(p));
    EXPECT_NEAR(at_free, 0.0, 1e-9) << p;
    // The buckling rule makes the force exactly zero at and beyond eps_fit.
    EXPECT_EQ(actuator.Force(p, actuator.FreeStrain(p)), 0.0);
    EXPECT_EQ(actuator.Force(p, actuator.FreeStrain(p) + 0.01), 0.0);
  }
}

TEST(CorrectedModel, KappaDefinitionsE13E14) {
  const Actuator actuator = LatexActuator();
  const ActuatorGeometry& g = actuator.geometry();
  const double p = 300e3;
  EXPECT_NEAR(actuator.KappaF(p) * p * g.area_m2() * (g.a() - g.b()), actuator.BlockedForce(p), 1e-9);
  EXPECT_NEAR(actuator.KappaEps(p) * actuator.FreeStrain(p), g.ideal_free_strain(), 1e-14);
  // Limit at P = 0: F_fit'(0) / (pi r0^2 (a - b)).
  EXPECT_NEAR(actuator.KappaF(0.0), 6.877e-4 / (g.area_m2() * (g.a() - g.b())), 1e-12);
  EXPECT_NEAR(actuator.KappaF(1e-3), actuator.KappaF(0.0), 1e-9);
}

TEST(CorrectedModel, ExtensionRuleUsesUnitKappaEps) {
  const Actuator actuator = LatexActuator();
  const ActuatorGeometry& g = actuator.geometry();
  for (double p : {5e3, 100e3, 600e3}) {
    for (double eps : {-0.01, -0.1, -0.138}) {
      const double expected = actuator.KappaF(p) * IdealForce(g, p, eps);
      EXPECT_NEAR(actuator.Force(p, eps), expected, 1e-9 * expected);
    }
  }
  // Continuous at eps = 0 from both sides.
  EXPECT_NEAR(actuator.Force(200e3, -1e-12), actuator.Force(200e3, 1e-12), 1e-6);
}

TEST(CorrectedModel, NoForceWithoutPressure) {
  const Actuator actuator = LatexActuator();
  for (double eps : {-0.2, 0.0, 0.1}) {
    EXPECT_EQ(actuator.Force(0.0, eps), 0.0);
    EXPECT_EQ(actuator.Force(-5.0, eps), 0.0);
  }
}

// Tension only on the active branch (issue 29): beyond the fits' range F_fit(P) turns negative
// (the Latex fit's maximum is at P = 6.877e-4 / (2 1.156e-10) = 2.97 MPa, its zero at 5.95 MPa);
// the force is max(0, E15), at 100 MPa as at 1e12 Pa, with a derivative of 0 there.
TEST(CorrectedModel, NeverANegativeActiveForceBeyondTheFits) {
  const Actuator actuator = LatexActuator();
  EXPECT_LT(actuator.BlockedForce(100e6), 0.0);  // the fit itself: -1.09e6 N at 100 MPa
  for (double p : {6e6, 100e6, 1e12}) {
    for (double eps : {-0.1, 0.0, 0.1}) {
      EXPECT_EQ(actuator.Force(p, eps), 0.0) << p << " " << eps;
      double slope = 1.0;
      EXPECT_EQ(actuator.ForceAndPressureDerivative(p, eps, &slope), 0.0);
      EXPECT_EQ(slope, 0.0);
    }
  }
  // Below the zero of F_fit the force is E15 itself (positive).
  EXPECT_NEAR(actuator.Force(2e6, 0.0), actuator.BlockedForce(2e6), 1e-9 * actuator.BlockedForce(2e6));
  EXPECT_GT(actuator.Force(2e6, 0.0), 0.0);
}

// The stretched braid's limit (docs/model.md section 4): E7 falls to 0 at 1 - 1/cos(alpha0)
// = -0.1401; at eps_e, where E7 = 1 % of V(0), the FAM counts as empty.
// E26 (buckling): no force at or past the free strain, at any pressure and however far past it.
// E15 continued there is negative just past eps_fit (which the tension clamp would also zero),
// but positive again once 1 - kappa_eps eps < -sqrt(b / a): at 20 kPa (kappa_eps 16.5) from
// eps = 0.1, where only the buckling rule gives 0 (issue 29: the rule is not redundant).
TEST(CorrectedModel, BuckledAtAndFarPastTheFreeStrainAtEveryPressure) {
  const Actuator actuator = LatexActuator();
  for (double p_kpa : {5.0, 20.0, 50.0, 100.0, 300.0, 600.0}) {
    const double p = p_kpa * 1e3, free = actuator.FreeStrain(p);
    for (double f : {0.0, 0.01, 0.1, 0.3, 0.6, 0.95}) {
      const double strain = free + f * (1.0 - free);
      EXPECT_EQ(actuator.Force(p, strain), 0.0) << p_kpa << " kPa, eps " << strain;
    }
  }
  // The continued E15 the rule overrides is positive at 20 kPa, eps = 0.5 (so the check can fail).
  const double kappa = actuator.KappaEps(20e3), s = 1.0 - kappa * 0.5;
  EXPECT_GT(3.0 * s * s / std::pow(std::tan(actuator.geometry().alpha0_rad), 2) -
                1.0 / std::pow(std::sin(actuator.geometry().alpha0_rad), 2),
            0.0);
}

TEST(Geometry, EmptyStrainIsWhereTheVolumeFallsToOnePercent) {
  const Actuator actuator = LatexActuator();
  const ActuatorGeometry& g = actuator.geometry();
  EXPECT_NEAR(g.braid_limit_strain(), 1.0 - 1.0 / std::cos(28.7 * std::numbers::pi / 180.0), 1e-15);
  EXPECT_NEAR(g.braid_limit_strain(), -0.140061, 1e-6);
  EXPECT_NEAR(g.Volume(g.braid_limit_strain()), 0.0, 1e-18);
  const double eps_e = g.EmptyStrain();
  EXPECT_NEAR(g.Volume(eps_e), 0.01 * g.Volume(0.0), 1e-12 * g.Volume(0.0));
  // Near the limit dV/deps = pi r0^2 l0 2 / sin^2(alpha0): eps_e - limit ~ 0.01 V(0) / that slope.
  const double slope = g.area_m2() * g.l0_m * 2.0 * g.b();
  EXPECT_NEAR(eps_e - g.braid_limit_strain(), 0.01 * g.Volume(0.0) / slope, 2e-5);
  EXPECT_EQ(actuator.empty_strain(), eps_e);
}

TEST(UncorrectedModel, IsTheIdealForce) {
  const ActuatorGeometry g;
  const Actuator ideal = Actuator::Uncorrected(g);
  for (double p : {50e3, 600e3}) {
    EXPECT_NEAR(ideal.KappaF(p), 1.0, 1e-14);
    EXPECT_NEAR(ideal.KappaEps(p), 1.0, 1e-14);
    for (double eps : {-0.1, 0.0, 0.2, 0.3}) EXPECT_NEAR(ideal.Force(p, eps), IdealForce(g, p, eps), 1e-9);
    EXPECT_EQ(ideal.Force(p, 0.35), 0.0);
  }
  EXPECT_EQ(ideal.ThresholdPressure(0.3, 700e3), 0.0);
  EXPECT_TRUE(std::isinf(ideal.ThresholdPressure(0.35, 700e3)));
}

TEST(ThresholdPressure, IsWhereTheFreeStrainReachesTheStrain) {
  const Actuator actuator = LatexActuator();
  EXPECT_EQ(actuator.ThresholdPressure(0.0, 700e3), 0.0);
  EXPECT_EQ(actuator.ThresholdPressure(-0.1, 700e3), 0.0);
  for (double eps = 0.02; eps < 0.25; eps += 0.02) {  // eps_fit(700 kPa) = 0.2568
    const double p_th = actuator.ThresholdPressure(eps, 700e3);
    ASSERT_TRUE(std::isfinite(p_th)) << eps;
    EXPECT_NEAR(actuator.FreeStrain(p_th), eps, 1e-12) << eps;
    EXPECT_TRUE(actuator.Buckled(p_th * (1 - 1e-6), eps));
    EXPECT_FALSE(actuator.Buckled(p_th * (1 + 1e-6), eps));
  }
  EXPECT_TRUE(std::isinf(actuator.ThresholdPressure(actuator.FreeStrain(700e3) + 0.01, 700e3)));
}

TEST(PressureDerivative, AutodiffMatchesFiniteDifferences) {
  const Actuator actuator = LatexActuator();
  for (double p = 50e3; p <= 650e3; p += 50e3) {
    for (double eps : {-0.1, 0.0, 0.05, 0.15}) {
      if (actuator.Buckled(p * 0.999, eps)) continue;
      double dfdp = 0.0;
      const double f = actuator.ForceWithPressureDerivative(p, eps, &dfdp);
      EXPECT_DOUBLE_EQ(f, actuator.Force(p, eps));
      const double h = 1.0;  // Pa
      const double fd = (actuator.Force(p + h, eps) - actuator.Force(p - h, eps)) / (2 * h);
      EXPECT_NEAR(dfdp, fd, 1e-7 * std::abs(fd) + 1e-12) << p << " " << eps;
    }
  }
}

TEST(PressureDerivative, ClosedFormMatchesAutodiff) {
  // Two independent methods for dF/dP of E15: the hand-derived closed form (used by
  // the pressure solve) against forward-mode autodiff through the same force model,
  // over extension (kappa_eps = 1), contraction and pressures near the threshold.
  const Actuator actuator = LatexActuator();
  int compared = 0;
  for (double p = 10e3; p <= 700e3; p += 10e3) {
    for (double eps : {-0.15, -0.01, 0.0, 0.02, 0.1, 0.2, 0.3}) {
      double closed = -1.0, autodiff = -1.0;
      const double f = actuator.ForceAndPressureDerivative(p, eps, &closed);
      EXPECT_EQ(f, actuator.Force(p, eps)) << p << " " << eps;  // the same arithmetic as Force
      actuator.ForceWithPressureDerivative(p, eps, &autodiff);
      EXPECT_NEAR(closed, autodiff, 1e-12 * std::abs(autodiff) + 1e-18) << p << " " << eps;
      if (actuator.Buckled(p, eps)) {
        EXPECT_EQ(closed, 0.0);
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 70 * 7);
}

TEST(PressureInversion, RoundTripOverExtensionContractionAndBuckledRegion) {
  const Actuator actuator = LatexActuator();
  const double p_sys = kSupplyPressurePa;
  int reachable = 0, unreachable = 0;
  for (double eps = -0.2; eps <= 0.36; eps += 0.02) {
    for (int n = 1; n <= 3; ++n) {
      for (double p = 0.0; p <= 700e3; p += 25e3) {
        // Request the force the model gives at P (beyond P_sys: unreachable ones).
        const double requested = n * actuator.Force(p, eps);
        if (requested <= 0.0) continue;
        const PressureSolution s = SolvePressureForForce(actuator, requested, eps, n, p_sys);
        ASSERT_TRUE(std::isfinite(s.pressure_pa));
        ASSERT_GE(s.pressure_pa, 0.0);
        ASSERT_LE(s.pressure_pa, p_sys);
        if (s.reachable) {
          ++reachable;
          EXPECT_NEAR(n * actuator.Force(s.pressure_pa, eps), requested, 1e-9 * requested)
              << "eps=" << eps << " n=" << n << " P=" << p;
          // Smallest such pressure: a little less gives less force.
          EXPECT_LT(n * actuator.Force(s.pressure_pa * (1 - 1e-7), eps), requested);
        } else {
          ++unreachable;
          EXPECT_EQ(s.pressure_pa, p_sys);
          EXPECT_LT(n * actuator.Force(p_sys, eps), requested);
        }
      }
    }
  }
  EXPECT_GT(reachable, 500);
  EXPECT_GT(unreachable, 50);
}

TEST(PressureInversion, EdgeCases) {
  const Actuator actuator = LatexActuator();
  const double p_sys = kSupplyPressurePa;
  // Nothing asked: vent.
  EXPECT_EQ(SolvePressureForForce(actuator, 0.0, 0.1, 1, p_sys).pressure_pa, 0.0);
  EXPECT_EQ(SolvePressureForForce(actuator, -10.0, 0.1, 1, p_sys).pressure_pa, 0.0);
  // Strain at and beyond eps_fit(P_sys): buckled at every pressure, saturate.
  for (double eps : {actuator.FreeStrain(p_sys), actuator.FreeStrain(p_sys) + 0.05, 0.9}) {
    const PressureSolution s = SolvePressureForForce(actuator, 1.0, eps, 1, p_sys);
    EXPECT_EQ(s.pressure_pa, p_sys);
    EXPECT_FALSE(s.reachable);
  }
  // NaN request: never NaN out.
  const PressureSolution nan = SolvePressureForForce(actuator, std::nan(""), 0.1, 1, p_sys);
  EXPECT_EQ(nan.pressure_pa, 0.0);
  EXPECT_FALSE(nan.reachable);
  // Warm start far off still converges.
  const double f = actuator.Force(300e3, 0.1);
  const PressureSolution warm = SolvePressureForForce(actuator, f, 0.1, 1, p_sys, 599e3);
  EXPECT_NEAR(warm.pressure_pa, 300e3, 1e-4);
}

TEST(FitCurve, PolynomialAndLogarithmicWithDerivatives) {
  const std::array<double, 3> c{1.0, 2.0, 3.0};
  const FitCurve poly = FitCurve::Polynomial(c);
  EXPECT_DOUBLE_EQ(poly(2.0), 1.0 + 4.0 + 12.0);
  EXPECT_DOUBLE_EQ(poly.Derivative(2.0), 2.0 + 12.0);
  EXPECT_DOUBLE_EQ(poly.Scaled(2.0)(2.0), 34.0);
  const FitCurve log_fit = FitCurve::Logarithmic(0.3, 200e3);
  EXPECT_NEAR(log_fit(200e3), 0.3 * std::log(2.0), 1e-15);
  using Jet = ceres::Jet<double, 1>;
  const Jet y = log_fit(Jet(200e3, 0));
  EXPECT_NEAR(log_fit.Derivative(200e3), y.v[0], 1e-18);
  EXPECT_NEAR(log_fit.Scaled(1.1)(200e3), 1.1 * log_fit(200e3), 1e-15);
  EXPECT_THROW(FitCurve::Polynomial(std::span<const double>{}), std::invalid_argument);
  EXPECT_THROW(FitCurve::Logarithmic(0.3, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace famvr
