#pragma once
// `famvr gsa` (issue 14): a gsa study (gsa_study.h) run on the sweep engine
// (studies/sweep: OpenMP, resumable partial results, shards, MPI) and analyzed.
//
//   const GsaStudy study = LoadGsaStudy("studies-data/gsa_lift.json");
//   GsaRunOptions options;  options.out_dir = "out";  options.threads = 2;
//   const GsaRunSummary summary = RunGsa(study, options);
//
// Files in DIR:
//   study.json         the resolved study (so `--analyze DIR` needs nothing else)
//   design.csv         the design: one column per factor (field path), one row per
//                      run of the design in SALib's order (a valid points_file)
//   results.csv/.json  every run (the sweep table: [run,] factors..., outputs..., steps)
//   indices.csv        [run,] output, factor, S1, S1_low, S1_high, S1_conf, ST, ST_low, ST_high,
//                      ST_conf (Sobol); [run,] output, factor, mu, mu_star, sigma, mu_star_low,
//                      mu_star_high, mu_star_conf (Morris)
//   convergence.csv    the same indices at N/8, N/4, N/2, N (Morris: r/8 ... r trajectories)
//   indices2.csv       [run,] output, factor_i, factor_j, S2, S2_low, S2_high, S2_conf (Sobol with
//                      "second_order": true: the design has BA_i blocks, N (2d + 2) rows)
//   indices.json       all of the above plus the resolved study, seed, N, method, famvr
//                      version and the chatter probability with its Wilson interval (X17)
//   provenance.json    {"provenance": ...} (studies/io/provenance.h), written by `famvr gsa` for
//                      every folder (run, design only, shard, --analyze), so `famvr rerun DIR`
//                      repeats it; apart from indices.json, which stays the same bytes for any
//                      thread count, output folder or resume
// The "run" column appears when the study lists "runs" (e.g. batch and orderly).
// The analysis runs in stages: gsa_estimates.h (typed estimates), gsa_tables.h (typed tables
// of the CSV files) and gsa_writers.h (CSV, indices.json and console text).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/gsa/gsa_estimates.h"
#include "studies/gsa/gsa_study.h"
#include "studies/gsa/gsa_tables.h"
#include "studies/gsa/gsa_writers.h"
#include "studies/sampling/design_csv.h"
#include "studies/sweep/sweep_driver.h"

namespace famvr {

struct GsaRunOptions {
  std::string out_dir;
  int threads = 0;  ///< 0: OMP_NUM_THREADS or all cores
  bool resume = false;
  SweepShard shard;
  bool design_only = false;  ///< write study.json and design.csv only
  bool in_memory = false;    ///< no files at all (out_dir, resume unused): the analysis is only returned
  bool progress = true;
  bool progress_terminal = false;
  std::string famvr_version = "unknown";
};

/// An analysis, typed (issue 27): the files and the console text are written from it by
/// gsa_writers.h (WriteGsaAnalysis, GsaConsoleReport, GsaSummaryText).
struct GsaAnalysis;
/// The analysis files as they are written (name -> contents): indices.csv, convergence.csv,
/// indices2.csv (second order), indices.json.
std::vector<std::pair<std::string, std::string>> GsaAnalysisFiles(const GsaStudy& study, const GsaAnalysis& analysis);

struct GsaAnalysis {
  GsaEstimates estimates;     ///< indices, convergence, S2, chatter probability, fit draws, warnings
  GsaTables tables;           ///< the rows of indices.csv, convergence.csv and indices2.csv
  std::string famvr_version;  ///< for indices.json
};

struct GsaRunSummary {
  size_t design_rows = 0;
  bool ran = false;       ///< the sweep ran (not --design-only)
  bool analyzed = false;  ///< every point present (not a partial shard)
  SweepResult sweep;
  GsaAnalysis analysis;
  /// in_memory with design_only: the files a design-only run writes (study.json, design.csv).
  std::vector<std::pair<std::string, std::string>> design_files;
};

/// Writes study.json and design.csv, runs the design (unless design_only) and,
/// for an unsharded run on rank 0, writes the analysis files.
GsaRunSummary RunGsa(const GsaStudy& study, const GsaRunOptions& options);

/// One design row's simulation: the scalar factors set in the run's study by path (StudyAtPoint),
/// a `fit` factor's accepted z (its columns in `cells`) mapped to the plant's actuator mu + D L z
/// (docs/model.md X11), while the controller's model is built from the study's
/// "controller_actuator" or else its unsampled "actuator" (SimulationConfig::controller_nominal,
/// as robust-csf keeps the nominal fit). `cells`: the row's FactorSet::columns() values.
SimulationConfig GsaDesignRowConfig(const StudyRun& run, const FactorSet& factors, const nlohmann::json* cells,
                                    const std::string& where);

/// The metric columns a study's runs produce (the outputs plus "steps" for a simulation: the
/// kGsaColumn metrics, then max_bulge_mm when the study's MUs resist, GsaStudy::resistive_columns;
/// studies/sweep/simulation_metrics.h).
std::vector<SweepMetric> GsaMetrics(const GsaStudy& study);

/// Analyzes a results table: columns [run,] factors (needed for Morris only), the
/// study's outputs; rows in the design's order (per run): EstimateGsa (exact Morris moves
/// when the table holds the study's own design, else read from the factor values), then
/// GsaIndexTables. Throws InputError naming `where` for a table that does not fit the study.
GsaAnalysis AnalyzeGsaTable(const GsaStudy& study, const DesignTable& table, const std::string& where, int threads,
                            const std::string& famvr_version);

/// `famvr gsa --analyze DIR`: reads DIR/results.csv (from famvr or another tool)
/// and writes the analysis files to `out_dir`.
GsaAnalysis AnalyzeGsaDirectory(const GsaStudy& study, const std::string& dir, const std::string& out_dir, int threads,
                                const std::string& famvr_version);

/// indices.csv, convergence.csv, indices.json (and indices2.csv) in `dir`, each atomically
/// (GsaTableCsv, GsaIndicesJson).
void WriteGsaAnalysis(const GsaStudy& study, const GsaAnalysis& analysis, const std::string& dir);

}  // namespace famvr
