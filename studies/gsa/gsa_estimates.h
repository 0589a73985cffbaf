#pragma once
// Stage (a) of a gsa analysis (issue 27): a results table to typed estimates, with no
// formatting. The estimators themselves are sobol_indices.h (docs/model.md X12-X14, second
// order after section 15), morris_indices.h (X15) and wilson_interval.h (X17); this stage
// groups the rows by run, reads each output, runs the estimators at every convergence size
// and collects the warnings. Stage (b), gsa_tables.h, lays the estimates out as the rows of
// indices.csv, indices2.csv and convergence.csv; stage (c), gsa_writers.h, writes the text.
//
//   const GsaEstimates e = EstimateGsa(study, table, "results.csv", threads);
//   for (const GsaOutputEstimates& o : e.outputs)       // run-major, then the study's outputs
//     for (const GsaSizeEstimates& at : o.convergence)  // N/8, N/4, N/2, N
//       if (at.size == e.design_size) ...                // the full design: at.sobol[i].S1 ...

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "studies/gsa/gsa_study.h"
#include "studies/gsa/morris_indices.h"
#include "studies/gsa/sobol_indices.h"
#include "studies/sampling/design_csv.h"
#include "studies/sampling/fit_distribution.h"
#include "studies/sampling/wilson_interval.h"

namespace famvr {

/// One output's indices at one design size: the first `size` rows j of a Saltelli design
/// (or trajectories of a Morris design), one entry per factor in the study's order.
struct GsaSizeEstimates {
  size_t size = 0;                  ///< N (Sobol') or r (Morris trajectories)
  std::vector<SobolIndex> sobol;    ///< Sobol': S1 (X13), ST (X14) and their bootstrap 95 % intervals
  std::vector<MorrisIndex> morris;  ///< Morris: mu, mu*, sigma (X15) and the bootstrap interval of mu*
};

/// One output of one run.
struct GsaOutputEstimates {
  std::string run;       ///< "" without named runs
  std::string output;    ///< the study's output (a results column)
  size_t rows = 0;       ///< rows of the run (its design)
  size_t nonfinite = 0;  ///< rows whose output is not finite (the indices are then NaN)
  /// N/8, N/4, N/2, N (those >= 2 and distinct; Morris: of r), ascending: the entry whose size
  /// is GsaEstimates::design_size is the full design.
  std::vector<GsaSizeEstimates> convergence;
  /// Sobol' with second_order: S_ik for i < k (Saltelli 2002, docs/model.md section 15) at the
  /// full N, pairs (0,1), (0,2) ... (d-2,d-1); else empty.
  std::vector<SobolIndex2> second;
  /// Every usable row gives the same value (SALib's ptp == 0): no index is estimated (the
  /// convergence is empty), indices.json and the console say "constant output, no index".
  bool constant = false;
};

/// X17 (revised) for a Saltelli design: only the N rows of A are a sample of the input
/// distribution (B and AB_i come from the same quasi-random points), so the trials are the A
/// rows (draws); a draw chatters when any run of the set chatters on it. One entry per run
/// (its own fraction over the same draws) and, with named runs, one for "any run".
struct GsaChatter {
  std::string run;                ///< the run, "any" (a draw chatters when any run does), or "" without runs
  std::vector<std::string> runs;  ///< the runs counted (one, or all for "any")
  ProportionInterval wilson;      ///< the fraction of draws that chatter with its Wilson 95 % interval
  double clopper_pearson_low = 0.0, clopper_pearson_high = 0.0;  ///< exact 95 % interval (0.025 each side)
};

/// The accepted and rejected draws of a `fit` factor over the 2N draws (the A and B
/// rows) of a Saltelli design.
struct GsaFitDraws {
  std::string factor;    ///< the factor's field ("actuator")
  std::string fit_file;  ///< its fit file
  FitDrawStats stats;
};

struct GsaEstimates {
  GsaMethod method = GsaMethod::kSobol;
  bool second_order = false;                ///< Sobol' with BA_i blocks: `second` is estimated
  bool named_runs = false;                  ///< the study lists runs (a "run" column)
  std::string results;                      ///< the table analyzed (`where`: "results.csv" or DIR/results.csv)
  std::vector<std::string> factors;         ///< factor fields, in the study's order
  std::vector<std::string> runs;            ///< run names in the study's order ({""} without named runs)
  size_t rows_per_run = 0;                  ///< the design's rows (study.design_rows())
  size_t design_size = 0;                   ///< N (Sobol') or r (Morris): the full design's size
  std::vector<GsaOutputEstimates> outputs;  ///< per run (in order), per output (in the study's order)
  std::vector<GsaFitDraws> fit_draws;       ///< per `fit` factor (Sobol' only)
  /// The chatter probability (X17) when "chatter" is an output of a Sobol' study; a Morris
  /// design is no sample of the inputs and reports none.
  std::vector<GsaChatter> chatter;
  /// Outputs that are not finite in some rows or constant, then the fit factors rejecting most draws, as
  /// sentences without the CLI's "famvr: warning: " prefix.
  std::vector<std::string> warnings;

  bool sobol() const { return method == GsaMethod::kSobol; }
};

/// Estimates the indices of a results table: columns [run,] factors (needed for Morris only),
/// the study's outputs; rows in the design's order (per run). Morris moves are exact from the
/// study's own unit design when the table holds its values, else read from the values. Throws
/// InputError naming `where` for a table that does not fit the study. `threads`: OpenMP threads
/// for the Sobol' bootstrap (the estimates do not depend on it).
GsaEstimates EstimateGsa(const GsaStudy& study, const DesignTable& table, const std::string& where, int threads);

}  // namespace famvr
