// libFuzzer target: what `famvr merge` reads (studies/sweep/sweep_results.h):
// a shard folder's results.json, read back and merged with itself split by
// point parity (two disjoint parts) and alone. A table that reads back must
// merge or be refused with an InputError, and merging its parts must give its rows.
#include <cstdlib>
#include <filesystem>

#include "fuzz/fuzz_support.h"
#include "studies/sweep/sweep_results.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path dir = famvr::fuzz::ProcessFolder() / "shard";
  std::filesystem::create_directories(dir);
  const std::string name = "shard/results.json";
  famvr::fuzz::WriteInput(data, size, name);
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const famvr::SweepTable table = famvr::ReadSweepTable(dir.string());
    const famvr::SweepTable alone = famvr::MergeSweepTables({table}, {"shard"});
    (void)alone;
    if (table.shard.count == 1) {
      famvr::SweepTable even = table, odd = table;
      even.rows.clear();
      odd.rows.clear();
      for (const famvr::SweepRow& row : table.rows) (row.point % 2 == 0 ? even : odd).rows.push_back(row);
      even.shard = {0, 2};
      odd.shard = {1, 2};
      const famvr::SweepTable joined = famvr::MergeSweepTables({even, odd}, {"even", "odd"});
      if (joined.rows.size() != table.rows.size()) std::abort();
    }
  });
  return 0;
}
