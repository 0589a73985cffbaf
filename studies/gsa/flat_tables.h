#pragma once
// The tables of a test-function gsa run (Ishigami, G: issue 14) from flat doubles: a
// 2^16-point Ishigami design is 327 680 rows, and building them as nlohmann::json cells
// cost 20x the functions themselves. The text is byte for byte that of DesignCsv
// (studies/sampling/design_csv.h), SweepTableCsv and SweepTableJson(...).dump(1)
// (studies/sweep/sweep_results.h) for the same values: numbers by std::to_chars
// (FormatNumber) in the CSV files, by nlohmann's own shortest round-trip form in the
// JSON, object keys sorted as nlohmann sorts them. Rows are formatted in parallel in
// fixed chunks (a few per thread at a time, into buffers that are reused) and written in
// order, so the text does not depend on the thread count and no file is held in memory.

#include <iosfwd>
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

/// design.csv (as DesignCsv of the same double values) to `design` and, when `metrics` is given,
/// results.csv (as SweepTableCsv of rows 0 ... n-1 with the factor values and the real metrics) to
/// `results`, in one pass: a row's factor values are formatted once for both files.
void WriteFlatCsvs(std::ostream& design, const FlatColumns& factors, std::ostream* results, const FlatColumns* metrics,
                   int threads);

/// results.json: as SweepTableJson(table).dump(1) + "\n" where `table` has everything but its
/// rows (all metrics real) and the rows are points 0 ... n-1 with these values.
void WriteFlatResultsJson(std::ostream& out, const SweepTable& table_without_rows, const FlatColumns& factors,
                          const FlatColumns& metrics, int threads);

}  // namespace famvr
