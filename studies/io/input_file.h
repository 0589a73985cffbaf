#pragma once
// Reading input files: every reader goes through ReadInputFile, so a folder, a
// missing file or an unreadable one is an InputError naming the path (exit 2),
// and every message quotes file contents through PrintableText (binary bytes
// escaped, never echoed raw to the terminal).

#include <cstddef>
#include <string>
#include <string_view>

namespace famvr {

/// Input files larger than this are refused (a result table or a study is far smaller).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;

/// The whole contents of the regular file `path`. Throws InputError naming it when
/// it does not exist, is a folder (or another non-regular file), is larger than
/// kMaxInputFileBytes or cannot be read.
std::string ReadInputFile(const std::string& path);

/// Throws InputError naming `path` (and `what`, e.g. "--actuator") unless it is an
/// existing regular file.
void RequireRegularFile(const std::string& path, std::string_view what = {});

/// `text` with every byte outside printable ASCII written as \xNN (and cut to
/// `max_chars` with "..."), for quoting file contents in messages.
std::string PrintableText(std::string_view text, std::size_t max_chars = 80);

}  // namespace famvr
