#pragma once
// The metrics of one closed-loop simulation (SimulationResult, core/simulator.h), declared
// once: name with its unit, kind, accessor, and where each is used. Every list of metrics in
// studies/ is derived from this table:
//   - `famvr sweep`'s result columns (SimulationSweepMetrics, studies/sweep/simulation_sweep.h),
//     with the air and valve columns for a fluid/valve study;
//   - `famvr gsa`'s result columns and the outputs a gsa study may analyze (studies/gsa/);
//   - the packing of a SimulationResult into doubles that SimulateAll sends between MPI ranks
//     (studies/sweep/point_evaluation.h): every scalar field of the result struct.
//
//   for (const SimulationMetric& m : SimulationMetrics())
//     if (m.Has(kSweepColumn)) row.push_back(m.value(result));
//
// A field added to SimulationResult must be added here (kPacked, with `set`), or an MPI run
// loses it; tests/studies/sweep/test_simulation_metrics.cpp fails until it is.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/sweep/sweep_results.h"

namespace famvr {

/// Where a metric is used (bit flags of SimulationMetric::uses).
enum SimulationMetricUse : unsigned {
  /// A scalar field of SimulationResult, packed exactly (PackSimulationResult) by `value` and
  /// restored by `set`.
  kPacked = 1u << 0,
  kSweepColumn = 1u << 1,       ///< a results column of every simulation sweep
  kSweepFluidColumn = 1u << 2,  ///< a results column of a sweep with fluid/valve models (X5-X10)
  kGsaColumn = 1u << 3,         ///< a results column of a gsa simulation study
  kGsaOutput = 1u << 4,         ///< an output a gsa study may analyze ("outputs")
  /// A results column of a sweep whose MUs resist in compression (docs/model.md section 17)
  kSweepResistiveColumn = 1u << 5,
  /// A results column and an output of a gsa study whose MUs resist in compression (section 17),
  /// or whose factors set a resistive parameter or the mounting
  kGsaResistiveColumn = 1u << 6,
};

struct SimulationMetric {
  const char* name;  ///< column name with its unit, e.g. "IAE_rad_s"
  SweepMetricKind kind;
  unsigned uses;  ///< SimulationMetricUse flags
  /// The metric of a result as a double (integers exactly, a boolean as 0 / 1).
  double (*value)(const SimulationResult&);
  /// For kPacked: sets the field from what `value` gave (the exact inverse); else nullptr.
  void (*set)(SimulationResult&, double);

  constexpr bool Has(SimulationMetricUse use) const { return (uses & use) != 0; }
  SweepMetric sweep_metric() const { return {name, kind}; }
};

/// Every metric, in the order of every column list derived from it.
std::span<const SimulationMetric> SimulationMetrics();

/// The metrics that have `use`, in table order.
std::vector<SimulationMetric> SimulationMetricsWith(SimulationMetricUse use);
/// The same as SweepMetric columns (name and kind).
std::vector<SweepMetric> SimulationSweepMetricsWith(SimulationMetricUse use);
/// The metric named `name`; nullptr when there is none.
const SimulationMetric* FindSimulationMetric(const std::string& name);

/// Doubles per packed result: the kPacked metrics (every scalar field of SimulationResult).
size_t PackedSimulationResultSize();
/// Writes the kPacked metrics of `result` to out[0 .. PackedSimulationResultSize()), in table order.
void PackSimulationResult(const SimulationResult& result, double* out);
/// Sets the scalar fields of `result` from PackSimulationResult's values (bit for bit; the
/// transitions list is not packed and stays as it is).
void UnpackSimulationResult(const double* packed, SimulationResult& result);

}  // namespace famvr
