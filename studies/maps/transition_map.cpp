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

}  // namespace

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

double OutputForce(const BundleUnits& truth, const BundleModel& model, double control_signal_n, double strain) {
  return BundleForce(truth, CommandBundle(model, control_signal_n, strain), strain);
}

OrderedBundle MapBundle(const Actuator& truth, int units, const BundleList& bundle, const ControllerModelSpec& spec,
                        double supply_pressure_pa) {
  const BundleUnits plant = bundle.listed() ? bundle.units : BundleUnits(truth, units);
  // Section 17: a tendon mounting has R = 0 for plant and controller, whatever the actuators say.
  return OrderBundle(bundle.mounting == BundleMounting::kTendon ? WithoutResistance(plant) : plant, spec, bundle.order,
                     supply_pressure_pa);
}

namespace {
/// The plant's capacities F_i(P_sys, eps) per group (the same arithmetic as the controller's).
UnitCapacities TrueCapacities(const BundleUnits& truth, double p_sys, double strain) {
  UnitCapacities c;
  for (int g = 0; g < truth.group_count(); ++g) {
    c.max_unit_force_n[g] = truth.group(g).actuator.MaxForce(p_sys, strain);
    c.vented_unit_force_n[g] = truth.group(g).actuator.Force(0.0, strain);  // X25: -R(0, eps) (0 without a block)
  }
  return c;
}

/// The lowest true threshold pressure P_th(eps) among MUs [first, last] (E26).
double LowestTrueThreshold(const BundleUnits& truth, int first, int last, double strain, double p_sys) {
  double p = std::numeric_limits<double>::infinity();
  for (int g = truth.GroupOfUnit(first); g <= truth.GroupOfUnit(last); ++g) {
    p = std::min(p, truth.group(g).actuator.ThresholdPressure(strain, p_sys));
  }
  return p;
}

/// sum over MUs [0, n) of F_c,i(P, eps) (one group: n F_c(P)).
double ModelForceOfFirst(const BundleModel& model, int n, double pressure_pa, double strain) {
  double total = 0.0;
  for (int g = 0; g < model.units.group_count(); ++g) {
    const int in_group = std::min(model.units.group(g).count, n - model.units.GroupStart(g));
    if (in_group <= 0) break;
    total += in_group * model.units.group(g).actuator.Force(pressure_pa, strain);
  }
  return total;
}
}  // namespace

TransitionAnalysis AnalyzeTransitions(const Actuator& truth, const Actuator& model, const BundleSpec& spec,
                                      double strain, double relative_tolerance) {
  return AnalyzeTransitions(BundleUnits(truth, spec.units), BundleModel(model, spec), strain, relative_tolerance);
}

