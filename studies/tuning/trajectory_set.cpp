#include "studies/tuning/trajectory_set.h"

#include <cmath>
#include <limits>

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

SetMetrics SummarizeSet(const std::vector<SimulationResult>& results) {
  SetMetrics m;
  m.trajectories = static_cast<int>(results.size());
  double iae = 0.0, energy = 0.0, efficiency = 0.0;
  int with_energy = 0;
  for (const SimulationResult& r : results) {
    iae += r.IAE_rad_s;
    energy += r.E_in_J;
    if (r.E_in_J > 0.0 && std::isfinite(r.efficiency)) {
      efficiency += r.efficiency;
      ++with_energy;
    }
    if (r.chatter) ++m.chatter_count;
  }
  const double n = static_cast<double>(results.size());
  m.mean_IAE_rad_s = results.empty() ? std::numeric_limits<double>::quiet_NaN() : iae / n;
  m.mean_E_in_J = results.empty() ? std::numeric_limits<double>::quiet_NaN() : energy / n;
  m.mean_efficiency = with_energy > 0 ? efficiency / with_energy : std::numeric_limits<double>::quiet_NaN();
  return m;
}

TrajectorySet ParseTrajectorySet(const nlohmann::json& space_json, const nlohmann::json& study, const std::string& file,
                                 const std::string& prefix, const std::vector<std::string>& reserved_fields) {
  TrajectorySet set{study, file, {}};
  const SweepFieldCheck check = [&](const std::string& field, const nlohmann::json& value) {
    for (const std::string& reserved : reserved_fields) {
      if (field == reserved) throw InputError("\"" + field + "\" is tuned here; a trajectory set may not set it");
    }
    if (field == "tune" || field.rfind("tune.", 0) == 0 || field == "tune_csf" || field.rfind("tune_csf.", 0) == 0) {
      throw InputError("\"" + field + "\" is not a simulation field");
    }
    ParseSimulationConfig(StudyAtPoint(study, {field}, {value}),
                          file + " (" + field + " = " + SweepValueText(value) + ")");
  };
  set.space = ParseSweepSpace(space_json, file, check, prefix);
  // Every member as a whole must be a valid study (a check per value cannot see combinations).
  for (size_t i = 0; i < set.space.size(); ++i) {
    ParseSimulationConfig(StudyAtPoint(study, set.space.fields, set.space.points[i]),
                          file + " " + prefix + " member " + std::to_string(i + 1));
  }
  return set;
}

std::vector<SimulationConfig> SetConfigs(const TrajectorySet& set, const std::vector<std::string>& fields,
                                         const std::vector<nlohmann::json>& values) {
  std::vector<SimulationConfig> configs;
  configs.reserve(set.size());
  for (size_t i = 0; i < set.size(); ++i) {
    nlohmann::json member = StudyAtPoint(set.study, set.space.fields, set.space.points[i]);
    member = StudyAtPoint(std::move(member), fields, values);
    configs.push_back(ParseSimulationConfig(member, set.where + " member " + std::to_string(i + 1)));
  }
  return configs;
}

}  // namespace famvr
