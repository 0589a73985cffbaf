#pragma once
// Runs the famvr binary for CLI tests and captures stdout, stderr and the exit code.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace famvr::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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

/// Rows of a plain CSV file (no quoted commas), split at commas.
inline std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadWholeFile(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream cell_stream(line);
    for (std::string cell; std::getline(cell_stream, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

/// Runs `famvr ARGS` (a shell-quoted argument string) from the source folder.
inline RunResult RunFamvr(const std::string& args) {
  static int counter = 0;
  const std::string base = UniqueTempPath("famvr_cli_", std::to_string(counter++));
  const std::string command = std::string("cd '") + FAMVR_SOURCE_DIR + "' && '" + FAMVR_BINARY + "' " + args + " >'" +
                              base + ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadWholeFile(base + ".out");
  result.err = ReadWholeFile(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return result;
}

}  // namespace famvr::testing
