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
// Student t draws (X24): when a curve's sigma was estimated from n points with p coefficients,
// its coefficients may be drawn from the multivariate t with nu = n - p degrees of freedom,
//
//     c = mu + D L z / sqrt(w),   w ~ chi^2_nu / nu (one w per curve and draw)               (X24)
//
// (Boost.Random chi_squared_distribution after the curve's normals; set_degrees_of_freedom);
// 0 degrees of freedom (the default) is the normal of X11.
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
  /// X24: draw each curve from the multivariate t with these degrees of freedom (n - p of its fit);
  /// 0: the normal (X11). Negative: std::invalid_argument.
  void set_degrees_of_freedom(int blocked_force_dof, int free_strain_dof);
  int blocked_force_dof() const { return dof_[0]; }
  int free_strain_dof() const { return dof_[1]; }

  /// The actuator with coefficients mu + D L z (X11), or nullopt when the draw is rejected
  /// (not positive and increasing on (0, P_max], eps_fit >= 1, log c2 <= 0). z has dimension().
  std::optional<Actuator> FromStandardNormals(std::span<const double> z) const;

  /// Draw `index` under `seed`, redrawn until accepted; `rejected` counts the redraws.
  /// Throws InputError naming the file after 10^4 consecutive rejections.
  Actuator Draw(std::uint64_t seed, std::uint64_t index, long* rejected = nullptr) const;
  /// The draw at unit coordinates `unit` (dimension() of them, a design's group columns):
  /// z = Phi^-1(unit) when mu + D L z is accepted (X11); otherwise a deterministic redraw, z from
  /// boost mt19937_64 seeded by the bits of `unit`, until accepted. The result is a pure function
  /// of the group's own coordinates (so Saltelli's A, B and AB_i rows that share them share the
  /// draw); `rejected` counts the rejected attempts. Throws InputError after 10^4 rejections.
  struct UnitDraw {
    std::vector<double> z;  ///< the accepted standard normals
    long rejected = 0;
    Actuator actuator;
  };
  UnitDraw FromUnit(std::span<const double> unit) const;

  /// Draws 0 .. count-1 (in parallel over `threads`, identical for any thread count).
  std::vector<Actuator> DrawMany(std::uint64_t seed, long count, int threads, FitDrawStats* stats) const;

 private:
  std::string file_;
  ActuatorData nominal_;
  FitCurveDistribution blocked_force_;
  FitCurveDistribution free_strain_;
  int dof_[2] = {0, 0};  ///< X24's nu per curve (0: normal)
};

/// The most memory a set of draws may take (their actuators; a bigger request is refused with an estimate).
inline constexpr double kMaxDrawMemoryBytes = 2e9;
/// Bytes one draw keeps (its Actuator and its rejection count).
double BytesPerDraw();
/// InputError "`what` N would need about X GB for the draws (B bytes each); at most M draws" when
/// `draws` x (BytesPerDraw() + extra_bytes_per_draw) exceeds kMaxDrawMemoryBytes.
void RefuseUnaffordableDraws(const std::string& what, long draws, double extra_bytes_per_draw = 0.0);

/// The shift the rejection of unphysical draws causes (X11): the mean of F_fit(P_sys) and
/// eps_fit(P_sys) over the accepted draws against the nominal fit's values, with the standard
/// error of each mean (a shift of a few standard errors is the truncation, not sampling noise).
struct FitDrawShift {
  double pressure_pa = 0.0;
  double nominal_force_n = 0.0, mean_force_n = 0.0, force_standard_error_n = 0.0;
  double nominal_strain = 0.0, mean_strain = 0.0, strain_standard_error = 0.0;
  double force_shift_n() const { return mean_force_n - nominal_force_n; }
  double strain_shift() const { return mean_strain - nominal_strain; }
  nlohmann::ordered_json ToJson() const;
};
FitDrawShift DrawShift(const Actuator& nominal, const std::vector<Actuator>& draws, double pressure_pa);

/// True when `fit` is finite, positive and strictly increasing on (0, p_max_pa] and below
/// `upper_bound` there (the grid check of ValidateFitIncreasing, without an exception).
bool FitIncreasingOnRange(const FitCurve& fit, double p_max_pa, double upper_bound);

}  // namespace famvr
