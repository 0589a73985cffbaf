#include "studies/maps/transition_map.h"

#include "core/switching_rule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace famvr {

std::string_view DiscontinuityTypeName(DiscontinuityType type) {
  switch (type) {
    case DiscontinuityType::kNone:
      return "none";
    case DiscontinuityType::kJump:
      return "jump";
    case DiscontinuityType::kDwell:
      return "dwell";
    case DiscontinuityType::kMixed:
      return "mixed";
  }
  return "unknown";
}

std::string_view JumpDirectionName(JumpDirection direction) {
  switch (direction) {
    case JumpDirection::kNone:
      return "none";
    case JumpDirection::kIncrease:
      return "increase";
    case JumpDirection::kDecrease:
      return "decrease";
    case JumpDirection::kMixed:
      return "mixed";
  }
  return "unknown";
}

std::string_view MapBranchName(MapBranch branch) { return branch == MapBranch::kRising ? "rising" : "falling"; }

namespace {
constexpr std::string_view kSmooth = "Smooth transition";
constexpr std::string_view kJerkDown = "Jerk downward, efficiency reduction";
constexpr std::string_view kJerkUp = "Jerk upwards, potential for chatter";
constexpr std::string_view kDwell = "Dwell at constant position";

void AddEffect(std::vector<std::string_view>& effects, std::string_view effect) {
  if (std::find(effects.begin(), effects.end(), effect) == effects.end()) effects.push_back(effect);
}

// The effects of one transition: its jump part, then its dwell part (docs/model.md section 9).
void AddTransitionEffects(std::vector<std::string_view>& effects, const MapTransition& t) {
  if (t.direction == JumpDirection::kIncrease) AddEffect(effects, kJerkUp);
  if (t.direction == JumpDirection::kDecrease) AddEffect(effects, kJerkDown);
  if (t.dwell_width_n > 0.0) AddEffect(effects, kDwell);
}

std::string JoinEffects(const std::vector<std::string_view>& effects) {
  if (effects.empty()) return std::string(kSmooth);
  std::string text;
  for (std::string_view e : effects) {
    if (!text.empty()) text += "; ";
    text += e;
  }
  return text;
}
}  // namespace

namespace {
/// Sets the dwell width (kept when above the tolerance), the jump direction and the type.
void ClassifyTransition(MapTransition& t, double dwell_width_n, double tolerance) {
  t.dwell_width_n = dwell_width_n > tolerance ? dwell_width_n : 0.0;
  const bool jump = std::abs(t.jump_n) > tolerance;
  if (jump) t.direction = t.jump_n > 0.0 ? JumpDirection::kIncrease : JumpDirection::kDecrease;
  const bool dwell = t.dwell_width_n > 0.0;
  t.type = jump && dwell ? DiscontinuityType::kMixed
           : jump        ? DiscontinuityType::kJump
           : dwell       ? DiscontinuityType::kDwell
                         : DiscontinuityType::kNone;
}

/// The row's type, direction and effect from its transitions: the distinct non-"none"
/// types (one -> it, several -> mixed), directions likewise over the jumps.
void CombineTransitions(TransitionAnalysis& a) {
  std::vector<DiscontinuityType> types;
  std::vector<JumpDirection> directions;
  std::vector<std::string_view> effects;
  for (const MapTransition& t : a.transitions) {
    if (t.type != DiscontinuityType::kNone && std::find(types.begin(), types.end(), t.type) == types.end()) {
      types.push_back(t.type);
    }
    if (t.direction != JumpDirection::kNone &&
        std::find(directions.begin(), directions.end(), t.direction) == directions.end()) {
      directions.push_back(t.direction);
    }
    AddTransitionEffects(effects, t);
  }
  a.type = types.empty() ? DiscontinuityType::kNone : types.size() == 1 ? types[0] : DiscontinuityType::kMixed;
  a.direction = directions.empty()       ? JumpDirection::kNone
                : directions.size() == 1 ? directions[0]
                                         : JumpDirection::kMixed;
  a.effect = JoinEffects(effects);
}
}  // namespace

std::string_view TransitionEffect(DiscontinuityType type, JumpDirection direction) {
  if (type == DiscontinuityType::kNone) return kSmooth;
  if (type == DiscontinuityType::kDwell) return kDwell;
  if (type == DiscontinuityType::kJump && direction == JumpDirection::kIncrease) return kJerkUp;
  if (type == DiscontinuityType::kJump && direction == JumpDirection::kDecrease) return kJerkDown;
  return "Mixed";
}

