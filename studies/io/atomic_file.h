#pragma once
// Files written so that an interrupted run never leaves a half-written result.

#include <functional>
#include <iosfwd>
#include <string>

namespace famvr {

/// Writes `contents` to `path` through a temporary file in the same folder and
/// a rename, so readers see the old file or the complete new one. Refuses (InputError naming
/// both) to replace a file this run read (RequireNotAnInput, base/input_files.h). Creates the
/// parent folders. Throws InputError naming the path on failure. The temporary
/// is removed on error and, through the handlers of InstallTemporaryFileCleanup,
/// when SIGINT, SIGTERM or SIGHUP ends the process while it is written.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// The same, with the contents streamed by `write` into the temporary file (a large
/// table is written row by row, never held as one string). An exception thrown by
/// `write` removes the temporary and propagates; the old file stays in place.
void WriteFileAtomicallyWith(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Creates `dir` and its parents; throws InputError naming it on failure.
void EnsureDirectory(const std::string& dir);

/// Installs (once) handlers for SIGINT, SIGTERM and SIGHUP, where their action is the
/// default, that unlink every registered temporary file and then end the process by
/// the same signal. WriteFileAtomically calls it; async-signal-safe (unlink only).
void InstallTemporaryFileCleanup();

/// Registers a temporary file for removal by those handlers while it exists.
class PendingTemporaryFile {
 public:
  explicit PendingTemporaryFile(const std::string& path);
  ~PendingTemporaryFile();
  PendingTemporaryFile(const PendingTemporaryFile&) = delete;
  PendingTemporaryFile& operator=(const PendingTemporaryFile&) = delete;

 private:
  int slot_ = -1;  ///< -1 when the registry was full (the file is then only removed on errors)
};

}  // namespace famvr
