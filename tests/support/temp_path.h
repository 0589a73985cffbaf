#pragma once
// Temporary paths for tests: unique per process, removed at exit, never stale.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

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

/// A fixture with an empty folder of its own for each test, UniqueTempPath(prefix, the test's name),
/// removed after the test; Write puts a JSON value (a study, an actuator) there as a file.
class TempFolderTest : public ::testing::Test {
 protected:
  explicit TempFolderTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = UniqueTempPath(prefix_, ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string Write(const std::string& name, const nlohmann::json& value) const {
    std::ofstream(Path(name)) << value.dump(2);
    return Path(name);
  }
  std::string dir_;

 private:
  std::string prefix_;
};

}  // namespace famvr::testing
