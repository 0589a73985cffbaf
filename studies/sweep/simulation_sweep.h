#pragma once
// Sweeps of the closed-loop simulator (issue 6, `famvr sweep`): a simulation
// study (study_file.h, docs/model.md sections 5-7, 10) plus a "space"
// (sweep_space.h), evaluated by the sweep driver (sweep_driver.h).
//
//   const SimulationSweepStudy study = LoadSimulationSweepStudy("studies/fig11.json");
//   SweepOptions options;  options.out_dir = "out";  options.threads = 2;
//   const SweepResult result = RunSimulationSweep(study, options);
//
// The study without its space (the "base") must be a valid simulation study on
// its own; every point sets its swept fields on the base (SetStudyField) and is
// parsed by ParseSimulationConfig, so a swept field is validated exactly as the
// same field in `famvr simulate`. All points of a shard are parsed before any
// is simulated: a bad point fails the run before it starts.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/sweep/sweep_driver.h"
#include "studies/sweep/sweep_results.h"
#include "studies/sweep/sweep_space.h"

namespace famvr {

struct SimulationSweepStudy {
  std::string file;     ///< the study file (messages, provenance)
  nlohmann::json base;  ///< resolved study without "space" (a valid simulation study)
  SweepSpace space;
  /// StudyIdentity of the resolved study (space included) without the
  /// provenance paths of the actuator and arm files, so the same study run
  /// from another folder (another relative path) resumes and merges.
  std::string study_id;
  /// The resolved study with its space, as read (for the provenance of the results).
  nlohmann::json resolved;
};

/// Reads, resolves (ResolveStudyReferences) and validates a sweep study.
/// Throws InputError naming the file and field.
SimulationSweepStudy LoadSimulationSweepStudy(const std::string& file);
/// The same for a study already resolved (no file I/O).
SimulationSweepStudy ParseSimulationSweepStudy(const nlohmann::json& resolved_study, const std::string& file);

/// The result columns after the swept fields: efficiency, IAE_rad_s, W_out_J,
/// E_in_J, switches_plus, reversals_plus, chatter, max_units_plus, steps.
const std::vector<SweepMetric>& SimulationSweepMetrics();
/// A simulation's values of SimulationSweepMetrics(), in that order
/// (efficiency E5 is NaN when E_in = 0).
std::vector<double> SimulationSweepMetricValues(const SimulationResult& result);

/// The configurations of the points of `shard` (points K, K + M, ...), in
/// order. Throws InputError naming the file and the point, or for an invalid shard.
std::vector<SimulationConfig> ShardConfigs(const SimulationSweepStudy& study, const SweepShard& shard);

/// Runs the sweep of `study` with `options` (out_dir, threads, resume, shard,
/// progress); fills options' space, metrics, evaluator and study identity.
/// `shard_configs` are ShardConfigs(study, options.shard).
SweepResult RunSimulationSweep(const SimulationSweepStudy& study, const std::vector<SimulationConfig>& shard_configs,
                               SweepOptions options);
/// The same, parsing the shard's configurations first.
SweepResult RunSimulationSweep(const SimulationSweepStudy& study, SweepOptions options);

}  // namespace famvr
