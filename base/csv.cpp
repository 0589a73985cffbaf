#include "base/csv.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "base/input_error.h"
#include "base/input_files.h"

namespace famvr {

namespace {

bool IsLineEnd(char c) { return c == '\n' || c == '\r'; }

/// Invisible or space-like code points a spreadsheet may leave in a cell.
bool IsInvisible(char32_t cp) {
  return (cp >= 0x80 && cp <= 0x9F) || cp == 0xA0 || cp == 0xAD || cp == 0x34F || cp == 0x61C || cp == 0x115F ||
         cp == 0x1160 || cp == 0x17B4 || cp == 0x17B5 || cp == 0x180E || (cp >= 0x2000 && cp <= 0x200F) ||
         (cp >= 0x2028 && cp <= 0x202F) || (cp >= 0x205F && cp <= 0x206F) || cp == 0x3000 || cp == 0x3164 ||
         cp == 0xFEFF || cp == 0xFFA0 || (cp >= 0xFFF9 && cp <= 0xFFFB);
}

}  // namespace

CsvReader::CsvReader(std::string_view text, std::string source, char separator)
    : text_(text), source_(std::move(source)), separator_(separator) {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte-order mark
}

void CsvReader::Fail(int line, size_t at, const std::string& message) const {
  // The physical line holding text_[at].
  size_t begin = at;
  while (begin > 0 && !IsLineEnd(text_[begin - 1])) --begin;
  size_t end = at;
  while (end < text_.size() && !IsLineEnd(text_[end])) ++end;
  ThrowCsvError(source_, line, message + " (line: \"" + EscapeInvisible(text_.substr(begin, end - begin)) + "\")");
}

char CsvReader::DetectSeparator(size_t from) const {
  bool quoted = false, semicolon = false, tab = false;
  for (size_t i = from; i < text_.size(); ++i) {
    const char c = text_[i];
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (IsLineEnd(c)) break;
    if (c == ',') return ',';
    semicolon = semicolon || c == ';';
    tab = tab || c == '\t';
  }
  return semicolon ? ';' : tab ? '\t' : ',';
}

size_t CsvReader::SkipLineEnd(size_t at) {
  ++line_;
  if (at >= text_.size()) return at;
  return at + (text_[at] == '\r' && at + 1 < text_.size() && text_[at + 1] == '\n' ? 2 : 1);
}

bool CsvReader::Next(CsvRecord* record) {
  const size_t n = text_.size();
  while (pos_ < n) {
    // A blank line or a comment: skipped whole.
    size_t i = pos_;
    while (i < n && (text_[i] == ' ' || text_[i] == '\t')) ++i;
    if (i == n || IsLineEnd(text_[i]) || text_[i] == '#') {
      while (i < n && !IsLineEnd(text_[i])) ++i;
      pos_ = SkipLineEnd(i);
      continue;
    }
    if (separator_ == kDetectSeparator) separator_ = DetectSeparator(pos_);

    const size_t begin = pos_;
    const int first_line = line_;
    std::vector<std::string> cells;
    i = begin;
    while (true) {
      while (i < n && IsBlank(text_[i])) ++i;
      std::string cell;
      if (i < n && text_[i] == '"') {
        const size_t open_at = i;
        const int open_line = line_;
        bool closed = false;
        for (++i; i < n; ++i) {
          const char c = text_[i];
          if (c == '"') {
            if (i + 1 < n && text_[i + 1] == '"') {
              cell += '"';
              ++i;
              continue;
            }
            ++i;
            closed = true;
            break;
          }
          // A line break inside the quotes: LF, or a CR not followed by LF (CRLF counts at its LF).
          if (c == '\n' || (c == '\r' && !(i + 1 < n && text_[i + 1] == '\n'))) ++line_;
          cell += c;
        }
        if (!closed) Fail(open_line, open_at, "a quoted cell is not closed (a \" without its closing \")");
        while (i < n && IsBlank(text_[i])) ++i;
        if (i < n && text_[i] != separator_ && !IsLineEnd(text_[i])) {
          Fail(line_, i, "text after the closing quote of cell " + std::to_string(cells.size() + 1));
        }
      } else {
        const size_t cell_begin = i;
        while (i < n && text_[i] != separator_ && !IsLineEnd(text_[i])) ++i;
        size_t cell_end = i;
        while (cell_end > cell_begin && IsBlank(text_[cell_end - 1])) --cell_end;
        cell.assign(text_.substr(cell_begin, cell_end - cell_begin));
      }
      cells.push_back(std::move(cell));
      if (i < n && text_[i] == separator_) {
        ++i;
        continue;
      }
      break;  // the record's line end, or the end of the text
    }
    record->cells = std::move(cells);
    record->line = first_line;
    record->text = text_.substr(begin, i - begin);
    pos_ = SkipLineEnd(i);
    return true;
  }
  return false;
}

std::vector<CsvRecord> ParseCsvRecords(std::string_view text, const std::string& source, char separator) {
  CsvReader reader(text, source, separator);
  std::vector<CsvRecord> records;
  CsvRecord record;
  while (reader.Next(&record)) records.push_back(std::move(record));
  return records;
}

std::string ReadCsvFile(const std::string& path) {
  const std::string open = InputPathToOpen(path);
  errno = 0;
  std::ifstream in(open, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + ErrnoText(errno != 0 ? errno : ENOENT));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read");
  NoteInputRead(path, text.str());
  return text.str();
}

void ThrowCsvError(const std::string& source, int line, const std::string& message) {
  throw InputError(source + ":" + std::to_string(line) + ": " + message);
}

std::string CsvCell(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  const bool quote = text.find_first_of(",\"\r\n") != std::string_view::npos ||
                     (!text.empty() && (blank(text.front()) || blank(text.back()) || text.front() == '#')) ||
                     text.substr(0, 3) == "\xEF\xBB\xBF";  // a byte-order mark is dropped at the start of a text
  if (!quote) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void AppendCsvRow(std::string& out, const std::vector<std::string>& cells) {
  if (cells.size() == 1 && cells[0].empty()) {
    out += "\"\"\n";
    return;
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    out += CsvCell(cells[i]);
  }
  out += '\n';
}

std::string CsvRow(const std::vector<std::string>& cells) {
  std::string out;
  AppendCsvRow(out, cells);
  return out;
}

std::string EscapeInvisible(std::string_view text) {
  std::string out;
  char buffer[16];
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '\t') {
        out += "\\t";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c == '\n') {
        out += "\\n";
      } else if (c < 0x20 || c == 0x7F) {
        std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
        out += buffer;
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, then continuation bytes 10xxxxxx.
    const int length = (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    char32_t cp = length == 2 ? c & 0x1F : length == 3 ? c & 0x0F : c & 0x07;
    for (int k = 1; valid && k < length; ++k) {
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      valid = (cc >> 6) == 0x2;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!valid) {
      std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
      out += buffer;
      ++i;
      continue;
    }
    if (IsInvisible(cp)) {
      std::snprintf(buffer, sizeof buffer, "\\u{%04X}", static_cast<unsigned>(cp));
      out += buffer;
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  return out;
}

std::optional<double> ParseCsvNumber(std::string_view cell) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  double x = 0.0;
  const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), x);
  if (result.ec != std::errc() || result.ptr != cell.data() + cell.size()) return std::nullopt;
  return x;
}

std::string AsciiLowerCase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace famvr
