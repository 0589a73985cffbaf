#include "studies/sweep/simulation_sweep.h"

#include <stdexcept>

#include "studies/io/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

namespace {

/// The resolved study without the "file" provenance of its actuator and arm.
nlohmann::json WithoutProvenance(nlohmann::json study) {
  for (const char* key : {"actuator", "arm"}) {
    if (study.contains(key) && study[key].is_object()) study[key].erase("file");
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
  SimulationSweepStudy study;
  study.file = file;
  study.base = resolved_study;
  study.resolved = resolved_study;
  study.base.erase("space");
  // The base alone must be a valid study (the values of the space replace its fields).
  try {
    ParseSimulationConfig(study.base, file);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the study without its space must be a valid simulation study)");
  }
  const SweepFieldCheck check = [&study](const std::string& field, const nlohmann::json& value) {
    nlohmann::json point = study.base;
    SetStudyField(point, field, value);
    ParseSimulationConfig(point, "the study");
  };
  study.space = ParseSweepSpace(top.Get("space"), file, check);
  study.study_id = StudyIdentity(WithoutProvenance(resolved_study));
  return study;
}

SimulationSweepStudy LoadSimulationSweepStudy(const std::string& file) {
  return ParseSimulationSweepStudy(ResolveStudyReferences(ReadJsonFile(file), file), file);
}

const std::vector<SweepMetric>& SimulationSweepMetrics() {
  static const std::vector<SweepMetric> metrics = {
      {"efficiency", SweepMetricKind::kReal},       {"IAE_rad_s", SweepMetricKind::kReal},
      {"W_out_J", SweepMetricKind::kReal},          {"E_in_J", SweepMetricKind::kReal},
      {"switches_plus", SweepMetricKind::kInteger}, {"reversals_plus", SweepMetricKind::kInteger},
      {"chatter", SweepMetricKind::kBoolean},       {"max_units_plus", SweepMetricKind::kInteger},
      {"steps", SweepMetricKind::kInteger}};
  return metrics;
}

std::vector<double> SimulationSweepMetricValues(const SimulationResult& r) {
  return {r.efficiency,
          r.IAE_rad_s,
          r.W_out_J,
          r.E_in_J,
          static_cast<double>(r.switches_plus),
          static_cast<double>(r.reversals_plus),
          r.chatter ? 1.0 : 0.0,
          static_cast<double>(r.max_units_plus),
          static_cast<double>(r.steps)};
}

std::vector<SimulationConfig> ShardConfigs(const SimulationSweepStudy& study, const SweepShard& shard) {
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw InputError("sweep: invalid shard " + shard.Text() + " (K/M needs 0 <= K < M)");
  }
  std::vector<SimulationConfig> configs;
  const SweepSpace& space = study.space;
  for (size_t p = static_cast<size_t>(shard.index); p < space.size(); p += static_cast<size_t>(shard.count)) {
    const std::string where =
        study.file + " point " + std::to_string(p) + " (" + SweepPointText(space.fields, space.points[p]) + ")";
    configs.push_back(ParseSimulationConfig(StudyAtPoint(study.base, space.fields, space.points[p]), where));
  }
  return configs;
}

SweepResult RunSimulationSweep(const SimulationSweepStudy& study, SweepOptions options) {
  const std::vector<SimulationConfig> configs = ShardConfigs(study, options.shard);
  return RunSimulationSweep(study, configs, std::move(options));
}

SweepResult RunSimulationSweep(const SimulationSweepStudy& study, const std::vector<SimulationConfig>& configs,
                               SweepOptions options) {
  const size_t shard_points =
      options.shard.count >= 1 && options.shard.index >= 0 && options.shard.index < options.shard.count
          ? (study.space.size() + options.shard.count - 1 - options.shard.index) / options.shard.count
          : 0;
  if (configs.size() != shard_points) {
    throw std::logic_error("RunSimulationSweep: " + std::to_string(configs.size()) + " configurations for shard " +
                           options.shard.Text() + " of " + std::to_string(study.space.size()) + " points");
  }
  const size_t first = static_cast<size_t>(options.shard.index);
  const size_t stride = static_cast<size_t>(options.shard.count);
  options.space = study.space;
  options.metrics = SimulationSweepMetrics();
  options.steps_metric = "steps";
  options.study_id = study.study_id;
  options.study_file = study.file;
  options.evaluate = [&configs, first, stride](size_t point, const std::vector<nlohmann::json>&) {
    return SimulationSweepMetricValues(Simulate(configs[(point - first) / stride]));
  };
  return RunSweep(options);
}

}  // namespace famvr
