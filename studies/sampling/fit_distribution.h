#pragma once
// The `fit` distribution of docs/model.md section 14 (X11): the coefficients of an actuator's
// F_fit(P) and eps_fit(P), from a `famvr fit` file with covariance, are jointly normal with
// the fit's mean and covariance,
//
//     c = mu + D L z,   z ~ N(0, I_d),   D = diag(standard deviations),  L L^T = D^-1 C D^-1  (X11)
//
// (L: Cholesky factor of the correlation matrix of the free coefficients, Eigen LLT; the two
// curves are independent fits, so C is block diagonal). The whole fit is one input factor (a
// group of d standard normals). A draw whose fits are not positive and strictly increasing on
// (0, P_max] (eps_fit also below 1; checked on the 4096-point grid of the actuator files) is
// rejected and redrawn; the rejections are counted.
//
// Draw i under a seed uses its own boost::random::mt19937_64 seeded from (seed, i) and Boost's
// normal_distribution (the same numbers with every compiler and standard library), so draws do
// not depend on the thread or rank count. The sampled fit is the plant's actuator; the
// controller keeps the nominal fit (SimulationConfig::controller_nominal).

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/actuator.h"
#include "studies/io/actuator_file.h"

namespace famvr {

/// One fitted curve as a normal distribution of its coefficients.
struct FitCurveDistribution {
  std::string name;                    ///< "blocked_force" or "free_strain"
  FitCurve mean;                       ///< the fit (coefficients mu, Pa units)
  std::vector<int> free_index;         ///< coefficients with positive variance (a fixed c_0 = 0 has none)
  Eigen::VectorXd standard_deviation;  ///< of the free coefficients
  Eigen::MatrixXd cholesky;            ///< lower L with L L^T = their correlation matrix
};

/// Accepted and rejected draws of a run.
struct FitDrawStats {
  long accepted = 0;
  long rejected = 0;
  double rejection_rate() const {
    return accepted + rejected > 0 ? static_cast<double>(rejected) / static_cast<double>(accepted + rejected) : 0.0;
  }
  /// A warning naming `fit_file` when more than half the draws were rejected, else "".
  std::string Warning(const std::string& fit_file) const;
};

class FitDistribution {
 public:
  /// Reads `fit_file` (famvr fit's output). Both "blocked_force" and "free_strain" must be
  /// there with "coefficients" and "covariance" (InputError naming the file and the field).
  /// A fit file that is a complete actuator file (famvr fit --actuator) gives the geometry
  /// and pressure range; otherwise they are `base`'s.
  static FitDistribution Load(const std::string& fit_file, const ActuatorData& base);
  static FitDistribution Parse(const nlohmann::json& fit, const std::string& fit_file, const ActuatorData& base);
  /// From two curves and their covariances (Pa units, one row per coefficient).
  static FitDistribution FromCurves(const std::string& name, const ActuatorData& base, const FitCurve& blocked_force,
                                    const Eigen::MatrixXd& blocked_force_covariance, const FitCurve& free_strain,
                                    const Eigen::MatrixXd& free_strain_covariance);

  const std::string& file() const { return file_; }
  /// The nominal actuator (the fit's mean); the controller's model is built from it.
  const ActuatorData& nominal() const { return nominal_; }
  const FitCurveDistribution& blocked_force() const { return blocked_force_; }
  const FitCurveDistribution& free_strain() const { return free_strain_; }
  /// d: standard normals per draw (free coefficients of both curves, F_fit's first).
  int dimension() const;

  /// The actuator with coefficients mu + D L z (X11), or nullopt when the draw is rejected
  /// (not positive and increasing on (0, P_max], eps_fit >= 1, log c2 <= 0). z has dimension().
  std::optional<Actuator> FromStandardNormals(std::span<const double> z) const;

  /// Draw `index` under `seed`, redrawn until accepted; `rejected` counts the redraws.
  /// Throws InputError naming the file after 10^4 consecutive rejections.
  Actuator Draw(std::uint64_t seed, std::uint64_t index, long* rejected = nullptr) const;
  /// Draws 0 .. count-1 (in parallel over `threads`, identical for any thread count).
  std::vector<Actuator> DrawMany(std::uint64_t seed, long count, int threads, FitDrawStats* stats) const;

 private:
  std::string file_;
  ActuatorData nominal_;
  FitCurveDistribution blocked_force_;
  FitCurveDistribution free_strain_;
};

/// True when `fit` is finite, positive and strictly increasing on (0, p_max_pa] and below
/// `upper_bound` there (the grid check of ValidateFitIncreasing, without an exception).
bool FitIncreasingOnRange(const FitCurve& fit, double p_max_pa, double upper_bound);

}  // namespace famvr
