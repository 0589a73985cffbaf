#include "studies/io/study_file.h"

#include "studies/io/adaptation_config.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "core/units.h"
#include "studies/io/actuator_file.h"
#include "studies/io/arm_file.h"
#include "studies/io/folder_name.h"
#include "studies/io/install_paths.h"
#include "studies/io/json_fields.h"
#include "studies/io/number_format.h"

namespace famvr {

namespace {

/// Arm angles are limited to |theta| < 90 deg (the arm above or below the pivot).
constexpr double kMaxAngleDeg = 90.0;
/// A run may have at most this many samples (the CSV and the run time stay finite).
constexpr double kMaxSamples = 2e9;

std::string ResolvePath(const std::string& reference, const std::string& study_path) {
  const std::filesystem::path p(reference);
  if (p.is_absolute()) return reference;
  const std::filesystem::path dir = std::filesystem::path(study_path).parent_path();
  return (dir / p).lexically_normal().string();
}

std::string DefaultDataFile(const char* name) { return DataDirectory() + "/" + name; }

/// Where a resolved "arm" keeps the values its file gave for fields the study did not set.
constexpr const char* kFileFieldsKey = "file_fields";

/// Resolves one "actuator" / "arm" value (see ResolveStudyReferences).
nlohmann::json ResolveReference(const nlohmann::json& value, const std::string& study_path, const std::string& field) {
  std::string file;
  nlohmann::json overrides = nlohmann::json::object();
  if (value.is_string()) {
    file = value.get<std::string>();
  } else if (value.is_object()) {
    if (!value.contains("file")) return value;  // inline data or run overrides
    if (!value["file"].is_string()) {
      throw InputError(study_path + ": field \"" + field + ".file\": expected a file path, got " +
                       JsonValueText(value["file"]));
    }
    file = value["file"].get<std::string>();
    overrides = value;
    overrides.erase("file");
  } else {
    throw InputError(study_path + ": field \"" + field + "\": expected a file path or an object, got " +
                     JsonValueText(value));
  }
  const std::string path = ResolvePath(file, study_path);
  nlohmann::json contents;
  try {
    contents = ReadJsonFile(path);
  } catch (const InputError& e) {
    throw InputError(study_path + ": field \"" + field + "\": " + e.what());
  }
  if (!contents.is_object()) {
    throw InputError(study_path + ": field \"" + field + "\": " + path + " does not hold a JSON object");
  }
  // The arm file's value of a field a listed bundle replaces is kept apart from the study's own
  // (issue 29): an explicit arm.units_per_bundle that contradicts the bundle is refused, the file's
  // default is replaced (ParseSimulationConfig).
  nlohmann::json file_fields = nlohmann::json::object();
  if (field.ends_with("arm") && contents.contains("units_per_bundle") && !overrides.contains("units_per_bundle")) {
    file_fields["units_per_bundle"] = contents["units_per_bundle"];
  }
  nlohmann::json resolved = DeepMerge(std::move(contents), overrides);
  resolved["file"] = path;
  if (!file_fields.empty()) resolved[kFileFieldsKey] = std::move(file_fields);
  return resolved;
}

/// The bundle fields of docs/model.md section 16 (a study gives "bundle" or one or both sides).
constexpr std::array<const char*, 3> kBundleKeys = {"bundle", "bundle_plus", "bundle_minus"};

/// Each listed MU's "actuator" of a bundle object is a reference like the study's own.
void ResolveBundleUnits(nlohmann::json& bundle, const std::string& study_path, const std::string& prefix) {
  if (!bundle.is_object() || !bundle.contains("units") || !bundle["units"].is_array()) return;  // named when parsed
  nlohmann::json& units = bundle["units"];
  for (size_t i = 0; i < units.size(); ++i) {
    if (units[i].is_object() && units[i].contains("actuator")) {
      units[i]["actuator"] =
          ResolveReference(units[i]["actuator"], study_path, prefix + "units[" + std::to_string(i) + "].actuator");
    }
  }
}

void ResolveIn(nlohmann::json& object, const std::string& study_path, const std::string& prefix) {
  for (const char* key : {"actuator", "arm", "controller_actuator"}) {
    if (object.contains(key)) object[key] = ResolveReference(object[key], study_path, prefix + key);
  }
  for (const char* key : kBundleKeys) {
    if (object.contains(key)) ResolveBundleUnits(object[key], study_path, prefix + key + ".");
  }
}

/// A resolved "actuator" / "arm" object without its provenance field, and the
/// name to use in messages.
std::pair<nlohmann::json, std::string> Inline(const FieldReader& top, std::string_view key) {
  const nlohmann::json& value = top.Get(key);
  if (!value.is_object()) {
    top.Fail(key, "expected an object (references must be resolved first), got " + JsonValueText(value));
  }
  nlohmann::json data = value;
  std::string where = top.file() + ": " + top.FieldPath(key);
  if (data.contains("file")) {
    if (data["file"].is_string()) where += " (" + data["file"].get<std::string>() + ")";
    data.erase("file");
  }
  data.erase(kFileFieldsKey);
  return {std::move(data), where};
}

/// Exact equality of two JSON values: the same types (1 and 1.0 differ) and numbers
/// bit for bit (0.0 and -0.0 differ), so equal values parse to equal results.
bool SameJson(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case nlohmann::json::value_t::object: {
      if (a.size() != b.size()) return false;
      for (auto it = a.begin(); it != a.end(); ++it) {
        const auto other = b.find(it.key());
        if (other == b.end() || !SameJson(*it, *other)) return false;
      }
      return true;
    }
    case nlohmann::json::value_t::array:
      if (a.size() != b.size()) return false;
      for (size_t i = 0; i < a.size(); ++i) {
        if (!SameJson(a[i], b[i])) return false;
      }
      return true;
    case nlohmann::json::value_t::number_float:
      return std::bit_cast<uint64_t>(a.get<double>()) == std::bit_cast<uint64_t>(b.get<double>());
    default:
      return a == b;
  }
}

/// parse(data, where), remembering per thread the last content that parsed: the
/// points of a sweep share their actuator and arm, so these are parsed and validated
/// once per distinct content and thread, not at every point (issue 12). The result
/// does not depend on `where` (it only names the place in messages), and a failing
/// parse is never remembered, so every bad point still reports its own error.
template <class Data, Data (*Parse)(const nlohmann::json&, const std::string&)>
const Data& ParseRemembered(const nlohmann::json& data, const std::string& where) {
  struct Memo {
    bool valid = false;
    nlohmann::json content;
    Data parsed;
  };
  thread_local Memo memo;
  if (!memo.valid || !SameJson(memo.content, data)) {
    memo.valid = false;
    memo.parsed = Parse(data, where);
    memo.content = data;
    memo.valid = true;
  }
  return memo.parsed;
}

/// A listed bundle (docs/model.md section 16): {"units": [{"actuator": ..., "count": c}, ...],
/// "order": "listed" | "size"}. Every MU shares the study actuator's l0 (the plant's strains,
/// E4); P_sys must lie in each MU's fit range.
BundleList ParseBundleObject(const FieldReader& b, double l0_m, double p_sys_pa) {
  b.RejectUnknownKeys({"units", "order", "mounting"});
  BundleList list;
  if (b.Has("mounting")) {  // docs/model.md section 17
    const std::string mounting = b.String("mounting");
    const auto parsed = ParseMounting(mounting);
    if (!parsed) b.Fail("mounting", "unknown mounting \"" + mounting + "\" (known: fixed_end, tendon)");
    list.mounting = *parsed;
    // A bundle object may hold only the mounting: N identical MUs of the study actuator.
    if (!b.Has("units")) {
      if (b.Has("order")) b.Fail("order", "an order needs listed \"units\"");
      return list;
    }
  }
  if (b.Has("order")) {
    const std::string order = b.String("order");
    const auto parsed = ParseRecruitmentOrder(order);
    if (!parsed) b.Fail("order", "unknown order \"" + order + "\" (known: listed, size)");
    list.order = *parsed;
  }
  const nlohmann::json& units = b.Get("units");
  if (!units.is_array() || units.empty()) {
    b.Fail("units",
           "expected a non-empty array of {\"actuator\": ..., \"count\": ...} objects, got " + JsonValueText(units));
  }
  const std::string units_path = b.FieldPath("units");
  double first_l0 = 0.0;
  for (size_t i = 0; i < units.size(); ++i) {
    const FieldReader u(units[i], b.file(), units_path + "[" + std::to_string(i) + "]");
    if (!units[i].is_object()) {
      b.Fail("units", "entry " + std::to_string(i) + " is not an object: " + JsonValueText(units[i]));
    }
    u.RejectUnknownKeys({"actuator", "count"});
    const int count = u.Integer("count", 1, kMaxUnitsPerBundle);
    const auto [actuator_json, actuator_where] = Inline(u, "actuator");
    const ActuatorData data = ParseActuatorJson(actuator_json, actuator_where);
    const double l0 = data.actuator.geometry().l0_m;
    if (i == 0) first_l0 = l0;
    if (l0 != first_l0) {
      u.Fail("actuator", "l0_m = " + FormatNumber(l0) + " m differs from " + units_path + "[0]'s l0_m = " +
                             FormatNumber(first_l0) + " m: the MUs of a bundle share their length and strain");
    }
    if (std::isfinite(l0_m) && l0 != l0_m) {
      u.Fail("actuator", "l0_m = " + FormatNumber(l0) + " m differs from the study actuator's l0_m = " +
                             FormatNumber(l0_m) + " m: both bundles and the arm's strains (E4) share l0");
    }
    if (list.units.units() + count > kMaxUnitsPerBundle) {
      u.Fail("count", "the bundle would hold " + std::to_string(list.units.units() + count) + " MUs (at most " +
                          std::to_string(kMaxUnitsPerBundle) + ")");
    }
    ValidateSupplyPressure(data, p_sys_pa, actuator_where + ": P_sys (arm field \"P_sys_Pa\")");
    list.units.Add(data.actuator, count);
  }
  return list;
}

BundleList ParseBundle(const FieldReader& top, std::string_view key, double l0_m, double p_sys_pa) {
  return ParseBundleObject(top.Object(key), l0_m, p_sys_pa);
}

}  // namespace

