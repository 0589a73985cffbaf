// The closed loop with valve dynamics integrated as a stiff system (docs/model.md section 13,
// X5-X10; issue 33). The arm (E1-E4) keeps its RK4 with the configured substeps; the MU
// pressures it needs at the stage times t, t + h/2 and t + h come from each MU's own valve ODE:
// - first_order (X8): exact, P(t) = P_cmd + (P(t_k) - P_cmd) exp(-(t - t_k) / tau);
// - iso6358 (X9, X10): the mass ODE along the arm's path by the L-stable SDIRK of
//   core/valve_integrator.h, first along the Taylor predictor theta0 + omega0 s + alpha0 s^2 / 2,
//   then (kStiff) once more along the Hermite cubic of the step's RK4 end states.
// The air bookkeeping of X7 is exact per internal step: a connected MU's positive mass steps
// come from the supply, the rest goes to the atmosphere (drawn - vented = change of the MUs'
// air to rounding).

#include "core/valve_integrator.h"

#include <cmath>
#include <sstream>

#include "core/simulator.h"

namespace famvr {

namespace {

// Q(p_u, p_d) of X9 and its partial derivatives dQ/dp_u, dQ/dp_d.
struct IsoPartials {
  double q, dq_dup, dq_dpd;
};

IsoPartials Iso6358FlowPartials(double p_up, double p_down, double C, double b_c) {
  if (!(p_up > 0.0) || p_down >= p_up) return {0.0, 0.0, 0.0};
  const double k = C * kAirReferenceDensityKg_per_m3;
  const double ratio = p_down / p_up;
  const double q = Iso6358MassFlowKg_per_s(p_up, p_down, C, b_c);
  if (ratio <= b_c) return {q, k, 0.0};  // choked: q = k p_u
  const double x = (ratio - b_c) / (1.0 - b_c);
  // d sqrt(1 - x^2) / dx = -x / sqrt(1 - x^2): unbounded as p_d -> p_u; kept finite (the
  // Newton solve it serves is bracketed).
  const double root = std::sqrt(std::max(1.0 - x * x, 1e-12));
  const double dq_dx = -k * p_up * x / root;
  return {q, k * std::sqrt(std::max(0.0, 1.0 - x * x)) + dq_dx * (-ratio / p_up) / (1.0 - b_c),
          dq_dx / (p_up * (1.0 - b_c))};
}

}  // namespace

FlowAndSlope Iso6358MuInflowAndSlope(const FluidValveParameters& v, double p_sys_pa, double p_cmd_pa,
                                     double pressure_pa) {
  const double difference = p_cmd_pa - pressure_pa;
  const double gap = std::abs(difference);
  const double opening = std::min(1.0, gap / v.dP_band_Pa);
  const double dopening_dgap = gap < v.dP_band_Pa ? 1.0 / v.dP_band_Pa : 0.0;
  const double p_abs = pressure_pa + kAtmosphericPressurePa;
  FlowAndSlope r;
  r.flow_kg_per_s = Iso6358MuInflowKg_per_s(v, p_sys_pa, p_cmd_pa, pressure_pa);
  if (difference > 0.0 && p_cmd_pa > 0.0) {  // filling: gap falls as P rises
    const IsoPartials f = Iso6358FlowPartials(p_sys_pa + kAtmosphericPressurePa, p_abs, v.C_m3_per_s_Pa, v.b_c);
    r.slope_kg_per_s_Pa = -dopening_dgap * f.q + opening * f.dq_dpd;
  } else if (difference < 0.0) {  // venting: -opening Q(p, P_atm), gap grows with P
    const IsoPartials f = Iso6358FlowPartials(p_abs, kAtmosphericPressurePa, v.C_m3_per_s_Pa, v.b_c);
    r.slope_kg_per_s_Pa = -(dopening_dgap * f.q + opening * f.dq_dup);
  } else {  // back through the vent (P_cmd = 0, P < 0)
    const IsoPartials f = Iso6358FlowPartials(kAtmosphericPressurePa, p_abs, v.C_m3_per_s_Pa, v.b_c);
    r.slope_kg_per_s_Pa = -dopening_dgap * f.q + opening * f.dq_dpd;
  }
  return r;
}

ClosedLoopSimulation::ArmRates ClosedLoopSimulation::ValveArmRates(double t_s, double theta, double omega,
                                                                   const std::array<double, kMaxUnits>& p_force,
                                                                   const std::array<double, kMaxUnits>& p,
                                                                   std::array<double, kMaxUnits>* mass_rate) const {
  const FluidValveParameters& v = config_.fluid_valve;
  const bool air = v.fluid == FluidModel::kAir;
  const BundleStrains strains = plant_.Strains(theta);
  const double strain_rate_plus = plant_.StrainRatePlus(omega);
  const double strain[2] = {strains.plus, strains.minus};
  const double strain_rate[2] = {strain_rate_plus, -strain_rate_plus};
  double force[2] = {0.0, 0.0};
  double supply = 0.0;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < controller_plus_.spec.units; ++i) {
      const int u = side * kMaxUnitsPerBundle + i;
      // E15, E26 at the MU's own pressure; an empty MU pulls nothing (section 4).
      if (strain[side] > unit_volume_[u].empty_strain) force[side] += UnitTruth(u).Force(p_force[u], strain[side]);
      if (!air) {
        const double volume_rate = unit_volume_[u].Rate(strain[side], strain_rate[side]);  // E8
        if (command_pa_[u] > 0.0 && volume_rate > 0.0) supply += p_sys_ * volume_rate;     // E6
      } else if (mass_rate != nullptr) {
        const double dp = (command_pa_[u] - p[u]) / v.tau_s;  // X8
        (*mass_rate)[u] = AirMassRateKg_per_s(p[u], dp, unit_volume_[u].Volume(strain[side]),
                                              unit_volume_[u].Rate(strain[side], strain_rate[side]));
      }
    }
  }
  const double torque = plant_.ActuatorTorque(force[0], force[1]);  // E2
  return {omega, plant_.AngularAcceleration(theta, omega, torque),  // E1, E3
          MechanicalPowerW(torque, plant_.rotational_damping_N_m_s(), omega),
          std::abs(config_.trajectory.AngleRad(t_s) - theta), supply};
}

