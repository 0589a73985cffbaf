#include "studies/io/actuator_file.h"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

namespace famvr {

namespace {
std::string Kpa(double p_pa) {
  std::ostringstream s;
  s << p_pa / 1e3 << " kPa";
  return s.str();
}

/// The optional statistics `famvr fit` writes next to a fit (covariance, rmse, r2, n,
/// pressure_range_Pa): validated when present, not used by the model.
void ValidateFitStatistics(const FieldReader& fit, size_t coefficients) {
  if (fit.Has("covariance")) {
    const nlohmann::json& rows = fit.Get("covariance");
    if (!rows.is_array() || rows.size() != coefficients) {
      fit.Fail("covariance", "expected a " + std::to_string(coefficients) + " x " + std::to_string(coefficients) +
                                 " array (one row per coefficient), got " + JsonValueText(rows));
    }
    for (size_t i = 0; i < rows.size(); ++i) {
      const nlohmann::json& row = rows[i];
      if (!row.is_array() || row.size() != coefficients) {
        fit.Fail("covariance", "row " + std::to_string(i) + " must have " + std::to_string(coefficients) +
                                   " numbers, got " + JsonValueText(row));
      }
      for (const nlohmann::json& x : row) {
        if (!x.is_number() || !std::isfinite(x.get<double>())) {
          fit.Fail("covariance", "row " + std::to_string(i) + " holds a non-number " + JsonValueText(x));
        }
      }
    }
  }
  if (fit.Has("rmse")) fit.NonNegativeNumber("rmse");
  if (fit.Has("r2")) fit.Number("r2");
  if (fit.Has("n")) fit.Integer("n", 1, 1 << 30);
  if (fit.Has("pressure_range_Pa")) {
    const std::vector<double> range = fit.NumberArray("pressure_range_Pa");
    if (range.size() != 2 || !(range[0] >= 0.0 && range[1] >= range[0])) {
      fit.Fail("pressure_range_Pa",
               "expected [lo, hi] with 0 <= lo <= hi, got " + JsonValueText(fit.Get("pressure_range_Pa")));
    }
  }
}
}  // namespace

FitCurve ParseFitCurve(const FieldReader& fit) {
  fit.RejectUnknownKeys({"model", "coefficients", "covariance", "rmse", "r2", "n", "pressure_range_Pa"});
  const std::string model = fit.String("model");
  const std::vector<double> c = fit.NumberArray("coefficients");
  ValidateFitStatistics(fit, c.size());
  if (model == "polynomial") {
    if (c.empty() || c.size() > static_cast<size_t>(FitCurve::kMaxCoefficients)) {
      fit.Fail("coefficients", "a polynomial needs 1 to " + std::to_string(FitCurve::kMaxCoefficients) +
                                   " coefficients, got " + std::to_string(c.size()));
    }
    return FitCurve::Polynomial(c);
  }
  if (model == "log") {
    if (c.size() != 2)
      fit.Fail("coefficients", "the log model needs [c1, c2], got " + std::to_string(c.size()) + " values");
    if (!(c[1] > 0.0)) fit.Fail("coefficients", "the log model needs c2 > 0, got " + JsonValueText(c[1]));
    return FitCurve::Logarithmic(c[0], c[1]);
  }
  fit.Fail("model", "unknown fit model \"" + model + "\" (known: polynomial, log)");
}

nlohmann::json FitCurveToJson(const FitCurve& fit) {
  nlohmann::json j;
  j["model"] = std::string(FitModelName(fit.model()));
  j["coefficients"] = std::vector<double>(fit.coefficients().begin(), fit.coefficients().end());
  return j;
}

namespace {

/// The fits that passed ValidateFitIncreasing lately, per thread. The check is a
/// pure function of (fit, p_max, upper bound), and a sweep parses the same actuator
/// at every point: a repeated check is then one comparison instead of 4096
/// evaluations. Only passes are remembered (a failure throws each time, with its message).
class PassedFitChecks {
 public:
  bool Contains(const FitCurve& fit, double p_max_pa, double upper_bound) const {
    for (int i = 0; i < count_; ++i) {
      const Entry& e = entries_[i];
      if (e.fit == fit && e.p_max_pa == p_max_pa && e.upper_bound == upper_bound) return true;
    }
    return false;
  }
  void Insert(const FitCurve& fit, double p_max_pa, double upper_bound) {
    entries_[next_] = {fit, p_max_pa, upper_bound};
    next_ = (next_ + 1) % kEntries;
    if (count_ < kEntries) ++count_;
  }

