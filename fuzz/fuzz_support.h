#pragma once
// Shared by the libFuzzer targets of fuzz/ (issue 13): the input as a file in a
// folder unique to the process (the readers under test take paths), and the
// rule that bad input may only end in famvr's InputError.
//
// FAMVR_FUZZ_STRICT=0 in the environment lets any std::exception pass (to keep
// fuzzing past a known defect); by default an exception other than InputError
// aborts: the command line would report it as an internal error (exit 1).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "base/input_error.h"

namespace famvr::fuzz {

/// A folder of this process under the system temporary folder, removed at exit,
/// holding `studies/` (where study inputs are written) and `data` (a link to the
/// project's data/), so the shipped studies' "../data/latex_fam.json" resolve.
inline const std::filesystem::path& ProcessFolder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path p =
        std::filesystem::temp_directory_path() / ("famvr_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p / "studies");
    std::error_code ignored;
    std::filesystem::create_directory_symlink(std::filesystem::path(FAMVR_SOURCE_DIR) / "data", p / "data", ignored);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("famvr_fuzz_" + std::to_string(::getpid())),
                                  ignored);
    });
    return p;
  }();
  return folder;
}

/// Writes the input to ProcessFolder()/name and returns the path.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path path = ProcessFolder() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

inline bool Strict() {
  static const bool strict = [] {
    const char* v = std::getenv("FAMVR_FUZZ_STRICT");
    return v == nullptr || std::string(v) != "0";
  }();
  return strict;
}

/// Runs `body`; InputError is the expected outcome of bad input, anything else
/// aborts (in strict mode) with the exception's type and message.
template <typename Body>
void ExpectOnlyInputErrors(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    if (Strict()) {
      std::fprintf(stderr, "famvr fuzz: not an InputError: %s: %s\n", typeid(e).name(), e.what());
      std::abort();
    }
  }
}

}  // namespace famvr::fuzz
