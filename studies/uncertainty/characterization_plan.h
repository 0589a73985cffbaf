#pragma once
// Planning the lab work (issue 15): how many characterization points make a c_SF safe?
// Over a grid of point counts n and noise levels, synthetic data of a known actuator
// (fitting/synthetic_characterization.h: n pressures equally spaced over [p_lo, p_hi], one
// measurement each, Gaussian noise noise_scale x (sigma_F, sigma_eps)) are fitted
// (fitting/actuator_fit.h, with covariance), the fit's uncertainty is sampled (X11) and
//  - the static transition risk (X19) is evaluated on a c_SF grid at the transitions a reference
//    lift crosses quasi-statically (robust_csf.h, QuasiStaticCrossings: where the gravity load
//    equals k F_max; far from them no transition happens in a lift, and at small strain the
//    F_fit shape error alone makes half the batch transitions jump up by a hair at any c_SF):
//    per scheme the fraction of draws with a jump up at some crossed transition, the larger of
//    the two schemes, and the static safe c_SF = the smallest grid c_SF whose one-sided 95 %
//    Clopper-Pearson upper bound (X17, a decision's guaranteed bound) of it is <= alpha there and
//    at every larger grid value;
//  - the coefficients are drawn (X24) from the multivariate t with n - p degrees of freedom per
//    curve (p its fitted coefficients; sigma is estimated from the n points), or the normal of X11;
//  - the calibration (X24): the replicate's safe c_SF is truly safe when the truth as the plant
//    and the replicate's fit x that c_SF as the controller give no jump up at any scheme and
//    transition at the strains where the reference lift crosses them (the same grid as the
//    risk); per (points, noise) the fraction of the replicates with a safe c_SF that are truly
//    safe, with its Wilson interval (CalibrationOf);
//  - optionally (a robust-csf study) the closed-loop robust c_SF (X18, robust_csf.h).
//
// Deterministic under the seed: replicate r of point count n uses the data seed
// Mix(seed, n, r) at every noise level (the same normal deviates scaled by the noise: common
// random numbers across noise levels), and the draws of the fit use `seed`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fitting/actuator_fit.h"
#include "studies/io/actuator_file.h"
#include "studies/sampling/wilson_interval.h"
#include "studies/uncertainty/robust_csf.h"

namespace famvr {

struct CharacterizationPlanOptions {
  ActuatorData truth;  ///< the actuator the synthetic lab measures
  std::vector<int> points = {6, 10, 14, 28, 56};
  std::vector<double> noise_scales = {0.5, 1.0, 2.0};
  double force_sigma_n = 2.0;  ///< noise at scale 1 (data/latex_characterization.csv)
  double strain_sigma = 0.002;
  double pressure_low_pa = 50e3;
  double pressure_high_pa = 700e3;
  int replicates = 1;
  std::uint64_t seed = 1;
  FitOptions fit;  ///< orders and loss of famvr fit (defaults 2, 3)
  long draws = 1000;
  bool student_t = true;          ///< X24: t draws with n - p degrees of freedom (false: the normal of X11)
  std::vector<double> c_SF_grid;  ///< ascending
  double alpha = 0.05;
  /// The reference lift (arm, N, P_sys, trajectory; scheme set per row), e.g. 0 -> 42 deg.
  SimulationConfig lift;
  int threads = 0;
  /// Closed loop per cell (robust-csf; its out_dir is set per cell under out_dir).
  std::optional<RobustCsfOptions> closed_loop;
  std::string out_dir;
  bool progress = true;
};

struct PlanCell {
  int points = 0;
  double noise_scale = 1.0;
  int replicate = 0;
  std::uint64_t data_seed = 0;
  bool fit_valid = true;  ///< false: the fit is not positive and increasing on [0, P_sys]
  double rmse_force_n = 0.0;
  double rmse_strain = 0.0;
  FitDrawStats draw_stats;
  std::vector<long> max_jump_up;  ///< per c_SF of the grid: draws with a jump up on the lift (larger scheme)
  std::vector<double> p_max_jump_up;
  std::vector<double> p_max_jump_up_high;      ///< its upper Wilson bound
  std::vector<double> p_max_jump_up_upper_cp;  ///< its one-sided 95 % Clopper-Pearson bound (the decision)
  bool static_found = false;
  double static_robust_c_SF = 0.0;    ///< NaN when none
  int force_dof = 0, strain_dof = 0;  ///< n - p of the two fits (the t draws' nu; 0 with normal draws)
  bool truly_safe = false;            ///< X24: the safe c_SF gives no jump up on the truth (false without one)
  bool closed_loop = false;
  bool closed_loop_found = false;
  double closed_loop_robust_c_SF = 0.0;
  double closed_loop_p_chatter_at_1 = 0.0;
  std::string cell_dir;  ///< closed-loop files (empty without)
};

/// The smallest grid value whose upper bound is <= alpha there and at every larger value (NaN if none).
double SmallestSafeValue(const std::vector<double>& grid, const std::vector<double>& upper_bounds, double alpha);

/// X24's calibration of one (points, noise): over its replicates with a safe c_SF, the fraction truly safe.
struct PlanCalibration {
  int points = 0;
  double noise_scale = 1.0;
  long replicates = 0;
  long claims = 0;                   ///< replicates with a static safe c_SF
  long truly_safe = 0;               ///< of them, truly safe on the truth
  ProportionInterval calibration;    ///< truly_safe / claims, Wilson 95 %
  bool below_target = false;         ///< calibration.p < 1 - alpha
  bool significantly_below = false;  ///< calibration.high < 1 - alpha
};
std::vector<PlanCalibration> CalibrationOf(const std::vector<PlanCell>& cells, double alpha);

/// Whether `controller_fit` x c_SF is truly safe for `truth` (X24): no jump up at any scheme (batch,
/// orderly) and transition crossed by `lift` (crossings of the controller's model).
bool TrulySafe(const Actuator& truth, const Actuator& controller_fit, double c_SF, const SimulationConfig& lift);

/// Cells ordered points (slowest), noise scale, replicate. Every MPI rank calls it (the closed loop is collective).
std::vector<PlanCell> ComputeCharacterizationPlan(const CharacterizationPlanOptions& options);

}  // namespace famvr
