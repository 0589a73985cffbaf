#include "studies/io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <system_error>

#include "base/input_error.h"
#include "base/input_files.h"

namespace famvr {

namespace {

// Registry of temporaries, readable from a signal handler: fixed slots, no allocation.
constexpr int kSlots = 64;
constexpr size_t kMaxPath = 4096;
char g_paths[kSlots][kMaxPath];
std::atomic<int> g_state[kSlots];  // 0 free, 1 being filled, 2 registered

void RemoveTemporariesAndReraise(int signal_number) {
  for (int i = 0; i < kSlots; ++i) {
    if (g_state[i].load() == 2) ::unlink(g_paths[i]);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

}  // namespace

void InstallTemporaryFileCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction current {};
      if (::sigaction(signal_number, nullptr, &current) != 0 || current.sa_handler != SIG_DFL) continue;
      struct sigaction action {};
      action.sa_handler = RemoveTemporariesAndReraise;
      sigemptyset(&action.sa_mask);
      ::sigaction(signal_number, &action, nullptr);
    }
  });
}

PendingTemporaryFile::PendingTemporaryFile(const std::string& path) {
  if (path.size() >= kMaxPath) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      g_state[i].store(2);
      slot_ = i;
      return;
    }
  }
}

PendingTemporaryFile::~PendingTemporaryFile() {
  if (slot_ >= 0) g_state[slot_].store(0);
}

void EnsureDirectory(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir + ": is a file, expected a folder");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create folder: " + ec.message());
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  WriteFileAtomicallyWith(path, [&contents](std::ostream& out) {
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  });
}

void WriteFileAtomicallyWith(const std::string& path, const std::function<void(std::ostream&)>& write) {
  InstallTemporaryFileCleanup();
  RequireNotAnInput(path);  // the one output-path check: an output never replaces a file this run read
  const std::filesystem::path target(path);
  if (target.has_parent_path()) EnsureDirectory(target.parent_path().string());
  std::error_code status_ec;
  if (std::filesystem::is_directory(target, status_ec)) throw InputError(path + ": is a folder, expected a file");
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const PendingTemporaryFile pending(temporary);
  {
    errno = 0;
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write file: " + ErrnoText(errno != 0 ? errno : EIO));
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(temporary.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(temporary.c_str());
      throw InputError(path + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace famvr
