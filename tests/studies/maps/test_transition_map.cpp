// Recruitment transitions (docs/model.md section 9): exact one-sided limits against brute-force
// sampling of the control signal, a controller identical to the plant, hand-built
// plant/model pairs with a known jump up, jump down and dwell, the transition map (Table 2),
// the control map (Figures 6, 7) and the force-strain space (Figures 8, 9).

#include "studies/maps/transition_map.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <type_traits>

#include "core/controller_model.h"
#include "core/switching_stats.h"
#include "studies/maps/control_map.h"
#include "studies/maps/force_strain.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::kSupplyPressurePa;
using testing::LatexActuator;

// The map's transition (static, with force limits) and the simulator's state change
// (core/switching_stats.h) are two types that one translation unit can see together: both were
// famvr::Transition, an ODR violation the ASan build caught (a vector of one freed with the
// other's size, reads past the end of famvr simulate's transitions).
static_assert(!std::is_same_v<MapTransition, Transition>);
TEST(TransitionMap, ItsTransitionTypeIsNotTheSimulatorsStateChange) {
  EXPECT_NE(sizeof(MapTransition), sizeof(Transition));
}

constexpr std::array<RecruitmentScheme, 2> kSchemes = {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly};

// Shape factor (a s^2 - b) / (a - b) of E15 at a constant kappa_eps = eps_ideal / eps_fit.
double ShapeFactor(const ActuatorGeometry& g, double eps, double free_strain) {
  const double s = 1.0 - g.ideal_free_strain() * eps / free_strain;
  return (g.a() * s * s - g.b()) / (g.a() - g.b());
}

Actuator MakeActuator(std::array<double, 3> force, std::array<double, 2> strain) {
  return Actuator(ActuatorGeometry{}, FitCurve::Polynomial(force), FitCurve::Polynomial(strain));
}

TEST(Transitions, ControllerIdenticalToThePlantHasNoDiscontinuity) {
  const Actuator truth = LatexActuator();
  for (RecruitmentScheme scheme : kSchemes) {
    for (int units : {2, 3, 5}) {
      for (double eps : {-0.05, 0.0, 0.1, 0.15, 0.25}) {
        const TransitionAnalysis a = AnalyzeTransitions(truth, truth, {scheme, units, kSupplyPressurePa}, eps);
        ASSERT_EQ(a.transitions.size(), static_cast<size_t>(units - 1));
        EXPECT_EQ(a.type, DiscontinuityType::kNone) << SchemeName(scheme) << " " << eps;
        EXPECT_EQ(a.effect, "Smooth transition");
        for (const MapTransition& t : a.transitions) {
          EXPECT_NEAR(t.jump_n, 0.0, 1e-9 * a.full_bundle_force_n);
          EXPECT_EQ(t.dwell_width_n, 0.0);
          EXPECT_NEAR(t.force_before_n, t.control_signal_n, 1e-9 * a.full_bundle_force_n);  // matched: output = input
        }
      }
    }
  }
}

// Batch, plant F_fit = alpha P, model F_fit = beta P^2, both eps_fit = 0.3 (no threshold):
// after k -> k+1 the model needs (k+1) beta P^2 = k beta P_sys^2, the plant then gives
// (k+1) c alpha P, a jump of c alpha P_sys (sqrt(k (k+1)) - k) > 0. Swapped: a jump of
// -c beta P_sys^2 k / (k+1).
TEST(Transitions, HandBuiltBatchJumpUpAndDown) {
  const double eps = 0.15;
  const double alpha = 6e-4, beta = alpha / kSupplyPressurePa;
  const Actuator linear = MakeActuator({0.0, alpha, 0.0}, {0.3, 0.0});
  const Actuator quadratic = MakeActuator({0.0, 0.0, beta}, {0.3, 0.0});
  const double c = ShapeFactor(linear.geometry(), eps, 0.3);
  const BundleSpec spec{RecruitmentScheme::kBatch, 3, kSupplyPressurePa};

  const TransitionAnalysis up = AnalyzeTransitions(linear, quadratic, spec, eps);
  ASSERT_EQ(up.transitions.size(), 2u);
  for (const MapTransition& t : up.transitions) {
    const int k = t.from_state;
    EXPECT_NEAR(t.jump_n, c * alpha * kSupplyPressurePa * (std::sqrt(k * (k + 1.0)) - k), 1e-7);
    EXPECT_EQ(t.type, DiscontinuityType::kJump);
    EXPECT_EQ(t.direction, JumpDirection::kIncrease);
  }
  EXPECT_EQ(up.effect, "Jerk upwards, potential for chatter");

  const TransitionAnalysis down = AnalyzeTransitions(quadratic, linear, spec, eps);
  ASSERT_EQ(down.transitions.size(), 2u);
  for (const MapTransition& t : down.transitions) {
    const int k = t.from_state;
    EXPECT_NEAR(t.jump_n, -c * beta * kSupplyPressurePa * kSupplyPressurePa * k / (k + 1.0), 1e-7);
    EXPECT_EQ(t.direction, JumpDirection::kDecrease);
  }
  EXPECT_EQ(down.type, DiscontinuityType::kJump);
  EXPECT_EQ(down.effect, "Jerk downward, efficiency reduction");
}