TransitionAnalysis AnalyzeTransitions(const BundleUnits& truth, const BundleModel& model, double strain,
                                      double relative_tolerance) {
  const BundleSpec& spec = model.spec;
  if (spec.scheme == RecruitmentScheme::kSemu) throw std::invalid_argument("SEMU has no recruitment transitions");
  if (truth.units() != spec.units) throw std::invalid_argument("the plant and the controller list different MUs");
  const double p_sys = spec.supply_pressure_pa;
  const UnitCapacities capacities = model.Capacities(strain);  // E22
  const BundleModel plant(truth, spec);                        // for the plant's sums of F(P_sys)
  const UnitCapacities true_capacities = TrueCapacities(truth, p_sys, strain);
  TransitionAnalysis a;
  a.scheme = spec.scheme;
  a.strain = strain;
  a.controller_unit_force_n = capacities.max_unit_force_n[0];
  a.true_unit_force_n = true_capacities.max_unit_force_n[0];
  a.full_bundle_force_n = plant.CapacityOfFirst(spec.units, true_capacities);
  // State n ends with its MUs at P_sys, the others vented (X25: -R(0, eps) each when they resist).
  for (int n = 1; n <= spec.units; ++n) a.state_end_force_n.push_back(plant.NetCapacityOfFirst(n, true_capacities));
  const double scale = std::max(a.full_bundle_force_n, model.CapacityOfFirst(spec.units, capacities));
  const double tolerance = relative_tolerance * (scale > 0.0 ? scale : 1.0);

  bool every_capacity_positive = true;
  for (int g = 0; g < model.units.group_count(); ++g) {
    every_capacity_positive = every_capacity_positive && capacities.max_unit_force_n[g] > 0.0;
  }
  if (!every_capacity_positive) {
    // Identical MUs, E23: n = N for every signal, every MU at P_sys: the output is the full bundle.
    a.onset_force_n = a.full_bundle_force_n;
    a.effect = JoinEffects({});
    return a;
  }
  // State 1 as F_tot -> 0+: MU 1 at its controller model's threshold pressure (modelled
  // resistance, X28: at the P where F_c,1(P) = sum_{i>1} R_c,i(0, eps)); the others vented.
  const double onset_pressure_pa = model.UnitModel(0).ThresholdPressure(strain, p_sys);
  if (model.resistive || plant.resistive) {
    BundleCommand onset;
    onset.active_units = 1;
    onset.controlled_units = 1;
    onset.supply_pressure_pa = p_sys;
    onset.controlled_pressure_pa = onset_pressure_pa;
    if (model.resistive) onset = CommandBundleInState(model, std::numeric_limits<double>::min(), strain, 1);
    a.onset_force_n = BundleForce(truth, onset, strain);
  } else {
    a.onset_force_n = truth.UnitActuator(0).Force(onset_pressure_pa, strain);
  }

  for (int k = 1; k < spec.units; ++k) {
    const TransitionCommands limits = CommandsAtTransition(model, strain, k);
    MapTransition t;
    t.from_state = limits.from_state;
    t.to_state = limits.to_state;
    t.control_signal_n = limits.control_signal_n;
    t.force_before_n = BundleForce(truth, limits.before, strain);
    t.force_after_n = BundleForce(truth, limits.after, strain);
    t.jump_n = t.force_after_n - t.force_before_n;
    t.pressure_after_pa = limits.after.controlled_pressure_pa;
    // Dwell: in state k+1 the controlled pressure rises with F_tot from pressure_after; the
    // output is constant until it reaches the plant's threshold of the controlled MUs (batch:
    // the lowest of MUs 1..k+1; orderly: MU k+1's), i.e. until F_tot = the controller's force
    // of the controlled MUs there plus the capacity of the MUs at P_sys (capped at the end
    // of the state, C_{k+1}).
    const double state_end = model.NetCapacityOfFirst(k + 1, capacities);
    const bool batch = spec.scheme == RecruitmentScheme::kBatch;
    const double true_threshold = LowestTrueThreshold(truth, batch ? 0 : k, k, strain, p_sys);
    double dwell_end = state_end;
    if (std::isfinite(true_threshold)) {
      dwell_end = batch ? ModelForceOfFirst(model, k + 1, true_threshold, strain)
                        : 1 * model.UnitModel(k).Force(true_threshold, strain) + model.CapacityOfFirst(k, capacities);
    }
    double width = std::min(dwell_end, state_end) - t.control_signal_n;
    // Section 17: a resisting MU's net force rises with P below its threshold too (X25), so the
    // output is never constant over an interval: no dwell.
    if (plant.resistive) width = 0.0;
    ClassifyTransition(t, width, tolerance);
    a.transitions.push_back(t);
  }
  CombineTransitions(a);
  return a;
}

TransitionAnalysis AnalyzeFallingTransitions(const Actuator& truth, const Actuator& model, const BundleSpec& spec,
                                             double strain, double hysteresis, double relative_tolerance) {
  return AnalyzeFallingTransitions(BundleUnits(truth, spec.units), BundleModel(model, spec), strain, hysteresis,
                                   relative_tolerance);
}

