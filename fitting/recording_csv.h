#pragma once
// Recorded lifts for the identification of docs/model.md section 18: a CSV with the measured arm
// angle and the measured gauge pressure of every MU of both bundles, read with base/csv.h:
//
// - columns t_s, theta_deg, P_plus_1_<unit> ... P_plus_N_<unit>, P_minus_1_<unit> ...
//   P_minus_N_<unit>, <unit> one of Pa, kPa, bar, psi (case-insensitive, as the lab CSV of
//   fitting/characterization_csv.h); any other column (theta_des_deg, commands, ...) is kept,
//   not fitted (its cells as numbers, NaN where a cell is not one);
// - times strictly increasing, not necessarily uniform; a step longer than kMaxStepRatio times
//   the median step is a gap in the recording and refused;
// - a negative gauge pressure (sensor noise around 0) is kept as read and counts as 0 for the
//   force (the replay's Pressure()); a pressure below -1 atm is refused (not a gauge reading);
//   the negative readings also estimate the transducer noise of a vented MU, sigma_P = their RMS
//   (a half-normal's), and a reading below the floor 4 sigma_P counts as 0 too (a vented MU's
//   positive noise would otherwise act as a force that only ever pulls: a bias);
// - a missing or non-numeric (NaN, inf) cell of a fitted column, a duplicated or decreasing
//   time, a gap, a P_plus / P_minus column count that differs (or is not 1..N) are refused
//   with file:line.

#include <string>
#include <string_view>
#include <vector>

namespace famvr {

struct Recording {
  std::string source;  ///< file name, for messages
  int units = 0;       ///< N, MUs per bundle
  std::vector<double> t_s;
  std::vector<double> theta_rad;  ///< measured angle (converted from theta_deg)
  /// Gauge pressures as read [Pa], sample-major: unit j of sample k at [k * 2N + j], the + bundle's
  /// MUs first (j < N), then the - bundle's.
  std::vector<double> pressure_pa;
  std::vector<int> line;  ///< 1-based line of each sample
  std::vector<std::string> extra_columns;
  std::vector<std::vector<double>> extra_values;  ///< [column][sample]
  /// Readings at or below it count as 0 for the force [Pa]: kNoiseFloorSigmas x the RMS of the
  /// negative readings (0 with fewer than kMinNoiseReadings of them); the caller may set it.
  double pressure_floor_pa = 0.0;
  double pressure_noise_estimate_pa = 0.0;  ///< the RMS of the negative readings (0: none)

  size_t samples() const { return t_s.size(); }
  /// The pressure of unit j at sample k for the force: a negative gauge reading counts as 0.
  double Pressure(size_t k, int j) const {
    const double p = pressure_pa[k * 2 * static_cast<size_t>(units) + static_cast<size_t>(j)];
    return p > pressure_floor_pa ? p : 0.0;
  }
};

inline constexpr double kNoiseFloorSigmas = 4.0;
inline constexpr int kMinNoiseReadings = 10;

/// A time step longer than this many median steps is a gap (refused).
inline constexpr double kMaxStepRatio = 10.0;

/// Sets pressure_noise_estimate_pa and pressure_floor_pa from the negative readings.
void SetPressureNoiseFloor(Recording& recording);

/// Parses CSV text; `source` names it in messages. Throws InputError (source:line: ...).
Recording ParseRecordingCsv(std::string_view text, const std::string& source);
/// Reads and parses a file (InputError when it cannot be opened).
Recording ReadRecordingCsv(const std::string& path);

}  // namespace famvr