// Orderly, eps_fit = gamma P (threshold P_th = eps / gamma), same F_fit = alpha P. A model
// with gamma_c > gamma (threshold below the plant's) commands the new MU buckled: dwell of
// width F_c(P_th,plant) = alpha P_th c(gamma/gamma_c). gamma_c < gamma: jump up of F(P_th,model).
TEST(Transitions, HandBuiltOrderlyDwellAndJumpUp) {
  const double eps = 0.15;
  const double alpha = 6e-4;
  const double gamma = 0.4 / kSupplyPressurePa;
  const Actuator plant = MakeActuator({0.0, alpha, 0.0}, {0.0, gamma});
  const BundleSpec spec{RecruitmentScheme::kOrderly, 3, kSupplyPressurePa};
  const ActuatorGeometry g;
  const double e_ideal = g.ideal_free_strain();
  auto shape = [&](double ratio) {  // (a (1 - eps_ideal ratio)^2 - b) / (a - b)
    const double s = 1.0 - e_ideal * ratio;
    return (g.a() * s * s - g.b()) / (g.a() - g.b());
  };

  const double gamma_high = 1.2 * gamma;
  const TransitionAnalysis dwell =
      AnalyzeTransitions(plant, MakeActuator({0.0, alpha, 0.0}, {0.0, gamma_high}), spec, eps);
  const double width = alpha * (eps / gamma) * shape(gamma / gamma_high);
  EXPECT_EQ(dwell.type, DiscontinuityType::kDwell);
  EXPECT_EQ(dwell.direction, JumpDirection::kNone);
  EXPECT_EQ(dwell.effect, "Dwell at constant position");
  ASSERT_EQ(dwell.transitions.size(), 2u);
  for (const MapTransition& t : dwell.transitions) {
    EXPECT_NEAR(t.dwell_width_n, width, 1e-8 * width);
    EXPECT_NEAR(t.jump_n, 0.0, 1e-9);
    EXPECT_NEAR(t.pressure_after_pa, eps / gamma_high, 1e-6);
  }

  const double gamma_low = 0.85 * gamma;
  const TransitionAnalysis up = AnalyzeTransitions(plant, MakeActuator({0.0, alpha, 0.0}, {0.0, gamma_low}), spec, eps);
  const double jump = alpha * (eps / gamma_low) * shape(gamma_low / gamma);
  EXPECT_EQ(up.type, DiscontinuityType::kJump);
  EXPECT_EQ(up.direction, JumpDirection::kIncrease);
  ASSERT_EQ(up.transitions.size(), 2u);
  for (const MapTransition& t : up.transitions) {
    EXPECT_NEAR(t.jump_n, jump, 1e-8 * jump);
    EXPECT_EQ(t.dwell_width_n, 0.0);
  }
}

