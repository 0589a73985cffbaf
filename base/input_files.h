#pragma once
// The files a run read (issue 29): every reader of famvr (ReadInputFile of studies/io, ReadCsvFile
// here) notes each file it read, with its bytes, so that
// - every output's provenance lists every file the run read (the study, the actuator files a
//   bundle lists, a sweep's points_file, a characterization CSV, ...), and `famvr rerun` can
//   repeat the run from the record alone;
// - no output replaces an input: RequireNotAnInput, called by the one file writer, refuses to
//   write over a file this run read (`sweep --out .` in the folder of its points_file results.csv);
// - a rerun replays the recorded contents: with FAMVR_REPLAY_INPUTS set (by `famvr rerun`, to a
//   file of NUL-separated pairs "absolute path", "path of the recorded copy"), InputPathToOpen
//   returns the recorded copy of a file the original run read; relative paths are taken from
//   FAMVR_REPLAY_CWD (the recorded working folder), so the replay does not depend on it existing.
//
// The log is per process and reset by the command layer at the start of each command run.

#include <cstddef>
#include <string>
#include <vector>

namespace famvr {

/// One file read: its absolute path (lexically normal), the path as given, and its bytes (kept up
/// to kMaxLoggedInputBytes; larger files keep their size and hash only).
struct InputRead {
  std::string absolute;
  std::string given;
  std::size_t bytes = 0;
  std::string fnv1a64;
  bool has_content = false;
  std::string content;
};

inline constexpr std::size_t kMaxLoggedInputBytes = std::size_t{4} << 20;

/// The file to open for `path`: the recorded copy when a rerun replays this run's inputs and the
/// original run read `path`, else `path` itself.
std::string InputPathToOpen(const std::string& path);

/// `path` absolute and lexically normal (relative paths from FAMVR_REPLAY_CWD during a replay, else
/// from the current folder).
std::string AbsoluteInputPath(const std::string& path);

/// Notes that this run read `path` (as given) with these bytes.
void NoteInputRead(const std::string& path, const std::string& bytes);

/// The files read since the last ForgetInputsRead, in order of first reading (one entry per file).
std::vector<InputRead> InputsRead();

/// Starts a new run's log.
void ForgetInputsRead();

/// Throws InputError "<output>: would replace <input>, an input of this run ..." when `output` is a
/// file this run read (the same absolute path, or the same file through another name: a link, "."
/// for the folder, ...).
void RequireNotAnInput(const std::string& output);

/// FNV-1a 64 of bytes as 16 hex digits.
std::string Fnv1a64HexOf(const std::string& bytes);

/// "No such file or directory" for errno `error` (strerror, thread-safe).
std::string ErrnoText(int error);

}  // namespace famvr
