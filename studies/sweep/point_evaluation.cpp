#include "studies/sweep/point_evaluation.h"

#include <omp.h>

#include <exception>
#include <stdexcept>

#include "base/input_error.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/json_path.h"
#include "studies/sweep/simulation_metrics.h"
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
    // Every scalar field of a result (studies/sweep/simulation_metrics.h: kPacked).
    const size_t packed = PackedSimulationResultSize();
    std::vector<double> local;
    for (long i = rank; i < n; i += stride) {
      local.resize(local.size() + packed);
      PackSimulationResult(results[i], local.data() + local.size() - packed);
    }
    const std::vector<double> all = MpiSession::AllGather(local);
    // Rank r contributed runs r, r + stride, ... in that order.
    size_t offset = 0;
    for (long r = 0; r < stride; ++r) {
      for (long i = r; i < n; i += stride) {
        if (r != rank) UnpackSimulationResult(all.data() + offset, results[i]);
        offset += packed;
      }
    }
    return results;
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace famvr
