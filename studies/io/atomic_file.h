#pragma once
// Files written so that an interrupted run never leaves a half-written result.

#include <string>

namespace famvr {

/// Writes `contents` to `path` through a temporary file in the same folder and
/// a rename, so readers see the old file or the complete new one. Creates the
/// parent folders. Throws InputError naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Creates `dir` and its parents; throws InputError naming it on failure.
void EnsureDirectory(const std::string& dir);

}  // namespace famvr
