#pragma once
// Study files (JSON) for `famvr simulate` and the studies built on it: the
// true actuator, the arm, the recruitment scheme, the controller and the
// trajectory, with named runs deep-merged over a base (issue 4).
//
// Data flow: ReadJsonFile -> ResolveStudyReferences (the only file I/O) ->
// ExpandRuns -> (a sweep may set fields by dotted path: SetJsonPath in json_path.h,
// SetStudyField in studies/sweep/point_evaluation.h) -> ParseSimulationConfig.

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/simulator.h"
#include "studies/io/json_fields.h"

namespace famvr {

/// Objects merge key by key, recursively; any other value (arrays included)
/// replaces the base value.
nlohmann::json DeepMerge(nlohmann::json base, const nlohmann::json& overrides);

/// Replaces "actuator", "controller_actuator" and "arm" (at the top and in every run) by inline
/// objects: a string is a file path relative to the study file; an object
/// {"file": path, ...} is that file's contents deep-merged with the other
/// fields; an object without "file" is kept as given (inline data, or overrides
/// of the base in a run). Resolved objects keep "file" (the resolved path) for
/// provenance. A study without "actuator" / "arm" gets the project defaults
/// data/latex_fam.json and data/arm.json. Throws InputError naming the study
/// file and field for a missing or invalid file.
nlohmann::json ResolveStudyReferences(const nlohmann::json& study, const std::string& study_path);

/// A bundle file for the maps (`--bundle FILE`, docs/model.md section 16): the object of a
/// study's "bundle" field, {"units": [{"actuator": ..., "count": c}, ...], "order": "listed" |
/// "size"}, actuator references relative to the file. Validated as the study field is (every
/// MU the same l0, a non-empty list, count >= 1, at most kMaxUnitsPerBundle MUs, P_sys in
/// each MU's fit range); throws InputError naming the file and field.
BundleList LoadBundleFile(const std::string& path, double p_sys_pa);

struct StudyRun {
  std::string name;
  nlohmann::json spec;  ///< the base deep-merged with the run's overrides (no "runs")
};

/// The runs of a resolved study: base (everything but "runs") deep-merged with
/// each run; a study without "runs" is one run named by its "name" or the file
/// stem. Run names must be unique and usable as file names ([A-Za-z0-9_.-]).
std::vector<StudyRun> ExpandRuns(const nlohmann::json& resolved_study, const std::string& study_path);

/// A run may list the MUs of its bundles ("bundle" for both, or "bundle_plus" /
/// "bundle_minus", docs/model.md section 16): every MU shares the study actuator's l0, and a
/// listed bundle's MU count is N for both bundles (arm.units_per_bundle is replaced).
/// Validates a resolved run and builds its configuration; every message names
/// `where` (e.g. "studies-data/fig10.json run batch_csf") and the dotted field.
/// Unknown keys are errors, except `extra_top_level_keys` (a sweep's "space").
/// No file I/O, so a sweep can call it per grid point. Checks P_sys against
/// the actuator's fit range (ValidateSupplyPressure).
SimulationConfig ParseSimulationConfig(const nlohmann::json& resolved_run, const std::string& where,
                                       std::initializer_list<std::string_view> extra_top_level_keys = {});

// The checks of ParseSimulationConfig that join several fields, for the sweep's point setters
// (studies/sweep/point_setters.h), which change a parsed configuration field by field (issue 33).
// Each message is the parser's own.

/// The lift's ends from trajectory.range_deg and center_deg (start = center - range / 2, end =
/// center + range / 2), both inside (-90, 90) deg; `t` is the trajectory's reader (messages).
void SetLiftFromRange(const FieldReader& t, double range_deg, double center_deg, LiftTrajectory& traj);
/// At least kMinSamplesPerLift samples of Ts in the lift (field controller.Ts_s).
void CheckLiftSamples(const SimulationConfig& config, const std::string& where);
/// At most 2e9 samples in the run, and the valve models within the fixed-step integrator's
/// limits (docs/input_ranges.md, core/simulator.h).
void CheckRunLimits(const SimulationConfig& config, const std::string& where);

}  // namespace famvr
