#include "studies/sweep/point_setters.h"

#include <string_view>

#include "base/input_error.h"
#include "core/units.h"
#include "studies/io/json_fields.h"
#include "studies/io/numeric_field.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

namespace {

using nlohmann::json;

/// The swept value as the one field of its object, read as ParseSimulationConfig reads that
/// object ("controller", "trajectory" or the top): the same checks and the same messages
/// ("WHERE: field "controller.KP": must be ..., got ...").
class OneField {
 public:
  OneField(std::string_view object, const char* key, const json& value, const std::string& where)
      : holder_(json::object()), reader_(holder_, where, std::string(object)), key_(key) {
    holder_[key] = value;
  }
  const FieldReader& reader() const { return reader_; }
  double NumberIn(const NumericRange& range) const { return reader_.NumberIn(key_, range); }
  double Number() const { return reader_.Number(key_); }

 private:
  json holder_;
  FieldReader reader_;
  const char* key_;
};

bool BaseHasObject(const json& base, const char* key) { return base.contains(key) && base[key].is_object(); }
bool BaseHasController(const json& base) { return BaseHasObject(base, "controller"); }
bool BaseAlways(const json&) { return true; }
bool BaseTrajectoryHas(const json& base, const char* key) {
  return BaseHasObject(base, "trajectory") && base["trajectory"].contains(key);
}
bool BaseRanged(const json& base) { return BaseTrajectoryHas(base, "range_deg"); }
bool BaseEnds(const json& base) { return BaseTrajectoryHas(base, "theta_start_deg"); }

struct SetterEntry {
  const char* field;
  bool (*available)(const json& base);
  PointSetter setter;
};

// Each setter reads its value as the parser's line for that field does (studies/io/study_file.cpp,
// ParseSimulationConfig); tests/studies/sweep/test_point_setters.cpp compares every message.
const SetterEntry kSetters[] = {
    {"scheme", BaseAlways,
     [](PointSetterState& s, const json& v, const std::string& where) {
       const OneField f("", "scheme", v, where);
       const std::string scheme = f.reader().String("scheme");
       const auto parsed = ParseScheme(scheme);
       if (!parsed) f.reader().Fail("scheme", "unknown scheme \"" + scheme + "\" (known: batch, orderly, semu)");
       s.config.scheme = *parsed;
     }},
    {"controller.c_SF", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.controller_model.c_SF = OneField("controller", "c_SF", v, where).NumberIn(ranges::kModelScale);
     }},
    {"controller.s_F", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.controller_model.s_F = OneField("controller", "s_F", v, where).NumberIn(ranges::kModelScale);
     }},
    {"controller.s_eps", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.controller_model.s_eps = OneField("controller", "s_eps", v, where).NumberIn(ranges::kModelScale);
     }},
    {"controller.KP", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.gains.KP_N_per_rad = OneField("controller", "KP", v, where).NumberIn(ranges::kGain);
     }},
    {"controller.KI", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.gains.KI_N_per_rad_s = OneField("controller", "KI", v, where).NumberIn(ranges::kGain);
     }},
    {"controller.KD", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.gains.KD_N_s_per_rad = OneField("controller", "KD", v, where).NumberIn(ranges::kGain);
     }},
    {"controller.Ts_s", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.Ts_s = OneField("controller", "Ts_s", v, where).NumberIn(ranges::kSampleTimeS);
     }},
    {"controller.substeps", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.substeps = OneField("controller", "substeps", v, where).reader().Integer("substeps", 1, 1000);
     }},
    {"controller.hysteresis", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       const OneField f("controller", "hysteresis", v, where);
       const double h = f.Number();
       if (!(h >= 0.0 && h < 1.0)) {
         f.reader().Fail("hysteresis", "the band is a fraction of F_max, 0 <= h < 1, got " +
                                           JsonValueText(f.reader().Get("hysteresis")));
       }
       s.config.switching.hysteresis = h;
     }},
    {"controller.min_dwell_s", BaseHasController,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.switching.min_dwell_s =
           OneField("controller", "min_dwell_s", v, where).reader().NonNegativeNumber("min_dwell_s");
     }},
    {"trajectory.duration_s", BaseAlways,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.trajectory.duration_s = OneField("trajectory", "duration_s", v, where).NumberIn(ranges::kDurationS);
     }},
    {"trajectory.hold_before_s", BaseAlways,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.trajectory.hold_before_s = OneField("trajectory", "hold_before_s", v, where).NumberIn(ranges::kHoldS);
     }},
    {"trajectory.hold_after_s", BaseAlways,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.trajectory.hold_after_s = OneField("trajectory", "hold_after_s", v, where).NumberIn(ranges::kHoldS);
     }},
    {"trajectory.range_deg", BaseRanged,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.range_deg = OneField("trajectory", "range_deg", v, where).NumberIn(ranges::kRangeDeg);
       s.ends_from_range = true;
     }},
    {"trajectory.center_deg", BaseRanged,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.center_deg = OneField("trajectory", "center_deg", v, where).Number();
       s.ends_from_range = true;
     }},
    {"trajectory.theta_start_deg", BaseEnds,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.trajectory.theta_start_rad =
           OneField("trajectory", "theta_start_deg", v, where).reader().NumberInRange("theta_start_deg", -90.0, 90.0) *
           kDegToRad;
     }},
    {"trajectory.theta_end_deg", BaseEnds,
     [](PointSetterState& s, const json& v, const std::string& where) {
       s.config.trajectory.theta_end_rad =
           OneField("trajectory", "theta_end_deg", v, where).reader().NumberInRange("theta_end_deg", -90.0, 90.0) *
           kDegToRad;
     }},
};

