#pragma once
// `famvr export --mat`: every table (*.csv) and summary (*.json) of a famvr output
// folder in one MAT-file (MATLAB level 5, libmatio), for MATLAB and scipy.io.loadmat.
//
//   One variable per file, named by its path in the folder without the extension
//   (fig10/summary.json -> fig10_summary; results.csv and results.json, which share a
//   stem, -> results_csv and results_json), made a MATLAB identifier (matlab_names.h).
//   CSV: a struct with a field per column (N x 1): double where every non-empty field
//   is a number (empty fields NaN), otherwise a cell of char. JSON: objects become
//   structs, arrays of numbers (null = NaN) double row vectors, arrays of equal-length
//   number arrays double matrices (one row per inner array), arrays of booleans
//   logical, other arrays cells; numbers double, null NaN, strings char.
//   The variable `famvr_names` holds, per variable, `file` (its path in the folder)
//   and the cells `matlab` / `original`: every field name as written and as in the
//   file (nested JSON fields as dotted paths, array elements as {:}).
//
// *.partial.csv (a sweep still running) is skipped. Written atomically.

#include <string>
#include <vector>

namespace famvr {

struct MatExportSummary {
  std::vector<std::string> files;      ///< paths inside the folder, in the order written
  std::vector<std::string> variables;  ///< the MAT variable of each file
};

/// Throws InputError naming the folder or file: not a folder, nothing to export, a
/// malformed CSV or JSON file, a MAT-file that cannot be written.
MatExportSummary ExportFolderToMat(const std::string& dir, const std::string& mat_path);

}  // namespace famvr