BundleList LoadBundleFile(const std::string& path, double p_sys_pa) {
  nlohmann::json bundle = ReadJsonFile(path);
  if (!bundle.is_object()) {
    throw InputError(path + ": expected a JSON object {\"units\": [...], \"order\": ...}, got " +
                     JsonValueText(bundle));
  }
  ResolveBundleUnits(bundle, path, "");
  return ParseBundleObject(FieldReader(bundle, path), std::numeric_limits<double>::quiet_NaN(), p_sys_pa);
}

nlohmann::json DeepMerge(nlohmann::json base, const nlohmann::json& overrides) {
  if (!base.is_object() || !overrides.is_object()) return overrides;
  for (const auto& item : overrides.items()) {
    auto it = base.find(item.key());
    if (it == base.end()) {
      base[item.key()] = item.value();
    } else {
      *it = DeepMerge(std::move(*it), item.value());
    }
  }
  return base;
}

nlohmann::json ResolveStudyReferences(const nlohmann::json& study, const std::string& study_path) {
  const FieldReader top(study, study_path);  // checks it is an object
  nlohmann::json resolved = study;
  if (!resolved.contains("actuator")) resolved["actuator"] = DefaultDataFile("latex_fam.json");
  if (!resolved.contains("arm")) resolved["arm"] = DefaultDataFile("arm.json");
  ResolveIn(resolved, study_path, "");
  if (resolved.contains("runs") && resolved["runs"].is_array()) {
    nlohmann::json& runs = resolved["runs"];
    for (size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].is_object()) ResolveIn(runs[i], study_path, "runs[" + std::to_string(i) + "].");
    }
  }
  return resolved;
}

