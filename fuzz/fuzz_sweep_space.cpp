// libFuzzer target: the sweep space parser (studies/sweep/sweep_space.h) as
// `famvr sweep` uses it: a sweep study file, read and resolved, its space parsed
// and every point's configuration built (ShardConfigs), nothing simulated.
// Configurations are built for spaces of at most 64 points (each one validates a
// whole study; the 1200 points of fig11.json take seconds under the sanitizers).
#include "fuzz/fuzz_support.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/simulation_sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = famvr::fuzz::WriteInput(data, size, "studies/sweep.json");
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json resolved = famvr::ResolveStudyReferences(famvr::ReadJsonFile(path), path);
    const famvr::SimulationSweepStudy study = famvr::ParseSimulationSweepStudy(resolved, path);
    if (study.space.size() <= 64) (void)famvr::ShardConfigs(study, famvr::SweepShard{});
  });
  return 0;
}