double OutputForce(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double control_signal_n,
                   double strain) {
  return BundleForce(truth, CommandBundle(model, spec, control_signal_n, strain), strain);
}

TransitionAnalysis AnalyzeTransitions(const Actuator& truth, const Actuator& model, const BundleSpec& spec,
                                      double strain, double relative_tolerance) {
  if (spec.scheme == RecruitmentScheme::kSemu) throw std::invalid_argument("SEMU has no recruitment transitions");
  const double p_sys = spec.supply_pressure_pa;
  TransitionAnalysis a;
  a.scheme = spec.scheme;
  a.strain = strain;
  a.controller_unit_force_n = model.MaxForce(p_sys, strain);  // E22
  a.true_unit_force_n = truth.MaxForce(p_sys, strain);
  a.full_bundle_force_n = spec.units * a.true_unit_force_n;
  const double scale = std::max(a.full_bundle_force_n, spec.units * a.controller_unit_force_n);
  const double tolerance = relative_tolerance * (scale > 0.0 ? scale : 1.0);

  if (!(a.controller_unit_force_n > 0.0)) {
    // E23: n = N for every signal, every MU at P_sys: the output is N F(P_sys) for any F_tot > 0.
    a.onset_force_n = a.full_bundle_force_n;
    a.effect = JoinEffects({});
    return a;
  }
  // State 1 as F_tot -> 0+: one MU at the controller model's threshold pressure.
  a.onset_force_n = truth.Force(model.ThresholdPressure(strain, p_sys), strain);

  // The plant's threshold pressure: below it a commanded MU adds no force (E26).
  const double true_threshold = truth.ThresholdPressure(strain, p_sys);
  const double model_force_at_true_threshold =
      std::isfinite(true_threshold) ? model.Force(true_threshold, strain) : std::numeric_limits<double>::infinity();

  for (int k = 1; k < spec.units; ++k) {
    const TransitionCommands limits = CommandsAtTransition(model, spec, strain, k);
    MapTransition t;
    t.from_state = limits.from_state;
    t.to_state = limits.to_state;
    t.control_signal_n = limits.control_signal_n;
    t.force_before_n = BundleForce(truth, limits.before, strain);
    t.force_after_n = BundleForce(truth, limits.after, strain);
    t.jump_n = t.force_after_n - t.force_before_n;
    t.pressure_after_pa = limits.after.controlled_pressure_pa;
    // Dwell: in state k+1 the controlled pressure rises with F_tot from pressure_after; the
    // output is constant until it reaches the plant's threshold, i.e. until
    // F_tot = n_c F_c(P_th) + n_s F_max (capped at the end of the state, (k+1) F_max).
    const double state_end = (k + 1) * a.controller_unit_force_n;
    const double dwell_end = std::isfinite(model_force_at_true_threshold)
                                 ? limits.after.controlled_units * model_force_at_true_threshold +
                                       limits.after.supply_units * a.controller_unit_force_n
                                 : state_end;
    const double width = std::min(dwell_end, state_end) - t.control_signal_n;
    ClassifyTransition(t, width, tolerance);
    a.transitions.push_back(t);
  }
  CombineTransitions(a);
  return a;
}