std::vector<StudyRun> ExpandRuns(const nlohmann::json& resolved_study, const std::string& study_path) {
  const FieldReader top(resolved_study, study_path);
  nlohmann::json base = resolved_study;
  base.erase("runs");
  std::vector<StudyRun> runs;
  if (!top.Has("runs")) {
    std::string name = top.Has("name") ? top.String("name") : std::filesystem::path(study_path).stem().string();
    if (!IsSafeFolderName(name))
      top.Fail("name", std::string("a run name ") + kSafeFolderNameRule + ", got \"" + name + "\"");
    base["name"] = name;
    runs.push_back({name, std::move(base)});
    return runs;
  }
  const nlohmann::json& list = top.Get("runs");
  if (!list.is_array() || list.empty())
    top.Fail("runs", "expected a non-empty array of run objects, got " + JsonValueText(list));
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string key = "runs[" + std::to_string(i) + "]";
    const FieldReader run(list[i], study_path, key);
    const std::string name = run.String("name");
    if (!IsSafeFolderName(name))
      run.Fail("name", std::string("a run name ") + kSafeFolderNameRule + ", got \"" + name + "\"");
    if (!names.insert(name).second) run.Fail("name", "duplicate run name \"" + name + "\"");
    nlohmann::json spec = DeepMerge(base, list[i]);
    runs.push_back({name, std::move(spec)});
  }
  return runs;
}

