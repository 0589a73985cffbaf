// libFuzzer target: simulation study files (studies/io/study_file.h) as
// `famvr simulate` reads them: read, resolve the actuator and arm references,
// expand the runs and validate each run's configuration (no simulation).
#include "fuzz/fuzz_support.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = famvr::fuzz::WriteInput(data, size, "studies/study.json");
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json resolved = famvr::ResolveStudyReferences(famvr::ReadJsonFile(path), path);
    for (const famvr::StudyRun& run : famvr::ExpandRuns(resolved, path)) {
      (void)famvr::ParseSimulationConfig(run.spec, path + " run " + run.name);
    }
  });
  return 0;
}
