#pragma once
// Evaluating a study at points of a parameter space: the one place where a
// point's field values are applied to a study and where many simulations run
// in parallel. Shared by `famvr sweep`, `famvr tune` and `famvr tune-csf`.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/simulator.h"

namespace famvr {

/// Sets a field of a resolved study by dotted path (studies/io/json_path.h). The
/// two trajectory forms exclude each other, so setting trajectory.range_deg or
/// trajectory.center_deg removes theta_start_deg / theta_end_deg, and setting
/// either of those removes range_deg / center_deg.
void SetStudyField(nlohmann::json& study, std::string_view path, nlohmann::json value);

/// The study with fields[j] set to values[j], in order.
nlohmann::json StudyAtPoint(nlohmann::json study, const std::vector<std::string>& fields,
                            const std::vector<nlohmann::json>& values);

/// Simulates every configuration, in parallel over `threads` OpenMP threads
/// (0: omp_get_max_threads()), dynamic schedule. Results are in input order and
/// bit-identical for any thread count (each run is independent and deterministic).
///
/// With `across_ranks` in an MPI run (studies/distributed/mpi_session.h) the call
/// is collective: every rank passes the same configurations, simulates every
/// size-th one from its rank on, and all ranks receive every result (every scalar
/// field, air and valve metrics included: PackSimulationResult of
/// studies/sweep/simulation_metrics.h; `transitions` only for the runs a rank
/// simulated itself), bit for bit
/// what one process computes. The tuner uses this so that every rank follows
/// the same optimizer path.
std::vector<SimulationResult> SimulateAll(const std::vector<SimulationConfig>& configs, int threads = 0,
                                          bool across_ranks = false);

}  // namespace famvr
