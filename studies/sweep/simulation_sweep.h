#pragma once
// Sweeps of the closed-loop simulator (issue 6, `famvr sweep`): a simulation
// study (studies/io/study_file.h, docs/model.md sections 5-7, 10) plus a "space"
// (sweep_space.h), evaluated by the sweep driver (sweep_driver.h).
//
//   const SimulationSweepStudy study = LoadSimulationSweepStudy("studies-data/fig11.json");
//   SweepOptions options;  options.out_dir = "out";  options.threads = 2;
//   const SweepResult result = RunSimulationSweep(study, options);
//
// The study without its space (the "base") must be a valid simulation study on
// its own; every point is the base with its swept fields set, validated exactly as
// the same fields in `famvr simulate`: through the setters of point_setters.h on
// the base parsed once, or (a field without a setter) by setting the field in the
// study (SetStudyField) and parsing it (ParseSimulationConfig). All points of a shard are validated before any
// is simulated (a bad point fails the run before it starts), by a pass that keeps
// no configuration; each point's configuration is built again when the point is
// evaluated, so a sweep's memory does not grow with its points beyond the result
// table. What is the same at every point is not recomputed: the actuator's fit
// check is remembered per distinct fit (ValidateFitIncreasing), and a simulation
// builds its P_sys terms once (ClosedLoopSimulation).

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/sweep/point_setters.h"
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
  /// True when the base uses the fluid/valve models of docs/model.md section 13 (not the
  /// study's incompressible fluid with ideal valves) or the space sweeps "fluid" / "valve.*":
  /// the results then carry the per-run air and valve columns (SimulationSweepMetrics).
  bool fluid_columns = false;
  /// True when some MU resists in compression (a resistive actuator in a fixed-end bundle, or a
  /// space over "actuator.resistive..." / "bundle.mounting", docs/model.md section 17): the
  /// results then end with max_bulge_mm (X29).
  bool resistive_columns = false;
  /// The base parsed once and a setter per swept field (issue 33, point_setters.h): PointConfig
  /// builds a point from them without parsing the study again.
  std::shared_ptr<const PointConfigBuilder> builder;
};

/// Reads, resolves (ResolveStudyReferences) and validates a sweep study.
/// Throws InputError naming the file and field.
SimulationSweepStudy LoadSimulationSweepStudy(const std::string& file);
/// The same for a study already resolved (no file I/O).
/// A named variant of a sweep study ("variants": [{"name": ..., "description": ..., fields}]):
/// the study (without "variants") with the variant's fields deep-merged over it (arrays
/// replace), e.g. another bundle (docs/model.md section 16). `famvr sweep` runs the study
/// itself; `famvr reproduce` runs each variant into its own folder.
struct SweepStudyVariant {
  std::string name;
  std::string description;
  nlohmann::json study;  ///< as the variant's fields make it (resolve it like a study read from `file`)
};
/// The variants of `study` (resolved or not); empty without "variants". Throws InputError
/// naming the field for a bad list, name or a variant that sets "space".
std::vector<SweepStudyVariant> SweepStudyVariants(const nlohmann::json& study, const std::string& file);

SimulationSweepStudy ParseSimulationSweepStudy(const nlohmann::json& resolved_study, const std::string& file);

/// The result columns after the swept fields, derived from SimulationMetrics()
/// (studies/sweep/simulation_metrics.h: kSweepColumn): efficiency, IAE_rad_s, W_out_J,
/// E_in_J, switches_plus, reversals_plus, chatter, max_units_plus, steps; with
/// `fluid_columns` also (kSweepFluidColumn) air_mass_drawn_kg, air_mass_vented_kg,
/// peak_valve_flow_kg_per_s (X5-X10; empty for an incompressible fluid), pressure_error_rms_kPa
/// and pressure_error_max_kPa (commanded minus actual MU pressure; 0 for ideal valves).
const std::vector<SweepMetric>& SimulationSweepMetrics(bool fluid_columns = false, bool resistive_columns = false);
/// A simulation's values of SimulationSweepMetrics(fluid_columns), in that order
/// (efficiency E5 is NaN when E_in = 0).
std::vector<double> SimulationSweepMetricValues(const SimulationResult& result, bool fluid_columns = false,
                                                bool resistive_columns = false);
/// The index of column `name` in SimulationSweepMetrics(fluid_columns); throws
/// std::logic_error when there is no such column.
size_t SimulationSweepColumn(const std::string& name, bool fluid_columns = false, bool resistive_columns = false);

/// The configuration of point `point` of the space. Throws InputError naming the
/// file and the point ("fig11.json point 7 (trajectory.duration_s=0.1, ...)").
SimulationConfig PointConfig(const SimulationSweepStudy& study, size_t point);

/// Receives each point's configuration during CheckShardConfigs (the point's index
/// in the space); the configuration is dropped after the call.
using ShardConfigVisitor = std::function<void(size_t point, const SimulationConfig& config)>;

/// Validates the points of `shard` (points K, K + M, ...) in order, keeping none:
/// PointConfig of each, passed to `visit` if given. Throws InputError for the first
/// bad point, or for an invalid shard.
void CheckShardConfigs(const SimulationSweepStudy& study, const SweepShard& shard,
                       const ShardConfigVisitor& visit = {});

/// All configurations of the points of `shard`, in order (for tests and small
/// studies: the sweep itself never holds them). Throws as CheckShardConfigs.
std::vector<SimulationConfig> ShardConfigs(const SimulationSweepStudy& study, const SweepShard& shard);

/// Runs the sweep of `study` with `options` (out_dir, threads, resume, shard,
/// progress); fills options' space, metrics, evaluator and study identity.
/// Validates every point first (CheckShardConfigs), then evaluates each with the
/// configuration built when it is evaluated.
SweepResult RunSimulationSweep(const SimulationSweepStudy& study, SweepOptions options);
/// The same for a shard the caller has validated already with CheckShardConfigs
/// (famvr sweep, which looks at every configuration once for its warnings).
SweepResult RunCheckedSimulationSweep(const SimulationSweepStudy& study, SweepOptions options);

}  // namespace famvr
