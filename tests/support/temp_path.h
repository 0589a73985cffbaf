#pragma once
// Temporary paths for tests: unique per process, removed at exit, never stale.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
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

/// A path unique to this process: ProcessTempRoot()/<prefix><name>. The first
/// request of a path in the process removes whatever is there, so a test never
/// reads a file of an earlier run; later requests of the same path return it as is.
inline std::string UniqueTempPath(const std::string& prefix, const std::string& name) {
  static std::mutex mutex;
  static std::set<std::string> handed_out;
  const std::string path = ProcessTempRoot() + "/" + prefix + name;
  const std::lock_guard<std::mutex> lock(mutex);
  if (handed_out.insert(path).second) std::filesystem::remove_all(path);
  return path;
}

}  // namespace famvr::testing