TransitionAnalysis AnalyzeFallingTransitions(const Actuator& truth, const Actuator& model, const BundleSpec& spec,
                                             double strain, double hysteresis, double relative_tolerance) {
  if (!(hysteresis >= 0.0 && hysteresis < 1.0)) throw std::invalid_argument("hysteresis must be in [0, 1)");
  // The rising analysis gives the scales, the onset and F_max <= 0 (no transition on either branch).
  TransitionAnalysis a = AnalyzeTransitions(truth, model, spec, strain, relative_tolerance);
  a.branch = MapBranch::kFalling;
  a.hysteresis = hysteresis;
  a.transitions.clear();
  if (!(a.controller_unit_force_n > 0.0)) {
    CombineTransitions(a);
    return a;
  }
  const double p_sys = spec.supply_pressure_pa;
  const double f_max = a.controller_unit_force_n;
  const double scale = std::max(a.full_bundle_force_n, spec.units * f_max);
  const double tolerance = relative_tolerance * (scale > 0.0 ? scale : 1.0);
  const double true_threshold = truth.ThresholdPressure(strain, p_sys);
  // The controller force per MU below which a controlled MU adds no plant force (E26).
  const double flat_force =
      std::isfinite(true_threshold) ? model.Force(true_threshold, strain) : std::numeric_limits<double>::infinity();
  for (int k = spec.units - 1; k >= 1; --k) {
    MapTransition t;
    t.from_state = k + 1;
    t.to_state = k;
    t.control_signal_n = k * (1.0 - hysteresis) * f_max;  // X2
    const BundleCommand before = CommandBundleInBand(model, spec, t.control_signal_n, strain, k + 1);
    const BundleCommand after = CommandBundleInBand(model, spec, t.control_signal_n, strain, k);
    t.force_before_n = BundleForce(truth, before, strain);
    t.force_after_n = BundleForce(truth, after, strain);
    t.jump_n = t.force_after_n - t.force_before_n;
    t.pressure_after_pa = after.controlled_pressure_pa;
    // State k holds on [(k-1)(1-h) F_max, k (1-h) F_max) (down to 0 for k = 1); its output is
    // constant right below the transition when the controlled MU(s) get at most flat_force there
    // (batch: F / k; orderly: the remainder F - (k-1) F_max, clamped at 0), and then down to the
    // state's lower end, as the demand per controlled MU only falls.
    const double per_unit =
        spec.scheme == RecruitmentScheme::kBatch ? t.control_signal_n / k : t.control_signal_n - (k - 1) * f_max;
    const bool flat = per_unit <= std::max(flat_force, 0.0);
    const double lower_end = (k - 1) * (1.0 - hysteresis) * f_max;
    ClassifyTransition(t, flat ? t.control_signal_n - lower_end : 0.0, tolerance);
    a.transitions.push_back(t);
  }
  CombineTransitions(a);
  return a;
}

double FallingOutputForce(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double control_signal_n,
                          double strain, double hysteresis, int* state) {
  const double f_max = model.MaxForce(spec.supply_pressure_pa, strain);
  int n = 0;
  if (control_signal_n > 0.0) {
    n = f_max > 0.0 ? static_cast<int>(std::clamp(std::ceil(control_signal_n / ((1.0 - hysteresis) * f_max)), 1.0,
                                                  static_cast<double>(spec.units)))
                    : spec.units;  // X2, E23
  }
  if (state != nullptr) *state = n;
  return BundleForce(truth, CommandBundleInBand(model, spec, control_signal_n, strain, n), strain);
}

std::vector<TransitionMapRow> ComputeTransitionMap(const Actuator& truth, const TransitionMapOptions& o) {
  std::vector<TransitionMapRow> rows;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleSpec spec{scheme, o.units, o.supply_pressure_pa};
    for (ModelScenario scenario : kAllScenarios) {
      const Actuator model = BuildControllerModel(truth, SpecForScenario(scenario, o.c_SF));
      rows.push_back({scheme, scenario, AnalyzeTransitions(truth, model, spec, o.strain, o.relative_tolerance)});
      if (o.hysteresis > 0.0) {
        rows.push_back({scheme, scenario,
                        AnalyzeFallingTransitions(truth, model, spec, o.strain, o.hysteresis, o.relative_tolerance)});
      }
    }
  }
  return rows;
}

std::vector<ModelErrorPoint> ComputeModelErrorGrid(const Actuator& truth, const TransitionMapOptions& o,
                                                   double scale_min, double scale_max, int points_per_axis) {
  if (points_per_axis < 2 || !(scale_min > 0.0) || !(scale_max > scale_min)) {
    throw std::invalid_argument("model-error grid: need points_per_axis >= 2 and 0 < scale_min < scale_max");
  }
  std::vector<ModelErrorPoint> points;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleSpec spec{scheme, o.units, o.supply_pressure_pa};
    for (int i = 0; i < points_per_axis; ++i) {
      const double s_eps = scale_min + (scale_max - scale_min) * i / (points_per_axis - 1);
      for (int j = 0; j < points_per_axis; ++j) {
        const double s_F = scale_min + (scale_max - scale_min) * j / (points_per_axis - 1);
        const Actuator model = BuildControllerModel(truth, ControllerModelSpec{false, s_F, s_eps, o.c_SF});
        points.push_back({scheme, s_eps, s_F, AnalyzeTransitions(truth, model, spec, o.strain, o.relative_tolerance)});
      }
    }
  }
  return points;
}

}  // namespace famvr
