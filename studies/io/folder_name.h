#pragma once
// Names that become file or folder names (a study's run names, a sweep study's variants).

#include <string>

namespace famvr {

/// A non-empty name of letters, digits, '_', '-' and '.', other than "." and "..": safe as
/// one path component on every platform (no separators, no traversal).
inline bool IsSafeFolderName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace famvr