// Orderly with unequal listed MUs (section 16): after k -> k+1 the output dwells until the
// controlled MU k+1 reaches its TRUE threshold; the width is the controller's model of MU k+1
// (not MU k's) there: alpha_{k+1} (eps / gamma) shape(gamma / gamma_high), closed form of the
// linear fits F_fit = alpha P, eps_fit = gamma P.
TEST(Transitions, HandBuiltOrderlyDwellOfUnequalMusUsesTheNewMusModel) {
  const double eps = 0.15, gamma = 0.4 / kSupplyPressurePa, gamma_high = 1.2 * gamma;
  const std::array<double, 3> alphas{3e-4, 6e-4, 1.2e-3};  // three sizes in recruitment order
  const ActuatorGeometry g;
  const double s = 1.0 - g.ideal_free_strain() * gamma / gamma_high;
  const double shape = (g.a() * s * s - g.b()) / (g.a() - g.b());
  BundleUnits truth, model;
  for (double alpha : alphas) {
    truth.Add(MakeActuator({0.0, alpha, 0.0}, {0.0, gamma}), 1);
    model.Add(MakeActuator({0.0, alpha, 0.0}, {0.0, gamma_high}), 1);
  }
  const TransitionAnalysis a =
      AnalyzeTransitions(truth, BundleModel(model, BundleSpec{RecruitmentScheme::kOrderly, 3, kSupplyPressurePa}), eps);
  ASSERT_EQ(a.transitions.size(), 2u);
  for (int k = 1; k <= 2; ++k) {
    const MapTransition& t = a.transitions[k - 1];
    const double width = alphas[k] * (eps / gamma) * shape;  // MU k+1 is alphas[k] (0-based)
    EXPECT_NEAR(t.dwell_width_n, width, 1e-8 * width) << k;
    EXPECT_EQ(t.type, DiscontinuityType::kDwell) << k;
  }
}

// Table 2's row from its transitions (CombineTransitions): one kind -> that kind; several ->
// "mixed", for the types and for the jump directions; the effects of all joined.
TEST(TransitionMap, ARowWithSeveralKindsIsMixed) {
  const auto transition = [](DiscontinuityType type, JumpDirection direction, double dwell) {
    MapTransition t;
    t.type = type;
    t.direction = direction;
    t.dwell_width_n = dwell;
    return t;
  };
  const MapTransition up = transition(DiscontinuityType::kJump, JumpDirection::kIncrease, 0.0);
  const MapTransition down = transition(DiscontinuityType::kJump, JumpDirection::kDecrease, 0.0);
  const MapTransition dwell = transition(DiscontinuityType::kDwell, JumpDirection::kNone, 2.0);
  const MapTransition none = transition(DiscontinuityType::kNone, JumpDirection::kNone, 0.0);
  TransitionAnalysis a;
  a.transitions = {up, dwell};
  CombineTransitions(a);
  EXPECT_EQ(a.type, DiscontinuityType::kMixed);
  EXPECT_EQ(DiscontinuityTypeName(a.type), "mixed");
  EXPECT_EQ(a.direction, JumpDirection::kIncrease);  // one jump direction among the jumps
  EXPECT_EQ(a.effect, "Jerk upwards, potential for chatter; Dwell at constant position");
  a.transitions = {none, dwell, none};  // "none" does not count as a kind
  CombineTransitions(a);
  EXPECT_EQ(a.type, DiscontinuityType::kDwell);
  EXPECT_EQ(a.direction, JumpDirection::kNone);
  a.transitions = {up, none, down};
  CombineTransitions(a);
  EXPECT_EQ(a.type, DiscontinuityType::kJump);
  EXPECT_EQ(a.direction, JumpDirection::kMixed);
  EXPECT_EQ(JumpDirectionName(a.direction), "mixed");
  a.transitions = {up, up};
  CombineTransitions(a);
  EXPECT_EQ(a.type, DiscontinuityType::kJump);
  EXPECT_EQ(a.direction, JumpDirection::kIncrease);
  a.transitions = {};
  CombineTransitions(a);
  EXPECT_EQ(a.type, DiscontinuityType::kNone);
  EXPECT_EQ(a.effect, "Smooth transition");
}

