// Bundles of unequal motor units (docs/model.md section 16, X20-X23): size order, the
// recruitment state, the transition limits and the state forces of a hand-built two-size
// bundle against closed forms, each MU's own volume in E6, and N identical MUs as the
// one-group case of the list.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/bundle_units.h"
#include "core/controller_model.h"
#include "core/energetics.h"
#include "core/recruitment.h"
#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace famvr {
namespace {

using testing::kSupplyPressurePa;
using testing::LatexActuator;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kStrain = 0.1;
constexpr double kSEps = 0.9;  // the controller's free-strain scale (an under_eps-like model error)

// Two sizes of ideal FAM (E11: F = P pi r0^2 (a (1 - eps)^2 - b), linear in P, P_th = 0).
ActuatorGeometry SmallGeometry() { return {0.16, 0.004, 25.0 * kDegToRad}; }
ActuatorGeometry LargeGeometry() { return {0.16, 0.00635, 28.7 * kDegToRad}; }

/// K = pi r0^2 (a (1 - kappa_eps eps)^2 - b): force per pascal (E11, E15 with kappa_F = 1).
double ForcePerPascal(const ActuatorGeometry& g, double kappa_eps, double strain) {
  const double t = std::tan(g.alpha0_rad), s = std::sin(g.alpha0_rad);
  const double a = 3.0 / (t * t), b = 1.0 / (s * s);
  const double x = 1.0 - kappa_eps * strain;
  return std::numbers::pi * g.r0_m * g.r0_m * (a * x * x - b);
}

/// One small MU then two large ones, the truth ideal, the controller's model ideal with
/// eps_fit scaled by s_eps (kappa_eps = 1 / s_eps).
struct TwoSizeBundle {
  BundleUnits truth;
  BundleUnits model;
  double K1, K2;    // truth's force per pascal at kStrain
  double Kc1, Kc2;  // the controller's
};

TwoSizeBundle MakeTwoSizeBundle() {
  TwoSizeBundle b;
  b.truth.Add(Actuator::Uncorrected(SmallGeometry()), 1);
  b.truth.Add(Actuator::Uncorrected(LargeGeometry()), 2);
  b.model = ControllerModels(b.truth, ControllerModelSpec{true, 1.0, kSEps, 1.0});
  b.K1 = ForcePerPascal(SmallGeometry(), 1.0, kStrain);
  b.K2 = ForcePerPascal(LargeGeometry(), 1.0, kStrain);
  b.Kc1 = ForcePerPascal(SmallGeometry(), 1.0 / kSEps, kStrain);
  b.Kc2 = ForcePerPascal(LargeGeometry(), 1.0 / kSEps, kStrain);
  return b;
}

TEST(BundleUnits, GroupsAndRangesAndBadCounts) {
  BundleUnits units;
  units.Add(LatexActuator(), 1);
  units.Add(LatexActuator(), 2);
  EXPECT_EQ(units.units(), 3);
  EXPECT_EQ(units.group_count(), 2);
  EXPECT_EQ(units.GroupOfUnit(0), 0);
  EXPECT_EQ(units.GroupOfUnit(1), 1);
  EXPECT_EQ(units.GroupOfUnit(2), 1);
  EXPECT_THROW(units.Add(LatexActuator(), 0), std::invalid_argument);
  EXPECT_THROW(units.Add(LatexActuator(), kMaxUnitsPerBundle), std::invalid_argument);
  EXPECT_THROW(BundleUnits(LatexActuator(), 0), std::invalid_argument);
}

TEST(SizeOrder, SortsByMaxForceAtZeroStrainAndKeepsTheListOtherwise) {
  const Actuator small = Actuator::Uncorrected(SmallGeometry());
  const Actuator large = Actuator::Uncorrected(LargeGeometry());
  // F_max at eps = 0 is P_sys pi r0^2 (a - b): the small one is smaller (E11).
  ASSERT_LT(small.MaxForce(kSupplyPressurePa, 0.0), large.MaxForce(kSupplyPressurePa, 0.0));
  BundleUnits listed;
  listed.Add(large, 2);
  listed.Add(small, 1);
  const ControllerModelSpec spec{true, 1.0, 1.0, 1.0};
  const OrderedBundle by_size = OrderBundle(listed, spec, RecruitmentOrder::kSize, kSupplyPressurePa);
  EXPECT_EQ(by_size.truth.group(0).count, 1);
  EXPECT_EQ(by_size.truth.group(0).actuator.geometry().r0_m, SmallGeometry().r0_m);
  EXPECT_EQ(by_size.model.group(0).actuator.geometry().r0_m, SmallGeometry().r0_m);
  EXPECT_EQ(by_size.truth.group(1).count, 2);
  const OrderedBundle as_listed = OrderBundle(listed, spec, RecruitmentOrder::kListed, kSupplyPressurePa);
  EXPECT_EQ(as_listed.truth.group(0).actuator.geometry().r0_m, LargeGeometry().r0_m);
  EXPECT_EQ(as_listed.truth.group(1).actuator.geometry().r0_m, SmallGeometry().r0_m);
  // Equal sizes keep the listed order (a stable sort): a marker count tells them apart.
  BundleUnits same;
  same.Add(large, 2);
  same.Add(large, 1);
  const OrderedBundle tie = OrderBundle(same, spec, RecruitmentOrder::kSize, kSupplyPressurePa);
  EXPECT_EQ(tie.truth.group(0).count, 2);
  EXPECT_EQ(tie.truth.group(1).count, 1);
}

TEST(RecruitmentStateX20, SmallestPrefixWhoseCapacityCoversTheDemand) {
  const TwoSizeBundle b = MakeTwoSizeBundle();
  const BundleModel model(b.model, BundleSpec{RecruitmentScheme::kBatch, 3, kSupplyPressurePa});
  const UnitCapacities cap = model.Capacities(kStrain);
  const double f1 = b.Kc1 * kSupplyPressurePa, f2 = b.Kc2 * kSupplyPressurePa;
  EXPECT_NEAR(cap.max_unit_force_n[0], f1, 1e-12 * f1);
  EXPECT_NEAR(cap.max_unit_force_n[1], f2, 1e-12 * f2);
  EXPECT_EQ(model.StateForDemand(1e-9, cap), 1);
  EXPECT_EQ(model.StateForDemand(0.999 * f1, cap), 1);
  EXPECT_EQ(model.StateForDemand(1.001 * f1, cap), 2);
  EXPECT_EQ(model.StateForDemand(f1 + 0.999 * f2, cap), 2);
  EXPECT_EQ(model.StateForDemand(f1 + 1.001 * f2, cap), 3);
  EXPECT_EQ(model.StateForDemand(10.0 * (f1 + 2.0 * f2), cap), 3);  // N if none
  EXPECT_NEAR(model.CapacityOfFirst(2, cap), f1 + f2, 1e-12 * f2);
  // A MU buckled at P_sys has capacity 0 and is passed over.
  UnitCapacities buckled = cap;
  buckled.max_unit_force_n[0] = 0.0;
  EXPECT_EQ(model.StateForDemand(0.5 * f2, buckled), 2);
  // One group: E23 exactly, for any demand.
  const BundleModel identical(LatexActuator(), BundleSpec{RecruitmentScheme::kBatch, 3, kSupplyPressurePa});
  const UnitCapacities one = identical.Capacities(0.15);
  for (double fraction = 0.013; fraction < 4.0; fraction += 0.0931) {
    const double demand = fraction * one.max_unit_force_n[0];
    EXPECT_EQ(identical.StateForDemand(demand, one), RecruitmentState(demand, one.max_unit_force_n[0], 3));
  }
}

// X20 with groups of several equal listed MUs, [L x 2, S x 2] (issue 29: a walk that took one
// MU per group off the demand changed 1049 rows of a control map): n against the cumulative
// capacities counted MU by MU, and the states CommandBundle reports.
TEST(RecruitmentStateX20, GroupsOfEqualListedMusCountEveryMu) {
  BundleUnits truth;
  truth.Add(Actuator::Uncorrected(LargeGeometry()), 2);
  truth.Add(Actuator::Uncorrected(SmallGeometry()), 2);
  const BundleUnits units = ControllerModels(truth, ControllerModelSpec{true, 1.0, 1.0, 1.0});
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    const BundleModel model(units, BundleSpec{scheme, 4, kSupplyPressurePa});
    const UnitCapacities cap = model.Capacities(kStrain);
    const double fl = ForcePerPascal(LargeGeometry(), 1.0, kStrain) * kSupplyPressurePa;
    const double fs = ForcePerPascal(SmallGeometry(), 1.0, kStrain) * kSupplyPressurePa;
    const std::array<double, 4> cumulative{fl, 2 * fl, 2 * fl + fs, 2 * fl + 2 * fs};  // C_1 .. C_4
    int checked = 0;
    for (double demand = 0.01 * fl; demand < 1.2 * cumulative[3]; demand += 0.0137 * fl) {
      int expected = 4;  // N if none covers it
      for (int n = 4; n >= 1; --n) {
        if (cumulative[n - 1] >= demand) expected = n;
      }
      EXPECT_EQ(model.StateForDemand(demand, cap), expected) << demand;
      EXPECT_EQ(CommandBundle(model, demand, kStrain).active_units, expected) << demand;
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

TEST(TwoSizeBundle, BatchTransitionsMatchClosedForms) {
  const TwoSizeBundle b = MakeTwoSizeBundle();
  const BundleModel model(b.model, BundleSpec{RecruitmentScheme::kBatch, 3, kSupplyPressurePa});
  const double ps = kSupplyPressurePa;
  // 1 -> 2 at C_1 = Kc1 P_sys: before MU 1 at P_sys; after MUs 1, 2 at P = P_sys Kc1 / (Kc1 + Kc2) (X21).
  const TransitionCommands t1 = CommandsAtTransition(model, kStrain, 1);
  EXPECT_NEAR(t1.control_signal_n, b.Kc1 * ps, 1e-12 * b.Kc1 * ps);
  EXPECT_NEAR(BundleForce(b.truth, t1.before, kStrain), b.K1 * ps, 1e-12 * b.K1 * ps);
  const double p_after1 = ps * b.Kc1 / (b.Kc1 + b.Kc2);
  EXPECT_NEAR(t1.after.controlled_pressure_pa, p_after1, 1e-9 * p_after1);
  EXPECT_EQ(t1.after.controlled_units, 2);
  const double out_after1 = (b.K1 + b.K2) * p_after1;
  EXPECT_NEAR(BundleForce(b.truth, t1.after, kStrain), out_after1, 1e-9 * out_after1);
  // The MUs' truth-to-model ratios differ (alpha0 differs), so the output jumps at 1 -> 2.
  EXPECT_GT(std::abs(out_after1 - b.K1 * ps), 1e-3 * b.K1 * ps);
  // 2 -> 3 at C_2 = (Kc1 + Kc2) P_sys; after all three at P = P_sys (Kc1 + Kc2) / (Kc1 + 2 Kc2).
  const TransitionCommands t2 = CommandsAtTransition(model, kStrain, 2);
  EXPECT_NEAR(t2.control_signal_n, (b.Kc1 + b.Kc2) * ps, 1e-12 * (b.Kc1 + b.Kc2) * ps);
  EXPECT_NEAR(BundleForce(b.truth, t2.before, kStrain), (b.K1 + b.K2) * ps, 1e-12 * b.K2 * ps);
  const double p_after2 = ps * (b.Kc1 + b.Kc2) / (b.Kc1 + 2.0 * b.Kc2);
  EXPECT_NEAR(t2.after.controlled_pressure_pa, p_after2, 1e-9 * p_after2);
  EXPECT_NEAR(BundleForce(b.truth, t2.after, kStrain), (b.K1 + 2.0 * b.K2) * p_after2, 1e-9 * b.K2 * ps);
  // The one-sided limits are limits of the sampled map (CommandBundle either side of C_k).
  for (const TransitionCommands& t : {t1, t2}) {
    const double below =
        BundleForce(b.truth, CommandBundle(model, t.control_signal_n * (1.0 - 1e-9), kStrain), kStrain);
    const double above =
        BundleForce(b.truth, CommandBundle(model, t.control_signal_n * (1.0 + 1e-9), kStrain), kStrain);
    EXPECT_NEAR(below, BundleForce(b.truth, t.before, kStrain), 1e-6 * b.K2 * ps);
    EXPECT_NEAR(above, BundleForce(b.truth, t.after, kStrain), 1e-6 * b.K2 * ps);
  }
}

TEST(TwoSizeBundle, StateForcesMatchClosedFormsForEveryScheme) {
  const TwoSizeBundle b = MakeTwoSizeBundle();
  const double ps = kSupplyPressurePa;
  const double c1 = b.Kc1 * ps, c2 = (b.Kc1 + b.Kc2) * ps;
  const BundleModel batch(b.model, BundleSpec{RecruitmentScheme::kBatch, 3, ps});
  const BundleModel orderly(b.model, BundleSpec{RecruitmentScheme::kOrderly, 3, ps});
  const BundleModel semu(b.model, BundleSpec{RecruitmentScheme::kSemu, 3, ps});
  int checked = 0;
  for (double f = 0.02 * c1; f < 1.3 * (c2 + b.Kc2 * ps); f += 0.037 * c1) {
    // X21: state n's MUs at one P with sum_{i<=n} Kc_i P = F; output sum_{i<=n} K_i P (saturating at P_sys).
    const double kc_n = f <= c1 ? b.Kc1 : f <= c2 ? b.Kc1 + b.Kc2 : b.Kc1 + 2.0 * b.Kc2;
    const double k_n = f <= c1 ? b.K1 : f <= c2 ? b.K1 + b.K2 : b.K1 + 2.0 * b.K2;
    const double p_batch = std::min(f / kc_n, ps);
    const BundleCommand cb = CommandBundle(batch, f, kStrain);
    EXPECT_EQ(cb.active_units, f <= c1 ? 1 : f <= c2 ? 2 : 3);
    EXPECT_NEAR(cb.controlled_pressure_pa, p_batch, 1e-9 * ps);
    EXPECT_NEAR(BundleForce(b.truth, cb, kStrain), k_n * p_batch, 1e-9 * b.K2 * ps);
    // X22: MUs before n at P_sys, MU n at P with Kc_n P = F - C_{n-1}.
    const double c_before = f <= c1 ? 0.0 : f <= c2 ? c1 : c2;
    const double kc_new = f <= c1 ? b.Kc1 : b.Kc2;
    const double k_new = f <= c1 ? b.K1 : b.K2;
    const double k_full = f <= c1 ? 0.0 : f <= c2 ? b.K1 : b.K1 + b.K2;
    const double p_orderly = std::min((f - c_before) / kc_new, ps);
    const BundleCommand co = CommandBundle(orderly, f, kStrain);
    EXPECT_NEAR(co.controlled_pressure_pa, p_orderly, 1e-9 * ps);
    EXPECT_NEAR(BundleForce(b.truth, co, kStrain), k_full * ps + k_new * p_orderly, 1e-9 * b.K2 * ps);
    // X23: all N at one P with sum_i Kc_i P = F.
    const double p_semu = std::min(f / (b.Kc1 + 2.0 * b.Kc2), ps);
    const BundleCommand cs = CommandBundle(semu, f, kStrain);
    EXPECT_EQ(cs.active_units, 3);
    EXPECT_NEAR(cs.controlled_pressure_pa, p_semu, 1e-9 * ps);
    EXPECT_NEAR(BundleForce(b.truth, cs, kStrain), (b.K1 + 2.0 * b.K2) * p_semu, 1e-9 * b.K2 * ps);
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(TwoSizeBundle, OrderlyTransitionsAreTheNewMuAtItsThreshold) {
  // Corrected (Latex) truth and model with c_SF = 1.1: the new MU enters at its model's P_th.
  BundleUnits truth;
  const Actuator latex = LatexActuator();
  const ActuatorGeometry small_geometry{0.16, 0.004, latex.geometry().alpha0_rad};
  const double area_ratio = std::pow(0.004 / 0.00635, 2);
  const std::array<double, 3> small_force{0.0, 6.877e-4 * area_ratio, -1.156e-10 * area_ratio};
  const Actuator small(small_geometry, FitCurve::Polynomial(small_force), latex.free_strain_fit());
  truth.Add(small, 1);
  truth.Add(latex, 2);
  const BundleUnits model_units = ControllerModels(truth, SpecForScenario(ModelScenario::kCorrected, 1.1));
  const BundleModel model(model_units, BundleSpec{RecruitmentScheme::kOrderly, 3, kSupplyPressurePa});
  const double strain = 0.15;
  for (int k = 1; k <= 2; ++k) {
    const TransitionCommands t = CommandsAtTransition(model, strain, k);
    double c_k = 0.0;  // C_k = sum_{i<=k} F_c,i(P_sys, eps)
    for (int i = 0; i < k; ++i) c_k += model.UnitModel(i).MaxForce(kSupplyPressurePa, strain);
    EXPECT_NEAR(t.control_signal_n, c_k, 1e-12 * c_k);
    double before = 0.0;  // the first k true MUs at P_sys
    for (int i = 0; i < k; ++i) before += truth.UnitActuator(i).MaxForce(kSupplyPressurePa, strain);
    EXPECT_NEAR(BundleForce(truth, t.before, strain), before, 1e-12 * before);
    const double p_th = model_units.UnitActuator(k).ThresholdPressure(strain, kSupplyPressurePa);
    EXPECT_EQ(t.after.controlled_pressure_pa, p_th);
    EXPECT_NEAR(BundleForce(truth, t.after, strain), before + truth.UnitActuator(k).Force(p_th, strain),
                1e-12 * before);
  }
}

TEST(BundleEnergetics, EachMuDrawsThroughItsOwnVolume) {
  const TwoSizeBundle b = MakeTwoSizeBundle();
  const BundleTruth truth(b.truth, kSupplyPressurePa);
  const BundleVolumes volumes(b.truth);
  // Orderly state 2: MU 1 at P_sys, MU 2 at a controlled pressure, MU 3 vented.
  BundleCommand command;
  command.active_units = 2;
  command.supply_units = 1;
  command.controlled_units = 1;
  command.supply_pressure_pa = kSupplyPressurePa;
  command.controlled_pressure_pa = 2e5;
  BundleForceTerms terms;
  SetBundleForceTerms(truth, command, terms);
  const double rate = 0.4;  // d eps / dt > 0: the FAMs fill
  // P dV/deps = F_ideal l0 (E8): dV/deps per MU from the ideal force at 1 Pa.
  const double dv1 = IdealForce(SmallGeometry(), 1.0, kStrain) * 0.16;
  const double dv2 = IdealForce(LargeGeometry(), 1.0, kStrain) * 0.16;
  const double expected = kSupplyPressurePa * (dv1 + dv2) * rate;  // E6 over the connected MUs
  EXPECT_NEAR(BundleSupplyPowerW(volumes, kSupplyPressurePa, terms, kStrain, rate), expected, 1e-12 * expected);
  EXPECT_EQ(BundleSupplyPowerW(volumes, kSupplyPressurePa, terms, kStrain, -rate), 0.0);  // outflow is free
  // The force terms: MU 1 at P_sys, one of the large MUs at 2e5 Pa.
  const double force = b.K1 * kSupplyPressurePa + b.K2 * 2e5;
  EXPECT_NEAR(BundleForce(b.truth, terms, kStrain), force, 1e-12 * force);
}

SimulationConfig ShortLift(RecruitmentScheme scheme) {
  SimulationConfig c;
  c.truth = LatexActuator();
  c.scheme = scheme;
  c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
  c.trajectory.theta_start_rad = 0.0;
  c.trajectory.theta_end_rad = 42.0 * kDegToRad;
  c.trajectory.duration_s = 2.0;
  c.trajectory.hold_before_s = 0.2;
  c.trajectory.hold_after_s = 0.5;
  return c;
}

class Schemes : public ::testing::TestWithParam<RecruitmentScheme> {};

TEST_P(Schemes, OneListedGroupIsTodaysSimulationBitForBit) {
  const SimulationConfig plain = ShortLift(GetParam());
  SimulationConfig listed = plain;
  listed.bundle_plus.units = BundleUnits(LatexActuator(), 3);
  listed.bundle_plus.order = RecruitmentOrder::kSize;
  listed.bundle_minus = listed.bundle_plus;
  const SimulationResult a = Simulate(plain);
  const SimulationResult b = Simulate(listed);
  EXPECT_EQ(a.efficiency, b.efficiency);
  EXPECT_EQ(a.E_in_J, b.E_in_J);
  EXPECT_EQ(a.W_out_J, b.W_out_J);
  EXPECT_EQ(a.IAE_rad_s, b.IAE_rad_s);
  EXPECT_EQ(a.final_state.theta_rad, b.final_state.theta_rad);
  EXPECT_EQ(a.switches_plus, b.switches_plus);
  EXPECT_GT(a.steps, 2000);
  if (GetParam() != RecruitmentScheme::kSemu) {
    EXPECT_GT(a.switches_plus, 0);  // the lift recruits
  }
}

TEST_P(Schemes, IdenticalMusSplitIntoTwoGroupsAgreeTo1e12) {
  // Two groups of the same actuator run the general sum (X21, X23) and per-group terms;
  // only the order of the sums differs from one group.
  const SimulationConfig plain = ShortLift(GetParam());
  SimulationConfig split = plain;
  split.bundle_plus.units.Add(LatexActuator(), 1);
  split.bundle_plus.units.Add(LatexActuator(), 2);
  split.bundle_minus = split.bundle_plus;
  const SimulationResult a = Simulate(plain);
  const SimulationResult b = Simulate(split);
  EXPECT_NEAR(b.efficiency, a.efficiency, 1e-12 * std::abs(a.efficiency));
  EXPECT_NEAR(b.E_in_J, a.E_in_J, 1e-12 * a.E_in_J);
  EXPECT_NEAR(b.IAE_rad_s, a.IAE_rad_s, 1e-12 * a.IAE_rad_s);
  EXPECT_EQ(a.switches_plus, b.switches_plus);
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, Schemes,
                         ::testing::Values(RecruitmentScheme::kSemu, RecruitmentScheme::kBatch,
                                           RecruitmentScheme::kOrderly));

TEST(UnequalSimulation, BundlesMustHaveTheSameN) {
  SimulationConfig c = ShortLift(RecruitmentScheme::kBatch);
  c.bundle_plus.units = BundleUnits(LatexActuator(), 2);
  EXPECT_THROW(ClosedLoopSimulation{c}, std::invalid_argument);
}

}  // namespace
}  // namespace famvr
