#include "studies/uncertainty/characterization_plan.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "base/input_error.h"
#include "fitting/synthetic_characterization.h"
#include "studies/distributed/mpi_session.h"
#include "studies/sampling/splitmix64.h"
#include "studies/sampling/wilson_interval.h"
#include "studies/uncertainty/transition_risk.h"

namespace famvr {

namespace {

std::uint64_t Mix(std::uint64_t x) { return SplitMix64(x); }

std::string CellName(int points, double noise_scale, int replicate) {
  std::ostringstream s;
  s << "n" << points << "_noise" << noise_scale << "_r" << replicate;
  return s.str();
}

}  // namespace

double SmallestSafeValue(const std::vector<double>& grid, const std::vector<double>& upper, double alpha) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = grid.size(); i-- > 0;) {
    if (!(upper[i] <= alpha)) break;
    best = grid[i];
  }
  return best;
}

bool TrulySafe(const Actuator& truth, const Actuator& controller_fit, double c_SF, const SimulationConfig& lift) {
  const Actuator model(controller_fit.geometry(), controller_fit.blocked_force_fit(),
                       controller_fit.free_strain_fit().Scaled(c_SF));
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    SimulationConfig config = lift;
    config.scheme = scheme;
    const BundleSpec spec{scheme, config.arm.units_per_bundle, config.arm.P_sys_Pa};
    for (const LiftCrossing& x : QuasiStaticCrossings(config, model)) {
      if (TransitionClassifier(model, spec, x.strain, x.from_state).Classify(truth) == TransitionOutcome::kJumpUp)
        return false;
    }
  }
  return true;
}

std::vector<PlanCalibration> CalibrationOf(const std::vector<PlanCell>& cells, double alpha) {
  std::vector<PlanCalibration> out;
  for (const PlanCell& c : cells) {
    auto it = std::find_if(out.begin(), out.end(), [&](const PlanCalibration& k) {
      return k.points == c.points && k.noise_scale == c.noise_scale;
    });
    if (it == out.end()) {
      out.push_back({});
      it = out.end() - 1;
      it->points = c.points;
      it->noise_scale = c.noise_scale;
    }
    ++it->replicates;
    if (c.static_found) {
      ++it->claims;
      it->truly_safe += c.truly_safe;
    }
  }
  for (PlanCalibration& k : out) {
    k.calibration = WilsonInterval(k.truly_safe, k.claims);
    k.below_target = k.claims > 0 && k.calibration.p < 1.0 - alpha;
    k.significantly_below = k.claims > 0 && k.calibration.high < 1.0 - alpha;
  }
  return out;
}

