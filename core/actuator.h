#pragma once
// McKibben fluidic artificial muscle (FAM): geometry, volume and force model.
// docs/model.md sections 2 and 4, equations E7, E8, E11-E15, E22, E26.

#include <cmath>
#include <limits>
#include <numbers>

#include "core/fit_curve.h"

namespace famvr {

/// Resting geometry of one FAM (Table 1 of the study).
struct ActuatorGeometry {
  double l0_m = 0.16;                                   ///< resting length l0
  double r0_m = 0.00635;                                ///< resting radius r0
  double alpha0_rad = 28.7 * std::numbers::pi / 180.0;  ///< resting braid angle alpha0

  /// a = 3 / tan^2(alpha0)   (E12)
  double a() const {
    const double t = std::tan(alpha0_rad);
    return 3.0 / (t * t);
  }
  /// b = 1 / sin^2(alpha0)   (E12)
  double b() const {
    const double s = std::sin(alpha0_rad);
    return 1.0 / (s * s);
  }
  /// The strain range the engine accepts, kMinStrain < eps < kMaxStrain (docs/input_ranges.md):
  /// eps < 1 keeps the length l0 (1 - eps) positive; eps > -0.5 bounds the extension
  /// (stretched to at most 1.5 l0). The inextensible braid would stop at
  /// 1 - 1 / cos(alpha0) = -0.14, but the study's own Figure 10 lift stretches the - bundle
  /// to -0.23 under the extension rule of docs/model.md section 2, so the bound is looser.
  static constexpr double kMinStrain = -0.5;
  static constexpr double kMaxStrain = 1.0;
  /// The braid's geometric limit 1 - 1 / cos(alpha0), where E7 reaches 0 (the braid straight,
  /// -0.1401 for alpha0 = 28.7 deg).
  double braid_limit_strain() const { return 1.0 - 1.0 / std::cos(alpha0_rad); }
  /// The fraction of V(0) below which a stretched FAM counts as empty (docs/model.md section 4).
  static constexpr double kEmptyVolumeFraction = 0.01;
  /// eps_e: the strain (just above braid_limit_strain) where E7 falls to kEmptyVolumeFraction V(0).
  /// At eps <= eps_e the FAM is empty (docs/model.md section 4): the study's model (E6, E15 with
  /// the extension rule) continues E7, E8 there; the air and valve models hold the volume at that
  /// floor and refuse a pulling MU there. Bisection on the decreasing branch of E7.
  double EmptyStrain() const {
    const double a3 = a() / 3.0, bb = b();
    const double floor = kEmptyVolumeFraction * (bb - a3);  // V(0) / (pi r0^2 l0)
    double lo = 1.0, hi = 1.0 / std::cos(alpha0_rad);       // s = 1 - eps: V(lo) = V(0), V(hi) = 0
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
      const double s = 0.5 * (lo + hi);
      (s * bb - s * s * s * a3 > floor ? lo : hi) = s;
    }
    return 1.0 - lo;
  }
  /// pi r0^2 [m^2]
  double area_m2() const { return std::numbers::pi * r0_m * r0_m; }
  /// eps_ideal = 1 - 1 / (sqrt(3) cos(alpha0)), where E11 vanishes.
  double ideal_free_strain() const { return 1.0 - 1.0 / (std::sqrt(3.0) * std::cos(alpha0_rad)); }

  /// V(eps) = pi r0^2 l0 ((1 - eps) / sin^2(alpha0) - (1 - eps)^3 / tan^2(alpha0))   (E7)
  template <typename T>
  T Volume(const T& strain) const {
    const T s = 1.0 - strain;
    return area_m2() * l0_m * (s * b() - s * s * s * (a() / 3.0));
  }
  /// dV/deps (E8); P dV/deps = F_ideal l0. See VolumeStrainDerivative below.
  template <typename T>
  T VolumeStrainDerivative(const T& strain) const;
};

/// dV/deps = pi r0^2 l0 (a (1 - eps)^2 - b)   (E8), with scale = pi r0^2 l0 [m^3] and
/// a, b of E12 given (the one implementation of E8: the geometry and the
/// energetics' FamVolumeRate, which caches the constants, both call it).
template <typename T>
T VolumeStrainDerivative(double scale_m3, double a, double b, const T& strain) {
  const T s = 1.0 - strain;
  return scale_m3 * (a * s * s - b);
}

template <typename T>
T ActuatorGeometry::VolumeStrainDerivative(const T& strain) const {
  return famvr::VolumeStrainDerivative(area_m2() * l0_m, a(), b(), strain);
}

/// F_ideal(P, eps) = P pi r0^2 (a (1 - eps)^2 - b)   (E11, virtual work)
template <typename T>
T IdealForce(const ActuatorGeometry& g, const T& pressure_pa, const T& strain) {
  const T s = 1.0 - strain;
  return pressure_pa * g.area_m2() * (g.a() * s * s - g.b());
}

