#include "studies/io/provenance.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "base/input_error.h"
#include "base/input_files.h"
#include "famvr_build_info.h"  // generated at build time (cmake/FamvrBuildInfo.cmake)
#include "studies/io/input_file.h"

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

std::string Fnv1a64Hex(const std::string& bytes) { return Fnv1a64HexOf(bytes); }

namespace {

bool IsValidUtf8(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    const int length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > text.size()) return false;
    for (int k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return false;
    }
    i += length;
  }
  return true;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

nlohmann::json FilesReadRecord() {
  nlohmann::json list = nlohmann::json::array();
  for (const InputRead& read : InputsRead()) {
    nlohmann::json r = {
        {"path", read.absolute}, {"given", read.given}, {"bytes", read.bytes}, {"fnv1a64", read.fnv1a64}};
    if (read.has_content) {
      if (IsValidUtf8(read.content)) {
        r["content"] = read.content;
      } else {
        r["content_base64"] = Base64(read.content);
      }
    }
    list.push_back(std::move(r));
  }
  return list;
}

}  // namespace

nlohmann::json Provenance(const nlohmann::json& inputs, const nlohmann::json& files) {
  std::error_code ec;
  const std::string cwd = std::filesystem::current_path(ec).string();
  return {{"famvr_version", FAMVR_BUILD_VERSION},
          {"git_commit", FAMVR_BUILD_GIT_COMMIT},
          {"git_tree_modified", FAMVR_BUILD_GIT_DIRTY != 0},
          {"command_line", CommandLineStore()},
          {"working_directory", cwd},
          {"inputs", inputs},
          {"files", files},
          {"files_read", FilesReadRecord()}};
}

nlohmann::json ProvenanceJsonFile(const std::string& path, const nlohmann::json& resolved) {
  return {{"path", path}, {"content", resolved}};
}

nlohmann::json ProvenanceTextFile(const std::string& path) {
  const std::string bytes = ReadInputFile(path);
  nlohmann::json record = {{"path", path}, {"bytes", bytes.size()}, {"fnv1a64", Fnv1a64Hex(bytes)}};
  if (bytes.size() <= kMaxRecordedTextBytes) record["content"] = bytes;
  return record;
}

std::string Unbase64(std::string_view text) {
  std::string out;
  std::uint32_t n = 0;
  int bits = 0;
  for (char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) continue;
    n = (n << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((n >> bits) & 0xFF);
    }
  }
  return out;
}

}  // namespace famvr
