#pragma once
// Compression tests of fixed-end MUs and the fit of their resistance (docs/model.md section 17,
// X25, X26): rows (pressure, strain, force_N < 0) past the free strain at that pressure; the
// parameters k_0, k_1, delta_c, k_c by least squares (Ceres, the residual F_i + R(P_i, delta_i)
// differentiated with Jets through ResistiveForceOf) given the free-strain fit eps_fit, with the
// covariance s^2 (J^T J)^-1 (s^2 = SSR / (n - 4)) and t-intervals.
//
// CSV: a header naming one pressure column (pressure_Pa, pressure_kPa, pressure_bar,
// pressure_psi), "strain" and "force_N" (case-insensitive); '#' lines are comments.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/actuator.h"

namespace famvr {

struct CompressionPoint {
  double pressure_pa = 0.0;
  double strain = 0.0;
  double force_n = 0.0;  ///< measured, < 0 (the MU pushes back)
  int line = 0;          ///< CSV line (0: not from a file)
};

/// Parses compression-test CSV text; throws InputError naming `source`, the line and the field
/// (a missing column, a non-numeric cell, a negative pressure, a force >= 0).
std::vector<CompressionPoint> ParseCompressionCsv(std::string_view text, const std::string& source);
std::vector<CompressionPoint> ReadCompressionCsv(const std::string& path);
/// CSV text (pressure_kPa, strain, force_N) of `points`, after `comment` lines ("# ...").
std::string CompressionCsvText(const std::vector<CompressionPoint>& points, const std::vector<std::string>& comment);

struct CompressionFit {
  ResistiveParameters parameters;
  /// Covariance of (k0_N, k1_N_per_Pa, delta_c, kc_N), SI units.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  std::array<double, 4> standard_error{};
  std::array<double, 4> half_width{};  ///< t_{(1 + confidence) / 2, n - 4} standard_error
  double confidence = 0.95;
  int n = 0;
  double rmse = 0.0;              ///< sqrt(SSR / n)
  double sigma = 0.0;             ///< sqrt(SSR / (n - 4))
  std::vector<double> residuals;  ///< F_i - (-R(P_i, delta_i)), data order
  bool converged = false;
  int iterations = 0;
  std::string solver_report;
};

/// Fits X26 to `points` given the free-strain fit of `actuator` (its eps_fit; eps_fit = 0 at
/// P = 0). Start: for each of 24 delta_c candidates, the linear least squares in (k_0, k_1, k_c);
/// then Ceres over all four (delta_c kept in (0, 1), k >= 0). Throws InputError naming `source`
/// for fewer than 6 points, a point not past its free strain (delta <= 0), or data that cannot
/// separate the parameters (no compression beyond the fitted delta_c, or one pressure only).
CompressionFit FitCompression(const std::vector<CompressionPoint>& points, const Actuator& actuator,
                              const std::string& source, double confidence = 0.95);

/// Synthetic compression tests of `truth` (its resistive block): at each pressure, compressions
/// delta_j from `compressions` past eps_fit(P), F = -R(P, delta) + sigma z, z ~ N(0, 1) from
/// GaussianGenerator(seed) (fitting/synthetic_characterization.h); `repeats` per point.
/// The default design is a lab's compression ramp at the characterization's pressures (0 to
/// 600 kPa every 100 kPa): every 0.005 up to 0.05 (the post-buckling slope k(P) and the kink at
/// delta_c, which the example puts at 0.04) and every 0.02 on to 0.2 (the post-collapse slope k_c);
/// 7 x 18 = 126 points (docs/decisions.md).
struct CompressionSynthesisOptions {
  std::vector<double> pressures_pa = {0.0, 1e5, 2e5, 3e5, 4e5, 5e5, 6e5};
  std::vector<double> compressions = {0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045,
                                      0.05,  0.06, 0.08,  0.1,  0.12,  0.14, 0.16,  0.18, 0.2};
  int repeats = 1;
  double force_sigma_n = 0.2;
  std::uint64_t seed = 1;
};
std::vector<CompressionPoint> SynthesizeCompression(const Actuator& truth, const CompressionSynthesisOptions& options);

}  // namespace famvr
