#pragma once
// McKibben fluidic artificial muscle (FAM): geometry, volume and force model.
// docs/model.md sections 2, 4 and 17, equations E7, E8, E11-E15, E22, E26, X25, X26, X29.

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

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

/// The resistive block of a fixed-end MU compressed past its free strain (docs/model.md
/// section 17): R(P, delta) piecewise linear in the compression delta = eps - eps_fit(P).
struct ResistiveParameters {
  double k0_N = 0.0;         ///< k_0: stiffness of a vented MU [N per unit strain]
  double k1_N_per_Pa = 0.0;  ///< k_1: growth of the stiffness with pressure [N per unit strain per Pa]
  double delta_c = 0.5;      ///< collapse compression delta_c, 0 < delta_c < 1
  double kc_N = 0.0;         ///< k_c: post-collapse stiffness [N per unit strain]
};

/// k(P) = k_0 + k_1 P   (X26)
template <typename T>
T ResistiveStiffness(const ResistiveParameters& r, const T& pressure_pa) {
  return r.k0_N + r.k1_N_per_Pa * pressure_pa;
}

/// R(P, delta) = k(P) delta for 0 <= delta <= delta_c, k(P) delta_c + k_c (delta - delta_c)
/// beyond (X26); delta >= 0.
template <typename T>
T ResistiveForce(const ResistiveParameters& r, const T& pressure_pa, const T& compression) {
  const T k = ResistiveStiffness(r, pressure_pa);
  if (compression <= r.delta_c) return k * compression;
  return k * r.delta_c + r.kc_N * (compression - r.delta_c);
}

/// X26 with every parameter of the scalar type (the compression fit differentiates it in
/// k_0, k_1, delta_c and k_c with Ceres Jets); the same arithmetic as ResistiveForce.
template <typename T>
T ResistiveForceOf(const T& k0_N, const T& k1_N_per_Pa, const T& delta_c, const T& kc_N, const T& pressure_pa,
                   const T& compression) {
  const T k = k0_N + k1_N_per_Pa * pressure_pa;
  if (compression <= delta_c) return k * compression;
  return k * delta_c + kc_N * (compression - delta_c);
}

/// w = (2 l0 / pi) sqrt(delta): the outward bow of a compressed MU (X29), 0 for delta <= 0.
inline double BulgeM(double l0_m, double compression) {
  return compression > 0.0 ? 2.0 * l0_m / std::numbers::pi * std::sqrt(compression) : 0.0;
}

/// The semi-empirical actuator of docs/model.md section 2: E15 with the tensile-only
/// (buckling) rule E26 and the extension rule (kappa_eps = 1 for eps < 0).
/// The uncorrected model E11 is the special case F_fit = P pi r0^2 (a - b),
/// eps_fit = eps_ideal (kappa_F = kappa_eps = 1, P_th = 0).
/// With a resistive block (section 17, fixed-end mounting) Force is the net force X25:
/// -R(P, delta) instead of 0 at and past the free strain (eps_fit = 0 at P = 0); without one
/// (the study, or a tendon mounting) E26 exactly, the same arithmetic.
class Actuator {
 public:
  /// The default geometry with empty fits, copied from one built once (a bundle holds
  /// kMaxUnitsPerBundle actuators and each simulation builds several bundles: issue 33).
  Actuator() : Actuator(Default()) {}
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
  /// Actuator(ActuatorGeometry{}, FitCurve(), FitCurve()), built once.
  static const Actuator& Default();

  const ActuatorGeometry& geometry() const { return geometry_; }
  const FitCurve& blocked_force_fit() const { return blocked_force_; }
  const FitCurve& free_strain_fit() const { return free_strain_; }
  /// True when the actuator carries a resistive block (X25, X26 apply).
  bool resistive() const { return resistive_; }
  const ResistiveParameters& resistive_parameters() const { return resistive_parameters_; }
  /// This actuator with the resistive block `r` (X25, X26).
  Actuator WithResistance(const ResistiveParameters& r) const {
    Actuator out = *this;
    out.resistive_ = true;
    out.resistive_parameters_ = r;
    return out;
  }
  /// This actuator with its fits scaled, F_fit * blocked_factor and eps_fit * free_strain_factor (the
  /// controller scales of section 7; the adaptive law's rescaling X38), geometry and resistance kept.
  Actuator WithScaledFits(double blocked_factor, double free_strain_factor) const {
    Actuator out = *this;
    out.blocked_force_ = blocked_force_.Scaled(blocked_factor);
    out.free_strain_ = free_strain_.Scaled(free_strain_factor);
    return out;
  }
  /// This actuator with R = 0: the study's E26 (tendon mounting, or a controller that ignores R).
  Actuator WithoutResistance() const {
    Actuator out = *this;
    out.resistive_ = false;
    out.resistive_parameters_ = ResistiveParameters{};
    return out;
  }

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
  /// fits' range F_fit(P) may turn negative, the force never does. With a resistive block, the
  /// net force X25: -R(P, eps - eps_fit(P)) at and past the free strain, eps_fit = 0 at P <= 0.
  template <typename T>
  T Force(const PressureTerms<T>& terms, const T& strain) const {
    if (!(terms.pressure_pa > 0.0) || !(strain < terms.free_strain)) {
      if (!resistive_) return T(0.0);
      return CompressedForce(terms, strain);
    }
    const T s = strain < 0.0 ? T(1.0 - strain) : T(1.0 - terms.kappa_eps * strain);
    const T force = terms.force_scale_n * (a_ * s * s - b_);
    return force > 0.0 ? force : T(0.0);
  }
  template <typename T>
  T Force(const T& pressure_pa, const T& strain) const {
    return Force(AtPressure(pressure_pa), strain);
  }

