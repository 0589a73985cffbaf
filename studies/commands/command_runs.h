#pragma once
// The run functions of the `famvr` study commands, shared by each command's callback
// (cmd_<name>.cpp, which parses flags into the options below and prints the returned
// JSON) and by `famvr reproduce` (cmd_reproduce.cpp, which calls them in-process with
// its own options). One implementation per study: reproduce never re-implements one.
//
// Every Run... function validates its options (throwing InputError), writes its files
// atomically and returns the JSON the command prints on stdout (paths of the files
// written and a summary).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fitting/synthetic_characterization.h"
#include "studies/commands/command_common.h"
#include "studies/commands/output_folder.h"
#include "studies/sweep/sweep_driver.h"

namespace famvr::commands {

/// famvr actuator: the force model at one point, or the pressure of a force (--invert-force-N).
struct ActuatorCommandOptions {
  std::string actuator_file = DefaultActuatorFile();
  std::optional<double> pressure_kPa;
  std::optional<double> strain;
  std::optional<double> invert_force_N;
  int units = 3;
  double psys_kPa = 600.0;
};
/// Returns the JSON the command prints (writes nothing).
nlohmann::json RunActuator(const ActuatorCommandOptions& o);

/// famvr sensitivity (E29-E38): one point (returns its JSON, writes nothing) or a grid (--grid --out).
struct SensitivityCliOptions {
  std::string actuator_file = DefaultActuatorFile();
  std::optional<double> pressure_kPa;
  std::optional<double> strain;
  int units = 3;
  double psys_kPa = 600.0;
  double fd_step = 1e-5;
  bool grid = false;
  std::string out_dir;
  double p_min_kPa = 50.0;
  std::optional<double> p_max_kPa;
  int pressure_points = 23;
  int strain_points = 41;
};
nlohmann::json RunSensitivity(const SensitivityCliOptions& o, OutputFolder& folder);

/// The options control-map and transition-map share: the plant (actuator, or listed MUs), the
/// bundle's strain, P_sys, N, c_SF, the hysteresis band and the output folder.
struct MapAtStrainOptions {
  std::string actuator_file = DefaultActuatorFile();
  std::string bundle_file;  ///< --bundle: listed MUs (docs/model.md section 16) instead of --actuator/--units
  double strain = 0.15;
  double psys_kPa = 600.0;
  std::optional<int> units;  ///< --units (default kDefaultMapUnits); refused with a --bundle that lists MUs
  double c_SF = 1.0;
  double hysteresis = 0.0;              ///< > 0: also the falling branch (X2), with hysteresis,branch columns
  std::string resistance = "modelled";  ///< --resistance: modelled | ignored (docs/model.md section 17)
  std::string out_dir;
};

/// famvr control-map (Figures 6, 7): DIR/control_map.csv, DIR/control_map.json.
struct ControlMapCliOptions : MapAtStrainOptions {
  int points = 2001;
  double range_factor = 1.05;
};
nlohmann::json RunControlMap(const ControlMapCliOptions& o, OutputFolder& folder);

/// famvr transition-map (Table 2): DIR/transition_map.json, .csv [, transition_map_model_error.csv].
struct TransitionMapCliOptions : MapAtStrainOptions {
  bool model_error_grid = false;
  int grid_points = 41;
  double scale_min = 0.8;
  double scale_max = 1.2;
};
nlohmann::json RunTransitionMap(const TransitionMapCliOptions& o, OutputFolder& folder);

/// famvr force-strain (Figures 8, 9): DIR/force_strain_states.csv, force_strain_boundaries.csv, force_strain.json.
struct ForceStrainCliOptions {
  std::string actuator_file = DefaultActuatorFile();
  std::string bundle_file;  ///< --bundle: listed MUs (docs/model.md section 16) instead of --actuator/--units
  double psys_kPa = 600.0;
  std::optional<int> units;  ///< --units (default kDefaultMapUnits); refused with a --bundle that lists MUs
  double c_SF = 1.0;
  int strain_points = 61;
  std::string resistance = "modelled";  ///< --resistance: modelled | ignored (docs/model.md section 17)
  std::string out_dir;
};
nlohmann::json RunForceStrain(const ForceStrainCliOptions& o, OutputFolder& folder);

/// famvr simulate (Figure 10 and any study file): DIR/NAME.csv per run, DIR/summary.json.
struct SimulateOptions {
  std::string study_file;
  /// The study itself (not resolved) instead of reading study_file, which then only names it in
  /// messages; its relative actuator / arm paths are taken from the current folder (the Python module).
  std::optional<nlohmann::json> study;
  std::string out_dir;  ///< empty: no files (with a SimulateRecord to receive the results)
  int every = 1;
  std::string run;
  // Field overrides, applied to every run after the runs are expanded.
  std::optional<std::string> scheme, scenario;
  std::optional<std::string> resistance;  ///< controller.resistance (docs/model.md section 17)
  std::optional<double> c_SF, s_F, s_eps, KP, KI, KD, Ts_s, hysteresis, min_dwell_s;
  std::optional<int> substeps, units;
  std::optional<double> duration_s, theta_start_deg, theta_end_deg, range_deg, center_deg, hold_before_s, hold_after_s,
      M_ext_kg, psys_kPa;
  std::optional<std::string> fluid, valve;  // docs/model.md section 13
  std::optional<double> valve_tau_s, valve_C, valve_b_c, valve_dP_band_Pa;
  bool progress = true;  ///< a line per run on stderr (not an option: the front end's choice)
  // Synthetic recording (docs/model.md section 18): the plant's own trace of the one run, with noise.
  std::string record_file;
  std::optional<double> sample_rate_hz;  ///< default 1 / Ts
  double sigma_theta_deg = 0.0;
  double sigma_p_pa = 0.0;
  std::uint64_t seed = 1;
};
/// One run's samples in memory: the CSV's columns (t_s, theta_des_deg, theta_deg, F_tot_N, n_plus,
/// n_minus, P_plus_1_kPa ... P_minus_N_kPa), every K-th sample, the doubles the CSV prints.
struct SimulateTrace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  ///< values[c][sample]
};
/// What RunSimulate gives in memory (the Python module): the summary.json object and the traces.
struct SimulateRecord {
  nlohmann::ordered_json summary;
  std::vector<SimulateTrace> traces;  ///< per run, in summary["runs"] order
};
/// Returns {"summary": path, "runs": [{"name", "csv", "efficiency", "IAE_rad_s", ...}]}; fills
/// `record` when given (the traces are then kept in memory, and files written only with out_dir).
nlohmann::json RunSimulate(const SimulateOptions& o, SimulateRecord* record = nullptr);

