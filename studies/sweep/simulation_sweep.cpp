#include "studies/sweep/simulation_sweep.h"
#include <array>
#include <optional>
#include <set>
#include <stdexcept>

#include "base/input_error.h"
#include "studies/io/folder_name.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_metrics.h"

namespace famvr {

namespace {

/// The resolved study without the "file" provenance of its actuator and arm.
nlohmann::json WithoutProvenance(nlohmann::json study) {
  for (const char* key : {"actuator", "arm"}) {
    if (study.contains(key) && study[key].is_object()) study[key].erase("file");
  }
  for (const char* key : {"bundle", "bundle_plus", "bundle_minus"}) {  // listed MUs (docs/model.md section 16)
    if (!study.contains(key) || !study[key].is_object() || !study[key].contains("units")) continue;
    for (nlohmann::json& unit : study[key]["units"]) {
      if (unit.is_object() && unit.contains("actuator") && unit["actuator"].is_object()) unit["actuator"].erase("file");
    }
  }
  return study;
}

}  // namespace

SimulationSweepStudy ParseSimulationSweepStudy(const nlohmann::json& resolved_study, const std::string& file) {
  const FieldReader top(resolved_study, file);
  if (top.Has("runs")) {
    top.Fail("runs", "a sweep study has a \"space\" instead of runs (sweep a field such as \"scheme\")");
  }
  if (!top.Has("space")) {
    throw InputError(file + ": field \"space\" is missing (a sweep study is a simulation study plus a space)");
  }
  if (top.Has("variants")) SweepStudyVariants(resolved_study, file);  // validates their names
  SimulationSweepStudy study;
  study.file = file;
  study.base = resolved_study;
  study.resolved = resolved_study;
  study.base.erase("space");
  study.base.erase("variants");
  // The base alone must be a valid study (the values of the space replace its fields).
  std::optional<PointConfigBuilder> base_only;
  try {
    base_only.emplace(study.base, std::vector<std::string>{}, file);
    study.fluid_columns = !base_only->base_config().fluid_valve.StudyModel();
    study.resistive_columns = SimulationHasResistance(base_only->base_config());
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the study without its space must be a valid simulation study)");
  }
  const SweepFieldCheck check = [&base_only](const std::string& field, const nlohmann::json& value) {
    base_only->CheckField(field, value, "the study");
  };
  study.space = ParseSweepSpace(top.Get("space"), file, check);
  study.builder = std::make_shared<const PointConfigBuilder>(study.base, study.space.fields, file);
  for (const std::string& field : study.space.fields) {
    if (field == "fluid" || field.rfind("valve.", 0) == 0 || field == "valve") study.fluid_columns = true;
    if (field.find("resistive") != std::string::npos || field.find("mounting") != std::string::npos) {
      study.resistive_columns = true;  // section 17
    }
  }
  nlohmann::json identity = WithoutProvenance(resolved_study);
  if (!study.space.source_digest.empty()) identity["space"]["points_file_contents"] = study.space.source_digest;
  study.study_id = StudyIdentity(identity);
  return study;
}

std::vector<SweepStudyVariant> SweepStudyVariants(const nlohmann::json& study, const std::string& file) {
  const FieldReader top(study, file);
  std::vector<SweepStudyVariant> variants;
  if (!top.Has("variants")) return variants;
  const nlohmann::json& list = top.Get("variants");
  if (!list.is_array() || list.empty()) {
    top.Fail("variants",
             "expected a non-empty array of {\"name\": ..., fields to override} objects, got " + JsonValueText(list));
  }
  nlohmann::json base = study;
  base.erase("variants");
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const FieldReader v(list[i], file, "variants[" + std::to_string(i) + "]");
    const std::string name = v.String("name");
    if (!IsSafeFolderName(name)) {
      v.Fail("name", std::string("a variant name ") + kSafeFolderNameRule + ", got \"" + name + "\"");
    }
    if (!names.insert(name).second) v.Fail("name", "duplicate variant name \"" + name + "\"");
    if (v.Has("space")) v.Fail("space", "a variant overrides the study's fields, not its space");
    nlohmann::json overrides = list[i];
    overrides.erase("name");
    SweepStudyVariant variant;
    variant.name = name;
    if (overrides.contains("description")) {
      variant.description = v.String("description");
      overrides.erase("description");
    }
    variant.study = DeepMerge(base, overrides);
    variants.push_back(std::move(variant));
  }
  return variants;
}

SimulationSweepStudy LoadSimulationSweepStudy(const std::string& file) {
  return ParseSimulationSweepStudy(ResolveStudyReferences(ReadJsonFile(file), file), file);
}

