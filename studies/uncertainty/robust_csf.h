#pragma once
// The robust chatter safety factor (issue 15, docs/model.md sections 14-15, X11, X17, X18):
// plants drawn from a fit's uncertainty (X11), the controller on the nominal fit x c_SF;
// over a trajectory set (as in tune-csf) and a grid of c_SF values, the chatter probability
// over the draws (X17, revised: the trials are the draws, independent; a draw chatters when any
// trajectory of the set chatters on it, section 10) with its Wilson 95 % interval and its
// one-sided 95 % Clopper-Pearson upper bound (studies/sampling/wilson_interval.h); per
// trajectory its own fraction and interval over the same draws; every c_SF on the same draws
// (common random numbers); and the robust c_SF (X18): the smallest grid value whose
// Clopper-Pearson upper bound is <= alpha, here also at every larger grid value (so a
// non-monotone curve cannot give a value below a failing one).
//
// The closed-loop runs are one sweep (studies/sweep: parallel, resumable, MPI) over the points
// (c_SF, member, draw), c_SF slowest; the deterministic answer (the nominal plant, no
// uncertainty) is tune-csf's bisection (studies/tuning/csf_curve.h) on the same set, and the
// c_SF values evaluated are the grid plus 1 and that answer, so the cost of the robust value
// can be read next to both.
//
// For every member that is a lift, the transitions it crosses quasi-statically (where the
// gravity load U_g (E18) of the + bundle equals k F_max of the controller model at
// eps = r theta / l0, E21-E23) are found, and the static jump-up probability there (X19,
// transition_risk.h; the union over the crossed transitions, per draw) is reported next to
// the member's closed-loop chatter frequency.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "studies/sampling/fit_distribution.h"
#include "studies/sampling/wilson_interval.h"
#include "studies/sweep/sweep_driver.h"
#include "studies/tuning/csf_curve.h"
#include "studies/tuning/trajectory_set.h"

namespace famvr {

struct RobustCsfOptions {
  std::string where;                    ///< study file, for messages
  nlohmann::json study;                 ///< resolved simulation study (without "robust_csf")
  ActuatorData study_actuator;          ///< the study's actuator (geometry and range when the fit file has none)
  std::optional<std::string> fit_file;  ///< robust_csf.fit resolved against the study's folder
  TrajectorySet set;                    ///< the trajectories (may not set controller.c_SF)
  std::vector<double> c_SF_grid;        ///< ascending, the search values
  double alpha = 0.05;                  ///< target: Clopper-Pearson upper bound of P(chatter) <= alpha (X18)
  long draws = 200;
  std::string draws_name = "robust_csf.draws";  ///< where `draws` came from, for messages ("--draws" when overridden)
  std::uint64_t seed = 1;
  double tolerance = 1e-3;  ///< of the deterministic (tune-csf) bisection
  // Running.
  std::string out_dir;  ///< the sweep's files go to out_dir/runs
  int threads = 0;
  bool resume = false;
  bool progress = true;
  bool progress_terminal = false;
};

/// Reads the "robust_csf" object of a resolved study (schema in README.md, famvr robust-csf);
/// InputError naming `file` and the field (alpha outside (0, 1), an empty c_SF range, draws <= 0, ...).
RobustCsfOptions ParseRobustCsfStudy(const nlohmann::json& resolved_study, const std::string& file);

struct ChatterAtCsf {
  double c_SF = 1.0;
  bool in_grid = true;           ///< a search value (else added: c_SF = 1 or the deterministic answer)
  long draws = 0;                ///< the trials of X17
  long chatter = 0;              ///< draws on which some trajectory of the set chatters
  long runs = 0;                 ///< (draw, trajectory) pairs: draws x trajectories
  long chatter_runs = 0;         ///< chattering pairs (not independent trials: for the record)
  ProportionInterval p_chatter;  ///< chatter / draws with its Wilson 95 % interval
  double p_upper_cp = 0.0;       ///< one-sided 95 % Clopper-Pearson upper bound of chatter / draws (X18)
  double mean_IAE_rad_s = 0.0;
  double mean_efficiency = 0.0;  ///< over runs with E_in > 0
  double mean_E_in_J = 0.0;
};

/// A transition a lift crosses quasi-statically.
struct LiftCrossing {
  int from_state = 1;
  double theta_deg = 0.0;
  double strain = 0.0;
};

struct TrajectoryRisk {
  size_t member = 0;
  std::string member_text;  ///< "scheme=batch, trajectory.duration_s=20"
  std::string scheme;
  double duration_s = 0.0;
  double c_SF = 1.0;
  long draws = 0;
  long chatter = 0;                     ///< draws on which this trajectory chatters
  ProportionInterval p_chatter;         ///< closed loop, over the draws
  std::vector<LiftCrossing> crossings;  ///< none for SEMU or a lift that crosses none
  long static_jump_up = 0;              ///< draws with a jump up at some crossed transition (X19)
  ProportionInterval p_static_jump_up;
};

struct RobustCsfSummary {
  std::vector<ChatterAtCsf> points;  ///< ascending c_SF
  bool found = false;                ///< some grid c_SF meets the target
  double robust_c_SF = 0.0;          ///< NaN when not found
  bool monotone = true;              ///< the chatter count never rises with c_SF
  CsfPoint deterministic;            ///< tune-csf's answer on the nominal plant
  FitDrawStats draw_stats;
  FitDrawShift draw_shift;                   ///< accepted draws' mean F_fit, eps_fit at P_sys vs the nominal (X11)
  std::vector<TrajectoryRisk> trajectories;  ///< member x evaluated c_SF
  SweepResult sweep;
  long simulations = 0;  ///< every simulation the result rests on (tune-csf's and the sweep's, resumed ones included)
  long simulations_resumed = 0;  ///< of them, taken from an interrupted run's partial file (--resume)
  double wall_s = 0.0;
  const ChatterAtCsf* At(double c_SF) const;
  std::string BriefReport() const;
};

/// X17 at one c_SF: `chatter[m][d]` is true when trajectory m chatters on draw d (every row the
/// same length, the draws). A draw chatters when any trajectory does; the point's counts,
/// Wilson interval over the draws and Clopper-Pearson bound (means left 0).
ChatterAtCsf ChatterOverDraws(double c_SF, const std::vector<std::vector<bool>>& chatter);

/// X18: the smallest in-grid c_SF of `points` (ascending) whose p_upper_cp <= alpha there and at
/// every larger in-grid value; NaN when none.
double RobustCsfOf(const std::vector<ChatterAtCsf>& points, double alpha);

/// Every rank of an MPI run calls it (the sweep and tune-csf are collective); the summary is
/// complete on rank 0.
RobustCsfSummary ComputeRobustCsf(const FitDistribution& fit, const RobustCsfOptions& options);

/// The transitions k -> k+1 that a lift of `config` crosses quasi-statically (E18 = k F_max).
std::vector<LiftCrossing> QuasiStaticCrossings(const SimulationConfig& config, const Actuator& controller_model);

}  // namespace famvr