// Exact limits against sampling the control signal at F* -/+ h: the sampled values
// converge to the limits at the rate of the map's slope (estimated from the samples).
TEST(Transitions, LimitsAgreeWithBruteForceSampling) {
  const Actuator truth = LatexActuator();
  int jumps = 0, dwells = 0;
  for (RecruitmentScheme scheme : kSchemes) {
    const BundleSpec spec{scheme, 3, kSupplyPressurePa};
    for (ModelScenario scenario : kAllScenarios) {
      const Actuator model = BuildControllerModel(truth, SpecForScenario(scenario));
      for (double eps : {0.1, 0.15}) {
        const TransitionAnalysis a = AnalyzeTransitions(truth, model, spec, eps);
        ASSERT_EQ(a.transitions.size(), 2u);
        for (const MapTransition& t : a.transitions) {
          const double f = t.control_signal_n;
          EXPECT_EQ(RecruitmentState(f * (1 - 1e-12), model.MaxForce(kSupplyPressurePa, eps), 3), t.from_state);
          EXPECT_EQ(RecruitmentState(f * (1 + 1e-12), model.MaxForce(kSupplyPressurePa, eps), 3), t.to_state);
          for (double h : {1e-2, 1e-4}) {
            auto g = [&](double x) { return OutputForce(truth, model, spec, x, eps); };
            const double slope_before = std::abs(g(f - h) - g(f - 2 * h)) / h;
            const double slope_after = std::abs(g(f + 2 * h) - g(f + h)) / h;
            EXPECT_NEAR(g(f - h), t.force_before_n, 2 * slope_before * h + 1e-9) << ScenarioKey(scenario);
            EXPECT_NEAR(g(f + h), t.force_after_n, 2 * slope_after * h + 1e-9) << ScenarioKey(scenario);
            EXPECT_NEAR(g(f + h) - g(f - h), t.jump_n, 2 * (slope_before + slope_after) * h + 2e-9);
          }
          if (t.type == DiscontinuityType::kJump) ++jumps;
          if (t.dwell_width_n > 0.0) {
            ++dwells;
            // Scan the state after: the output leaves its constant value at the dwell's end.
            const double step = 1e-3;
            double leave = f;
            for (double x = f + step; x < f + model.MaxForce(kSupplyPressurePa, eps); x += step) {
              if (OutputForce(truth, model, spec, x, eps) > t.force_after_n + 1e-9) {
                leave = x;
                break;
              }
            }
            EXPECT_NEAR(leave - f, t.dwell_width_n, step + 1e-6) << ScenarioKey(scenario);
          }
        }
      }
    }
  }
  EXPECT_GT(jumps, 0);  // the scenarios exercise both kinds
  EXPECT_GT(dwells, 0);
}

TEST(TransitionMap, SixteenRowsClassifiedByThresholdOrdering) {
  const Actuator truth = LatexActuator();
  const std::vector<TransitionMapRow> rows = ComputeTransitionMap(truth, {});
  ASSERT_EQ(rows.size(), 16u);
  for (const TransitionMapRow& row : rows) {
    const Actuator model = BuildControllerModel(truth, SpecForScenario(row.scenario));
    const double eps = 0.15;
    const double p_th_model = model.ThresholdPressure(eps, kSupplyPressurePa);
    const double p_th_plant = truth.ThresholdPressure(eps, kSupplyPressurePa);
    if (row.scheme == RecruitmentScheme::kOrderly) {
      // Orderly: the new MU starts at the model's threshold; the order of the thresholds decides.
      const DiscontinuityType expected = std::abs(p_th_model - p_th_plant) < 1e-6 * p_th_plant
                                             ? DiscontinuityType::kNone
                                         : p_th_model < p_th_plant ? DiscontinuityType::kDwell
                                                                   : DiscontinuityType::kJump;
      EXPECT_EQ(row.analysis.type, expected) << ScenarioKey(row.scenario);
      if (expected == DiscontinuityType::kJump) {
        EXPECT_EQ(row.analysis.direction, JumpDirection::kIncrease);
      }
    }
    // A pure force-scale error (s_F) scales the map without breaking it: smooth in both schemes.
    if (row.scenario == ModelScenario::kOverF || row.scenario == ModelScenario::kUnderF ||
        row.scenario == ModelScenario::kCorrected) {
      EXPECT_EQ(row.analysis.type, DiscontinuityType::kNone) << ScenarioKey(row.scenario);
    }
  }
}

// The onset force (state 1 as F_tot -> 0+) against sampling the map at a tiny
// signal: zero where the controller's threshold pressure is at or below the plant's
// (the new MU starts buckled), positive for an under-estimated free strain.
TEST(TransitionMap, OnsetForceIsTheOutputAtTheSmallestSignal) {
  const Actuator truth = LatexActuator();
  const std::vector<TransitionMapRow> rows = ComputeTransitionMap(truth, {});
  ASSERT_EQ(rows.size(), 16u);
  int positive = 0;
  for (const TransitionMapRow& row : rows) {
    const Actuator model = BuildControllerModel(truth, SpecForScenario(row.scenario));
    const BundleSpec spec{row.scheme, 3, kSupplyPressurePa};
    const double tiny = 1e-9 * model.MaxForce(kSupplyPressurePa, 0.15);
    const double sampled = OutputForce(truth, model, spec, tiny, 0.15);
    EXPECT_NEAR(row.analysis.onset_force_n, sampled, 1e-6) << ScenarioKey(row.scenario);
    if (row.scenario == ModelScenario::kUnderEps || row.scenario == ModelScenario::kUnderBoth) {
      EXPECT_GT(row.analysis.onset_force_n, 1.0) << ScenarioKey(row.scenario);
      ++positive;
    }
  }
  EXPECT_EQ(positive, 4);
}

