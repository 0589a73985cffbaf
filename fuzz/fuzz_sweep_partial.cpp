// libFuzzer target: the partial-results reader of `famvr sweep --resume`
// (studies/sweep/sweep_partial.h). The input is the file after a valid header
// of a 40-point, 3-metric shard 1/2; every point read back must be in the shard,
// below the total and carry the metric count.
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_support.h"
#include "studies/sweep/sweep_partial.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<famvr::SweepMetric> metrics{{"efficiency", famvr::SweepMetricKind::kReal},
                                                {"switches_plus", famvr::SweepMetricKind::kInteger},
                                                {"chatter", famvr::SweepMetricKind::kBoolean}};
  const famvr::SweepShard shard{1, 2};
  const size_t total = 40;
  const std::string header = famvr::PartialResultsHeader("fnv1a64:0123456789abcdef", shard, total, metrics);
  // Half the inputs start with the valid header (the interesting case), half are raw.
  std::string text;
  if (size > 0 && (data[0] & 1)) text = header;
  text.append(reinterpret_cast<const char*>(data) + (size > 0 ? 1 : 0), size > 0 ? size - 1 : 0);
  const std::string path =
      famvr::fuzz::WriteInput(reinterpret_cast<const uint8_t*>(text.data()), text.size(), "results.partial.csv");
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const auto rows = famvr::ReadPartialResults(path, header, shard, total, metrics.size());
    for (const auto& [point, values] : rows) {
      if (point >= total || !shard.Contains(point) || values.size() != metrics.size()) std::abort();
    }
  });
  return 0;
}
