#pragma once
// A global sensitivity study (issue 14; docs/model.md sections 14, 15): a
// simulation study (studies/io/study_file.h, optionally with "runs", e.g. batch and orderly)
// plus a "gsa" object,
//
//   "gsa": {"method": "sobol", "N": 1024, "seed": 1, "design": "sobol", "bootstrap": 1000,
//           "outputs": ["efficiency", "IAE_rad_s", "chatter"],
//           "factors": {"controller.s_eps": {"dist": "uniform", "a": 0.85, "b": 1.15}, ...}}
//   "gsa": {"method": "morris", "trajectories": 40, "levels": 4, "seed": 1, ...}
//   "gsa": {"method": "sobol", "N": 8192, "seed": 3, "model": "ishigami"}
//   "gsa": {"method": "sobol", "N": 8192, "seed": 3, "model": "ishigami", "second_order": true}
//   "gsa": {"method": "sobol", "N": 8192, "seed": 3, "model": {"sobol_g": [0, 1, 4.5, 9, 99]}}
//
// With a test-function model the factors are x1 ... xd (Ishigami on [-pi, pi]^3,
// G on [0, 1]^d) and the output is y; the study has no simulation fields.
// Every run of the study is analyzed on its own (the same design for each run).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/io/study_file.h"
#include "studies/sampling/factor_set.h"
#include "studies/sampling/saltelli_design.h"
#include "studies/sampling/unit_design.h"

namespace famvr {

enum class GsaMethod { kSobol, kMorris };
enum class GsaModel { kSimulation, kIshigami, kSobolG };

struct GsaSettings {
  GsaMethod method = GsaMethod::kSobol;
  size_t N = 0;          ///< Sobol: base sample size (N (d + 2) runs)
  int trajectories = 0;  ///< Morris: r (r (d + 1) runs)
  int levels = 4;        ///< Morris: p (even)
  uint64_t seed = 1;     ///< design and bootstrap
  BaseSampler design = BaseSampler::kSobol;
  int bootstrap = 1000;       ///< resamples for the 95 % intervals
  bool second_order = false;  ///< Sobol: also S_ij (BA_i blocks: N (2d + 2) runs)
  std::vector<std::string> outputs;
  FactorSet factors;
  GsaModel model = GsaModel::kSimulation;
  std::vector<double> g_a;  ///< G function's a_i
};

struct GsaStudy {
  std::string file;
  nlohmann::json resolved;  ///< the resolved study as read (recorded in indices.json, study.json)
  GsaSettings gsa;
  std::vector<StudyRun> runs;  ///< simulation runs (one for a study without "runs"; none for a test model)
  bool named_runs = false;     ///< the study lists "runs": the tables get a "run" column
  std::string study_id;        ///< StudyIdentity without provenance paths (resume, merge)
  /// Some run's MUs resist in compression (docs/model.md section 17), or a factor sets a
  /// "resistive" parameter or the "mounting": the results gain the kGsaResistiveColumn metrics
  /// (max_bulge_mm), which are then outputs the study may analyze.
  bool resistive_columns = false;

  size_t design_rows() const;  ///< N (d + 2), N (2d + 2) with second_order, or r (d + 1)
};

/// The outputs a simulation study may analyze, with their units in the name (the kGsaOutput
/// metrics, studies/sweep/simulation_metrics.h): efficiency, IAE_rad_s, max_abs_error_deg,
/// switches, reversals, chatter; with `resistive` (GsaStudy::resistive_columns) also the
/// kGsaResistiveColumn metrics: max_bulge_mm.
const std::vector<std::string>& GsaSimulationOutputs(bool resistive = false);

/// Reads, resolves and validates a study file; InputError names the file and field.
GsaStudy LoadGsaStudy(const std::string& file);
/// The same for an already resolved study (no file I/O), e.g. DIR/study.json.
GsaStudy ParseGsaStudy(const nlohmann::json& resolved, const std::string& file);

/// The design in the unit cube (Saltelli's or Morris's, in SALib's row order).
UnitDesign GsaUnitDesign(const GsaStudy& study);
/// Its factor values, row by row.
std::vector<std::vector<nlohmann::json>> GsaDesignValues(const GsaStudy& study, const UnitDesign& unit);

}  // namespace famvr