TEST(TransitionMap, ModelErrorGridOrderlyFollowsTheFreeStrainScale) {
  const std::vector<ModelErrorPoint> grid = ComputeModelErrorGrid(LatexActuator(), {}, 0.8, 1.2, 5);
  ASSERT_EQ(grid.size(), 50u);
  for (const ModelErrorPoint& p : grid) {
    if (p.scheme != RecruitmentScheme::kOrderly) continue;
    const DiscontinuityType expected = p.s_eps < 1.0   ? DiscontinuityType::kJump
                                       : p.s_eps > 1.0 ? DiscontinuityType::kDwell
                                                       : DiscontinuityType::kNone;
    EXPECT_EQ(p.analysis.type, expected) << p.s_eps << " " << p.s_F;
  }
}

TEST(ControlMap, CurvesFollowTheCommandAndShowTheJumps) {
  ControlMapOptions o;
  o.points = 801;
  const Actuator truth = LatexActuator();
  const std::vector<ControlMapCurve> curves = ComputeControlMap(truth, o);
  ASSERT_EQ(curves.size(), 16u);
  for (const ControlMapCurve& c : curves) {
    ASSERT_EQ(c.output_force_n.size(), 801u);
    EXPECT_EQ(c.state.front(), 0);
    EXPECT_EQ(c.state.back(), 3);
    EXPECT_NEAR(c.control_signal_n.back(), 1.05 * c.controller_full_bundle_force_n, 1e-9);
    const double spacing = c.control_signal_n[1];
    for (size_t i = 1; i < c.state.size(); ++i) {
      EXPECT_GE(c.state[i], c.state[i - 1]);
      const double step = c.output_force_n[i] - c.output_force_n[i - 1];
      if (c.state[i] == c.state[i - 1]) {
        EXPECT_GE(step, -1e-9);  // monotone within a state
      }
      if (c.state[i] != c.state[i - 1] && c.state[i - 1] > 0) {
        // The sampled step across a transition is the exact jump up to the sampling resolution.
        const MapTransition& t = c.transitions.transitions[c.state[i - 1] - 1];
        EXPECT_NEAR(step, t.jump_n, 3 * spacing) << ScenarioKey(c.scenario);
      }
    }
    if (c.scenario == ModelScenario::kCorrected) {
      for (size_t i = 0; i < c.state.size(); ++i) {
        EXPECT_NEAR(c.output_force_n[i], std::min(c.control_signal_n[i], c.controller_full_bundle_force_n), 1e-7);
      }
    }
  }
}

