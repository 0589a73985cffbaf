#include "studies/io/adaptation_config.h"

#include <cmath>
#include <numbers>

#include "studies/io/numeric_field.h"

namespace famvr {

namespace {
// docs/input_ranges.md, section "adaptive controller".
constexpr NumericRange kForgetting{0.9, 1.0, false, false};           ///< lambda per sample [-]
constexpr NumericRange kFilterBandwidthHz{0.0, 1000.0, true, false};  ///< omega_f / 2 pi [Hz]
constexpr NumericRange kCovariance{0.0, 1e6, true, false};            ///< P_0, trace bound [per (N m)^2]
constexpr NumericRange kDeadZoneNm{0.0, 1e3};                         ///< d_0 [N m]
constexpr NumericRange kScaleBound{0.0, 10.0, true, false};           ///< s_min, s_max, initial estimates [-]
constexpr NumericRange kTolerance{0.0, 1.0, true, true};              ///< convergence band [-]
constexpr NumericRange kSensorDeg{0.0, 10.0};                         ///< sigma_theta, resolution [deg]
}  // namespace

void ParseAdaptiveController(const FieldReader& c, SimulationConfig& config) {
  if (c.Has("adaptive")) config.adaptation.enabled = c.Boolean("adaptive");
  if (c.Has("adaptation")) {
    if (!config.adaptation.enabled) {
      c.Fail("adaptation", "has no effect without \"adaptive\": true (docs/model.md section 19)");
    }
    const FieldReader a = c.Object("adaptation");
    a.RejectUnknownKeys({"forgetting", "filter_bandwidth_Hz", "initial_covariance_per_N2m2", "max_covariance_per_N2m2",
                         "dead_zone_N_m", "s_min", "s_max", "s_F_initial", "s_eps_initial", "pressures",
                         "convergence_tolerance"});
    AdaptationParameters& p = config.adaptation.parameters;
    if (a.Has("forgetting")) p.forgetting = a.NumberIn("forgetting", kForgetting);
    if (a.Has("filter_bandwidth_Hz")) p.filter_bandwidth_hz = a.NumberIn("filter_bandwidth_Hz", kFilterBandwidthHz);
    if (a.Has("initial_covariance_per_N2m2")) {
      p.initial_covariance = a.NumberIn("initial_covariance_per_N2m2", kCovariance);
    }
    if (a.Has("max_covariance_per_N2m2")) p.max_covariance = a.NumberIn("max_covariance_per_N2m2", kCovariance);
    if (a.Has("dead_zone_N_m")) p.dead_zone_N_m = a.NumberIn("dead_zone_N_m", kDeadZoneNm);
    if (a.Has("s_min")) p.s_min = a.NumberIn("s_min", kScaleBound);
    if (a.Has("s_max")) p.s_max = a.NumberIn("s_max", kScaleBound);
    if (a.Has("s_F_initial")) p.s_F_initial = a.NumberIn("s_F_initial", kScaleBound);
    if (a.Has("s_eps_initial")) p.s_eps_initial = a.NumberIn("s_eps_initial", kScaleBound);
    if (a.Has("convergence_tolerance")) p.convergence_tolerance = a.NumberIn("convergence_tolerance", kTolerance);
    if (a.Has("pressures")) {
      const std::string name = a.String("pressures");
      const auto parsed = ParseAdaptationPressures(name);
      if (!parsed) a.Fail("pressures", "unknown pressures \"" + name + "\" (known: commanded, measured)");
      p.pressures = *parsed;
    }
    if (!(p.s_min < p.s_max)) {
      a.Fail("s_max", "the projection box needs s_min < s_max, got s_min = " + JsonValueText(p.s_min) +
                          ", s_max = " + JsonValueText(p.s_max));
    }
    if (!(p.initial_covariance <= p.max_covariance)) {
      a.Fail("initial_covariance_per_N2m2",
             "exceeds the covariance bound max_covariance_per_N2m2 = " + JsonValueText(p.max_covariance));
    }
    for (const char* key : {"s_F_initial", "s_eps_initial"}) {
      const double v = std::string_view(key) == "s_F_initial" ? p.s_F_initial : p.s_eps_initial;
      if (a.Has(key) && !(v >= p.s_min && v <= p.s_max)) {
        a.Fail(key, "outside the projection box [s_min, s_max] = [" + JsonValueText(p.s_min) + ", " +
                        JsonValueText(p.s_max) + "], got " + JsonValueText(v));
      }
    }
  }
  if (c.Has("sensor")) {  // X40
    const FieldReader s = c.Object("sensor");
    s.RejectUnknownKeys({"sigma_theta_deg", "resolution_deg", "seed", "derivative_filter_Hz"});
    constexpr double kDegToRad = std::numbers::pi / 180.0;
    if (s.Has("sigma_theta_deg")) config.sensor.sigma_theta_rad = s.NumberIn("sigma_theta_deg", kSensorDeg) * kDegToRad;
    if (s.Has("resolution_deg")) config.sensor.resolution_rad = s.NumberIn("resolution_deg", kSensorDeg) * kDegToRad;
    if (s.Has("derivative_filter_Hz")) {  // X41
      config.sensor.derivative_filter_hz = s.NumberIn("derivative_filter_Hz", kFilterBandwidthHz);
    }
    if (s.Has("seed")) config.sensor.seed = static_cast<std::uint64_t>(s.Integer("seed", 0, 2147483647));
  }
}

}  // namespace famvr
