#pragma once
// Lab characterization data of one FAM: blocked force and free strain measured
// versus pressure (docs/model.md section 11, use 1), read from a CSV file.
//
// Format: a header row naming one pressure column (`pressure_Pa`, `pressure_kPa`
// or `pressure_bar`; the unit comes from the name) and one or both of
// `blocked_force_N` and `free_strain`. A row may leave one measurement empty;
// repeated pressures are fine; a line whose first non-blank character is `#` is
// a comment; blank lines are skipped.

#include <string>
#include <string_view>
#include <vector>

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
};

/// Parses CSV text; `source` names it in messages. Throws InputError naming
/// source:line and the offending text for: an empty file, a missing or unknown
/// header, no pressure column, a non-numeric cell, a negative pressure, a free
/// strain outside [0, 1), a row with the wrong number of cells or no measurement.
CharacterizationData ParseCharacterizationCsv(std::string_view text, const std::string& source);

/// Reads and parses a file (InputError when it cannot be opened).
CharacterizationData ReadCharacterizationCsv(const std::string& path);

/// CSV text of `data` in the format above (pressure_kPa), preceded by `comment`
/// lines (each prefixed with "# "). Force printed to 0.01 N, strain to 1e-5.
std::string CharacterizationCsvText(const CharacterizationData& data, const std::vector<std::string>& comment);

}  // namespace famvr
