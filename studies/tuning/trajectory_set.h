#pragma once
// A set of trajectories for tuning (issue 7): a simulation study and a space
// (studies/sweep/sweep_space.h: grid, lhs or points) whose points are the members of
// the set, evaluated together at one setting of the tuned fields (PID gains,
// c_SF, s_eps) in parallel by SimulateAll, and summarized by set means.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/sweep/sweep_space.h"

namespace famvr {

/// Means over a set of trajectories at one point.
struct SetMetrics {
  int trajectories = 0;
  double mean_IAE_rad_s = 0.0;   ///< mean of IAE (docs/model.md section 5)
  double mean_E_in_J = 0.0;      ///< mean of the supply energy E_in (E6)
  double mean_efficiency = 0.0;  ///< mean of eta (E5) over the members with E_in > 0 (NaN if none)
  int chatter_count = 0;         ///< members that chatter (4+ reversals within 0.1 s, section 10)
};

/// Means over simulation results.
SetMetrics SummarizeSet(const std::vector<SimulationResult>& results);

struct TrajectorySet {
  nlohmann::json study;  ///< resolved simulation study (no "runs")
  std::string where;     ///< study file, for messages
  SweepSpace space;      ///< the members
  size_t size() const { return space.size(); }
};

/// Parses the space `space_json` (found at dotted path `prefix` of `file`) as a
/// set of trajectories of `study`. Every listed value is checked by building the
/// study at it (ParseSimulationConfig); a member may not set one of
/// `reserved_fields` (the tuned ones) nor a field under "tune". Errors name the
/// file and the field.
TrajectorySet ParseTrajectorySet(const nlohmann::json& space_json, const nlohmann::json& study, const std::string& file,
                                 const std::string& prefix, const std::vector<std::string>& reserved_fields);

/// The configuration of every member with `fields[j]` set to `values[j]` (after the member's own fields).
std::vector<SimulationConfig> SetConfigs(const TrajectorySet& set, const std::vector<std::string>& fields,
                                         const std::vector<nlohmann::json>& values);

}  // namespace famvr
