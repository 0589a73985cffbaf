// libFuzzer target: the recording reader of the identification (fitting/recording_csv.h,
// docs/model.md section 18). Bad input may only end in InputError. A parsed recording must hold
// its invariants: 1..N MUs, times finite and strictly increasing, angles finite, pressures finite
// and above -1 atm, one line number per sample, the extra columns as long as the samples, a
// finite non-negative noise floor, and Pressure() >= 0 everywhere (the force's input).
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "fitting/recording_csv.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const famvr::Recording r = famvr::ParseRecordingCsv(text, "fuzz.csv");
    const size_t n = r.samples();
    if (r.units < 1 || r.theta_rad.size() != n || r.line.size() != n) std::abort();
    if (r.pressure_pa.size() != n * 2 * static_cast<size_t>(r.units)) std::abort();
    if (!std::isfinite(r.pressure_floor_pa) || r.pressure_floor_pa < 0.0) std::abort();
    for (size_t k = 0; k < n; ++k) {
      if (!std::isfinite(r.t_s[k]) || !std::isfinite(r.theta_rad[k])) std::abort();
      if (k > 0 && !(r.t_s[k] > r.t_s[k - 1])) std::abort();
      for (int j = 0; j < 2 * r.units; ++j) {
        const double p = r.Pressure(k, j);
        if (!std::isfinite(p) || p < 0.0) std::abort();
        if (!(r.pressure_pa[k * 2 * r.units + j] >= -101325.0)) std::abort();
      }
    }
    for (const auto& column : r.extra_values) {
      if (column.size() != n) std::abort();
    }
    if (r.extra_values.size() != r.extra_columns.size()) std::abort();
  });
  return 0;
}
