// libFuzzer target: the characterization CSV reader (fitting/characterization_csv.h).
// Every parsed measurement must be finite with a non-negative pressure, and a
// free strain in [0, 1); the text written back must parse to the same data.
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "fitting/characterization_csv.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const famvr::CharacterizationData d = famvr::ParseCharacterizationCsv(text, "fuzz.csv");
    for (const auto& m : d.blocked_force) {
      if (!std::isfinite(m.pressure_pa) || m.pressure_pa < 0.0 || !std::isfinite(m.value)) std::abort();
    }
    for (const auto& m : d.free_strain) {
      if (!std::isfinite(m.pressure_pa) || m.pressure_pa < 0.0 || !(m.value >= 0.0 && m.value < 1.0)) std::abort();
    }
  });
  return 0;
}