namespace {

// The positive part of the mass change over [a, b] of a MU whose mass and dm/dt along the
// step are mass(s), rate(s): where the rate keeps its sign at both ends, the mass change
// itself; otherwise bisected (depth levels) around the sign change.
template <typename Mass, typename Rate>
double PositivePart(const Mass& mass, const Rate& rate, double a, double b, double ma, double mb, double ra, double rb,
                    int depth) {
  if (ra >= 0.0 && rb >= 0.0) return std::max(mb - ma, 0.0);
  if (ra <= 0.0 && rb <= 0.0) return 0.0;
  if (depth == 0) return std::max(mb - ma, 0.0);
  const double mid = 0.5 * (a + b);
  const double mm = mass(mid), rm = rate(mid);
  return PositivePart(mass, rate, a, mid, ma, mm, ra, rm, depth - 1) +
         PositivePart(mass, rate, mid, b, mm, mb, rm, rb, depth - 1);
}

}  // namespace

double ClosedLoopSimulation::FirstOrderPositiveInflowKg(int u, int side, const ArmAnglePath& path, double h,
                                                        double p0_pa) const {
  const double tau = config_.fluid_valve.tau_s;
  const double p_cmd = command_pa_[u];
  const double sign = side == 0 ? 1.0 : -1.0;
  const MuVolume& mu = unit_volume_[u];
  const auto pressure = [&](double s) { return p_cmd + (p0_pa - p_cmd) * std::exp(-s / tau); };  // X8
  const auto mass = [&](double s) {
    return AirMassKg(pressure(s), mu.Volume(sign * plant_.Strains(path.Theta(s)).plus));  // X5
  };
  const auto rate = [&](double s) {
    const double strain = sign * plant_.Strains(path.Theta(s)).plus;
    const double p = pressure(s);
    return AirMassRateKg_per_s(p, (p_cmd - p) / tau, mu.Volume(strain),
                               mu.Rate(strain, sign * plant_.StrainRatePlus(path.Omega(s))));
  };
  constexpr int kPieces = 32, kDepth = 16;
  double inflow = 0.0;
  double a = 0.0, ma = mass(0.0), ra = rate(0.0);
  for (int j = 1; j <= kPieces; ++j) {
    const double b = h * j / kPieces;
    const double mb = mass(b), rb = rate(b);
    inflow += PositivePart(mass, rate, a, b, ma, mb, ra, rb, kDepth);
    a = b;
    ma = mb;
    ra = rb;
  }
  return inflow;
}

