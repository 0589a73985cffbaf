#include "studies/sweep/simulation_metrics.h"

#include <algorithm>
#include <array>
#include <type_traits>

namespace famvr {

namespace {

constexpr unsigned kSweepAndGsaUses = kSweepColumn | kGsaColumn | kGsaOutput;

/// The kind of a field of type T: bool a boolean, other integers an integer, else a real.
template <class T>
constexpr SweepMetricKind KindOf() {
  if constexpr (std::is_same_v<T, bool>) {
    return SweepMetricKind::kBoolean;
  } else if constexpr (std::is_integral_v<T>) {
    return SweepMetricKind::kInteger;
  } else {
    return SweepMetricKind::kReal;
  }
}

/// The field `Member` of SimulationResult as a packed metric: a double as it is, an integer
/// exactly (far below 2^53), a boolean as 0 / 1; `set` converts back.
template <auto Member>
constexpr SimulationMetric Field(const char* name, unsigned uses) {
  using T = std::remove_cvref_t<decltype(SimulationResult{}.*Member)>;
  return {name, KindOf<T>(), kPacked | uses, [](const SimulationResult& r) { return static_cast<double>(r.*Member); },
          [](SimulationResult& r, double v) { r.*Member = static_cast<T>(v); }};
}

/// The field `Member` of the ArmState `State` of SimulationResult as a packed metric.
template <auto State, auto Member>
constexpr SimulationMetric StateField(const char* name) {
  return {name, SweepMetricKind::kReal, kPacked, [](const SimulationResult& r) { return (r.*State).*Member; },
          [](SimulationResult& r, double v) { (r.*State).*Member = v; }};
}

/// A metric computed from fields (not packed: its fields are).
constexpr SimulationMetric Derived(const char* name, SweepMetricKind kind, unsigned uses,
                                   double (*value)(const SimulationResult&)) {
  return {name, kind, uses, value, nullptr};
}

using SimResult = SimulationResult;

// The order is the order of every list derived from it (the sweep columns, then the fluid
// columns after them; the gsa columns): changing it changes results files.
constexpr std::array kSimulationMetricTable = {
    Field<&SimResult::efficiency>("efficiency", kSweepAndGsaUses),  // E5; NaN when E_in = 0
    Field<&SimResult::IAE_rad_s>("IAE_rad_s", kSweepAndGsaUses),
    Field<&SimResult::W_out_J>("W_out_J", kSweepColumn),
    Field<&SimResult::E_in_J>("E_in_J", kSweepColumn),
    Field<&SimResult::max_abs_error_deg>("max_abs_error_deg", kGsaColumn | kGsaOutput),
    Field<&SimResult::switches_plus>("switches_plus", kSweepColumn),
    Field<&SimResult::switches_minus>("switches_minus", 0u),
    Derived("switches", SweepMetricKind::kInteger, kGsaColumn | kGsaOutput,
            [](const SimResult& r) { return static_cast<double>(r.switches_plus + r.switches_minus); }),
    Field<&SimResult::reversals_plus>("reversals_plus", kSweepColumn),
    Field<&SimResult::reversals_minus>("reversals_minus", 0u),
    Derived("reversals", SweepMetricKind::kInteger, kGsaColumn | kGsaOutput,
            [](const SimResult& r) { return static_cast<double>(r.reversals_plus + r.reversals_minus); }),
    Field<&SimResult::chatter>("chatter", kSweepAndGsaUses),
    Field<&SimResult::max_units_plus>("max_units_plus", kSweepColumn),
    Field<&SimResult::steps>("steps", kSweepColumn | kGsaColumn),
    Field<&SimResult::simulated_time_s>("simulated_time_s", 0u),
    StateField<&SimResult::initial_state, &ArmState::theta_rad>("initial_theta_rad"),
    StateField<&SimResult::initial_state, &ArmState::omega_rad_per_s>("initial_omega_rad_per_s"),
    StateField<&SimResult::final_state, &ArmState::theta_rad>("final_theta_rad"),
    StateField<&SimResult::final_state, &ArmState::omega_rad_per_s>("final_omega_rad_per_s"),
    Field<&SimResult::mechanical_energy_change_J>("mechanical_energy_change_J", 0u),
    Field<&SimResult::unreachable_samples>("unreachable_samples", 0u),
    Field<&SimResult::pressure_solves>("pressure_solves", 0u),
    // Air and valves (docs/model.md section 13, X5-X10); NaN where they do not apply.
    Field<&SimResult::air_mass_drawn_kg>("air_mass_drawn_kg", kSweepFluidColumn),
    Field<&SimResult::air_mass_vented_kg>("air_mass_vented_kg", kSweepFluidColumn),
    Field<&SimResult::air_mass_change_kg>("air_mass_change_kg", 0u),
    Field<&SimResult::peak_valve_flow_kg_per_s>("peak_valve_flow_kg_per_s", kSweepFluidColumn),
    Field<&SimResult::pressure_error_rms_Pa>("pressure_error_rms_Pa", 0u),
    Derived("pressure_error_rms_kPa", SweepMetricKind::kReal, kSweepFluidColumn,
            [](const SimResult& r) { return r.pressure_error_rms_Pa / 1e3; }),
    Field<&SimResult::pressure_error_max_Pa>("pressure_error_max_Pa", 0u),
    Derived("pressure_error_max_kPa", SweepMetricKind::kReal, kSweepFluidColumn,
            [](const SimResult& r) { return r.pressure_error_max_Pa / 1e3; }),
    Field<&SimResult::max_substeps_per_sample>("max_substeps_per_sample", 0u),
    // Resistive forces of compressed fixed-end MUs (docs/model.md section 17): the largest bulge X29.
    Field<&SimResult::max_bulge_mm>("max_bulge_mm", kSweepResistiveColumn | kGsaResistiveColumn),
    // Adaptive control (docs/model.md section 19, X39): packed (a sweep point keeps them), no column yet.
    Field<&SimResult::s_F_hat_final>("s_F_hat_final", 0u),
    Field<&SimResult::s_eps_hat_final>("s_eps_hat_final", 0u),
    Field<&SimResult::estimate_convergence_time_s>("estimate_convergence_time_s", 0u),
    Field<&SimResult::estimator_updates>("estimator_updates", 0u),
};

constexpr size_t kPackedMetricCount =
    static_cast<size_t>(std::count_if(kSimulationMetricTable.begin(), kSimulationMetricTable.end(),
                                      [](const SimulationMetric& m) { return m.Has(kPacked); }));

static_assert(std::all_of(kSimulationMetricTable.begin(), kSimulationMetricTable.end(),
                          [](const SimulationMetric& m) { return m.Has(kPacked) == (m.set != nullptr); }),
              "a packed metric is set back by `set`; a derived one has none");

}  // namespace

std::span<const SimulationMetric> SimulationMetrics() { return kSimulationMetricTable; }

std::vector<SimulationMetric> SimulationMetricsWith(SimulationMetricUse use) {
  std::vector<SimulationMetric> metrics;
  for (const SimulationMetric& m : kSimulationMetricTable) {
    if (m.Has(use)) metrics.push_back(m);
  }
  return metrics;
}

std::vector<SweepMetric> SimulationSweepMetricsWith(SimulationMetricUse use) {
  std::vector<SweepMetric> metrics;
  for (const SimulationMetric& m : kSimulationMetricTable) {
    if (m.Has(use)) metrics.push_back(m.sweep_metric());
  }
  return metrics;
}

const SimulationMetric* FindSimulationMetric(const std::string& name) {
  for (const SimulationMetric& m : kSimulationMetricTable) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

size_t PackedSimulationResultSize() { return kPackedMetricCount; }

void PackSimulationResult(const SimulationResult& result, double* out) {
  for (const SimulationMetric& m : kSimulationMetricTable) {
    if (m.Has(kPacked)) *out++ = m.value(result);
  }
}

void UnpackSimulationResult(const double* packed, SimulationResult& result) {
  for (const SimulationMetric& m : kSimulationMetricTable) {
    if (m.Has(kPacked)) m.set(result, *packed++);
  }
}

}  // namespace famvr