const std::vector<SweepMetric>& SimulationSweepMetrics(bool fluid_columns, bool resistive_columns) {
  static const std::vector<SweepMetric> metrics = SimulationSweepMetricsWith(kSweepColumn);
  static const std::vector<SweepMetric> with_fluid = [] {
    std::vector<SweepMetric> m = metrics;
    for (const SweepMetric& fluid : SimulationSweepMetricsWith(kSweepFluidColumn)) m.push_back(fluid);
    return m;
  }();
  // Section 17: max_bulge_mm after the others.
  static const std::array<std::vector<SweepMetric>, 2> with_resistive = [] {
    std::array<std::vector<SweepMetric>, 2> m = {metrics, with_fluid};
    for (std::vector<SweepMetric>& list : m) {
      for (const SweepMetric& r : SimulationSweepMetricsWith(kSweepResistiveColumn)) list.push_back(r);
    }
    return m;
  }();
  if (resistive_columns) return with_resistive[fluid_columns ? 1 : 0];
  return fluid_columns ? with_fluid : metrics;
}

std::vector<double> SimulationSweepMetricValues(const SimulationResult& r, bool fluid_columns, bool resistive_columns) {
  std::vector<double> v;
  v.reserve(SimulationSweepMetrics(fluid_columns, resistive_columns).size());
  for (const SimulationMetricUse use : {kSweepColumn, kSweepFluidColumn, kSweepResistiveColumn}) {
    if (use == kSweepFluidColumn && !fluid_columns) continue;
    if (use == kSweepResistiveColumn && !resistive_columns) continue;
    for (const SimulationMetric& m : SimulationMetrics()) {
      if (m.Has(use)) v.push_back(m.value(r));
    }
  }
  return v;
}

size_t SimulationSweepColumn(const std::string& name, bool fluid_columns, bool resistive_columns) {
  const std::vector<SweepMetric>& metrics = SimulationSweepMetrics(fluid_columns, resistive_columns);
  for (size_t i = 0; i < metrics.size(); ++i) {
    if (metrics[i].name == name) return i;
  }
  throw std::logic_error("no sweep column " + name);
}

namespace {

void ValidateShard(const SweepShard& shard) {
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw InputError("sweep: invalid shard " + shard.Text() + " (K/M needs 0 <= K < M)");
  }
}

}  // namespace

SimulationConfig PointConfig(const SimulationSweepStudy& study, size_t point) {
  const SweepSpace& space = study.space;
  const std::vector<nlohmann::json>& values = space.points.at(point);
  const auto where = [&] {
    return study.file + " point " + std::to_string(point) + " (" + SweepPointText(space.fields, values) + ")";
  };
  if (study.builder && study.builder->fields() == space.fields) return study.builder->Build(values, where);
  return ParseSimulationConfig(StudyAtPoint(study.base, space.fields, values), where());
}

void CheckShardConfigs(const SimulationSweepStudy& study, const SweepShard& shard, const ShardConfigVisitor& visit) {
  ValidateShard(shard);
  const size_t stride = static_cast<size_t>(shard.count);
  for (size_t p = static_cast<size_t>(shard.index); p < study.space.size(); p += stride) {
    const SimulationConfig config = PointConfig(study, p);
    if (visit) visit(p, config);
  }
}

std::vector<SimulationConfig> ShardConfigs(const SimulationSweepStudy& study, const SweepShard& shard) {
  std::vector<SimulationConfig> configs;
  CheckShardConfigs(study, shard, [&configs](size_t, const SimulationConfig& config) { configs.push_back(config); });
  return configs;
}

SweepResult RunSimulationSweep(const SimulationSweepStudy& study, SweepOptions options) {
  CheckShardConfigs(study, options.shard);
  return RunCheckedSimulationSweep(study, std::move(options));
}

SweepResult RunCheckedSimulationSweep(const SimulationSweepStudy& study, SweepOptions options) {
  ValidateShard(options.shard);
  options.space_view = &study.space;
  options.metrics = SimulationSweepMetrics(study.fluid_columns, study.resistive_columns);
  options.steps_metric = "steps";
  options.study_id = study.study_id;
  options.study_file = study.file;
  // The configuration is built when the point is evaluated and dropped after it.
  options.evaluate = [&study](size_t point, const std::vector<nlohmann::json>&) {
    try {
      return SimulationSweepMetricValues(Simulate(PointConfig(study, point)), study.fluid_columns,
                                         study.resistive_columns);
    } catch (const SimulationDomainError& e) {  // a named failed point (the driver adds the point)
      throw InputError(e.what());
    }
  };
  return RunSweep(options);
}

}  // namespace famvr