/// F_mod = kappa_F P pi r0^2 (a (1 - kappa_eps eps)^2 - b)   (E15), the bare
/// equation without the buckling and extension rules.
template <typename T>
T CorrectedForce(const ActuatorGeometry& g, const T& pressure_pa, const T& strain, const T& kappa_F,
                 const T& kappa_eps) {
  const T s = 1.0 - kappa_eps * strain;
  return kappa_F * pressure_pa * g.area_m2() * (g.a() * s * s - g.b());
}

/// E15 written in the fit values: kappa_F = F_fit / (P pi r0^2 (a - b)) (E13) and
/// kappa_eps = eps_ideal / eps_fit (E14). P > 0.
template <typename T>
T ForceFromFitValues(const ActuatorGeometry& g, const T& pressure_pa, const T& strain, const T& blocked_force_n,
                     const T& free_strain) {
  const T kappa_F = blocked_force_n / (pressure_pa * g.area_m2() * (g.a() - g.b()));
  const T kappa_eps = g.ideal_free_strain() / free_strain;
  return CorrectedForce(g, pressure_pa, strain, kappa_F, kappa_eps);
}

/// What E15 needs of the pressure, evaluated once per pressure so the strain
/// dependence (the integrator's inner loop) costs a few multiplications.
template <typename T>
struct PressureTerms {
  T pressure_pa = T(0.0);
  /// kappa_F(P) P pi r0^2 = F_fit(P) / (a - b)   [N]
  T force_scale_n = T(0.0);
  /// kappa_eps(P) = eps_ideal / eps_fit(P)
  T kappa_eps = T(1.0);
  /// eps_fit(P)
  T free_strain = T(0.0);
};

/// The semi-empirical actuator of docs/model.md section 2: E15 with the tensile-only
/// (buckling) rule E26 and the extension rule (kappa_eps = 1 for eps < 0).
/// The uncorrected model E11 is the special case F_fit = P pi r0^2 (a - b),
/// eps_fit = eps_ideal (kappa_F = kappa_eps = 1, P_th = 0).
class Actuator {
 public:
  Actuator() : Actuator(ActuatorGeometry{}, FitCurve(), FitCurve()) {}
  Actuator(const ActuatorGeometry& geometry, const FitCurve& blocked_force, const FitCurve& free_strain)
      : geometry_(geometry),
        blocked_force_(blocked_force),
        free_strain_(free_strain),
        a_(geometry.a()),
        b_(geometry.b()),
        ideal_free_strain_(geometry.ideal_free_strain()),
        inverse_a_minus_b_(1.0 / (a_ - b_)),
        empty_strain_(geometry.EmptyStrain()) {}
  /// The ideal model E11 (kappa_F = kappa_eps = 1).
  static Actuator Uncorrected(const ActuatorGeometry& geometry);

  const ActuatorGeometry& geometry() const { return geometry_; }
  const FitCurve& blocked_force_fit() const { return blocked_force_; }
  const FitCurve& free_strain_fit() const { return free_strain_; }

  /// F_fit(P) [N]
  template <typename T>
  T BlockedForce(const T& pressure_pa) const {
    return blocked_force_(pressure_pa);
  }
  /// eps_fit(P)
  template <typename T>
  T FreeStrain(const T& pressure_pa) const {
    return free_strain_(pressure_pa);
  }
  /// kappa_F(P) = F_fit(P) / (P pi r0^2 (a - b))   (E13); limit F_fit'(0) / (pi r0^2 (a - b)) at P = 0.
  template <typename T>
  T KappaF(const T& pressure_pa) const {
    const double scale = geometry_.area_m2() * (a_ - b_);
    if (pressure_pa <= 0.0) return T(blocked_force_.SlopeAtZero() / scale);
    return BlockedForce(pressure_pa) / (pressure_pa * scale);
  }
  /// kappa_eps(P) = eps_ideal / eps_fit(P)   (E14)
  template <typename T>
  T KappaEps(const T& pressure_pa) const {
    return ideal_free_strain_ / FreeStrain(pressure_pa);
  }

  /// The pressure-only factors of E15 at P (hoisted out of the integrator).
  template <typename T>
  PressureTerms<T> AtPressure(const T& pressure_pa) const {
    PressureTerms<T> terms;
    terms.pressure_pa = pressure_pa;
    terms.free_strain = FreeStrain(pressure_pa);
    if (pressure_pa > 0.0) {
      terms.force_scale_n = BlockedForce(pressure_pa) * inverse_a_minus_b_;
      terms.kappa_eps = ideal_free_strain_ / terms.free_strain;
    }
    return terms;
  }

