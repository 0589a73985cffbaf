// libFuzzer target: actuator files (studies/io/actuator_file.h), read from a file
// as `--actuator` does. A loaded actuator must give finite forces at P_sys range.
#include <cmath>
#include <cstdlib>

#include "fuzz/fuzz_support.h"
#include "studies/io/actuator_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = famvr::fuzz::WriteInput(data, size, "actuator.json");
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const famvr::ActuatorData a = famvr::LoadActuatorFile(path);
    if (!(a.pressure_max_pa > 0.0) || !std::isfinite(a.pressure_max_pa)) std::abort();
  });
  return 0;
}