/// The reproduce part "identification" (docs/model.md section 18): synthetic recordings of
/// `truth_study`'s runs "lift" and "heldout", identify with `nominal_study` into `dir`
/// (`pressure_noise_draws` as identify's --pressure-noise-draws).
struct IdentificationPartOutput {
  std::vector<std::string> files;
  nlohmann::json summary;
};
IdentificationPartOutput RunIdentificationPart(const std::string& truth_study, const std::string& nominal_study,
                                               const std::string& dir, int pressure_noise_draws);

/// famvr sweep: DIR/results.csv and DIR/results.json (studies/sweep/simulation_sweep.h).
struct SweepCommandOptions {
  std::string study_file;
  /// The study itself (not resolved) instead of reading study_file (see SimulateOptions::study).
  std::optional<nlohmann::json> study;
  std::string out_dir;  ///< empty: no files, the table only in the result (SweepOptions::in_memory)
  int threads = 0;
  bool resume = false;
  std::string shard = "0/1";
  /// results.json lists the rows: auto (a shard of at most kSweepJsonRowsAutoMaxPoints), yes, no.
  std::string json_rows = "auto";
  bool progress = true;
  /// The rows in the returned table too (Python; the CLI streams them to the files only).
  bool keep_rows = true;
};
/// Returns the sweep's result (its table in the space's order; rows only with keep_rows or no folder).
SweepResult RunSweepCommand(const SweepCommandOptions& o);

/// The options of a command that runs a study file's object into a folder (tune, tune-csf,
/// anti-chatter): the study, the folder and the threads.
struct StudyCommandOptions {
  std::string study_file;
  std::string out_dir;
  int threads = 0;
  /// The resolved study to use instead of reading study_file (which then only names it), e.g. a
  /// coarsened copy (famvr reproduce --quick) or a Python dict.
  std::optional<nlohmann::json> resolved_study;
};