namespace {
/// "fluid": "incompressible" | "air" and "valve": {"model": "ideal" | "first_order" |
/// "iso6358", "tau_s", "C_m3_per_s_Pa", "b_c", "dP_band_Pa"} (docs/model.md section 13).
void ParseFluidAndValve(const FieldReader& top, SimulationConfig& config) {
  FluidValveParameters& fv = config.fluid_valve;
  if (top.Has("fluid")) {
    const std::string name = top.String("fluid");
    const auto fluid = ParseFluid(name);
    if (!fluid) top.Fail("fluid", "unknown fluid \"" + name + "\" (known: incompressible, air)");
    fv.fluid = *fluid;
  }
  if (top.Has("valve")) {
    const FieldReader v = top.Object("valve");
    v.RejectUnknownKeys({"model", "tau_s", "C_m3_per_s_Pa", "b_c", "dP_band_Pa"});
    // The model decides which other fields mean something: it is required, and a field of
    // another model is a contradiction (never silently ignored).
    if (!v.Has("model")) {
      v.Fail("model", "a valve needs its \"model\" (ideal, first_order or iso6358): its other fields depend on it");
    }
    const std::string name = v.String("model");
    const auto valve = ParseValve(name);
    if (!valve) v.Fail("model", "unknown valve model \"" + name + "\" (known: ideal, first_order, iso6358)");
    fv.valve = *valve;
    const auto belongs_to = [&](const char* field, ValveModel owner) {
      if (fv.valve != owner && v.Has(field)) {
        v.Fail(field, "is a field of the " + std::string(ValveName(owner)) + " valve, but the valve's model is \"" +
                          name + "\" (remove the field or change the model)");
      }
    };
    belongs_to("tau_s", ValveModel::kFirstOrder);
    belongs_to("C_m3_per_s_Pa", ValveModel::kIso6358);
    belongs_to("b_c", ValveModel::kIso6358);
    belongs_to("dP_band_Pa", ValveModel::kIso6358);
    if (v.Has("tau_s")) fv.tau_s = v.NumberIn("tau_s", ranges::kValveTimeS);
    if (v.Has("C_m3_per_s_Pa")) fv.C_m3_per_s_Pa = v.NumberIn("C_m3_per_s_Pa", ranges::kSonicConductance);
    if (v.Has("b_c")) fv.b_c = v.NumberIn("b_c", ranges::kCriticalRatio);
    if (v.Has("dP_band_Pa")) fv.dP_band_Pa = v.NumberIn("dP_band_Pa", ranges::kClosingBandPa);
    if (fv.valve == ValveModel::kIso6358 && fv.fluid != FluidModel::kAir) {
      v.Fail("model", "the iso6358 valve is a gas valve (X9, X10): it needs \"fluid\": \"air\"");
    }
  }
}
}  // namespace

