#include "studies/sweep/point_evaluation.h"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <stdexcept>

#include "base/input_error.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/json_path.h"
#include "studies/sweep/sweep_driver.h"

namespace famvr {

void SetStudyField(nlohmann::json& study, std::string_view path, nlohmann::json value) {
  nlohmann::json* trajectory =
      study.contains("trajectory") && study["trajectory"].is_object() ? &study["trajectory"] : nullptr;
  if (trajectory != nullptr) {
    if (path == "trajectory.range_deg" || path == "trajectory.center_deg") {
      trajectory->erase("theta_start_deg");
      trajectory->erase("theta_end_deg");
    } else if (path == "trajectory.theta_start_deg" || path == "trajectory.theta_end_deg") {
      trajectory->erase("range_deg");
      trajectory->erase("center_deg");
    }
  }
  SetJsonPath(study, path, std::move(value));
}

nlohmann::json StudyAtPoint(nlohmann::json study, const std::vector<std::string>& fields,
                            const std::vector<nlohmann::json>& values) {
  for (size_t j = 0; j < fields.size() && j < values.size(); ++j) SetStudyField(study, fields[j], values[j]);
  return study;
}

namespace {

// The scalar fields of a SimulationResult as doubles (exact: the integers are far below 2^53).
constexpr size_t kPackedFields = 20;

void Pack(const SimulationResult& r, double* out) {
  const double values[kPackedFields] = {r.efficiency,
                                        r.W_out_J,
                                        r.E_in_J,
                                        r.IAE_rad_s,
                                        r.max_abs_error_deg,
                                        static_cast<double>(r.switches_plus),
                                        static_cast<double>(r.switches_minus),
                                        static_cast<double>(r.reversals_plus),
                                        static_cast<double>(r.reversals_minus),
                                        static_cast<double>(r.max_units_plus),
                                        r.chatter ? 1.0 : 0.0,
                                        static_cast<double>(r.steps),
                                        r.simulated_time_s,
                                        r.initial_state.theta_rad,
                                        r.initial_state.omega_rad_per_s,
                                        r.final_state.theta_rad,
                                        r.final_state.omega_rad_per_s,
                                        r.mechanical_energy_change_J,
                                        static_cast<double>(r.unreachable_samples),
                                        static_cast<double>(r.pressure_solves)};
  std::copy(values, values + kPackedFields, out);
}

void Unpack(const double* v, SimulationResult& r) {
  r.efficiency = v[0];
  r.W_out_J = v[1];
  r.E_in_J = v[2];
  r.IAE_rad_s = v[3];
  r.max_abs_error_deg = v[4];
  r.switches_plus = static_cast<int>(v[5]);
  r.switches_minus = static_cast<int>(v[6]);
  r.reversals_plus = static_cast<int>(v[7]);
  r.reversals_minus = static_cast<int>(v[8]);
  r.max_units_plus = static_cast<int>(v[9]);
  r.chatter = v[10] != 0.0;
  r.steps = static_cast<long>(v[11]);
  r.simulated_time_s = v[12];
  r.initial_state.theta_rad = v[13];
  r.initial_state.omega_rad_per_s = v[14];
  r.final_state.theta_rad = v[15];
  r.final_state.omega_rad_per_s = v[16];
  r.mechanical_energy_change_J = v[17];
  r.unreachable_samples = static_cast<long>(v[18]);
  r.pressure_solves = static_cast<long>(v[19]);
}

}  // namespace

std::vector<SimulationResult> SimulateAll(const std::vector<SimulationConfig>& configs, int threads,
                                          bool across_ranks) {
  std::vector<SimulationResult> results(configs.size());
  const int thread_count = threads > 0 ? threads : DefaultSweepThreads();
  const bool distributed = across_ranks && MpiSession::distributed();
  const long rank = distributed ? MpiSession::rank() : 0;
  const long stride = distributed ? MpiSession::size() : 1;
  std::exception_ptr failure;
  const long n = static_cast<long>(configs.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(thread_count)
  for (long i = rank; i < n; i += stride) {
    try {
      results[i] = Simulate(configs[i]);
    } catch (const SimulationDomainError& e) {
#pragma omp critical(famvr_simulate_all_failure)
      if (!failure) {
        failure = std::make_exception_ptr(
            InputError("simulation " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " + e.what()));
      }
    } catch (...) {
#pragma omp critical(famvr_simulate_all_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (distributed) {
    // A failure on one rank is every rank's failure (no rank waits alone).
    if (MpiSession::MaxStatus(failure ? 1 : 0) != 0) {
      if (failure) std::rethrow_exception(failure);
      throw std::runtime_error("a simulation failed on another MPI rank");
    }
    std::vector<double> local;
    for (long i = rank; i < n; i += stride) {
      local.resize(local.size() + kPackedFields);
      Pack(results[i], local.data() + local.size() - kPackedFields);
    }
    const std::vector<double> all = MpiSession::AllGather(local);
    // Rank r contributed runs r, r + stride, ... in that order.
    size_t offset = 0;
    for (long r = 0; r < stride; ++r) {
      for (long i = r; i < n; i += stride) {
        if (r != rank) Unpack(all.data() + offset, results[i]);
        offset += kPackedFields;
      }
    }
    return results;
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace famvr
