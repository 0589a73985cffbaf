// SimulateAll across MPI ranks (studies/sweep/point_evaluation.h) with compressible air and
// valves: every rank receives every run's metrics (studies/sweep/simulation_metrics.h, air and
// valve metrics included) bit for bit as one process computes them. Run as a plain test (one
// process) and under mpirun with 2 ranks (tests/studies/sweep/CMakeLists.txt).

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "studies/distributed/mpi_session.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_metrics.h"
#include "studies/sweep/simulation_sweep.h"

namespace famvr {
namespace {

TEST(SimulateAllRanks, EveryRankGetsEveryMetricOfAirValveRuns) {
  const std::string file = std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11_air.json";
  const SimulationSweepStudy study = LoadSimulationSweepStudy(file);
  std::vector<SimulationConfig> configs;
  for (const char* scheme : {"batch", "orderly", "semu"}) {
    const nlohmann::json point =
        StudyAtPoint(study.base, {"scheme", "trajectory.duration_s", "trajectory.hold_after_s"}, {scheme, 0.4, 0.3});
    configs.push_back(ParseSimulationConfig(point, file));
  }
  const std::vector<SimulationResult> all = SimulateAll(configs, 1, /*across_ranks=*/true);
  ASSERT_EQ(all.size(), configs.size());
  for (size_t i = 0; i < configs.size(); ++i) {
    const SimulationResult direct = Simulate(configs[i]);
    ASSERT_TRUE(std::isfinite(direct.air_mass_drawn_kg)) << i;
    for (const SimulationMetric& m : SimulationMetrics()) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(m.value(all[i])), std::bit_cast<std::uint64_t>(m.value(direct)))
          << "run " << i << " metric " << m.name << " on rank " << MpiSession::rank() << " of " << MpiSession::size()
          << ": " << m.value(all[i]) << " vs " << m.value(direct);
    }
  }
}

}  // namespace
}  // namespace famvr

int main(int argc, char** argv) {
  famvr::MpiSessionGuard mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (!famvr::MpiSession::is_root()) {
    // One report, from rank 0; the other ranks still fail the job through their exit code.
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
        ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  }
  return RUN_ALL_TESTS();
}
