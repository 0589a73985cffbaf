#pragma once
// Lab characterization data of one FAM: blocked force and free strain measured
// versus pressure (docs/model.md section 11, use 1), read from a CSV file as labs
// write it (spreadsheets, acquisition software). The accepted form (data/README.md):
//
// - CSV as base/csv.h reads it: text in UTF-8, with or without a byte-order mark; lines
//   end in LF, CRLF or CR; cells separated by commas (or by semicolons / tabs when the
//   header has no comma), optionally quoted ("a ""quoted"" cell", quotes may hold the
//   separator and line breaks); blanks around cells are ignored; blank lines are
//   skipped; a line whose first non-blank character is `#` is a comment;
// - a header row naming one pressure column and one or both measurements, the unit in
//   the name (case-insensitive): pressure_Pa, pressure_kPa, pressure_bar, pressure_psi;
//   blocked_force_N or blocked_force_lbf (also force_N, force_lbf); free_strain (a
//   fraction) or free_strain_percent;
// - any other column (trial, temperature, notes, ...) is ignored, with one warning that
//   lists them; a column named like a measurement with an unknown unit is an error;
// - a row may leave one measurement empty; repeated pressures are fine.
//
// Every error names file:line and shows the line with invisible characters escaped
// (\t, \r, \x00, \u{00A0} for a no-break space, \u{FEFF}, ...), so a stray character
// that a spreadsheet hides is visible.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/csv.h"  // EscapeInvisible, for messages that show a line

namespace famvr {

/// One measurement y at pressure P.
struct Measurement {
  double pressure_pa = 0.0;
  double value = 0.0;  ///< blocked force [N] or free strain [-]
  int line = 0;        ///< 1-based line of the CSV file it came from
};

struct CharacterizationData {
  std::string source;  ///< file name, for messages
  bool has_blocked_force_column = false;
  bool has_free_strain_column = false;
  std::vector<Measurement> blocked_force;  ///< F_fit data [N]
  std::vector<Measurement> free_strain;    ///< eps_fit data, each in [0, 1)
  std::vector<std::string> warnings;       ///< e.g. the ignored extra columns (one message)
};

/// The factor from a pressure unit of a column name (lower case: "pa", "kpa", "bar", "psi") to Pa;
/// nullopt for another unit. The lab CSV, the compression tests and the recordings share it.
std::optional<double> PressureUnitToPa(std::string_view unit);

/// Parses CSV text; `source` names it in messages. Throws InputError naming
/// source:line and the offending text (invisible characters escaped) for: an empty
/// file, a missing header, no or two pressure columns, a measurement column with an
/// unknown unit, a duplicate column, a non-numeric cell, a negative pressure, a free
/// strain outside [0, 1), a row with the wrong number of cells or no measurement, an
/// unterminated quote.
CharacterizationData ParseCharacterizationCsv(std::string_view text, const std::string& source);

/// Reads and parses a file (InputError when it cannot be opened).
CharacterizationData ReadCharacterizationCsv(const std::string& path);

/// CSV text of `data` in the canonical form (pressure_kPa, blocked_force_N,
/// free_strain; LF, no cell needs quotes), preceded by `comment` lines (each prefixed with "# ").
/// Force printed to 0.01 N, strain to 1e-5.
std::string CharacterizationCsvText(const CharacterizationData& data, const std::vector<std::string>& comment);

}  // namespace famvr