 private:
  struct Entry {
    FitCurve fit;
    double p_max_pa = 0.0;
    double upper_bound = 0.0;
  };
  static constexpr int kEntries = 8;  // an actuator has two fits; a few actuators per study
  std::array<Entry, kEntries> entries_{};
  int count_ = 0;
  int next_ = 0;
};

thread_local PassedFitChecks passed_fit_checks;

}  // namespace

void ValidateFitIncreasing(const FitCurve& fit, double p_max_pa, double upper_bound, const FieldReader& where,
                           std::string_view key, std::string_view symbol) {
  if (passed_fit_checks.Contains(fit, p_max_pa, upper_bound)) return;
  constexpr int kGrid = 4096;
  double previous = fit(0.0);
  for (int i = 1; i <= kGrid; ++i) {
    const double p = p_max_pa * i / kGrid;
    const double y = fit(p);
    const bool ok = std::isfinite(y) && y > 0.0 && y > previous && y < upper_bound;
    if (!ok) {  // the message is built only on failure: a sweep validates every point's actuator
      std::ostringstream message;
      if (!std::isfinite(y)) {
        message << symbol << "(" << Kpa(p) << ") is not finite";
      } else if (!(y > 0.0)) {
        message << "must be positive on (0, " << Kpa(p_max_pa) << "], but " << symbol << "(" << Kpa(p) << ") = " << y;
      } else if (!(y > previous)) {
        message << "must be strictly increasing on (0, " << Kpa(p_max_pa) << "], but " << symbol << "(" << Kpa(p)
                << ") = " << y << " <= " << previous << " at " << Kpa(p_max_pa * (i - 1) / kGrid);
      } else {
        message << "must stay below " << upper_bound << " on (0, " << Kpa(p_max_pa) << "], but " << symbol << "("
                << Kpa(p) << ") = " << y;
      }
      where.Fail(key, message.str());
    }
    previous = y;
  }
  passed_fit_checks.Insert(fit, p_max_pa, upper_bound);
}

ActuatorData ParseActuatorJson(const nlohmann::json& j, const std::string& file) {
  const FieldReader top(j, file);
  top.RejectUnknownKeys({"name", "source", "description", "provenance", "l0_m", "r0_m", "alpha0_deg",
                         "pressure_range_Pa", "blocked_force", "free_strain", "resistive"});
  ActuatorData data;
  data.name = top.String("name");
  data.source = top.String("source");
  if (top.Has("description")) data.description = top.String("description");

  ActuatorGeometry g;
  g.l0_m = top.NumberIn("l0_m", ranges::kLengthM);
  g.r0_m = top.NumberIn("r0_m", ranges::kLengthM);
  g.alpha0_rad = top.NumberInRange("alpha0_deg", 0.0, kMagicAngleDeg) * std::numbers::pi / 180.0;

  const std::vector<double> range = top.NumberArray("pressure_range_Pa");
  if (range.size() != 2)
    top.Fail("pressure_range_Pa", "expected [lo, hi], got " + JsonValueText(top.Get("pressure_range_Pa")));
  if (!(range[0] >= 0.0 && range[1] > range[0] && range[1] <= ranges::kPressurePa.hi)) {
    top.Fail("pressure_range_Pa",
             "expected 0 <= lo < hi <= " + std::to_string(static_cast<long long>(ranges::kPressurePa.hi)) +
                 " Pa, got " + JsonValueText(top.Get("pressure_range_Pa")));
  }
  data.pressure_min_pa = range[0];
  data.pressure_max_pa = range[1];

  const FitCurve blocked_force = ParseFitCurve(top.Object("blocked_force"));
  const FitCurve free_strain = ParseFitCurve(top.Object("free_strain"));
  ValidateFitIncreasing(blocked_force, data.pressure_max_pa, std::numeric_limits<double>::infinity(), top,
                        "blocked_force", "F_fit");
  ValidateFitIncreasing(free_strain, data.pressure_max_pa, 1.0, top, "free_strain", "eps_fit");
  data.actuator = Actuator(g, blocked_force, free_strain);
  if (top.Has("resistive")) data.actuator = data.actuator.WithResistance(ParseResistive(top.Object("resistive")));
  return data;
}

ResistiveParameters ParseResistive(const FieldReader& r) {
  // The statistics `famvr fit --compression` writes are accepted and not used (as for the fits).
  r.RejectUnknownKeys({"k0_N", "k1_N_per_Pa", "delta_c", "kc_N", "covariance", "standard_error", "interval_half_width",
                       "confidence", "rmse_N", "sigma_N", "n"});
  ResistiveParameters p;  // X26: finite, k >= 0, 0 < delta_c < 1
  p.k0_N = r.NonNegativeNumber("k0_N");
  p.k1_N_per_Pa = r.NonNegativeNumber("k1_N_per_Pa");
  p.delta_c = r.NumberInRange("delta_c", 0.0, 1.0);
  p.kc_N = r.NonNegativeNumber("kc_N");
  return p;
}

nlohmann::json ResistiveToJson(const ResistiveParameters& r) {
  return {{"k0_N", r.k0_N}, {"k1_N_per_Pa", r.k1_N_per_Pa}, {"delta_c", r.delta_c}, {"kc_N", r.kc_N}};
}

std::string NetForceMonotoneWarning(const Actuator& actuator, double p_sys_pa) {
  if (!actuator.resistive()) return "";
  const double strain_max = actuator.FreeStrain(p_sys_pa);
  const std::optional<MonotoneViolation> v =
      NetForceMonotoneViolation(actuator, p_sys_pa, ActuatorGeometry::kMinStrain, strain_max);
  if (!v) return "";
  std::ostringstream message;
  message << "the net force X25 of this resistive actuator falls with pressure at strain " << v->strain << " near "
          << Kpa(v->pressure_pa) << " (F(" << Kpa(v->pressure_pa) << ") = " << actuator.Force(v->pressure_pa, v->strain)
          << " N < F(" << Kpa(v->pressure_pa - v->step_pa)
          << ") = " << actuator.Force(v->pressure_pa - v->step_pa, v->strain)
          << " N): the controller's pressure solves (X28) then find a root, not necessarily the smallest; "
             "lower k1_N_per_Pa";
  return message.str();
}

ActuatorData LoadActuatorFile(const std::string& path) { return ParseActuatorJson(ReadJsonFile(path), path); }

nlohmann::json ActuatorToJson(const ActuatorData& data) {
  const ActuatorGeometry& g = data.actuator.geometry();
  nlohmann::json j;
  j["name"] = data.name;
  j["source"] = data.source;
  if (!data.description.empty()) j["description"] = data.description;
  j["l0_m"] = g.l0_m;
  j["r0_m"] = g.r0_m;
  j["alpha0_deg"] = g.alpha0_rad * 180.0 / std::numbers::pi;
  j["pressure_range_Pa"] = {data.pressure_min_pa, data.pressure_max_pa};
  j["blocked_force"] = FitCurveToJson(data.actuator.blocked_force_fit());
  j["free_strain"] = FitCurveToJson(data.actuator.free_strain_fit());
  if (data.actuator.resistive()) j["resistive"] = ResistiveToJson(data.actuator.resistive_parameters());
  return j;
}

void ValidateSupplyPressure(const ActuatorData& actuator, double p_sys_pa, const std::string& where) {
  if (!(p_sys_pa > 0.0 && p_sys_pa <= actuator.pressure_max_pa)) {
    std::ostringstream message;
    message << where << ": supply pressure " << Kpa(p_sys_pa) << " is outside the actuator's valid range (0, "
            << Kpa(actuator.pressure_max_pa) << "] of " << actuator.name;
    throw InputError(message.str());
  }
}

void ValidateStrainBelowFreeStrain(const ActuatorData& actuator, double p_sys_pa, double strain,
                                   const std::string& where) {
  const double free_strain = actuator.actuator.FreeStrain(p_sys_pa);
  if (strain < free_strain) return;
  std::ostringstream message;
  message << where << ": at strain " << strain
          << " the FAM is buckled at every pressure up to P_sys = " << Kpa(p_sys_pa)
          << " (eps_fit(P_sys) = " << free_strain << " <= strain), so every output force is 0";
  const double threshold = actuator.actuator.ThresholdPressure(strain, actuator.pressure_max_pa);
  if (std::isfinite(threshold)) {
    message << "; the threshold pressure P_th(" << strain << ") is " << Kpa(threshold) << ": raise P_sys above it";
  } else {
    message << "; eps_fit stays below it over the actuator's whole range (up to " << Kpa(actuator.pressure_max_pa)
            << "): lower the strain";
  }
  throw InputError(message.str());
}

void ValidateStrainInsideBraid(const Actuator& actuator, double strain, const std::string& where) {
  const ActuatorGeometry& g = actuator.geometry();
  if (strain > actuator.empty_strain()) return;
  std::ostringstream message;
  message << where << ": strain " << strain
          << " is beyond the stretched braid's limit: the FAM is empty at eps <= " << actuator.empty_strain()
          << " (E7 at 1 % of V(0); the braid is straight at 1 - 1/cos(alpha0) = " << g.braid_limit_strain()
          << "), so there is no FAM state to evaluate";
  throw InputError(message.str());
}

}  // namespace famvr
