#pragma once
// A sweep point's configuration without parsing the study again (issue 33): the base study is
// parsed once into its SimulationConfig, every swept field is resolved once into a setter (the
// field's path -> a function that validates a value as ParseSimulationConfig validates that field,
// with the parser's message, and writes it into the typed configuration), and each point copies
// the base, applies its setters and runs the parser's checks that join several fields
// (CheckLiftSamples, CheckRunLimits of studies/io/study_file.h) on the result.
//
//   const PointConfigBuilder builder(base_study, {"trajectory.duration_s", "scheme"}, "fig11.json");
//   const SimulationConfig config = builder.Build(values, [&] { return "fig11.json point 7 (...)"; });
//
// Fields with setters: scheme; controller.c_SF, s_F, s_eps, KP, KI, KD, Ts_s, substeps, hysteresis,
// min_dwell_s (when the base has a "controller" object); trajectory.duration_s, hold_before_s,
// hold_after_s; trajectory.range_deg and center_deg when the base gives its lift by range,
// theta_start_deg and theta_end_deg when it gives its ends. A space with any other field (the
// actuator, the arm, the valve, a bundle, the scenario, ...) builds every point as before: the
// field set in the study JSON (SetStudyField) and the study parsed (ParseSimulationConfig).

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulator.h"

namespace famvr {

/// The state a point's setters write: the configuration, and the trajectory's range and center
/// (its ends are derived from both after every setter ran, SetLiftFromRange).
struct PointSetterState {
  SimulationConfig config;
  double range_deg = 0.0;
  double center_deg = 0.0;
  bool ends_from_range = false;  ///< a setter changed range_deg or center_deg
};

/// Validates `value` as the study field it sets (the parser's checks and messages: `where`
/// names the point) and writes it into `state`.
using PointSetter = void (*)(PointSetterState& state, const nlohmann::json& value, const std::string& where);

/// The setter of `field` for a base study `base` (resolved, without "space"); nullptr when the
/// field has none (see the list above) or when its meaning depends on fields the base lacks.
PointSetter FindPointSetter(const nlohmann::json& base, const std::string& field);

class PointConfigBuilder {
 public:
  /// Parses `base` (a resolved simulation study without "space") once; throws its InputError
  /// naming `file`. Resolves a setter for each of `fields`.
  PointConfigBuilder(nlohmann::json base, std::vector<std::string> fields, const std::string& file);

  /// The configuration with fields[j] = values[j]: exactly ParseSimulationConfig of the base with
  /// those fields set (SetStudyField), its InputError naming `where()` and the field.
  SimulationConfig Build(const std::vector<nlohmann::json>& values, const std::function<std::string()>& where) const;

  /// Validates one field's value alone on the base (the space's check of its listed values and
  /// range ends, SweepFieldCheck): throws the InputError of the base with that field set.
  void CheckField(const std::string& field, const nlohmann::json& value, const std::string& where) const;

  /// True when every field has a setter (no point is parsed from JSON).
  bool uses_setters() const { return uses_setters_; }
  const std::vector<std::string>& fields() const { return fields_; }
  const SimulationConfig& base_config() const { return base_state_.config; }

 private:
  /// The setters' path, `where` built only for a message.
  SimulationConfig BuildWithSetters(const std::vector<nlohmann::json>& values, const std::string& where) const;

  nlohmann::json base_;
  std::vector<std::string> fields_;
  std::vector<PointSetter> setters_;
  PointSetterState base_state_;
  bool uses_setters_ = false;
};

}  // namespace famvr