  /// F(P, eps) = max(0, F_mod(P, eps)) if P > 0 and eps < eps_fit(P), else 0   (E15, E26);
  /// kappa_eps = 1 for eps < 0 (extension rule). Tension only on the active branch: beyond the
  /// fits' range F_fit(P) may turn negative, the force never does.
  template <typename T>
  T Force(const PressureTerms<T>& terms, const T& strain) const {
    if (!(terms.pressure_pa > 0.0) || !(strain < terms.free_strain)) return T(0.0);
    const T s = strain < 0.0 ? T(1.0 - strain) : T(1.0 - terms.kappa_eps * strain);
    const T force = terms.force_scale_n * (a_ * s * s - b_);
    return force > 0.0 ? force : T(0.0);
  }
  template <typename T>
  T Force(const T& pressure_pa, const T& strain) const {
    return Force(AtPressure(pressure_pa), strain);
  }

  /// F and dF/dP at (P, eps), by forward-mode automatic differentiation of Force.
  double ForceWithPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const;

  /// F and dF/dP at (P, eps) in closed form (the pressure solve's Newton step; the
  /// same F as Force, a derivative equal to ForceWithPressureDerivative's to round-off).
  /// Unbuckled (E26), with s = 1 - kappa_eps(P) eps (E15; s = 1 - eps for eps < 0):
  ///   dF/dP = F_fit'(P) (a s^2 - b) / (a - b) + F_fit(P) / (a - b) 2 a s ds/dP,
  ///   ds/dP = eps_ideal eps eps_fit'(P) / eps_fit(P)^2   (0 for eps < 0).
  double ForceAndPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const;

  /// True when the FAM produces no force: P <= 0 or eps >= eps_fit(P)   (E26).
  bool Buckled(double pressure_pa, double strain) const {
    return !(pressure_pa > 0.0) || !(strain < FreeStrain(pressure_pa));
  }
  /// eps_e of the geometry (cached): at eps <= eps_e the FAM is empty (docs/model.md section 4).
  double empty_strain() const { return empty_strain_; }

  /// P_th(eps): the smallest P in [0, p_max] with eps_fit(P) > eps (0 for eps <= 0);
  /// +infinity when even eps_fit(p_max) <= eps. Assumes eps_fit increasing.
  double ThresholdPressure(double strain, double p_max_pa) const;

  /// Force of one fully pressurized unit, F_max = F(P_sys, eps)   (E22).
  double MaxForce(double p_sys_pa, double strain) const { return Force(p_sys_pa, strain); }

 private:
  ActuatorGeometry geometry_;
  FitCurve blocked_force_;
  FitCurve free_strain_;
  // Constants of E12 and eps_ideal, cached: the force is the integrator's inner loop.
  double a_ = 0.0;
  double b_ = 0.0;
  double ideal_free_strain_ = 0.0;
  double inverse_a_minus_b_ = 0.0;  // 1 / (a - b): F_fit / (a - b) as a product in AtPressure and the Newton step
  double empty_strain_ = -1.0;      // eps_e (ActuatorGeometry::EmptyStrain)
};

// Inline: the pressure solve's Newton step calls it once or twice per bundle and sample.
inline double Actuator::ForceAndPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const {
  if (dforce_dpressure != nullptr) *dforce_dpressure = 0.0;
  if (!(pressure_pa > 0.0)) return 0.0;  // E26: not pressurized
  double dfree_strain_dp = 0.0, dblocked_force_dp = 0.0;
  const double free_strain = free_strain_.ValueAndSlope(pressure_pa, &dfree_strain_dp);        // eps_fit(P)
  if (!(strain < free_strain)) return 0.0;                                                     // E26: buckled
  const double blocked_force = blocked_force_.ValueAndSlope(pressure_pa, &dblocked_force_dp);  // F_fit(P)
  // E15 with the arithmetic of AtPressure and Force (so F equals Force(P, eps) bit for bit).
  const double force_scale_n = blocked_force * inverse_a_minus_b_;
  const double kappa_eps = ideal_free_strain_ / free_strain;
  const double s = strain < 0.0 ? 1.0 - strain : 1.0 - kappa_eps * strain;
  const double shape = a_ * s * s - b_;
  if (!(force_scale_n * shape > 0.0)) return 0.0;  // tension only (beyond the fits' range)
  if (dforce_dpressure != nullptr) {
    const double ds_dp =
        strain < 0.0 ? 0.0 : ideal_free_strain_ * strain * dfree_strain_dp / (free_strain * free_strain);
    *dforce_dpressure = dblocked_force_dp * inverse_a_minus_b_ * shape + force_scale_n * 2.0 * a_ * s * ds_dp;
  }
  return force_scale_n * shape;
}

}  // namespace famvr
