#pragma once
// Runs the famvr binary for CLI tests and captures stdout, stderr and the exit code.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/temp_path.h"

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

/// A famvr result JSON without its "provenance" (the command line and folders differ between
/// runs that must otherwise be identical: threads, ranks, shards, resumes), dumped as text.
inline std::string JsonWithoutProvenance(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(ReadWholeFile(path));
  j.erase("provenance");
  return j.dump(1);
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
