#pragma once
// The stiff part of the fluid path (docs/model.md section 13, X8-X10): each MU's valve ODE
// is scalar once the arm's path over a step is known, so it is integrated on its own by an
// L-stable method while the arm keeps its RK4 (docs/decisions.md, issue 33).
//
// - first_order (X8): dP/dt = (P_cmd - P) / tau with P_cmd held over the sample is linear with
//   constant coefficients: P(t) = P_cmd + (P(t_k) - P_cmd) exp(-(t - t_k) / tau) exactly, for
//   either fluid (with air the mass follows from X5, m = (P + P_atm) V / (R T)). No step limit.
// - iso6358 (X9, X10): dm/dt = q(P(m, V(t))) with P = m R T / V - P_atm, integrated by the
//   two-stage, stiffly accurate, L-stable SDIRK of order 2 (Alexander 1977, gamma = 1 - 1/sqrt 2)
//   with an embedded first-order estimate and step control; each stage is a scalar implicit
//   equation solved by Newton with the analytic slope dq/dP, safeguarded by its bracket
//   (q is non-increasing in m and 0 at the command's mass, so the root is unique).
// Everything here is allocation-free and templated on the volume path (no virtual call).

#include <algorithm>
#include <cmath>

#include "core/fluid_valve.h"

namespace famvr {

/// gamma of the two-stage SDIRK (Alexander): A = [[g, 0], [1 - g, g]], b = (1 - g, g), c = (g, 1).
inline constexpr double kSdirkGamma = 0.29289321881345247560;  // 1 - 1 / sqrt(2)

/// The arm angle over one RK4 step as a cubic in the time s from the step's start:
/// theta(s) = c0 + c1 s + c2 s^2 + c3 s^3 (a Taylor predictor or the Hermite cubic of the
/// step's end states), and its rate.
struct ArmAnglePath {
  double c0 = 0.0, c1 = 0.0, c2 = 0.0, c3 = 0.0;
  /// theta0 + omega0 s + alpha0 s^2 / 2 (the predictor from the step's first stage).
  static ArmAnglePath Taylor(double theta0, double omega0, double alpha0) {
    return {theta0, omega0, 0.5 * alpha0, 0.0};
  }
  /// The cubic Hermite interpolant of (theta, omega) at s = 0 and s = h.
  static ArmAnglePath Hermite(double theta0, double omega0, double theta1, double omega1, double h) {
    const double d = (theta1 - theta0) / h;
    return {theta0, omega0, (3.0 * d - 2.0 * omega0 - omega1) / h, (omega0 + omega1 - 2.0 * d) / (h * h)};
  }
  double Theta(double s) const { return c0 + s * (c1 + s * (c2 + s * c3)); }
  double Omega(double s) const { return c1 + s * (2.0 * c2 + s * 3.0 * c3); }
};

/// The pressures the arm's RK4 stages read at s = 0, h/2, h (Simpson's weights 1/6, 4/6, 1/6):
/// the node values plus the part of P(s) its quadratic interpolant q(s) through them misses,
/// moment-matched: with D_k = int_0^1 x^k (P - q)(x h) dx the corrections (6 D0 - 18 D1 +
/// 12 D2, 6 (D1 - D2), 12 D2 - 6 D1) make the stages integrate P, s P and s^2 P exactly. A smooth
/// P changes by O(h^3) (the RK4 stays fourth order); a boundary layer of a valve much faster
/// than h (P at the step's start still the previous one) enters with its true weight, so
/// tau -> 0 gives the ideal valve. `moment` holds int_0^1 x^k P(x h) dx.
struct StagePressures {
  double start = 0.0, half = 0.0, end = 0.0;
};
/// The stages' pressures from the node values and D_k (normalized by h^(k+1)).
inline StagePressures CorrectedStagePressures(double p_start, double p_half, double p_end, const double d[3]) {
  return {p_start + 6.0 * d[0] - 18.0 * d[1] + 12.0 * d[2], p_half + 6.0 * (d[1] - d[2]),
          p_end + 12.0 * d[2] - 6.0 * d[1]};
}
/// The same with the exact moments int_0^1 x^k P(x h) dx (X8's exponential, ExponentialMoments).
inline StagePressures MomentMatchedStagePressures(double p_start, double p_half, double p_end, const double moment[3]) {
  // int_0^1 x^k q dx of the Lagrange quadratic through (0, 1/2, 1).
  const double d[3] = {moment[0] - (p_start / 6.0 + 2.0 * p_half / 3.0 + p_end / 6.0),
                       moment[1] - (p_half / 3.0 + p_end / 6.0),
                       moment[2] - (-p_start / 60.0 + p_half / 5.0 + 3.0 * p_end / 20.0)};
  return CorrectedStagePressures(p_start, p_half, p_end, d);
}
/// The Lagrange basis of the nodes 0, 1/2, 1 at x = s / h.
inline void LagrangeBasis(double x, double l[3]) {
  l[0] = (2.0 * x - 1.0) * (x - 1.0);
  l[1] = 4.0 * x * (1.0 - x);
  l[2] = x * (2.0 * x - 1.0);
}

/// int_0^1 x^k exp(-x / a) dx for k = 0, 1, 2 (a = tau / h > 0): closed forms, or the series
/// sum_n (-1/a)^n / (n! (n + k + 1)) where they would cancel (a > 8).
inline void ExponentialMoments(double a, double out[3]) {
  if (a > 8.0) {
    for (int k = 0; k < 3; ++k) {
      double term = 1.0, sum = 0.0;
      for (int n = 0; n < 18; ++n) {
        sum += term / (n + k + 1);
        term *= -1.0 / (a * (n + 1));
      }
      out[k] = sum;
    }
    return;
  }
  const double e = std::exp(-1.0 / a), one_minus_e = -std::expm1(-1.0 / a);
  out[0] = a * one_minus_e;
  out[1] = a * a * one_minus_e - a * e;
  out[2] = 2.0 * a * a * a * one_minus_e - e * (a + 2.0 * a * a);
}

/// X9 with the closing band (Iso6358MuInflowKg_per_s) and its slope d mdot / dP at the MU's
/// gauge pressure P [kg/(s Pa)], the Jacobian of X10's mass form times V / (R T). Non-positive:
/// more pressure fills slower and vents faster.
struct FlowAndSlope {
  double flow_kg_per_s = 0.0;
  double slope_kg_per_s_Pa = 0.0;
};
FlowAndSlope Iso6358MuInflowAndSlope(const FluidValveParameters& v, double p_sys_pa, double p_cmd_pa,
                                     double pressure_pa);

/// What one MU's valve did over an interval: its mass at the end and the bookkeeping of X7.
struct ValveInterval {
  double mass_kg = 0.0;
  double supply_kg = 0.0;       ///< air that came from the supply (positive mass steps of a connected MU)
  double vented_kg = 0.0;       ///< net air to the atmosphere
  double error_sq_Pa2_s = 0.0;  ///< integral of (P_cmd - P)^2 (trapezoid on the internal steps)
  double peak_flow_kg_per_s = 0.0;
  /// The trapezoid (on the internal steps) of int s^k (P - q) ds / h^(k+1), q the quadratic through
  /// the stage nodes: `moment` of P, `basis` of each Lagrange polynomial (q = sum P_i L_i).
  double moment[3] = {0.0, 0.0, 0.0};
  double basis[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  int steps = 0;               ///< accepted internal steps
  bool failed = false;         ///< the step size fell below the floor before meeting the tolerance
  double failed_at_s = 0.0;    ///< time (from the interval's start) of the failure
  double failed_step_s = 0.0;  ///< the rejected step size there
};

/// Tolerances of the ISO 6358 valve integrator (docs/input_ranges.md).
inline constexpr double kValveRelativeTolerance = 1e-5;  ///< local error per step / the MU's air mass
inline constexpr double kValveMinStepFraction = 1e-12;   ///< smallest step / the interval's length

/// One stage of the SDIRK: the mass m with m = base + c q(P(m)) at volume V (c = gamma h > 0).
/// Newton on F(m) = m - base - c q, F' = 1 - c q' R T / V >= 1, kept inside [base, m_cmd] (or
/// [m_cmd, base]) where m_cmd = (P_cmd + P_atm) V / (R T) is the mass at which the flow is 0.
/// The stage's solution and F'(m) = 1 - c dq/dm there (the filter of the error estimate).
struct StageSolution {
  double mass_kg = 0.0;
  double newton_slope = 1.0;
};
inline StageSolution SolveIsoStage(const FluidValveParameters& v, double p_sys_pa, double p_cmd_pa, double volume_m3,
                                   double base_kg, double c_s, double guess_kg) {
  const double rt_over_v = kAirRT_J_per_kg / volume_m3;
  const double m_cmd = AirMassKg(p_cmd_pa, volume_m3);
  double lo = std::min(base_kg, m_cmd), hi = std::max(base_kg, m_cmd);
  if (!(hi > lo)) return {lo, 1.0};
  double m = std::clamp(guess_kg, lo, hi);
  const double scale = std::max(hi, 1e-300);
  double slope = 1.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const FlowAndSlope q = Iso6358MuInflowAndSlope(v, p_sys_pa, p_cmd_pa, m * rt_over_v - kAtmosphericPressurePa);
    const double f = m - base_kg - c_s * q.flow_kg_per_s;
    slope = 1.0 - c_s * q.slope_kg_per_s_Pa * rt_over_v;
    if (f == 0.0) return {m, slope};
    if (f < 0.0)
      lo = m;
    else
      hi = m;
    double next = m - f / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // the bracket's midpoint
    if (std::abs(next - m) <= 1e-15 * scale || hi - lo <= 1e-15 * scale) return {next, slope};
    m = next;
  }
  return {m, slope};
}

/// Integrates one MU's ISO 6358 valve (X9, X10) from s0 to s1 along a volume path
/// volume(s) [m^3] (s from the RK4 step's start) with adaptive SDIRK steps, starting with
/// *step_s (updated to the next step to try); rk4_step_s: the arm's step h (the moments' scale). The MU is connected to
/// the supply when P_cmd > 0 (E6, X7).
template <typename VolumeAt>
ValveInterval IntegrateIso6358(const FluidValveParameters& v, double p_sys_pa, double p_cmd_pa, double mass_kg,
                               double s0, double s1, double rk4_step_s, const VolumeAt& volume, double* step_s) {
  constexpr double g = kSdirkGamma;
  ValveInterval out;
  out.mass_kg = mass_kg;
  const double length = s1 - s0;
  if (!(length > 0.0)) return out;
  const double min_step = kValveMinStepFraction * length;
  double h = std::min(std::max(*step_s, min_step), length);
  double s = s0;
  double volume_s = volume(s);
  double p = mass_kg * kAirRT_J_per_kg / volume_s - kAtmosphericPressurePa;
  while (s < s1) {
    if (s + h > s1 || s1 - (s + h) < 1e-3 * h) h = s1 - s;  // land on s1, no sliver
    const double m = out.mass_kg;
    // Stage 1 at s + g h: m1 = m + g h q(m1).
    const double v1 = volume(s + g * h);
    const double m1 = SolveIsoStage(v, p_sys_pa, p_cmd_pa, v1, m, g * h, m).mass_kg;
    const double k1 = (m1 - m) / (g * h);
    // Stage 2 at s + h: m2 = m + (1 - g) h k1 + g h q(m2); the step's result (stiffly accurate).
    const double v2 = volume(s + h);
    const double base2 = m + (1.0 - g) * h * k1;
    const StageSolution stage2 = SolveIsoStage(v, p_sys_pa, p_cmd_pa, v2, base2, g * h, m1 + h * k1 * (1.0 - g));
    const double m2 = stage2.mass_kg;
    const double k2 = (m2 - base2) / (g * h);
    // Embedded first-order solution m + h k1: the difference g h (k2 - k1), filtered by
    // (1 - g h J)^-1 (Shampine; Hairer and Wanner IV.8) so that it vanishes in the stiff limit
    // like the L-stable solution itself (unfiltered it stays 2.4 (m - m_cmd) for any h).
    const double error = g * h * (k2 - k1) / stage2.newton_slope;
    const double tolerance = kValveRelativeTolerance * std::max(m2, AirMassKg(0.0, v2));
    const double ratio = std::abs(error) / tolerance;
    if (ratio <= 1.0 || h <= min_step) {
      if (!(ratio <= 1.0)) {  // cannot meet the tolerance even at the smallest step: reported
        out.failed = true;
        out.failed_at_s = s - s0;
        out.failed_step_s = h;
        return out;
      }
      const double dm = m2 - m;
      if (p_cmd_pa > 0.0 && dm > 0.0)
        out.supply_kg += dm;
      else
        out.vented_kg -= dm;
      const double p2 = m2 * kAirRT_J_per_kg / v2 - kAtmosphericPressurePa;
      const double e0 = p_cmd_pa - p, e1 = p_cmd_pa - p2;
      out.error_sq_Pa2_s += 0.5 * h * (e0 * e0 + e1 * e1);
      const double xa = s / rk4_step_s, xb = (s + h) / rk4_step_s, w = 0.5 * h / rk4_step_s;
      double la[3], lb[3];
      LagrangeBasis(xa, la);
      LagrangeBasis(xb, lb);
      double pa = 1.0, pb = 1.0;  // x^k at both ends
      for (int k = 0; k < 3; ++k) {
        out.moment[k] += w * (pa * p + pb * p2);
        for (int i = 0; i < 3; ++i) out.basis[k][i] += w * (pa * la[i] + pb * lb[i]);
        pa *= xa;
        pb *= xb;
      }
      out.peak_flow_kg_per_s = std::max(out.peak_flow_kg_per_s, std::max(std::abs(k1), std::abs(k2)));
      out.mass_kg = m2;
      ++out.steps;
      s = (s1 - (s + h) < 1e-3 * h) ? s1 : s + h;
      p = p2;
      volume_s = v2;
    }
    // Step control for an order-1 estimate: h_new = h (1 / ratio)^(1/2), within [0.2, 4] h.
    const double factor = ratio > 0.0 ? 0.9 / std::sqrt(ratio) : 4.0;
    h = std::max(min_step, h * std::clamp(factor, 0.2, 4.0));
    if (s < s1) *step_s = h;
  }
  (void)volume_s;
  return out;
}

}  // namespace famvr
