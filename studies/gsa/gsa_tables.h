#pragma once
// Stage (b) of a gsa analysis (issue 27): typed estimates (gsa_estimates.h) laid out as typed
// tables, in the rows and columns of indices.csv, indices2.csv and convergence.csv. A table
// holds values, not text: stage (c), gsa_writers.h, formats them.
//
//   indices.csv      [run,] output, factor, S1, S1_low, S1_high, S1_conf, ST, ST_low, ST_high, ST_conf (Sobol')
//                    [run,] output, factor, mu, mu_star, sigma, mu_star_low, mu_star_high, mu_star_conf
//                    (Morris); _low/_high the bootstrap percentile 95 % interval, _conf SALib's
//                    normal half-width (1.96 sd of the resamples)
//   convergence.csv  the same with N (or trajectories) after factor, at every convergence size
//   indices2.csv     [run,] output, factor_i, factor_j, S2, S2_low, S2_high, S2_conf (second_order)
//
// Rows: per run, per output (the study's orders), then per size (convergence) and per factor,
// or per pair i < k (indices2).

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "studies/gsa/gsa_estimates.h"

namespace famvr {

/// What a column holds; the index of the matching GsaCell alternative.
enum class GsaCellKind { kNumber = 0, kInteger = 1, kText = 2 };

/// A cell: a number (double), an integer or text, as its column's kind says.
using GsaCell = std::variant<double, std::int64_t, std::string>;

struct GsaColumn {
  std::string name;  ///< the CSV header
  /// "1" for a dimensionless number or a count, "" for text, "output" for a number in the
  /// unit of the row's output (Morris' elementary effects: dy / Delta with Delta in the unit cube).
  std::string unit;
  GsaCellKind kind = GsaCellKind::kNumber;
};

struct GsaTable {
  std::vector<GsaColumn> columns;
  std::vector<std::vector<GsaCell>> rows;  ///< each row: one cell per column, of the column's kind

  /// The column named `name`, or SIZE_MAX.
  size_t column(const std::string& name) const;
};

/// The tables of one analysis.
struct GsaTables {
  GsaTable indices;                  ///< indices.csv: the full design's indices
  GsaTable convergence;              ///< convergence.csv: the indices at N/8, N/4, N/2, N (or of r)
  std::optional<GsaTable> indices2;  ///< indices2.csv: S_ik (Sobol' with second_order only)
};

/// The typed tables of `estimates`, in the files' row and column order.
GsaTables GsaIndexTables(const GsaEstimates& estimates);

}  // namespace famvr
