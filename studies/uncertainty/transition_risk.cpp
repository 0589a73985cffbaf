#include "studies/uncertainty/transition_risk.h"

#include <omp.h>

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace famvr {

namespace {
constexpr int kBisectionSteps = 100;

/// boost::math::tools::bisect on the sign of `above(P)` over [lo, hi] (above(lo) false, above(hi)
/// true), halving to the last representable midpoint or kBisectionSteps: the upper end (above).
template <class Above>
double BisectUpper(Above above, double lo, double hi) {
  boost::uintmax_t iterations = kBisectionSteps + 3;  // bisect counts its first three evaluations
  const auto sign = [&](double p) { return above(p) ? 1.0 : -1.0; };
  const auto never = [](double, double) { return false; };  // stop only at the representable midpoint
  return boost::math::tools::bisect(sign, lo, hi, never, iterations).second;
}
}  // namespace

double SortedQuantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(lo);
  return sorted[lo] + t * (sorted[hi] - sorted[lo]);
}

std::string_view TransitionOutcomeName(TransitionOutcome outcome) {
  switch (outcome) {
    case TransitionOutcome::kNone:
      return "none";
    case TransitionOutcome::kJumpUp:
      return "jump_up";
    case TransitionOutcome::kJumpDown:
      return "jump_down";
    case TransitionOutcome::kDwell:
      return "dwell";
  }
  return "unknown";
}

double ThresholdPressureByBisection(const Actuator& actuator, double strain, double p_max_pa) {
  if (strain < 0.0) return 0.0;
  if (actuator.FreeStrain(0.0) > strain) return 0.0;
  if (!(actuator.FreeStrain(p_max_pa) > strain)) return std::numeric_limits<double>::infinity();
  // eps_fit(0) <= strain < eps_fit(p_max)
  return BisectUpper([&](double p) { return actuator.FreeStrain(p) > strain; }, 0.0, p_max_pa);
}

TransitionClassifier::TransitionClassifier(const Actuator& model, const BundleSpec& spec, double strain, int from_state,
                                           double relative_tolerance)
    : model_(model), spec_(spec), strain_(strain), k_(from_state), relative_tolerance_(relative_tolerance) {
  if (spec.scheme == RecruitmentScheme::kSemu) throw std::invalid_argument("SEMU has no recruitment transitions");
  if (from_state < 1 || from_state >= spec.units) throw std::invalid_argument("transition k -> k+1 needs 1 <= k < N");
  const double p_sys = spec.supply_pressure_pa;
  f_max_ = model.MaxForce(p_sys, strain);  // E22
  exists_ = f_max_ > 0.0;
  if (!exists_) return;
  const double model_threshold = ThresholdPressureByBisection(model, strain, p_sys);
  if (spec.scheme == RecruitmentScheme::kOrderly) {
    // E25 as F_tot -> k F_max+: the new MU's share F_tot - k F_max -> 0+, at the model's threshold.
    pressure_after_ = model_threshold;
    controlled_after_ = 1;
    supply_after_ = k_;
    return;
  }
  // E24 as F_tot -> k F_max+: k+1 MUs at P_a with (k+1) M(P_a) = k F_max; M rises from 0 at the
  // model's threshold to F_max at P_sys.
  const double target = static_cast<double>(k_) * f_max_ / static_cast<double>(k_ + 1);
  pressure_after_ = BisectUpper([&](double p) { return model.Force(p, strain) >= target; }, model_threshold, p_sys);
  controlled_after_ = k_ + 1;
  supply_after_ = 0;
}

double TransitionClassifier::Jump(const Actuator& truth) const {
  if (!exists_) return 0.0;
  const double true_unit = truth.Force(spec_.supply_pressure_pa, strain_);
  const double before = k_ * true_unit;  // batch and orderly: k MUs at P_sys
  const double after = controlled_after_ * truth.Force(pressure_after_, strain_) + supply_after_ * true_unit;
  return after - before;  // E27, E28
}

