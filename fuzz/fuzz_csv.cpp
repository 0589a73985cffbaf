// libFuzzer target: the one CSV reader and cell writer (base/csv.h). Bad input may only end in
// InputError; every text the reader accepts, written back record by record with CsvRow, must
// read back to the same cells (with the first byte choosing the separator: ',' or detected).
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "base/csv.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const char separator = (data[0] & 1) ? famvr::CsvReader::kDetectSeparator : ',';
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    famvr::CsvReader reader(text, "fuzz.csv", separator);
    std::vector<std::vector<std::string>> rows;
    famvr::CsvRecord record;
    while (reader.Next(&record)) {
      if (record.cells.empty() || record.line < 1 || record.line > reader.lines_read()) std::abort();
      rows.push_back(record.cells);
    }
    std::string written;
    for (const auto& row : rows) famvr::AppendCsvRow(written, row);
    std::vector<std::vector<std::string>> again;
    for (const famvr::CsvRecord& r : famvr::ParseCsvRecords(written, "written.csv")) again.push_back(r.cells);
    if (again != rows) std::abort();
  });
  return 0;
}