/// The checks of ParseSimulationConfig that join fields, on a configuration the setters changed.
void FinishPoint(PointSetterState& s, const std::string& where) {
  if (s.ends_from_range) {
    const json empty = json::object();
    SetLiftFromRange(FieldReader(empty, where, "trajectory"), s.range_deg, s.center_deg, s.config.trajectory);
  }
  CheckLiftSamples(s.config, where);
  CheckRunLimits(s.config, where);
}

}  // namespace

PointSetter FindPointSetter(const json& base, const std::string& field) {
  for (const SetterEntry& e : kSetters) {
    if (field == e.field) return e.available(base) ? e.setter : nullptr;
  }
  return nullptr;
}

PointConfigBuilder::PointConfigBuilder(json base, std::vector<std::string> fields, const std::string& file)
    : base_(std::move(base)), fields_(std::move(fields)) {
  base_state_.config = ParseSimulationConfig(base_, file);
  if (BaseRanged(base_)) {
    const json& t = base_["trajectory"];
    base_state_.range_deg = t["range_deg"].get<double>();
    base_state_.center_deg = t.contains("center_deg") ? t["center_deg"].get<double>() : 0.0;
  }
  uses_setters_ = true;
  for (const std::string& field : fields_) {
    setters_.push_back(FindPointSetter(base_, field));
    uses_setters_ = uses_setters_ && setters_.back() != nullptr;
  }
}

SimulationConfig PointConfigBuilder::BuildWithSetters(const std::vector<json>& values, const std::string& where) const {
  PointSetterState s = base_state_;
  for (size_t j = 0; j < setters_.size() && j < values.size(); ++j) setters_[j](s, values[j], where);
  FinishPoint(s, where);
  return std::move(s.config);
}

SimulationConfig PointConfigBuilder::Build(const std::vector<json>& values,
                                           const std::function<std::string()>& where) const {
  if (!uses_setters_) return ParseSimulationConfig(StudyAtPoint(base_, fields_, values), where());
  try {
    return BuildWithSetters(values, std::string());
  } catch (const InputError&) {
    // The point is bad: build it again naming it (the same checks in the same order throw again).
    BuildWithSetters(values, where());
    throw;
  }
}

void PointConfigBuilder::CheckField(const std::string& field, const json& value, const std::string& where) const {
  const PointSetter setter = FindPointSetter(base_, field);
  if (setter == nullptr) {
    json point = base_;
    SetStudyField(point, field, value);
    ParseSimulationConfig(point, where);
    return;
  }
  PointSetterState s = base_state_;
  setter(s, value, where);
  FinishPoint(s, where);
}

}  // namespace famvr