SimulationConfig ParseSimulationConfig(const nlohmann::json& resolved_run, const std::string& where,
                                       std::initializer_list<std::string_view> extra_top_level_keys) {
  const FieldReader top(resolved_run, where);
  for (const auto& item : resolved_run.items()) {
    bool known = false;
    for (std::string_view k : {"name", "description", "actuator", "controller_actuator", "arm", "scheme", "controller",
                               "trajectory", "fluid", "valve", "bundle", "bundle_plus", "bundle_minus"}) {
      known = known || k == item.key();
    }
    for (std::string_view k : extra_top_level_keys) known = known || k == item.key();
    if (!known) {
      std::string list =
          "name, description, actuator, controller_actuator, arm, scheme, controller, trajectory, fluid, valve, "
          "bundle, "
          "bundle_plus, bundle_minus";
      for (std::string_view k : extra_top_level_keys) list += ", " + std::string(k);
      top.Fail(item.key(), "unknown field (known: " + list + ")");
    }
  }
  if (top.Has("name")) top.String("name");
  if (top.Has("description")) top.String("description");

  SimulationConfig config;
  const auto [actuator_json, actuator_where] = Inline(top, "actuator");
  const ActuatorData& actuator = ParseRemembered<ActuatorData, ParseActuatorJson>(actuator_json, actuator_where);
  config.truth = actuator.actuator;
  const auto [arm_json, arm_where] = Inline(top, "arm");
  const ArmData& arm = ParseRemembered<ArmData, ParseArmJson>(arm_json, arm_where);
  config.arm = arm.arm;
  config.gains = arm.gains;
  ValidateSupplyPressure(actuator, config.arm.P_sys_Pa, arm_where + ": field \"P_sys_Pa\"");
  // The actuator the controller's model is built from when it is not the plant's (docs/model.md
  // section 7 builds it from the true actuator; section 14, X11: a fitted model of a drawn plant).
  if (top.Has("controller_actuator")) {
    const auto [model_json, model_where] = Inline(top, "controller_actuator");
    const ActuatorData model = ParseActuatorJson(model_json, model_where);
    ValidateSupplyPressure(model, config.arm.P_sys_Pa, arm_where + ": field \"P_sys_Pa\"");
    config.controller_nominal = model.actuator;
  }

  // Listed bundles (docs/model.md section 16): "bundle" for both, or either side alone.
  if (top.Has("bundle") && (top.Has("bundle_plus") || top.Has("bundle_minus"))) {
    top.Fail(top.Has("bundle_plus") ? "bundle_plus" : "bundle_minus",
             "give either \"bundle\" (both bundles) or \"bundle_plus\" / \"bundle_minus\", not both");
  }
  const double l0 = config.truth.geometry().l0_m;
  if (top.Has("bundle")) {
    config.bundle_plus = ParseBundle(top, "bundle", l0, config.arm.P_sys_Pa);
    config.bundle_minus = config.bundle_plus;
  }
  if (top.Has("bundle_plus")) config.bundle_plus = ParseBundle(top, "bundle_plus", l0, config.arm.P_sys_Pa);
  if (top.Has("bundle_minus")) config.bundle_minus = ParseBundle(top, "bundle_minus", l0, config.arm.P_sys_Pa);
  // N of the listed bundle(s); an unlisted side gets N MUs of the study actuator.
  if (config.bundle_plus.listed() && config.bundle_minus.listed() &&
      config.bundle_plus.units.units() != config.bundle_minus.units.units()) {
    top.Fail("bundle_minus", "lists " + std::to_string(config.bundle_minus.units.units()) +
                                 " MUs but bundle_plus lists " + std::to_string(config.bundle_plus.units.units()) +
                                 ": both bundles have the same N");
  }
  const int arm_units = config.arm.units_per_bundle;
  if (config.bundle_plus.listed()) config.arm.units_per_bundle = config.bundle_plus.units.units();
  if (config.bundle_minus.listed()) config.arm.units_per_bundle = config.bundle_minus.units.units();
  // The arm file's N is a default the listed bundle replaces; an N the study gives itself (inline,
  // a run, a sweep or a flag) must agree with the bundle (issue 29: never ignore a field).
  if (arm_units != config.arm.units_per_bundle) {
    const nlohmann::json& arm_value = top.Get("arm");
    const nlohmann::json* from_file = arm_value.contains(kFileFieldsKey) && arm_value[kFileFieldsKey].is_object() &&
                                              arm_value[kFileFieldsKey].contains("units_per_bundle")
                                          ? &arm_value[kFileFieldsKey]["units_per_bundle"]
                                          : nullptr;
    if (from_file == nullptr || !SameJson(*from_file, arm_value["units_per_bundle"])) {
      const char* side = config.bundle_plus.listed() ? (top.Has("bundle") ? "bundle" : "bundle_plus") : "bundle_minus";
      const std::string arm_file = arm_value.contains("file") && arm_value["file"].is_string()
                                       ? " (arm file " + arm_value["file"].get<std::string>() + ")"
                                       : "";
      top.Fail("arm.units_per_bundle",
               std::to_string(arm_units) + arm_file + " contradicts \"" + side + "\", which lists " +
                   std::to_string(config.arm.units_per_bundle) +
                   " MUs (docs/model.md section 16: a listed bundle gives N); remove arm.units_per_bundle or set it "
                   "to " +
                   std::to_string(config.arm.units_per_bundle));
    }
  }
  // A listed bundle's MUs carry their own actuators and controller models (section 16): the controller's
  // actuator of the unlisted MUs would silently apply to none of them (issue 28). Only both sides
  // listed make it void; one unlisted side still uses it.
  if (top.Has("controller_actuator") && config.bundle_plus.listed() && config.bundle_minus.listed()) {
    top.Fail("controller_actuator",
             "has no effect with a listed \"bundle\" (docs/model.md section 16: every listed MU's controller model "
             "is built from its own actuator file); remove it, or give the MUs the actuators you mean");
  }

  const std::string scheme = top.String("scheme");
  const auto parsed_scheme = ParseScheme(scheme);
  if (!parsed_scheme) top.Fail("scheme", "unknown scheme \"" + scheme + "\" (known: batch, orderly, semu)");
  config.scheme = *parsed_scheme;

  if (top.Has("controller")) {
    const FieldReader c = top.Object("controller");
    c.RejectUnknownKeys({"scenario", "s_F", "s_eps", "c_SF", "KP", "KI", "KD", "Ts_s", "substeps", "hysteresis",
                         "min_dwell_s", "resistance", "adaptive", "adaptation", "sensor"});
    ModelScenario scenario = ModelScenario::kCorrected;
    if (c.Has("scenario")) {
      const std::string key = c.String("scenario");
      const auto parsed = ParseScenario(key);
      if (!parsed) {
        std::string list;
        for (ModelScenario s : kAllScenarios) list += (list.empty() ? "" : ", ") + std::string(ScenarioKey(s));
        c.Fail("scenario", "unknown scenario \"" + key + "\" (known: " + list + ")");
      }
      scenario = *parsed;
    }
    config.controller_model = SpecForScenario(scenario, c.Has("c_SF") ? c.NumberIn("c_SF", ranges::kModelScale) : 1.0);
    if (c.Has("resistance")) {  // docs/model.md section 17
      const std::string resistance = c.String("resistance");
      if (resistance != "modelled" && resistance != "ignored") {
        c.Fail("resistance", "unknown resistance \"" + resistance + "\" (known: modelled, ignored)");
      }
      config.controller_model.model_resistance = resistance == "modelled";
    }
    if (c.Has("s_F")) config.controller_model.s_F = c.NumberIn("s_F", ranges::kModelScale);
    if (c.Has("s_eps")) config.controller_model.s_eps = c.NumberIn("s_eps", ranges::kModelScale);
    if (c.Has("KP")) config.gains.KP_N_per_rad = c.NumberIn("KP", ranges::kGain);
    if (c.Has("KI")) config.gains.KI_N_per_rad_s = c.NumberIn("KI", ranges::kGain);
    if (c.Has("KD")) config.gains.KD_N_s_per_rad = c.NumberIn("KD", ranges::kGain);
    if (c.Has("Ts_s")) config.Ts_s = c.NumberIn("Ts_s", ranges::kSampleTimeS);
    if (c.Has("substeps")) config.substeps = c.Integer("substeps", 1, 1000);
    // Switching rules (docs/model.md section 12, X1-X4).
    if (c.Has("hysteresis")) {
      const double h = c.Number("hysteresis");
      if (!(h >= 0.0 && h < 1.0)) {
        c.Fail("hysteresis", "the band is a fraction of F_max, 0 <= h < 1, got " + JsonValueText(c.Get("hysteresis")));
      }
      config.switching.hysteresis = h;
    }
    if (c.Has("min_dwell_s")) config.switching.min_dwell_s = c.NonNegativeNumber("min_dwell_s");
    ParseAdaptiveController(c, config);  // docs/model.md section 19 (studies/io/adaptation_config.cpp)
  }

  const FieldReader t = top.Object("trajectory");
  t.RejectUnknownKeys(
      {"theta_start_deg", "theta_end_deg", "range_deg", "center_deg", "duration_s", "hold_before_s", "hold_after_s"});
  LiftTrajectory& traj = config.trajectory;
  const bool explicit_ends = t.Has("theta_start_deg") || t.Has("theta_end_deg");
  const bool ranged = t.Has("range_deg") || t.Has("center_deg");
  if (explicit_ends && ranged) {
    t.Fail(t.Has("range_deg") ? "range_deg" : "center_deg",
           "give either theta_start_deg and theta_end_deg, or range_deg (and center_deg), not both");
  }
  if (ranged) {
    const double range = t.NumberIn("range_deg", ranges::kRangeDeg);
    const double center = t.Has("center_deg") ? t.Number("center_deg") : 0.0;
    SetLiftFromRange(t, range, center, traj);
  } else {
    traj.theta_start_rad = t.NumberInRange("theta_start_deg", -kMaxAngleDeg, kMaxAngleDeg) * kDegToRad;
    traj.theta_end_rad = t.NumberInRange("theta_end_deg", -kMaxAngleDeg, kMaxAngleDeg) * kDegToRad;
  }
  traj.duration_s = t.NumberIn("duration_s", ranges::kDurationS);
  if (t.Has("hold_before_s")) traj.hold_before_s = t.NumberIn("hold_before_s", ranges::kHoldS);
  if (t.Has("hold_after_s")) traj.hold_after_s = t.NumberIn("hold_after_s", ranges::kHoldS);

  CheckLiftSamples(config, where);

  ParseFluidAndValve(top, config);

  CheckRunLimits(config, where);
  return config;
}

