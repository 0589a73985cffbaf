#pragma once
// Names that become file or folder names (a study's run names, a sweep study's variants).

#include <cstddef>
#include <string>

namespace famvr {

/// The longest name: a path component holds 255 bytes, and the files named by a run add a suffix
/// (".csv", an atomic write's ".tmp.PID"), so a longer name would fail only when its first file is
/// written, after the simulation (issue 29).
inline constexpr std::size_t kMaxFolderNameLength = 200;

/// What IsSafeFolderName accepts, for messages.
inline const char* kSafeFolderNameRule = "may use only letters, digits, '_', '-' and '.' (at most 200 of them)";

/// A non-empty name of letters, digits, '_', '-' and '.', other than "." and "..", at most
/// kMaxFolderNameLength long: safe as one path component on every platform (no separators, no
/// traversal, no name too long for the file system).
inline bool IsSafeFolderName(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.size() > kMaxFolderNameLength) return false;
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace famvr
