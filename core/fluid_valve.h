#pragma once
// Working fluid and valve models beyond the study (docs/model.md section 13,
// X5-X10). Pressures are gauge [Pa]; the air is an ideal gas, each MU isothermal.
// The defaults (incompressible fluid, ideal valves) are the study's model, for
// which the simulator runs its original rigid-body integration unchanged.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

namespace famvr {

enum class FluidModel {
  kIncompressible,  ///< E6: E_in = P_sys * inflow volume
  kAir,             ///< X5-X7: E_in = e_s * supply air mass
};

enum class ValveModel {
  kIdeal,       ///< P_i = P_cmd,i at every sample
  kFirstOrder,  ///< dP_i/dt = (P_cmd,i - P_i) / tau_v   (X8)
  kIso6358,     ///< sonic-conductance valve, air only   (X9, X10)
};

std::string_view FluidName(FluidModel fluid);  ///< "incompressible", "air"
std::string_view ValveName(ValveModel valve);  ///< "ideal", "first_order", "iso6358"
std::optional<FluidModel> ParseFluid(std::string_view name);
std::optional<ValveModel> ParseValve(std::string_view name);

/// Ambient conditions of section 13.
constexpr double kAtmosphericPressurePa = 101325.0;
constexpr double kAirTemperatureK = 293.15;
constexpr double kAirGasConstantJ_per_kg_K = 287.05;
constexpr double kAirReferenceDensityKg_per_m3 = 1.185;  ///< rho_0 of X9
constexpr double kAirRT_J_per_kg = kAirGasConstantJ_per_kg_K * kAirTemperatureK;

struct FluidValveParameters {
  FluidModel fluid = FluidModel::kIncompressible;
  ValveModel valve = ValveModel::kIdeal;
  double tau_s = 5e-3;          ///< first-order valve time constant tau_v
  double C_m3_per_s_Pa = 4e-9;  ///< ISO 6358 sonic conductance C of one MU's valve
  double b_c = 0.3;             ///< ISO 6358 critical pressure ratio
  double dP_band_Pa = 2e3;      ///< ISO 6358 closing band around the command
  /// How the valve states are integrated (docs/decisions.md, issue 33). kDefault: first_order by
  /// the stiff integrator of core/valve_integrator.h (X8 exactly), iso6358 by kRk4Substeps (the
  /// SDIRK of X9-X10 does not yet meet 1e-3 of the converged reference at large C: opt-in as
  /// kStiff / kStiffPredictorOnly, the latter without the Hermite corrector pass). kRk4Substeps:
  /// the RK4 of the whole state with substeps from the valve's stiffness (the previous path, the
  /// converged reference of bench/valve_reference).
  enum class Integrator { kDefault, kStiff, kStiffPredictorOnly, kRk4Substeps };
  Integrator integrator = Integrator::kDefault;
  /// True when the stiff integrator (core/valve_integrator.cpp) runs this valve.
  bool StiffIntegrator() const {
    if (valve == ValveModel::kIdeal || integrator == Integrator::kRk4Substeps) return false;
    return valve == ValveModel::kFirstOrder || integrator != Integrator::kDefault;
  }
  /// True for the study's model (the simulator's original integration).
  bool StudyModel() const { return fluid == FluidModel::kIncompressible && valve == ValveModel::kIdeal; }
  /// True when MU pressures are states of the plant (not equal to the commands).
  bool PressureStates() const { return valve != ValveModel::kIdeal; }
};

/// m = (P + P_atm) V / (R T)   (X5) [kg], P gauge.
inline double AirMassKg(double pressure_pa, double volume_m3) {
  return (pressure_pa + kAtmosphericPressurePa) * volume_m3 / kAirRT_J_per_kg;
}

/// dm/dt of the air in a MU whose gauge pressure P and volume V move at dP/dt and dV/dt:
/// d((P + P_atm) V / (R T))/dt = (dP/dt V + (P + P_atm) dV/dt) / (R T)   (X5 differentiated) [kg/s].
/// The first-order valve's flow (X8 with air); 0 for a sealed MU compressed isothermally
/// ((P + P_atm) V constant).
inline double AirMassRateKg_per_s(double pressure_pa, double pressure_rate_pa_per_s, double volume_m3,
                                  double volume_rate_m3_per_s) {
  return (pressure_rate_pa_per_s * volume_m3 + (pressure_pa + kAtmosphericPressurePa) * volume_rate_m3_per_s) /
         kAirRT_J_per_kg;
}

/// e_s = R T ln((P_sys + P_atm) / P_atm)   (X6) [J/kg], exergy of a kg of supply air.
inline double SupplyAirExergyJ_per_kg(double p_sys_pa) {
  return kAirRT_J_per_kg * std::log((p_sys_pa + kAtmosphericPressurePa) / kAtmosphericPressurePa);
}

/// Mass flow through an ISO 6358 valve from absolute p_up to p_down <= p_up (X9) [kg/s]:
///   q = C rho_0 p_u                                              if p_d / p_u <= b_c (choked)
///   q = C rho_0 p_u sqrt(1 - ((p_d / p_u - b_c) / (1 - b_c))^2)  otherwise
inline double Iso6358MassFlowKg_per_s(double p_up_abs_pa, double p_down_abs_pa, double C_m3_per_s_Pa, double b_c) {
  if (!(p_up_abs_pa > 0.0) || p_down_abs_pa >= p_up_abs_pa) return 0.0;
  const double choked = C_m3_per_s_Pa * kAirReferenceDensityKg_per_m3 * p_up_abs_pa;
  const double ratio = p_down_abs_pa / p_up_abs_pa;
  if (ratio <= b_c) return choked;
  const double x = (ratio - b_c) / (1.0 - b_c);
  return choked * std::sqrt(std::max(0.0, 1.0 - x * x));
}

/// Net mass flow into one MU at gauge pressure P through its valve, commanded to
/// P_cmd (X9 with the band of section 13): from the supply (p_u = P_sys + P_atm)
/// when P_cmd > P and P_cmd > 0, to (or from) the atmosphere otherwise, scaled by
/// min(1, |P_cmd - P| / dP_band) so the valve closes smoothly at the command. A
/// vented MU (P_cmd = 0) stays connected to the atmosphere in both directions.
inline double Iso6358MuInflowKg_per_s(const FluidValveParameters& v, double p_sys_pa, double p_cmd_pa,
                                      double pressure_pa) {
  const double difference = p_cmd_pa - pressure_pa;
  const double opening = std::min(1.0, std::abs(difference) / v.dP_band_Pa);
  const double p_abs = pressure_pa + kAtmosphericPressurePa;
  if (difference > 0.0 && p_cmd_pa > 0.0) {  // fill from the supply
    return opening * Iso6358MassFlowKg_per_s(p_sys_pa + kAtmosphericPressurePa, p_abs, v.C_m3_per_s_Pa, v.b_c);
  }
  if (difference < 0.0) {  // vent to the atmosphere
    return -opening * Iso6358MassFlowKg_per_s(p_abs, kAtmosphericPressurePa, v.C_m3_per_s_Pa, v.b_c);
  }
  // P_cmd = 0 and P below the atmosphere: air comes back in through the vent.
  return opening * Iso6358MassFlowKg_per_s(kAtmosphericPressurePa, p_abs, v.C_m3_per_s_Pa, v.b_c);
}

}  // namespace famvr
