#pragma once
// Design files: a CSV whose header names study fields (dotted paths) and whose
// rows are the points to run, so a design made here (`famvr gsa --design-only`),
// by SALib or by a lab plan runs as is in any sweep
// ("space": {"points_file": "design.csv"}).
//
//   controller.c_SF,controller.s_eps,scheme
//   1.05,0.93,batch
//
// Cells: numbers (written by FormatNumber, so they read back bit for bit),
// true / false, or other text (a string value, e.g. a scheme), each read and
// written as base/csv.h does (quoted when it holds a comma, a quote or a line
// break, ...; a quoted number is still a number). Blank lines and lines whose
// first non-blank character is '#' are skipped.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace famvr {

struct DesignTable {
  std::vector<std::string> fields;
  std::vector<std::vector<nlohmann::json>> rows;  ///< rows[i][j]: value of fields[j]
  std::vector<long> lines;                        ///< the file line (1-based) of each row when parsed (else empty)

  /// "FILE:LINE" of row i ("FILE row i+1" when the lines are unknown), for messages.
  std::string Where(const std::string& file, size_t i) const {
    return i < lines.size() ? file + ":" + std::to_string(lines[i]) : file + " row " + std::to_string(i + 1);
  }
};

/// The CSV text of a design (throws std::invalid_argument for an empty text value, which would
/// read back as a missing cell, or a value that is not a number, boolean or string).
std::string DesignCsv(const DesignTable& design);

/// Parses design CSV text; `file` names it in messages. Throws InputError naming
/// the file, line and column for a bad header (empty or repeated name), a row
/// with the wrong number of cells, an empty cell or a non-finite number, and the
/// file and line for a quote that is not closed or text after a closing quote.
/// `allow_nonfinite`: read nan / inf as numbers (a results table, whose outputs may be NaN).
DesignTable ParseDesignCsv(const std::string& text, const std::string& file, bool allow_nonfinite = false);

/// Reads and parses a design file.
DesignTable ReadDesignCsv(const std::string& path, bool allow_nonfinite = false);

}  // namespace famvr
