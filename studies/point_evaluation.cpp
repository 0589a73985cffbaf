#include "studies/point_evaluation.h"

#include <omp.h>

#include <exception>

#include "studies/json_path.h"

namespace famvr {

void SetStudyField(nlohmann::json& study, std::string_view path, nlohmann::json value) {
  nlohmann::json* trajectory = study.contains("trajectory") && study["trajectory"].is_object() ? &study["trajectory"] : nullptr;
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

std::vector<SimulationResult> SimulateAll(const std::vector<SimulationConfig>& configs, int threads) {
  std::vector<SimulationResult> results(configs.size());
  const int thread_count = threads > 0 ? threads : omp_get_max_threads();
  std::exception_ptr failure;
  const long n = static_cast<long>(configs.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(thread_count)
  for (long i = 0; i < n; ++i) {
    try {
      results[i] = Simulate(configs[i]);
    } catch (...) {
#pragma omp critical(famvr_simulate_all_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace famvr
