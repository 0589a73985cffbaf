#include "studies/io/input_file.h"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "base/input_error.h"
#include "base/input_files.h"

namespace famvr {

void RequireRegularFile(const std::string& path, std::string_view what) {
  const std::string who = what.empty() ? path : std::string(what) + " " + path;
  const std::string open = InputPathToOpen(path);
  std::error_code ec;
  const auto status = std::filesystem::status(open, ec);
  // The system's reason (a loop of links, no permission, ...): "no such file" only when it is that.
  if (ec && ec != std::errc::no_such_file_or_directory) throw InputError(who + ": cannot open: " + ec.message());
  if (ec || !std::filesystem::exists(status)) throw InputError(who + ": cannot open: no such file");
  if (std::filesystem::is_directory(status)) throw InputError(who + ": cannot open: is a folder, expected a file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(who + ": cannot open: not a regular file");
}

std::string ReadInputFile(const std::string& path) {
  RequireRegularFile(path);
  const std::string open = InputPathToOpen(path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(open, ec);
  if (ec) throw InputError(path + ": cannot read file: " + ec.message());
  if (size > kMaxInputFileBytes) {
    throw InputError(path + ": file of " + std::to_string(size) + " bytes is larger than the limit of " +
                     std::to_string(kMaxInputFileBytes) + " bytes for an input file");
  }
  errno = 0;
  std::ifstream in(open, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file: " + ErrnoText(errno != 0 ? errno : EIO));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  NoteInputRead(path, s.str());
  return s.str();
}

std::string PrintableText(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", byte);
      out += hex;
    }
  }
  return out;
}

}  // namespace famvr
