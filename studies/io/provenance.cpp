#include "studies/io/provenance.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "base/input_error.h"
#include "famvr_build_info.h"  // generated at build time (cmake/FamvrBuildInfo.cmake)

namespace famvr {

namespace {
std::vector<std::string>& CommandLineStore() {
  static std::vector<std::string> args;
  return args;
}
constexpr std::uintmax_t kMaxRecordedTextBytes = 4u << 20;
}  // namespace

void SetCommandLine(int argc, const char* const* argv) {
  std::vector<std::string>& args = CommandLineStore();
  args.assign(argv, argv + argc);
}

std::string FamvrVersion() { return FAMVR_BUILD_VERSION; }
std::string FamvrGitCommit() { return FAMVR_BUILD_GIT_COMMIT; }

std::string Fnv1a64Hex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

nlohmann::json Provenance(const nlohmann::json& inputs, const nlohmann::json& files) {
  std::error_code ec;
  const std::string cwd = std::filesystem::current_path(ec).string();
  return {{"famvr_version", FAMVR_BUILD_VERSION},
          {"git_commit", FAMVR_BUILD_GIT_COMMIT},
          {"git_tree_modified", FAMVR_BUILD_GIT_DIRTY != 0},
          {"command_line", CommandLineStore()},
          {"working_directory", cwd},
          {"inputs", inputs},
          {"files", files}};
}

nlohmann::json ProvenanceJsonFile(const std::string& path, const nlohmann::json& resolved) {
  return {{"path", path}, {"content", resolved}};
}

nlohmann::json ProvenanceTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the file to record it");
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  nlohmann::json record = {{"path", path}, {"bytes", bytes.size()}, {"fnv1a64", Fnv1a64Hex(bytes)}};
  if (bytes.size() <= kMaxRecordedTextBytes) record["content"] = bytes;
  return record;
}

}  // namespace famvr