TEST(ForceStrain, MatchedModelTilesTheForceRangeAndErrorsOpenGaps) {
  ForceStrainOptions o;
  o.strain_points = 21;
  const Actuator truth = LatexActuator();
  const std::vector<ForceStrainCurve> curves = ComputeForceStrainSpace(truth, o);
  ASSERT_EQ(curves.size(), 8u);
  for (const ForceStrainCurve& c : curves) {
    ASSERT_EQ(c.points.size(), 21u);
    EXPECT_EQ(c.points.front().strain, 0.0);
    EXPECT_NEAR(c.points.back().strain, truth.FreeStrain(kSupplyPressurePa), 1e-15);
    const Actuator model = BuildControllerModel(truth, SpecForScenario(c.scenario));
    int points_with_boundaries = 0;
    for (const ForceStrainPoint& p : c.points) {
      ASSERT_EQ(p.states.size(), 3u);
      ASSERT_TRUE(p.boundaries.empty() || p.boundaries.size() == 2u) << p.strain;
      points_with_boundaries += !p.boundaries.empty();
      for (const StateForceInterval& s : p.states) {
        if (s.produced) {
          EXPECT_LE(s.lowest_force_n, s.highest_force_n + 1e-9);
        }
      }
      for (const StateBoundary& b : p.boundaries) {
        EXPECT_FALSE(b.gap_n > 0.0 && b.overlap_n > 0.0);
        const StateForceInterval& lo = p.states[b.from_state - 1];
        const StateForceInterval& hi = p.states[b.to_state - 1];
        EXPECT_NEAR(hi.lowest_force_n - lo.highest_force_n, b.gap_n - b.overlap_n, 1e-6 * (1 + lo.highest_force_n));
        // Brute force: the output just after the transition is the next state's lowest force.
        const BundleSpec spec{c.scheme, 3, kSupplyPressurePa};
        const double f = b.from_state * model.MaxForce(kSupplyPressurePa, p.strain);
        const double sampled = OutputForce(truth, model, spec, f * (1 + 1e-9), p.strain);
        EXPECT_NEAR(sampled, hi.lowest_force_n, 1e-4)
            << SchemeName(c.scheme) << " " << ScenarioKey(c.scenario) << " eps " << p.strain << " " << b.from_state;
      }
    }
    EXPECT_GT(points_with_boundaries, 10) << SchemeName(c.scheme) << " " << ScenarioKey(c.scenario);
    if (c.scenario == ModelScenario::kCorrected) {
      EXPECT_LT(c.max_gap_n, 1e-6);
      EXPECT_LT(c.max_overlap_n, 1e-6);
      EXPECT_EQ(c.max_dwell_width_n, 0.0);
    }
    if (c.scenario == ModelScenario::kUnderBoth) {
      EXPECT_GT(c.max_gap_n, 1.0) << SchemeName(c.scheme);
    }
    if (c.scenario == ModelScenario::kOverBoth && c.scheme == RecruitmentScheme::kOrderly) {
      EXPECT_GT(c.max_dwell_width_n, 1.0);
    }
    if (c.scenario == ModelScenario::kOverBoth && c.scheme == RecruitmentScheme::kBatch) {
      EXPECT_GT(c.max_overlap_n, 1.0);
    }
  }
}

TEST(CoreTransitionCommands, RejectsSemuAndOutOfRangeStates) {
  const Actuator truth = LatexActuator();
  EXPECT_THROW(CommandsAtTransition(truth, {RecruitmentScheme::kSemu, 3, kSupplyPressurePa}, 0.1, 1),
               std::invalid_argument);
  EXPECT_THROW(CommandsAtTransition(truth, {RecruitmentScheme::kBatch, 3, kSupplyPressurePa}, 0.1, 3),
               std::invalid_argument);
  EXPECT_THROW(CommandsAtTransition(truth, {RecruitmentScheme::kBatch, 3, kSupplyPressurePa}, 0.5, 1),
               std::invalid_argument);  // buckled at P_sys: no transition
}

TEST(CoreTransitionCommands, CommandBundleFollowsE23ToE25ByHand) {
  // Independent of CommandBundleInState: n from E23 by hand, then the commanded
  // pressures must give the desired force on the model (E24, E25), at the
  // smallest such pressure. 200 N at eps = 0.15 needs two of the three MUs.
  const Actuator truth = LatexActuator();
  const double strain = 0.15, desired = 200.0;
  const double f_max = truth.Force(kSupplyPressurePa, strain);  // E22
  const int n = static_cast<int>(std::ceil(desired / f_max));   // E23
  ASSERT_EQ(n, 2);
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleSpec spec{scheme, 3, kSupplyPressurePa};
    const BundleCommand c = CommandBundle(truth, spec, desired, strain);
    EXPECT_EQ(c.active_units, n);
    const bool orderly = scheme == RecruitmentScheme::kOrderly;
    EXPECT_EQ(c.supply_units, orderly ? n - 1 : 0);
    EXPECT_EQ(c.controlled_units, orderly ? 1 : n);
    const double p = c.controlled_pressure_pa;
    const double produced = orderly ? truth.Force(p, strain) + (n - 1) * f_max : n * truth.Force(p, strain);
    EXPECT_NEAR(produced, desired, 1e-7 * desired) << SchemeName(scheme);
    const double below =
        orderly ? truth.Force(p * (1 - 1e-6), strain) + (n - 1) * f_max : n * truth.Force(p * (1 - 1e-6), strain);
    EXPECT_LT(below, desired) << SchemeName(scheme);
  }
}

}  // namespace
}  // namespace famvr
