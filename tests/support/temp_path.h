#pragma once
// Temporary paths for tests: unique per process, removed at exit, never stale.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace famvr::testing {

/// This process's folder under the test temp folder, TempDir/famvr_test_<pid>:
/// created empty on first use and removed (with everything in it) when the process exits.
inline const std::string& ProcessTempRoot() {
  static const std::string root = [] {
    static std::string path = ::testing::TempDir() + "/famvr_test_" + std::to_string(::getpid());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    });
    return path;
  }();
  return root;
}

/// A path unique to this process: ProcessTempRoot()/<prefix><name>. The root is
/// created empty by the process, so nothing there comes from an earlier run.
inline std::string UniqueTempPath(const std::string& prefix, const std::string& name) {
  return ProcessTempRoot() + "/" + prefix + name;
}

}  // namespace famvr::testing
