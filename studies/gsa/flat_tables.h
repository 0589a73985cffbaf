#pragma once
// The tables of a test-function gsa run (Ishigami, G: issue 14) from flat doubles: a
// 2^16-point Ishigami design is 327 680 rows, and building them as nlohmann::json cells
// cost 20x the functions themselves. The text is byte for byte that of DesignCsv
// (studies/sampling/design_csv.h), SweepTableCsv and SweepTableJson(...).dump(1)
// (studies/sweep/sweep_results.h) for the same values: numbers by std::to_chars
// (FormatNumber) in the CSV files, by nlohmann's own shortest round-trip form in the
// JSON, object keys sorted as nlohmann sorts them. Rows are formatted in parallel in
// fixed chunks and joined in order, so the text does not depend on the thread count.

#include <string>
#include <vector>

#include "studies/sweep/sweep_results.h"

namespace famvr {

/// Values of `fields.size()` columns per row, row-major.
struct FlatColumns {
  std::vector<std::string> fields;
  std::vector<double> values;
  size_t rows() const { return fields.empty() ? 0 : values.size() / fields.size(); }
};

/// design.csv: as DesignCsv of the same (double) values.
std::string FlatDesignCsv(const FlatColumns& design, int threads);

/// results.csv: as SweepTableCsv of rows 0 ... n-1 with the factor values and the (real) metrics.
std::string FlatResultsCsv(const FlatColumns& factors, const FlatColumns& metrics, int threads);

/// results.json: as SweepTableJson(table).dump(1) + "\n" where `table` has everything but its
/// rows (all metrics real) and the rows are points 0 ... n-1 with these values.
std::string FlatResultsJson(const SweepTable& table_without_rows, const FlatColumns& factors,
                            const FlatColumns& metrics, int threads);

}  // namespace famvr
