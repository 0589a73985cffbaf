#pragma once
// Actuator files (data/latex_fam.json): geometry of Table 1 and the fits of
// docs/model.md section 3, validated on load.

#include <nlohmann/json.hpp>
#include <string>

#include "core/actuator.h"
#include "studies/io/json_fields.h"

namespace famvr {

struct ActuatorData {
  std::string name;
  std::string source;
  std::string description;  ///< optional: what the file is (kept on output when set)
  Actuator actuator;
  double pressure_min_pa = 0.0;  ///< valid range of the fits
  double pressure_max_pa = 0.0;
};

/// Magic braid angle atan(sqrt(2)) = 54.7356 deg, where a = b and the FAM produces no force.
inline constexpr double kMagicAngleDeg = 54.735610317245346;

/// Reads a fit object {"model": "polynomial"|"log", "coefficients": [...]}
/// (polynomial coefficients ascending in Pa; log: [c1, c2] of c1 ln(1 + P / c2)), and
/// optionally the statistics `famvr fit` writes (covariance, rmse, r2, n, pressure_range_Pa),
/// validated but not used.
FitCurve ParseFitCurve(const FieldReader& fit);
nlohmann::json FitCurveToJson(const FitCurve& fit);

/// The "resistive" block {k0_N, k1_N_per_Pa, delta_c, kc_N} of docs/model.md section 17
/// (X26): finite, k >= 0, 0 < delta_c < 1; throws InputError naming the field.
ResistiveParameters ParseResistive(const FieldReader& resistive);
nlohmann::json ResistiveToJson(const ResistiveParameters& r);

/// Empty when the net force X25 of `actuator` is non-decreasing in P on [0, P_sys] for
/// strains up to eps_fit(P_sys) (or it has no resistive block); otherwise a warning that
/// names where it falls (the pressure solves X28 assume it rises).
std::string NetForceMonotoneWarning(const Actuator& actuator, double p_sys_pa);

/// Validates every field; throws InputError naming `file`, the field and the value.
ActuatorData ParseActuatorJson(const nlohmann::json& j, const std::string& file);
ActuatorData LoadActuatorFile(const std::string& path);
nlohmann::json ActuatorToJson(const ActuatorData& data);

/// Throws unless `fit` is positive and strictly increasing on (0, p_max_pa]
/// (checked on a grid of 4096 pressures), and below `upper_bound` there. A check that
/// passed is remembered per thread (it is a pure function of its arguments), so the
/// same fit validated again, as a sweep does at every point, costs a comparison.
void ValidateFitIncreasing(const FitCurve& fit, double p_max_pa, double upper_bound, const FieldReader& where,
                           std::string_view key, std::string_view symbol);

/// Throws unless 0 < P_sys <= the actuator's maximum valid pressure.
void ValidateSupplyPressure(const ActuatorData& actuator, double p_sys_pa, const std::string& where);

/// Throws InputError starting with `where` unless the true FAM produces force at `strain`
/// for some pressure up to P_sys, i.e. strain < eps_fit(P_sys) (E26): below the threshold
/// pressure every map would be all zeros. The message gives P_th(strain) when it exists.
void ValidateStrainBelowFreeStrain(const ActuatorData& actuator, double p_sys_pa, double strain,
                                   const std::string& where);

/// Throws InputError starting with `where` when `strain` is at or beyond the stretched braid's
/// limit eps_e (ActuatorGeometry::EmptyStrain, docs/model.md section 4): no FAM exists there to
/// evaluate (E7 would give a volume <= 1 % of V(0), then a negative one).
void ValidateStrainInsideBraid(const Actuator& actuator, double strain, const std::string& where);

}  // namespace famvr
