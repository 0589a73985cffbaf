#include "studies/io/install_paths.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "base/input_error.h"

namespace famvr {

namespace fs = std::filesystem;

std::string ExecutablePath() {
  std::vector<char> buffer(4096);
  const ssize_t n = readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
  if (n <= 0) return "";
  return std::string(buffer.data(), static_cast<size_t>(n));
}

namespace {

/// The file (executable or shared object) this function was loaded from; "" if unknown.
std::string ThisSharedObjectPath() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ThisSharedObjectPath), &info) == 0 || info.dli_fname == nullptr) return "";
  return fs::weakly_canonical(info.dli_fname).string();
}

/// `what` is "data" or "studies"; `marker` a file that must be inside.
std::string FindShareFolder(const char* environment_variable, const std::string& what, const std::string& marker,
                            bool throw_when_missing) {
  if (const char* env = std::getenv(environment_variable); env != nullptr && *env != '\0') {
    if (throw_when_missing && !fs::is_directory(env)) {
      throw InputError(std::string(environment_variable) + "=\"" + env + "\" is not a folder");
    }
    return fs::path(env).lexically_normal().string();
  }
  std::string searched;
  // From the executable (famvr) and from the shared object holding this code (the Python module,
  // whose host executable is python3): each has share/famvr/ at most four folders up.
  for (const std::string& binary : {ExecutablePath(), ThisSharedObjectPath()}) {
    if (binary.empty()) continue;
    fs::path dir = fs::path(binary).parent_path();
    for (int level = 0; level <= 4 && !dir.empty(); ++level) {
      const fs::path candidate = dir / "share" / "famvr" / what;
      if (fs::exists(candidate / marker)) return candidate.lexically_normal().string();
      searched += (searched.empty() ? "" : ", ") + candidate.string();
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
  }
  if (!throw_when_missing) return std::string("$") + environment_variable;
  throw InputError("cannot find famvr's " + what + " folder (searched " + (searched.empty() ? "nothing" : searched) +
                   "); set " + environment_variable + " to the folder holding " + marker);
}

}  // namespace

std::string DataDirectory() { return FindShareFolder("FAMVR_DATA_DIR", "data", "arm.json", true); }

std::string StudiesDirectory() { return FindShareFolder("FAMVR_STUDIES_DIR", "studies", "fig10.json", true); }

std::string ReportsDirectory() { return FindShareFolder("FAMVR_REPORTS_DIR", "reports", "plot.py", true); }

std::string DataDirectoryOrHint() { return FindShareFolder("FAMVR_DATA_DIR", "data", "arm.json", false); }

std::string StudiesDirectoryOrHint() { return FindShareFolder("FAMVR_STUDIES_DIR", "studies", "fig10.json", false); }

}  // namespace famvr
