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
  if (!(options.force_sigma_n >= 0.0) || !(options.strain_sigma >= 0.0)) {
    throw std::invalid_argument("synthetic noise sigmas must be >= 0");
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
      double strain = 0.0;
      do {
        strain = truth.FreeStrain(p) + options.strain_sigma * rng.Normal();
      } while (!(strain >= 0.0 && strain < 1.0));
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