void ClosedLoopSimulation::StepValves(double t_k) {
  using Integrator = FluidValveParameters::Integrator;
  const FluidValveParameters& v = config_.fluid_valve;
  const int units = controller_plus_.spec.units;
  const bool air = v.fluid == FluidModel::kAir;
  const bool iso = v.valve == ValveModel::kIso6358;
  const bool first_order_air = air && !iso;
  const int substeps = config_.substeps;
  const double h = config_.Ts_s / substeps;
  const double per_mu = 1.0 / (2.0 * units);  // the mean over the 2N MUs of the squared error
  double theta = state_.theta_rad, omega = state_.omega_rad_per_s, work = work_out_, iae = iae_;
  double supply = supply_, vented = vented_kg_, error_sq = error_sq_;
  std::array<double, kMaxUnits> p0 = pressure_pa_, p_half = p0, p1 = p0, mass{};
  const auto unit_strain = [this](int side, double theta_rad) {
    const BundleStrains s = plant_.Strains(theta_rad);
    return side == 0 ? s.plus : s.minus;
  };
  if (iso) {
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < units; ++i) {
        const int u = side * kMaxUnitsPerBundle + i;
        mass[u] = AirMassKg(p0[u], unit_volume_[u].Volume(unit_strain(side, theta)));  // X5
      }
    }
  }
  // X8 over half and whole RK4 steps.
  const double decay_half = iso ? 0.0 : std::exp(-0.5 * h / v.tau_s);
  const double decay_full = decay_half * decay_half;
  int busiest = substeps;
  for (int s = 0; s < substeps; ++s) {
    const double t = t_k + s * h;
    std::array<double, kMaxUnits> rate1{}, rate2{}, rate3{}, rate4{};
    std::array<double, kMaxUnits>* r1 = first_order_air ? &rate1 : nullptr;
    // Stage pressures for the force (moment-matched, MomentMatchedStagePressures).
    std::array<double, kMaxUnits> f0 = p0, f_half = p0, f1 = p0;

    // The valves along a path of the arm: p_half, p1 and what the valves drew.
    double step_supply = 0.0, step_vented = 0.0, step_error_sq = 0.0, step_peak = 0.0;
    int step_internal = 0;
    std::array<double, kMaxUnits> mass_end = mass, next_step = valve_step_s_;
    const auto integrate_iso = [&](const ArmAnglePath& path) {
      step_supply = step_vented = step_error_sq = step_peak = 0.0;
      step_internal = 0;
      for (int side = 0; side < 2; ++side) {
        for (int i = 0; i < units; ++i) {
          const int u = side * kMaxUnitsPerBundle + i;
          const auto volume = [&](double s_from_start) {
            return unit_volume_[u].Volume(unit_strain(side, path.Theta(s_from_start)));
          };
          // A MU of the same group, command and state as an earlier one of its bundle (batch's
          // equal MUs, orderly's full ones) has the same solution: copied, bit for bit.
          int same = -1;
          for (int j = 0; j < i && same < 0; ++j) {
            const int w = side * kMaxUnitsPerBundle + j;
            if (unit_group_[w] == unit_group_[u] && command_pa_[w] == command_pa_[u] && mass[w] == mass[u] &&
                valve_step_s_[w] == valve_step_s_[u])
              same = w;
          }
          ValveInterval a, b;
          if (same >= 0) {
            mass_end[u] = mass_end[same];
            p_half[u] = p_half[same];
            p1[u] = p1[same];
            f0[u] = f0[same];
            f_half[u] = f_half[same];
            f1[u] = f1[same];
            next_step[u] = next_step[same];
            step_supply += supply_part_[same];
            step_vented += vented_part_[same];
            step_error_sq += error_part_[same];
            continue;
          }
          double step = valve_step_s_[u] > 0.0 ? valve_step_s_[u] : 0.5 * h;
          a = IntegrateIso6358(v, p_sys_, command_pa_[u], mass[u], 0.0, 0.5 * h, h, volume, &step);
          if (!a.failed) b = IntegrateIso6358(v, p_sys_, command_pa_[u], a.mass_kg, 0.5 * h, h, h, volume, &step);
          if (a.failed || b.failed) {
            const ValveInterval& bad = a.failed ? a : b;
            std::ostringstream m;
            m << "the ISO 6358 valve integrator (SDIRK2) of the " << (side == 0 ? "+" : "-") << " bundle's MU " << i + 1
              << " cannot meet its relative tolerance " << kValveRelativeTolerance
              << " at t = " << t + (a.failed ? 0.0 : 0.5 * h) + bad.failed_at_s << " s: its step fell to "
              << bad.failed_step_s << " s, the floor of " << kValveMinStepFraction
              << " of the interval (P_cmd = " << command_pa_[u] << " Pa, C = " << v.C_m3_per_s_Pa
              << " m^3/(s Pa), b_c = " << v.b_c << ")";
            throw SimulationDomainError(m.str(), t);
          }
          mass_end[u] = b.mass_kg;
          p_half[u] = a.mass_kg * kAirRT_J_per_kg / volume(0.5 * h) - kAtmosphericPressurePa;
          p1[u] = b.mass_kg * kAirRT_J_per_kg / volume(h) - kAtmosphericPressurePa;
          double d[3];
          for (int k = 0; k < 3; ++k) {
            d[k] = a.moment[k] + b.moment[k] -
                   (p0[u] * (a.basis[k][0] + b.basis[k][0]) + p_half[u] * (a.basis[k][1] + b.basis[k][1]) +
                    p1[u] * (a.basis[k][2] + b.basis[k][2]));
          }
          const StagePressures f = CorrectedStagePressures(p0[u], p_half[u], p1[u], d);
          f0[u] = f.start;
          f_half[u] = f.half;
          f1[u] = f.end;
          next_step[u] = step;
          supply_part_[u] = a.supply_kg + b.supply_kg;
          vented_part_[u] = a.vented_kg + b.vented_kg;
          error_part_[u] = (a.error_sq_Pa2_s + b.error_sq_Pa2_s) * per_mu;
          step_supply += supply_part_[u];
          step_vented += vented_part_[u];
          step_error_sq += error_part_[u];
          step_peak = std::max(step_peak, std::max(a.peak_flow_kg_per_s, b.peak_flow_kg_per_s));
          step_internal = std::max(step_internal, a.steps + b.steps);
        }
      }
    };

    ArmRates k1{};
    if (iso) {
      const ArmRates predictor = ValveArmRates(t, theta, omega, p0, p0, nullptr);
      integrate_iso(ArmAnglePath::Taylor(theta, omega, predictor.omega));
    } else {
      double exponential[3];
      ExponentialMoments(v.tau_s / h, exponential);
      for (int side = 0; side < 2; ++side) {
        for (int i = 0; i < units; ++i) {
          const int u = side * kMaxUnitsPerBundle + i;
          const double e0 = p0[u] - command_pa_[u];
          p_half[u] = command_pa_[u] + e0 * decay_half;
          p1[u] = command_pa_[u] + e0 * decay_full;
          const double moment[3] = {command_pa_[u] + e0 * exponential[0], command_pa_[u] / 2.0 + e0 * exponential[1],
                                    command_pa_[u] / 3.0 + e0 * exponential[2]};
          const StagePressures f = MomentMatchedStagePressures(p0[u], p_half[u], p1[u], moment);
          f0[u] = f.start;
          f_half[u] = f.half;
          f1[u] = f.end;
          // integral of e0^2 exp(-2 s / tau) over the step (X8 exactly)
          step_error_sq += e0 * e0 * 0.5 * v.tau_s * (1.0 - decay_full * decay_full) * per_mu;
        }
      }
    }
    const auto rk4 = [&](ArmRates* k2_out, ArmRates* k3_out, ArmRates* k4_out) {
      k1 = ValveArmRates(t, theta, omega, f0, p0, r1);
      std::array<double, kMaxUnits>* r2 = first_order_air ? &rate2 : nullptr;
      std::array<double, kMaxUnits>* r3 = first_order_air ? &rate3 : nullptr;
      std::array<double, kMaxUnits>* r4 = first_order_air ? &rate4 : nullptr;
      *k2_out = ValveArmRates(t + 0.5 * h, theta + 0.5 * h * k1.theta, omega + 0.5 * h * k1.omega, f_half, p_half, r2);
      *k3_out = ValveArmRates(t + 0.5 * h, theta + 0.5 * h * k2_out->theta, omega + 0.5 * h * k2_out->omega, f_half,
                              p_half, r3);
      *k4_out = ValveArmRates(t + h, theta + h * k3_out->theta, omega + h * k3_out->omega, f1, p1, r4);
    };
    ArmRates k2{}, k3{}, k4{};
    rk4(&k2, &k3, &k4);
    const auto advance = [&](double y, double a1, double a2, double a3, double a4) {
      return y + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    };
    double theta1 = advance(theta, k1.theta, k2.theta, k3.theta, k4.theta);
    double omega1 = advance(omega, k1.omega, k2.omega, k3.omega, k4.omega);
    if (iso && v.integrator != Integrator::kStiffPredictorOnly) {  // the valves again along the corrected path
      integrate_iso(ArmAnglePath::Hermite(theta, omega, theta1, omega1, h));
      rk4(&k2, &k3, &k4);
      theta1 = advance(theta, k1.theta, k2.theta, k3.theta, k4.theta);
      omega1 = advance(omega, k1.omega, k2.omega, k3.omega, k4.omega);
    }
    work = advance(work, k1.work_out, k2.work_out, k3.work_out, k4.work_out);
    iae = advance(iae, k1.iae, k2.iae, k3.iae, k4.iae);
    if (!air) {
      supply = advance(supply, k1.supply, k2.supply, k3.supply, k4.supply);  // E6
    } else if (iso) {
      supply += step_supply;
      vented += step_vented;
      peak_flow_ = std::max(peak_flow_, step_peak);
      busiest = std::max(busiest, step_internal);
    } else {
      // X7 with the first-order valve: a connected MU's positive mass change; where its dm/dt
      // changes sign within the step, bisected along the Hermite path.
      double inflow = 0.0, change = 0.0;
      const ArmAnglePath path = ArmAnglePath::Hermite(theta, omega, theta1, omega1, h);
      for (int side = 0; side < 2; ++side) {
        for (int i = 0; i < units; ++i) {
          const int u = side * kMaxUnitsPerBundle + i;
          const double dm = AirMassKg(p1[u], unit_volume_[u].Volume(unit_strain(side, theta1))) -
                            AirMassKg(p0[u], unit_volume_[u].Volume(unit_strain(side, theta)));
          change += dm;
          peak_flow_ = std::max(peak_flow_, std::abs(rate1[u]));
          if (!(command_pa_[u] > 0.0)) continue;
          const double lo = std::min(std::min(rate1[u], rate2[u]), std::min(rate3[u], rate4[u]));
          const double hi = std::max(std::max(rate1[u], rate2[u]), std::max(rate3[u], rate4[u]));
          if (lo >= 0.0)
            inflow += std::max(dm, 0.0);
          else if (hi > 0.0)
            inflow += FirstOrderPositiveInflowKg(u, side, path, h, p0[u]);
        }
      }
      supply += inflow;
      vented += inflow - change;
    }
    error_sq += step_error_sq;
    theta = theta1;
    omega = omega1;
    if (iso) {
      mass = mass_end;
      valve_step_s_ = next_step;
      for (int side = 0; side < 2; ++side) {
        for (int i = 0; i < units; ++i) {
          const int u = side * kMaxUnitsPerBundle + i;
          p0[u] = mass[u] * kAirRT_J_per_kg / unit_volume_[u].Volume(unit_strain(side, theta)) -
                  kAtmosphericPressurePa;  // X5
        }
      }
    } else {
      p0 = p1;
    }
  }
  // The same guard as the study's path, before anything is committed.
  double fluid_states = vented;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < units; ++i) fluid_states += p0[side * kMaxUnitsPerBundle + i];
  }
  GuardDomain(t_k + config_.Ts_s, theta, omega, work, std::isfinite(fluid_states) ? supply : NAN, iae);
  max_substeps_ = std::max(max_substeps_, busiest);
  state_ = {theta, omega};
  work_out_ = work;
  iae_ = iae;
  supply_ = supply;
  vented_kg_ = vented;
  error_sq_ = error_sq;
  pressure_pa_ = p0;
}

}  // namespace famvr