/// famvr tune: DIR/tune.json and DIR/history.csv.
struct TuneCommandOptions : StudyCommandOptions {};
/// Returns the tune.json object.
nlohmann::json RunTune(const TuneCommandOptions& c, OutputFolder& folder);

/// famvr export --mat: every table and summary of a famvr output folder in one MAT-file.
struct ExportCommandOptions {
  std::string dir;
  std::string mat_file;
};
/// Returns {"mat", "files": [...], "variables": [...]}.
nlohmann::json RunExport(const ExportCommandOptions& o);

/// famvr fit: FIT.json, FIT.curves.csv, FIT.residuals.csv.
struct FitCommandOptions {
  std::string data_file;
  std::string out_file;
  std::optional<std::string> actuator_file;
  int force_order = 2;
  int strain_order = 3;
  std::string strain_model = "polynomial";
  std::string loss = "none";
  std::optional<double> loss_scale;
  bool with_constant = false;
  /// --compression: compression tests (docs/model.md section 17) whose resistive block X26 is
  /// fitted given the free-strain fit of --data (this run's) or of --actuator.
  std::optional<std::string> compression_file;
};
/// Returns {"json", "curves_csv", "residuals_csv", "blocked_force": {rmse, r2, n}, "free_strain": {...}}.
nlohmann::json RunFit(const FitCommandOptions& o, OutputFolder& folder);

/// famvr tune-csf (the c_SF design curve, docs/model.md section 7): DIR/csf_curve.csv, DIR/csf_curve.json.
struct TuneCsfCommandOptions : StudyCommandOptions {};
/// Returns {"csv", "json", "points", "simulations", "wall_s"}.
nlohmann::json RunTuneCsf(const TuneCsfCommandOptions& c, OutputFolder& folder);

/// famvr gsa (studies/gsa/gsa_run.h): DIR/study.json, design.csv, results.csv/.json, indices.csv,
/// convergence.csv, indices.json; or, with analyze_dir, the indices of an existing results table.
struct GsaCommandOptions {
  std::string study_file;
  std::string out_dir;
  std::string analyze_dir;
  int threads = 0;
  bool resume = false;
  bool design_only = false;
  std::string shard = "0/1";
};
/// Returns {"out", "design_rows", "analyzed", "files": [...]} (famvr gsa prints it on stderr only).
nlohmann::json RunGsaCommand(const GsaCommandOptions& o, OutputFolder& folder);

/// famvr anti-chatter: DIR/design_curves.csv, DIR/anti_chatter.csv, DIR/anti_chatter.json.
struct AntiChatterCommandOptions : StudyCommandOptions {};
/// Returns {"design_curves_csv", "csv", "json", "simulations", "wall_s"}.
nlohmann::json RunAntiChatterCommand(const AntiChatterCommandOptions& c, OutputFolder& folder);

/// famvr synthesize-characterization: the CSV of synthetic lab data (fitting/synthetic_characterization.h).
struct SynthesizeCommandOptions {
  std::string actuator_file = DefaultActuatorFile();
  std::string out_file;
  std::uint64_t seed = SyntheticOptions{}.seed;
  int repeats = SyntheticOptions{}.repeats;
  double force_sigma_n = SyntheticOptions{}.force_sigma_n;
  double strain_sigma = SyntheticOptions{}.strain_sigma;
  /// --compression: write synthetic compression tests of the actuator's resistive block
  /// (docs/model.md section 17; fitting/compression_fit.h) instead, force noise --force-sigma-N.
  bool compression = false;
};
/// Returns {"csv", "rows", "seed"}.
nlohmann::json RunSynthesize(const SynthesizeCommandOptions& o, OutputFolder& folder);

/// famvr merge: the shards' result folders joined into OUT/results.csv and OUT/results.json.
struct MergeCommandOptions {
  std::vector<std::string> inputs;
  std::string out_dir;
};
/// Returns {"csv", "json", "parts", "points"}.
nlohmann::json RunMerge(const MergeCommandOptions& o, OutputFolder& folder);

/// famvr reproduce --out DIR [--quick] [--threads N] (the parts' files and OUT/manifest.json);
/// threads 0: OMP_NUM_THREADS or all cores. Returns the summary the command prints.
nlohmann::json RunReproduceCommand(const std::string& out_dir, bool quick, int threads);

}  // namespace famvr::commands