TransitionOutcome TransitionClassifier::Classify(const Actuator& truth) const {
  if (!exists_) return TransitionOutcome::kNone;
  const double p_sys = spec_.supply_pressure_pa;
  const double eps = strain_;
  const double true_unit = truth.Force(p_sys, eps);
  const double tolerance =
      relative_tolerance_ * std::max(1e-300, std::max(spec_.units * true_unit, spec_.units * f_max_));
  const double jump = Jump(truth);
  if (jump > tolerance) return TransitionOutcome::kJumpUp;
  if (jump < -tolerance) return TransitionOutcome::kJumpDown;
  // Dwell: the new MU(s) commanded below the plant's threshold pressure (E26).
  if (truth.Buckled(pressure_after_, eps)) {
    const double true_threshold = ThresholdPressureByBisection(truth, eps, p_sys);
    const double state_end = (k_ + 1) * f_max_;
    const double dwell_end = std::isfinite(true_threshold)
                                 ? controlled_after_ * model_.Force(true_threshold, eps) + supply_after_ * f_max_
                                 : state_end;
    if (std::min(dwell_end, state_end) - k_ * f_max_ > tolerance) return TransitionOutcome::kDwell;
  }
  return TransitionOutcome::kNone;
}

std::vector<TransitionRiskRow> ComputeTransitionRisk(const Actuator& nominal, const std::vector<Actuator>& draws,
                                                     const TransitionRiskOptions& o) {
  if (o.strains.empty() || o.c_SF.empty()) throw std::invalid_argument("transition risk: no strains or c_SF values");
  if (o.units < 2) throw std::invalid_argument("transition risk: needs at least 2 units per bundle");
  std::vector<TransitionRiskRow> rows;
  const RecruitmentScheme schemes[2] = {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly};
  for (double c : o.c_SF) {
    for (RecruitmentScheme scheme : schemes) {
      for (int k = 1; k < o.units; ++k) {
        for (double strain : o.strains) {
          TransitionRiskRow row;
          row.scheme = scheme;
          row.from_state = k;
          row.strain = strain;
          row.c_SF = c;
          row.draws = static_cast<long>(draws.size());
          rows.push_back(row);
        }
      }
    }
  }
  const long n = static_cast<long>(rows.size());
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long r = 0; r < n; ++r) {
    TransitionRiskRow& row = rows[r];
    // The controller's model: nominal fit with c_SF on the free strain (section 7, s_F = s_eps = 1).
    const Actuator model(nominal.geometry(), nominal.blocked_force_fit(), nominal.free_strain_fit().Scaled(row.c_SF));
    const TransitionClassifier classifier(model, BundleSpec{row.scheme, o.units, o.supply_pressure_pa}, row.strain,
                                          row.from_state, o.relative_tolerance);
    row.exists = classifier.exists();
    row.state_max_force_n = classifier.state_max_force_n();
    row.min_jump_n = o.min_jump_n > 0.0 ? o.min_jump_n : kDefaultMinJumpFraction * row.state_max_force_n;
    std::vector<double> jumps;
    jumps.reserve(draws.size());
    for (const Actuator& truth : draws) {
      const double jump = classifier.Jump(truth);
      jumps.push_back(jump);
      const TransitionOutcome outcome = classifier.Classify(truth);
      // A jump up larger than the threshold (always a subset of the jumps up).
      if (outcome == TransitionOutcome::kJumpUp && jump > row.min_jump_n) ++row.jump_up_above;
      switch (outcome) {
        case TransitionOutcome::kJumpUp:
          ++row.jump_up;
          break;
        case TransitionOutcome::kJumpDown:
          ++row.jump_down;
          break;
        case TransitionOutcome::kDwell:
          ++row.dwell;
          break;
        case TransitionOutcome::kNone:
          ++row.none;
          break;
      }
    }
    std::sort(jumps.begin(), jumps.end());
    row.jump_median_n = SortedQuantile(jumps, 0.5);
    row.jump_p95_n = SortedQuantile(jumps, 0.95);
  }
  return rows;
}

}  // namespace famvr
