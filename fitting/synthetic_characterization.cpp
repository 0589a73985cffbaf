#include "fitting/synthetic_characterization.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace famvr {

double GaussianGenerator::Uniform() {
  // (k + 0.5) / 2^53 with k the top 53 bits: never 0 or 1.
  return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;
}

double GaussianGenerator::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(Uniform()));
  const double angle = 2.0 * std::numbers::pi * Uniform();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

std::vector<double> SyntheticOptions::DefaultPressures() {
  std::vector<double> p;
  for (int kpa = 50; kpa <= 700; kpa += 50) p.push_back(kpa * 1e3);
  return p;
}

CharacterizationData SynthesizeCharacterization(const Actuator& truth, const SyntheticOptions& options) {
  if (options.repeats < 1) throw std::invalid_argument("synthetic data needs repeats >= 1");
  if (!(options.force_sigma_n >= 0.0 && options.force_sigma_n <= kMaxForceSigmaN) ||
      !(options.strain_sigma >= 0.0 && options.strain_sigma <= kMaxStrainSigma)) {
    throw std::invalid_argument("synthetic noise sigmas must be in [0, " + std::to_string(kMaxForceSigmaN) +
                                "] N (force) and [0, " + std::to_string(kMaxStrainSigma) + "] (strain), got " +
                                std::to_string(options.force_sigma_n) + " and " + std::to_string(options.strain_sigma));
  }
  GaussianGenerator rng(options.seed);
  const int outlier_every =
      options.outlier_fraction > 0.0 ? std::max(1, static_cast<int>(std::lround(1.0 / options.outlier_fraction))) : 0;
  CharacterizationData data;
  data.source = "synthetic";
  data.has_blocked_force_column = data.has_free_strain_column = true;
  int row = 0;
  for (const double p : options.pressures_pa) {
    if (!(p >= 0.0)) throw std::invalid_argument("synthetic pressures must be >= 0");
    for (int r = 0; r < options.repeats; ++r, ++row) {
      const bool outlier = outlier_every > 0 && row % outlier_every == outlier_every / 2;
      double force = truth.BlockedForce(p) + options.force_sigma_n * rng.Normal();
      double strain = -1.0;
      // Redraw a strain outside [0, 1) at most kMaxStrainDraws times: the loop always ends.
      for (int draw = 0; draw < kMaxStrainDraws && !(strain >= 0.0 && strain < 1.0); ++draw) {
        strain = truth.FreeStrain(p) + options.strain_sigma * rng.Normal();
      }
      if (!(strain >= 0.0 && strain < 1.0)) {
        throw std::invalid_argument("synthetic free strain at " + std::to_string(p / 1e3) +
                                    " kPa: " + std::to_string(kMaxStrainDraws) + " draws with strain sigma " +
                                    std::to_string(options.strain_sigma) +
                                    " all fell outside [0, 1); use a smaller --strain-sigma");
      }
      if (!std::isfinite(force)) {
        throw std::invalid_argument("synthetic blocked force at " + std::to_string(p / 1e3) +
                                    " kPa is not finite; use a smaller --force-sigma-N");
      }
      if (outlier) {
        force += options.outlier_sigmas * options.force_sigma_n;
        strain = std::min(0.999, strain + options.outlier_sigmas * options.strain_sigma);
      }
      // Lines as in CharacterizationCsvText: comments are not counted here.
      data.blocked_force.push_back({p, force, row + 1});
      data.free_strain.push_back({p, strain, row + 1});
    }
  }
  return data;
}

}  // namespace famvr
