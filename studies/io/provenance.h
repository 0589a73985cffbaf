#pragma once
// Provenance of every output (issue 17): each command's JSON records, under "provenance",
// the famvr version, the git commit of the build (generated at build time, so it is the
// commit actually compiled, not the one at configure time), the command line, the working
// folder and the fully resolved inputs, so `famvr rerun DIR` can repeat the result from
// the record alone. One line per command:
//
//   summary["provenance"] = Provenance({{"study", resolved_runs}},
//                                      {{"--study", ProvenanceJsonFile(o.study_file, resolved_study)}});
//
// `inputs` holds whatever the command resolved (study after overrides, actuator, arm,
// settings); `files` maps each input-file flag of the command to the file's record
// ({"path", "content"}: the resolved JSON, or the text of a small text file, with its
// FNV-1a 64), which `famvr rerun` writes to a temporary file and passes instead of the
// original path.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace famvr {

/// Called once by main(): the command line that every output records.
void SetCommandLine(int argc, const char* const* argv);

/// {"famvr_version", "git_commit", "git_tree_modified", "command_line": [...],
///  "working_directory", "inputs", "files", "files_read"}: "files_read" lists every file the run
/// read (base/input_files.h), [{"path" (absolute), "given", "bytes", "fnv1a64", "content" (UTF-8
/// text) or "content_base64" (other bytes); no content beyond 4 MiB}], which `famvr rerun` replays.
nlohmann::json Provenance(const nlohmann::json& inputs, const nlohmann::json& files = nlohmann::json::object());

/// Where a command whose output is one file that is not JSON (synthesize-characterization's CSV,
/// export's MAT-file) writes its record (summary and provenance): FILE.json beside FILE.
inline std::string OutputRecordPath(const std::string& output_file) { return output_file + ".json"; }

/// A JSON input as the command resolved it: {"path", "content"}.
nlohmann::json ProvenanceJsonFile(const std::string& path, const nlohmann::json& resolved);
/// A text input (e.g. a characterization CSV): {"path", "bytes", "fnv1a64", "content"}; the
/// content is kept up to 4 MiB (larger files are identified by size and hash only).
nlohmann::json ProvenanceTextFile(const std::string& path);

/// The bytes of a "files_read" entry's "content_base64".
std::string Unbase64(std::string_view text);

/// FNV-1a 64 of bytes as 16 hex digits.
std::string Fnv1a64Hex(const std::string& bytes);

/// The famvr version and git commit of this build.
std::string FamvrVersion();
std::string FamvrGitCommit();

}  // namespace famvr