TransitionAnalysis AnalyzeFallingTransitions(const BundleUnits& truth, const BundleModel& model, double strain,
                                             double hysteresis, double relative_tolerance) {
  if (!(hysteresis >= 0.0 && hysteresis < 1.0)) throw std::invalid_argument("hysteresis must be in [0, 1)");
  // The rising analysis gives the scales, the onset and F_max <= 0 (no transition on either branch).
  TransitionAnalysis a = AnalyzeTransitions(truth, model, strain, relative_tolerance);
  a.branch = MapBranch::kFalling;
  a.hysteresis = hysteresis;
  a.transitions.clear();
  const BundleSpec& spec = model.spec;
  const double p_sys = spec.supply_pressure_pa;
  const UnitCapacities capacities = model.Capacities(strain);
  bool every_capacity_positive = true;
  for (int g = 0; g < model.units.group_count(); ++g) {
    every_capacity_positive = every_capacity_positive && capacities.max_unit_force_n[g] > 0.0;
  }
  if (!every_capacity_positive) {
    CombineTransitions(a);
    return a;
  }
  const double scale = std::max(a.full_bundle_force_n, model.CapacityOfFirst(spec.units, capacities));
  const double tolerance = relative_tolerance * (scale > 0.0 ? scale : 1.0);
  const double band = 1.0 - hysteresis;
  for (int k = spec.units - 1; k >= 1; --k) {
    MapTransition t;
    t.from_state = k + 1;
    t.to_state = k;
    t.control_signal_n = model.NetCapacityOfFirst(k, capacities, band);  // X2: k (1 - h) F_max (X27 net)
    const BundleCommand before = CommandBundleInBand(model, t.control_signal_n, strain, k + 1);
    const BundleCommand after = CommandBundleInBand(model, t.control_signal_n, strain, k);
    t.force_before_n = BundleForce(truth, before, strain);
    t.force_after_n = BundleForce(truth, after, strain);
    t.jump_n = t.force_after_n - t.force_before_n;
    t.pressure_after_pa = after.controlled_pressure_pa;
    // State k holds on [(1-h) C_{k-1}, (1-h) C_k) (down to 0 for k = 1); its output is
    // constant right below the transition when the controlled MU(s) get at most the
    // controller's force at their true threshold there (batch: the k MUs' sum at the lowest
    // threshold; orderly: the remainder F - C_{k-1}, clamped at 0, against MU k's), and then
    // down to the state's lower end, as the demand on the controlled MUs only falls.
    bool flat = false;
    if (spec.scheme == RecruitmentScheme::kBatch) {
      const double p_th = LowestTrueThreshold(truth, 0, k - 1, strain, p_sys);
      flat = !std::isfinite(p_th) || t.control_signal_n <= std::max(ModelForceOfFirst(model, k, p_th, strain), 0.0);
    } else {
      const double p_th = truth.UnitActuator(k - 1).ThresholdPressure(strain, p_sys);
      const double flat_force =
          std::isfinite(p_th) ? model.UnitModel(k - 1).Force(p_th, strain) : std::numeric_limits<double>::infinity();
      flat = t.control_signal_n - model.CapacityOfFirst(k - 1, capacities) <= std::max(flat_force, 0.0);
    }
    const double lower_end = model.NetCapacityOfFirst(k - 1, capacities, band);
    if (BundleModel(truth, spec).resistive) flat = false;  // X25: the net output moves with P (no dwell)
    ClassifyTransition(t, flat ? t.control_signal_n - lower_end : 0.0, tolerance);
    a.transitions.push_back(t);
  }
  CombineTransitions(a);
  return a;
}

double FallingOutputForce(const Actuator& truth, const Actuator& model, const BundleSpec& spec, double control_signal_n,
                          double strain, double hysteresis, int* state) {
  return FallingOutputForce(BundleUnits(truth, spec.units), BundleModel(model, spec), control_signal_n, strain,
                            hysteresis, state);
}

double FallingOutputForce(const BundleUnits& truth, const BundleModel& model, double control_signal_n, double strain,
                          double hysteresis, int* state) {
  int n = 0;
  if (control_signal_n > 0.0) n = model.StateForDemand(control_signal_n, model.Capacities(strain), 1.0 - hysteresis);
  if (state != nullptr) *state = n;  // X2, E23
  return BundleForce(truth, CommandBundleInBand(model, control_signal_n, strain, n), strain);
}

std::vector<TransitionMapRow> ComputeTransitionMap(const Actuator& truth, const TransitionMapOptions& o) {
  std::vector<TransitionMapRow> rows;
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    for (ModelScenario scenario : kAllScenarios) {
      ControllerModelSpec spec = SpecForScenario(scenario, o.c_SF);
      spec.model_resistance = o.model_resistance;
      const OrderedBundle b = MapBundle(truth, o.units, o.bundle, spec, o.supply_pressure_pa);
      const BundleModel model(b.model, BundleSpec{scheme, b.model.units(), o.supply_pressure_pa});
      rows.push_back({scheme, scenario, AnalyzeTransitions(b.truth, model, o.strain, o.relative_tolerance)});
      if (o.hysteresis > 0.0) {
        rows.push_back({scheme, scenario,
                        AnalyzeFallingTransitions(b.truth, model, o.strain, o.hysteresis, o.relative_tolerance)});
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
    for (int i = 0; i < points_per_axis; ++i) {
      const double s_eps = scale_min + (scale_max - scale_min) * i / (points_per_axis - 1);
      for (int j = 0; j < points_per_axis; ++j) {
        const double s_F = scale_min + (scale_max - scale_min) * j / (points_per_axis - 1);
        const OrderedBundle b =
            MapBundle(truth, o.units, o.bundle, ControllerModelSpec{false, s_F, s_eps, o.c_SF, o.model_resistance},
                      o.supply_pressure_pa);
        const BundleModel model(b.model, BundleSpec{scheme, b.model.units(), o.supply_pressure_pa});
        points.push_back({scheme, s_eps, s_F, AnalyzeTransitions(b.truth, model, o.strain, o.relative_tolerance)});
      }
    }
  }
  return points;
}

}  // namespace famvr