std::vector<PlanCell> ComputeCharacterizationPlan(const CharacterizationPlanOptions& o) {
  if (o.points.empty() || o.noise_scales.empty())
    throw InputError("plan-characterization: no point counts or noise levels");
  if (o.c_SF_grid.size() < 2) throw InputError("plan-characterization: the c_SF grid needs at least two values");
  RefuseUnaffordableDraws("plan-characterization: --draws", o.draws);
  const int needed = std::max(o.fit.force_order, o.fit.strain_order) + 1;  // through the origin: p + 1 points
  for (int n : o.points) {
    if (n < needed) {
      throw InputError("plan-characterization: --points " + std::to_string(n) + " is too few for the fits (orders " +
                       std::to_string(o.fit.force_order) + ", " + std::to_string(o.fit.strain_order) +
                       " need >= " + std::to_string(needed) + ")");
    }
  }
  std::vector<PlanCell> cells;
  const size_t total = o.points.size() * o.noise_scales.size() * static_cast<size_t>(o.replicates);
  for (int n : o.points) {
    for (double scale : o.noise_scales) {
      for (int r = 0; r < o.replicates; ++r) {
        PlanCell cell;
        cell.points = n;
        cell.noise_scale = scale;
        cell.replicate = r;
        cell.data_seed =
            Mix(Mix(o.seed ^ 0x5eedull) ^ (static_cast<std::uint64_t>(n) << 20) ^ static_cast<std::uint64_t>(r));
        SyntheticOptions synthetic;
        synthetic.seed = cell.data_seed;
        synthetic.repeats = 1;
        synthetic.force_sigma_n = scale * o.force_sigma_n;
        synthetic.strain_sigma = scale * o.strain_sigma;
        synthetic.pressures_pa.clear();
        for (int i = 0; i < n; ++i) {
          synthetic.pressures_pa.push_back(o.pressure_low_pa + (o.pressure_high_pa - o.pressure_low_pa) * i / (n - 1));
        }
        CharacterizationData data = SynthesizeCharacterization(o.truth.actuator, synthetic);
        data.source = "synthetic " + CellName(n, scale, r);
        const FitSummary fit = FitCharacterization(data, o.fit);
        cell.rmse_force_n = fit.blocked_force->rmse;
        cell.rmse_strain = fit.free_strain->rmse;
        ActuatorData frame = o.truth;
        frame.name = "fit of " + data.source;
        // The fits are used (and their draws checked) up to P_sys: a cubic free-strain fit of noisy data
        // often turns down between 600 and 700 kPa, where the Latex eps_fit is nearly flat.
        frame.pressure_max_pa = std::min(frame.pressure_max_pa, o.lift.arm.P_sys_Pa);
        const FitCurve& force = fit.blocked_force->curve;
        const FitCurve& strain = fit.free_strain->curve;
        if (!FitIncreasingOnRange(force, frame.pressure_max_pa, std::numeric_limits<double>::infinity()) ||
            !FitIncreasingOnRange(strain, frame.pressure_max_pa, 1.0)) {
          // famvr fit would refuse this data set's fit: the cell has no safe c_SF (a lab must measure again).
          cell.fit_valid = false;
          cell.static_robust_c_SF = std::numeric_limits<double>::quiet_NaN();
          cell.closed_loop_robust_c_SF = std::numeric_limits<double>::quiet_NaN();
          cell.closed_loop_p_chatter_at_1 = std::numeric_limits<double>::quiet_NaN();
          cell.max_jump_up.assign(o.c_SF_grid.size(), 0);
          cell.p_max_jump_up.assign(o.c_SF_grid.size(), std::numeric_limits<double>::quiet_NaN());
          cell.p_max_jump_up_high.assign(o.c_SF_grid.size(), std::numeric_limits<double>::quiet_NaN());
          cell.p_max_jump_up_upper_cp.assign(o.c_SF_grid.size(), std::numeric_limits<double>::quiet_NaN());
          cells.push_back(cell);
          continue;
        }
        FitDistribution distribution = FitDistribution::FromCurves(
            data.source, frame, force, fit.blocked_force->covariance, strain, fit.free_strain->covariance);
        if (o.student_t) {
          // X24: sigma estimated from n points with p coefficients: t with n - p degrees of freedom.
          cell.force_dof = fit.blocked_force->n - fit.blocked_force->parameters;
          cell.strain_dof = fit.free_strain->n - fit.free_strain->parameters;
          distribution.set_degrees_of_freedom(cell.force_dof, cell.strain_dof);
        }
        const std::vector<Actuator> draws = distribution.DrawMany(o.seed, o.draws, o.threads, &cell.draw_stats);
        const Actuator& nominal = distribution.nominal().actuator;
        for (double c : o.c_SF_grid) {
          long worst = 0;
          for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
            SimulationConfig lift = o.lift;
            lift.scheme = scheme;
            const Actuator model(nominal.geometry(), nominal.blocked_force_fit(), nominal.free_strain_fit().Scaled(c));
            std::vector<TransitionClassifier> classifiers;
            const BundleSpec spec{scheme, lift.arm.units_per_bundle, lift.arm.P_sys_Pa};
            for (const LiftCrossing& x : QuasiStaticCrossings(lift, model)) {
              classifiers.emplace_back(model, spec, x.strain, x.from_state);
            }
            long up = 0;
            for (const Actuator& truth : draws) {
              bool any = false;
              for (const TransitionClassifier& t : classifiers)
                any = any || t.Classify(truth) == TransitionOutcome::kJumpUp;
              up += any;
            }
            worst = std::max(worst, up);
          }
          const ProportionInterval p = WilsonInterval(worst, o.draws);
          cell.max_jump_up.push_back(worst);
          cell.p_max_jump_up.push_back(p.p);
          cell.p_max_jump_up_high.push_back(p.high);
          cell.p_max_jump_up_upper_cp.push_back(ClopperPearsonUpper(worst, o.draws));
        }
        // The decision on the guaranteed (Clopper-Pearson) bound.
        cell.static_robust_c_SF = SmallestSafeValue(o.c_SF_grid, cell.p_max_jump_up_upper_cp, o.alpha);
        cell.static_found = std::isfinite(cell.static_robust_c_SF);
        cell.truly_safe = cell.static_found && TrulySafe(o.truth.actuator, nominal, cell.static_robust_c_SF, o.lift);
        if (o.closed_loop) {
          RobustCsfOptions loop = *o.closed_loop;
          // Without an output folder (a Python call without `out`) the cells' runs stay in memory.
          cell.cell_dir = o.out_dir.empty() ? std::string() : o.out_dir + "/cells/" + CellName(n, scale, r);
          loop.out_dir = cell.cell_dir;
          loop.progress = false;
          const RobustCsfSummary s = ComputeRobustCsf(distribution, loop);
          cell.closed_loop = true;
          cell.closed_loop_found = s.found;
          cell.closed_loop_robust_c_SF = s.found ? s.robust_c_SF : std::numeric_limits<double>::quiet_NaN();
          const ChatterAtCsf* at1 = s.At(1.0);
          cell.closed_loop_p_chatter_at_1 =
              at1 != nullptr ? at1->p_chatter.p : std::numeric_limits<double>::quiet_NaN();
        }
        cells.push_back(cell);
        if (o.progress && MpiSession::is_root()) {
          std::cerr << "famvr: plan-characterization: " << cells.size() << "/" << total << " " << CellName(n, scale, r)
                    << ": static safe c_SF "
                    << (cell.static_found ? std::to_string(cell.static_robust_c_SF) : std::string("none"));
          if (cell.closed_loop) {
            std::cerr << ", closed-loop robust c_SF "
                      << (cell.closed_loop_found ? std::to_string(cell.closed_loop_robust_c_SF) : std::string("none"));
          }
          std::cerr << "\n";
        }
      }
    }
  }
  return cells;
}

}  // namespace famvr