void SetLiftFromRange(const FieldReader& t, double range_deg, double center_deg, LiftTrajectory& traj) {
  const double start = center_deg - 0.5 * range_deg, end = center_deg + 0.5 * range_deg;
  for (double angle : {start, end}) {
    if (!(std::abs(angle) < kMaxAngleDeg)) {
      std::ostringstream m;
      m << "the lift from " << start << " to " << end << " deg leaves the range (-90, 90) deg";
      t.Fail("range_deg", m.str());
    }
  }
  traj.theta_start_rad = start * kDegToRad;
  traj.theta_end_rad = end * kDegToRad;
}

void CheckLiftSamples(const SimulationConfig& config, const std::string& where) {
  const LiftTrajectory& traj = config.trajectory;
  if (!(traj.duration_s >= kMinSamplesPerLift * config.Ts_s)) {
    std::ostringstream m;
    m << "the lift of " << traj.duration_s << " s needs at least " << kMinSamplesPerLift
      << " controller samples, but Ts = " << config.Ts_s << " s (Ts must be <= duration_s / " << kMinSamplesPerLift
      << ")";
    throw InputError(where + ": field \"controller.Ts_s\": " + m.str());
  }
}

void CheckRunLimits(const SimulationConfig& config, const std::string& where) {
  const LiftTrajectory& traj = config.trajectory;
  const double samples = traj.total_time_s() / config.Ts_s;
  if (!(samples <= kMaxSamples)) {
    std::ostringstream m;
    m << "the run of " << traj.total_time_s() << " s needs " << samples << " samples of Ts = " << config.Ts_s
      << " s (at most " << kMaxSamples << ")";
    throw InputError(where + ": field \"controller.Ts_s\": " + m.str());
  }
  if (!config.fluid_valve.StudyModel()) {
    // The valve models' stiffness sets the RK4 steps per sample (X9-X10): refuse what the fixed-step
    // integrator cannot run (docs/input_ranges.md, the limits of core/simulator.h). The first-order
    // valve (X8) is integrated exactly (core/valve_integrator.h, issue 33): no limit. Estimated at
    // the smallest MU's rest volume (a contracted, pulling MU is larger); listed bundles
    // (section 16): each MU's own.
    double rest_volume_m3 = MuVolume(config.truth.geometry()).Volume(0.0);
    for (const BundleList* list : {&config.bundle_plus, &config.bundle_minus}) {
      for (int g = 0; g < list->units.group_count(); ++g) {
        rest_volume_m3 = std::min(rest_volume_m3, MuVolume(list->units.group(g).actuator.geometry()).Volume(0.0));
      }
    }
    const FluidValveParameters& fv = config.fluid_valve;
    const double per_sample = FluidRk4StepsPerSample(fv, config.arm.P_sys_Pa, config.Ts_s, rest_volume_m3);
    const std::string field = fv.valve == ValveModel::kFirstOrder ? "valve.tau_s"
                              : fv.valve == ValveModel::kIso6358  ? "valve.C_m3_per_s_Pa"
                                                                  : "valve";
    if (!fv.StiffIntegrator() && per_sample > kMaxFluidSubstepsPerSample) {
      std::ostringstream m;
      m << "the valve needs about " << std::ceil(per_sample) << " RK4 steps per sample of Ts = " << config.Ts_s
        << " s, more than the integrator's " << kMaxFluidSubstepsPerSample
        << " per sample (a step must stay below half the valve's time constant): ";
      if (fv.valve == ValveModel::kFirstOrder) {
        m << "tau_s must be at least 2 Ts / " << kMaxFluidSubstepsPerSample << " = "
          << 2.0 * config.Ts_s / kMaxFluidSubstepsPerSample << " s, got " << fv.tau_s << " s";
      } else {
        m << "C_m3_per_s_Pa must be at most " << fv.C_m3_per_s_Pa * kMaxFluidSubstepsPerSample / per_sample
          << " at this Ts, P_sys and MU volume, got " << fv.C_m3_per_s_Pa;
      }
      throw InputError(where + ": field \"" + field + "\": " + m.str());
    }
    const double total = samples * std::max(1.0, std::ceil(per_sample));
    if (!fv.StiffIntegrator() && total > kMaxFluidRk4StepsPerRun) {
      std::ostringstream m;
      m << "the valve needs about " << std::ceil(per_sample) << " RK4 steps per sample of Ts = " << config.Ts_s
        << " s over " << samples << " samples, about " << total << " steps in all, more than a run's "
        << kMaxFluidRk4StepsPerRun << " (about 10 s of computing); the valve's time constant, about "
        << config.Ts_s / (2.0 * per_sample) << " s, is far below Ts: the ideal valve is its limit";
      throw InputError(where + ": field \"" + field + "\": " + m.str());
    }
    if (fv.valve == ValveModel::kIso6358) {
      // C so small that the valve cannot fill one MU to P_sys in the whole run: no lift, and an
      // efficiency of W_out over almost no energy (issue 29: -4.1e288 at C = 1e-300).
      const double fill_s = Iso6358FillTimeS(fv, config.arm.P_sys_Pa, rest_volume_m3);
      if (!(fill_s <= traj.total_time_s())) {
        std::ostringstream m;
        m << "an ISO 6358 valve of C = " << fv.C_m3_per_s_Pa << " m^3/(s Pa) needs about " << fill_s
          << " s to fill one MU to P_sys at choked flow, longer than the whole run (" << traj.total_time_s()
          << " s): C must be at least " << fv.C_m3_per_s_Pa * fill_s / traj.total_time_s();
        throw InputError(where + ": field \"valve.C_m3_per_s_Pa\": " + m.str());
      }
    }
  }
}

}  // namespace famvr
