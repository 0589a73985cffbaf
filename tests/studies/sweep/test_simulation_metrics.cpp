// The metric table of a simulation (studies/sweep/simulation_metrics.h), without MPI: the
// packing SimulateAll sends between ranks carries every scalar field of SimulationResult (a
// real air + valve run packed and unpacked equals the run field by field), and the sweep and
// gsa column lists are the table's.

#include "studies/sweep/simulation_metrics.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "core/simulator.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_sweep.h"

namespace famvr {
namespace {

/// Every scalar member of `r` (all but `transitions`), by reference. The structured bindings
/// name every member of SimulationResult and ArmState: a member added to either struct stops
/// this file from compiling until it is named here, and the round trip below then fails until
/// it is a kPacked metric of studies/sweep/simulation_metrics.cpp.
auto Scalars(SimulationResult& r) {
  auto& [efficiency, W_out_J, E_in_J, IAE_rad_s, max_abs_error_deg, switches_plus, switches_minus, reversals_plus,
         reversals_minus, max_units_plus, chatter, steps, transitions, simulated_time_s, initial_state, final_state,
         mechanical_energy_change_J, unreachable_samples, pressure_solves, air_mass_drawn_kg, air_mass_vented_kg,
         air_mass_change_kg, peak_valve_flow_kg_per_s, pressure_error_rms_Pa, pressure_error_max_Pa,
         max_substeps_per_sample, max_bulge_mm, s_F_hat_final, s_eps_hat_final, estimate_convergence_time_s,
         estimator_updates] = r;
  static_assert(std::is_same_v<std::remove_cvref_t<decltype(transitions)>, std::vector<Transition>>);
  auto& [initial_theta, initial_omega] = initial_state;
  auto& [final_theta, final_omega] = final_state;
  return std::tie(efficiency, W_out_J, E_in_J, IAE_rad_s, max_abs_error_deg, switches_plus, switches_minus,
                  reversals_plus, reversals_minus, max_units_plus, chatter, steps, simulated_time_s, initial_theta,
                  initial_omega, final_theta, final_omega, mechanical_energy_change_J, unreachable_samples,
                  pressure_solves, air_mass_drawn_kg, air_mass_vented_kg, air_mass_change_kg, peak_valve_flow_kg_per_s,
                  pressure_error_rms_Pa, pressure_error_max_Pa, max_substeps_per_sample, max_bulge_mm, s_F_hat_final,
                  s_eps_hat_final, estimate_convergence_time_s, estimator_updates);
}

/// A value other than `x` (so a field the unpacking leaves alone is seen).
template <class T>
T Other(T x) {
  if constexpr (std::is_same_v<T, bool>) {
    return !x;
  } else {
    return x == T(12345) ? T(54321) : T(12345);
  }
}

/// Bit for bit (NaN equal to the same NaN).
template <class T>
bool Same(T a, T b) {
  if constexpr (std::is_same_v<T, double>) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
  } else {
    return a == b;
  }
}

/// A lift of studies-data/fig11_air.json's base (30 deg in 0.5 s) with compressible air and ISO 6358
/// valves (X5-X10), where every air and valve metric is a finite number.
SimulationResult AirValveRun() {
  const std::string file = std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11_air.json";
  const SimulationSweepStudy study = LoadSimulationSweepStudy(file);
  const nlohmann::json point =
      StudyAtPoint(study.base, {"trajectory.duration_s", "trajectory.hold_after_s"}, {0.5, 0.5});
  const SimulationConfig config = ParseSimulationConfig(point, file);
  EXPECT_FALSE(config.fluid_valve.StudyModel());
  return Simulate(config);
}

TEST(SimulationMetrics, PackUnpackOfAnAirValveRunRestoresEveryScalarField) {
  SimulationResult run = AirValveRun();
  ASSERT_TRUE(std::isfinite(run.air_mass_drawn_kg));
  ASSERT_TRUE(std::isfinite(run.peak_valve_flow_kg_per_s));
  ASSERT_GT(run.pressure_error_rms_Pa, 0.0);
  ASSERT_GT(run.max_substeps_per_sample, 1);

  std::vector<double> packed(PackedSimulationResultSize());
  PackSimulationResult(run, packed.data());
  SimulationResult unpacked;
  // Every scalar field starts as a value the run does not have.
  std::apply(
      [&](auto&... target) { std::apply([&](auto&... source) { ((target = Other(source)), ...); }, Scalars(run)); },
      Scalars(unpacked));
  UnpackSimulationResult(packed.data(), unpacked);

  size_t field = 0, wrong = 0;
  std::apply(
      [&](auto&... got) {
        std::apply(
            [&](auto&... want) {
              const auto check = [&](const auto& g, const auto& w) {
                if (!Same(g, w)) {
                  ADD_FAILURE() << "scalar field " << field << " of SimulationResult (in declaration order, "
                                << "transitions left out) is not restored by UnpackSimulationResult: " << g
                                << " instead of " << w << " (add it to studies/sweep/simulation_metrics.cpp)";
                  ++wrong;
                }
                ++field;
              };
              (check(got, want), ...);
            },
            Scalars(run));
      },
      Scalars(unpacked));
  EXPECT_EQ(field, std::tuple_size_v<decltype(Scalars(run))>);
  EXPECT_EQ(wrong, 0u);
  EXPECT_TRUE(unpacked.transitions.empty());  // not packed
  // Every metric, derived ones included, reads the same from the unpacked result.
  for (const SimulationMetric& m : SimulationMetrics()) {
    EXPECT_TRUE(Same(m.value(unpacked), m.value(run))) << m.name;
  }
}

TEST(SimulationMetrics, PackedIsEveryScalarFieldOnceInTableOrder) {
  SimulationResult run = AirValveRun();
  EXPECT_EQ(PackedSimulationResultSize(), std::tuple_size_v<decltype(Scalars(run))>);
  std::vector<double> packed(PackedSimulationResultSize());
  PackSimulationResult(run, packed.data());
  size_t k = 0;
  for (const SimulationMetric& m : SimulationMetrics()) {
    EXPECT_EQ(m.Has(kPacked), m.set != nullptr) << m.name;
    if (!m.Has(kPacked)) continue;
    ASSERT_LT(k, packed.size());
    EXPECT_TRUE(Same(packed[k++], m.value(run))) << m.name;
  }
  EXPECT_EQ(k, packed.size());
}

TEST(SimulationMetrics, NamesAreUniqueAndFound) {
  std::set<std::string> names;
  for (const SimulationMetric& m : SimulationMetrics()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    ASSERT_NE(FindSimulationMetric(m.name), nullptr) << m.name;
    EXPECT_EQ(FindSimulationMetric(m.name)->name, std::string(m.name));
  }
  EXPECT_EQ(FindSimulationMetric("nope"), nullptr);
}

TEST(SimulationMetrics, DerivedMetricsOfARun) {
  SimulationResult r;
  r.switches_plus = 3;
  r.switches_minus = 4;
  r.reversals_plus = 1;
  r.reversals_minus = 2;
  r.pressure_error_rms_Pa = 1500.0;
  r.pressure_error_max_Pa = 4200.0;
  r.chatter = true;
  EXPECT_EQ(FindSimulationMetric("switches")->value(r), 7.0);
  EXPECT_EQ(FindSimulationMetric("reversals")->value(r), 3.0);
  EXPECT_EQ(FindSimulationMetric("pressure_error_rms_kPa")->value(r), 1.5);
  EXPECT_EQ(FindSimulationMetric("pressure_error_max_kPa")->value(r), 4.2);
  EXPECT_EQ(FindSimulationMetric("chatter")->value(r), 1.0);
  EXPECT_EQ(FindSimulationMetric("chatter")->kind, SweepMetricKind::kBoolean);
  EXPECT_EQ(FindSimulationMetric("steps")->kind, SweepMetricKind::kInteger);
}

std::vector<std::string> Names(const std::vector<SweepMetric>& metrics) {
  std::vector<std::string> names;
  for (const SweepMetric& m : metrics) names.push_back(m.name);
  return names;
}

TEST(SimulationMetrics, SweepAndGsaColumnsAreTheTables) {
  // The column lists of results files: pinned, as earlier mains wrote them.
  EXPECT_EQ(Names(SimulationSweepMetrics()),
            (std::vector<std::string>{"efficiency", "IAE_rad_s", "W_out_J", "E_in_J", "switches_plus", "reversals_plus",
                                      "chatter", "max_units_plus", "steps"}));
  EXPECT_EQ(Names(SimulationSweepMetrics(true)),
            (std::vector<std::string>{"efficiency", "IAE_rad_s", "W_out_J", "E_in_J", "switches_plus", "reversals_plus",
                                      "chatter", "max_units_plus", "steps", "air_mass_drawn_kg", "air_mass_vented_kg",
                                      "peak_valve_flow_kg_per_s", "pressure_error_rms_kPa", "pressure_error_max_kPa"}));
  EXPECT_EQ(Names(SimulationSweepMetricsWith(kGsaColumn)),
            (std::vector<std::string>{"efficiency", "IAE_rad_s", "max_abs_error_deg", "switches", "reversals",
                                      "chatter", "steps"}));
  EXPECT_EQ(
      Names(SimulationSweepMetricsWith(kGsaOutput)),
      (std::vector<std::string>{"efficiency", "IAE_rad_s", "max_abs_error_deg", "switches", "reversals", "chatter"}));
  // Section 17: the bulge is a column (and an output) of a gsa study whose MUs resist only.
  EXPECT_EQ(Names(SimulationSweepMetricsWith(kGsaResistiveColumn)), (std::vector<std::string>{"max_bulge_mm"}));
  EXPECT_EQ(SimulationSweepColumn("chatter"), 6u);
  EXPECT_EQ(SimulationSweepColumn("pressure_error_max_kPa", true), 13u);
  EXPECT_THROW(SimulationSweepColumn("pressure_error_max_kPa"), std::logic_error);
  // A sweep row's values are the table's accessors.
  const SimulationResult run = AirValveRun();
  const std::vector<double> values = SimulationSweepMetricValues(run, true);
  const std::vector<SweepMetric>& columns = SimulationSweepMetrics(true);
  ASSERT_EQ(values.size(), columns.size());
  for (size_t i = 0; i < columns.size(); ++i) {
    EXPECT_TRUE(Same(values[i], FindSimulationMetric(columns[i].name)->value(run))) << columns[i].name;
  }
}

}  // namespace
}  // namespace famvr
