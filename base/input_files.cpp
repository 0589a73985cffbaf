#include "base/input_files.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <system_error>

#include "base/input_error.h"

namespace famvr {

namespace {

namespace fs = std::filesystem;

struct Log {
  std::mutex mutex;
  std::vector<InputRead> reads;
  std::map<std::string, size_t> index;  ///< absolute path -> reads[i]
};

Log& TheLog() {
  static Log log;
  return log;
}

/// The replay map of FAMVR_REPLAY_INPUTS (read once per process): absolute path -> recorded copy.
const std::map<std::string, std::string>& ReplayMap() {
  static const std::map<std::string, std::string> map = [] {
    std::map<std::string, std::string> m;
    const char* file = std::getenv("FAMVR_REPLAY_INPUTS");
    if (file == nullptr || *file == '\0') return m;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(std::string("FAMVR_REPLAY_INPUTS ") + file + ": cannot open the replay list");
    std::string original, copy;
    while (std::getline(in, original, '\0') && std::getline(in, copy, '\0')) m[original] = copy;
    return m;
  }();
  return map;
}

}  // namespace

std::string ErrnoText(int error) { return std::error_code(error, std::generic_category()).message(); }

std::string Fnv1a64HexOf(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string AbsoluteInputPath(const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  const char* replay_cwd = std::getenv("FAMVR_REPLAY_CWD");
  if (replay_cwd != nullptr && *replay_cwd != '\0') return (fs::path(replay_cwd) / p).lexically_normal().string();
  std::error_code ec;
  const fs::path absolute = fs::absolute(p, ec);
  return (ec ? p : absolute).lexically_normal().string();
}

std::string InputPathToOpen(const std::string& path) {
  const auto& map = ReplayMap();
  if (map.empty()) return path;
  const auto it = map.find(AbsoluteInputPath(path));
  return it == map.end() ? path : it->second;
}

void NoteInputRead(const std::string& path, const std::string& bytes) {
  InputRead read;
  read.absolute = AbsoluteInputPath(path);
  read.given = path;
  read.bytes = bytes.size();
  read.fnv1a64 = Fnv1a64HexOf(bytes);
  read.has_content = bytes.size() <= kMaxLoggedInputBytes;
  if (read.has_content) read.content = bytes;
  Log& log = TheLog();
  const std::lock_guard lock(log.mutex);
  const auto it = log.index.find(read.absolute);
  if (it != log.index.end()) {
    log.reads[it->second] = std::move(read);  // read again: its latest bytes
    return;
  }
  log.index[read.absolute] = log.reads.size();
  log.reads.push_back(std::move(read));
}

std::vector<InputRead> InputsRead() {
  Log& log = TheLog();
  const std::lock_guard lock(log.mutex);
  return log.reads;
}

void ForgetInputsRead() {
  Log& log = TheLog();
  const std::lock_guard lock(log.mutex);
  log.reads.clear();
  log.index.clear();
}

void RequireNotAnInput(const std::string& output) {
  const std::string absolute = AbsoluteInputPath(output);
  Log& log = TheLog();
  const std::lock_guard lock(log.mutex);
  for (const InputRead& read : log.reads) {
    std::error_code ec;
    const bool same = read.absolute == absolute || fs::equivalent(fs::path(output), fs::path(read.absolute), ec);
    if (same) {
      throw InputError(output + ": would replace " + read.given +
                       ", a file this run read (an output never overwrites an input); write the output elsewhere "
                       "(another --out) or move the input");
    }
  }
}

}  // namespace famvr
