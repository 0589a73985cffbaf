#pragma once
// Synthetic characterization data: measurements of a known actuator with a
// documented noise model, for tests and for data/latex_characterization.csv.
//
// Noise model: at each pressure of `pressures_pa`, `repeats` measurements
//   F_i   = F_fit(P) + sigma_F * z_i,       z_i ~ N(0, 1) independent
//   eps_i = eps_fit(P) + sigma_eps * w_i,   w_i ~ N(0, 1) independent (redrawn until in [0, 1))
// with the normal deviates from GaussianGenerator (std::mt19937_64 + Box-Muller,
// so the same seed gives the same data with every standard library).

#include <cstdint>
#include <random>
#include <vector>

#include "core/actuator.h"
#include "fitting/characterization_csv.h"

namespace famvr {

/// Deterministic standard normal deviates: 53-bit uniforms from std::mt19937_64,
/// Box-Muller transform (both values of each pair are used).
class GaussianGenerator {
 public:
  explicit GaussianGenerator(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in (0, 1).
  double Uniform();
  /// Standard normal N(0, 1).
  double Normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Noise bounds of synthetic data: a strain sigma above 0.5 puts most draws outside
/// [0, 1); a force sigma above 1e6 N is no instrument (and can overflow to inf).
inline constexpr double kMaxStrainSigma = 0.5;
inline constexpr double kMaxForceSigmaN = 1e6;
/// Draws of one free strain before SynthesizeCharacterization gives up.
inline constexpr int kMaxStrainDraws = 1000;

struct SyntheticOptions {
  std::uint64_t seed = 20240611;
  std::vector<double> pressures_pa = DefaultPressures();  ///< 50, 100, ..., 700 kPa
  int repeats = 3;                                        ///< measurements per pressure
  double force_sigma_n = 2.0;                             ///< sigma_F [N]
  double strain_sigma = 0.002;                            ///< sigma_eps [-]
  /// Add this to a fraction `outlier_fraction` of the force and strain values
  /// (every k-th row, k = round(1 / fraction)), in units of sigma; 0 = none.
  double outlier_fraction = 0.0;
  double outlier_sigmas = 0.0;

  static std::vector<double> DefaultPressures();
};

/// Measurements of `truth`'s F_fit and eps_fit with the noise model above.
CharacterizationData SynthesizeCharacterization(const Actuator& truth, const SyntheticOptions& options);

}  // namespace famvr