  /// X25 where E15 does not apply (P <= 0 or eps >= eps_fit(P)): -R(P, delta) for the
  /// compression delta = eps - eps_fit(P) >= 0 (eps_fit = 0 at P <= 0), and E15 at P = 0
  /// (0) for a stretched vented MU (delta < 0).
  template <typename T>
  T CompressedForce(const PressureTerms<T>& terms, const T& strain) const {
    const bool pressurized = terms.pressure_pa > 0.0;
    const T compression = pressurized ? T(strain - terms.free_strain) : strain;
    if (compression < 0.0) return T(0.0);
    const T pressure = pressurized ? terms.pressure_pa : T(0.0);
    return -ResistiveForce(resistive_parameters_, pressure, compression);
  }
  /// The compression delta = eps - eps_fit(P) of X25 (eps_fit = 0 at P <= 0).
  double Compression(double pressure_pa, double strain) const {
    return pressure_pa > 0.0 ? strain - FreeStrain(pressure_pa) : strain;
  }

  /// F and dF/dP at (P, eps), by forward-mode automatic differentiation of Force.
  double ForceWithPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const;

  /// F and dF/dP at (P, eps) in closed form (the pressure solve's Newton step; the
  /// same F as Force, a derivative equal to ForceWithPressureDerivative's to round-off).
  /// Unbuckled (E26), with s = 1 - kappa_eps(P) eps (E15; s = 1 - eps for eps < 0):
  ///   dF/dP = F_fit'(P) (a s^2 - b) / (a - b) + F_fit(P) / (a - b) 2 a s ds/dP,
  ///   ds/dP = eps_ideal eps eps_fit'(P) / eps_fit(P)^2   (0 for eps < 0).
  double ForceAndPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const;

  /// dR/dP at (P, delta) with d delta / dP = -eps_fit'(P) (X26).
  double ResistanceSlope(double pressure_pa, double compression, double dfree_strain_dp) const {
    const ResistiveParameters& r = resistive_parameters_;
    if (compression <= r.delta_c) {
      return r.k1_N_per_Pa * compression - ResistiveStiffness(r, pressure_pa) * dfree_strain_dp;
    }
    return r.k1_N_per_Pa * r.delta_c - r.kc_N * dfree_strain_dp;
  }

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
  bool resistive_ = false;          // X25, X26 apply
  ResistiveParameters resistive_parameters_;
  double empty_strain_ = -1.0;  // eps_e (ActuatorGeometry::EmptyStrain)
};

// Inline: the pressure solve's Newton step calls it once or twice per bundle and sample.
inline double Actuator::ForceAndPressureDerivative(double pressure_pa, double strain, double* dforce_dpressure) const {
  if (dforce_dpressure != nullptr) *dforce_dpressure = 0.0;
  if (!(pressure_pa > 0.0)) {  // E26: not pressurized
    if (!resistive_ || strain < 0.0) return 0.0;
    // X25 at P = 0: -R(0, eps); dF/dP the one-sided slope at 0+ (eps_fit(P) ~ eps_fit'(0) P).
    if (dforce_dpressure != nullptr) {
      *dforce_dpressure = -ResistanceSlope(0.0, strain, free_strain_.Derivative(0.0));
    }
    return -ResistiveForce(resistive_parameters_, 0.0, strain);
  }
  double dfree_strain_dp = 0.0, dblocked_force_dp = 0.0;
  const double free_strain = free_strain_.ValueAndSlope(pressure_pa, &dfree_strain_dp);  // eps_fit(P)
  if (!(strain < free_strain)) {                                                         // E26: buckled
    if (!resistive_) return 0.0;
    const double compression = strain - free_strain;  // X25: -R(P, delta)
    if (dforce_dpressure != nullptr) *dforce_dpressure = -ResistanceSlope(pressure_pa, compression, dfree_strain_dp);
    return -ResistiveForce(resistive_parameters_, pressure_pa, compression);
  }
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

/// Where the net force X25 falls with pressure: F(P, eps) < F(P - dP, eps) on a grid.
struct MonotoneViolation {
  double pressure_pa = 0.0;
  double strain = 0.0;
  double step_pa = 0.0;  ///< dP of the grid
};

/// Checks that F(P, eps) is non-decreasing in P over [0, P_sys] for strains in
/// [strain_min, strain_max] (the net pressure solves X28 assume it; docs/model.md section 17),
/// on a grid of 200 pressures x 101 strains; the first violation found, or none.
std::optional<MonotoneViolation> NetForceMonotoneViolation(const Actuator& actuator, double p_sys_pa, double strain_min,
                                                           double strain_max);

}  // namespace famvr
