// libFuzzer target: plant files (studies/io/arm_file.h), read from a file.
#include <cmath>
#include <cstdlib>

#include "fuzz/fuzz_support.h"
#include "studies/io/arm_file.h"
#include "studies/io/json_fields.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = famvr::fuzz::WriteInput(data, size, "arm.json");
  famvr::fuzz::ExpectOnlyInputErrors([&] {
    const famvr::ArmData a = famvr::LoadArmFile(path);
    if (!std::isfinite(a.arm.inertia_kg_m2()) || !(a.arm.inertia_kg_m2() > 0.0)) std::abort();
  });
  return 0;
}
