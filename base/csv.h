#pragma once
// CSV text: the one reader and the one cell writer of every famvr table (RFC 4180, with the
// lenient parts that spreadsheets and lab software need). fitting/ reads lab characterization
// data with it, studies/ its designs, sweep results, gsa tables and the commands' outputs.
//
// Reading (CsvReader):
// - UTF-8 text; a byte-order mark at the start is skipped;
// - records end in LF, CRLF or CR (outside quotes);
// - cells are separated by one character: a comma, or (CsvReader::kDetectSeparator) the first
//   record's: a comma when it has one outside quotes, else a semicolon when it has one, else a tab;
// - a cell whose first non-blank character is `"` is quoted: it ends at the next `"` that is not
//   doubled, `""` in it is one `"`, separators and line breaks in it are text; only blanks may
//   follow its closing quote;
// - spaces and tabs around a cell are dropped (RFC 4180 keeps them; labs pad cells with them), a
//   quoted cell keeps those inside its quotes; a `"` inside an unquoted cell is text;
// - a record that is blank, or whose first non-blank character is `#`, is skipped (a comment);
// - a syntax error (a quote not closed, text after a closing quote) is an InputError naming
//   source:line and showing that line with invisible characters escaped.
//
// Writing (CsvCell, the one quoting rule): a cell is quoted, its quotes doubled, when it holds a
// comma, a quote or a line break (RFC 4180), or when the reader would not read it back as it is:
// a blank at either end, a `#` first (a comment when it starts the record), a byte-order mark
// first (dropped when it starts the text). Numbers are the
// caller's text (FormatNumber for studies/, fixed digits for the characterization CSV).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace famvr {

/// One record (row) of a CSV text.
struct CsvRecord {
  std::vector<std::string> cells;  ///< unquoted, blanks around them dropped
  int line = 0;                    ///< 1-based physical line the record starts on
  std::string_view text;           ///< the record's raw text without its line end (into the parsed text)
};

/// Reads the records of a CSV text one at a time (the format: top of this file).
class CsvReader {
 public:
  /// A separator for the constructor: take the first record's (comma, else semicolon, else tab).
  static constexpr char kDetectSeparator = '\0';

  /// Reads `text`, which must outlive the reader (records point into it); `source` (a file name)
  /// names it in error messages.
  CsvReader(std::string_view text, std::string source, char separator = ',');

  /// Reads the next record into *record, skipping blank and comment lines; false (and *record
  /// untouched) at the end of the text. Throws InputError for a quoted cell that is not closed or
  /// text after a closing quote.
  bool Next(CsvRecord* record);

  /// The separator (the detected one once the first record is read; kDetectSeparator before).
  char separator() const { return separator_; }
  /// Physical lines read so far (the lines of the whole text once Next returned false).
  int lines_read() const { return line_ - 1; }
  const std::string& source() const { return source_; }

 private:
  [[noreturn]] void Fail(int line, size_t at, const std::string& message) const;
  bool IsBlank(char c) const { return c == ' ' || (c == '\t' && separator_ != '\t'); }
  char DetectSeparator(size_t from) const;
  size_t SkipLineEnd(size_t at);  ///< past the line end at `at` (LF, CRLF or CR); counts the line

  std::string_view text_;
  std::string source_;
  char separator_;
  size_t pos_ = 0;
  int line_ = 1;  ///< physical line of pos_
};

/// Every record of `text` (CsvReader's rules and errors).
std::vector<CsvRecord> ParseCsvRecords(std::string_view text, const std::string& source, char separator = ',');

/// The bytes of the file at `path`; InputError "<path>: cannot open" when it cannot be read.
std::string ReadCsvFile(const std::string& path);

/// "<source>:<line>: <message>" as an InputError: how every CSV reader reports a bad record.
[[noreturn]] void ThrowCsvError(const std::string& source, int line, const std::string& message);

/// `text` as one CSV cell: quoted ("..." with each `"` doubled) when it holds a comma, a quote, a
/// CR or LF, begins or ends with a space or tab, or begins with `#` or a UTF-8 byte-order mark;
/// otherwise `text` itself.
std::string CsvCell(std::string_view text);

/// Appends one record: the cells (each through CsvCell) joined by commas, then "\n". A record of
/// one empty cell is written `""` (a blank line would be skipped on reading).
void AppendCsvRow(std::string& out, const std::vector<std::string>& cells);

/// One record as AppendCsvRow writes it.
std::string CsvRow(const std::vector<std::string>& cells);

/// A cell as a number: a decimal or exponent form (std::from_chars, optional leading '+'), the
/// whole cell; nullopt for anything else (text, "nan" stays a number only as from_chars reads it).
std::optional<double> ParseCsvNumber(std::string_view cell);

/// `text` with ASCII letters lower-cased (header names compared case-insensitively).
std::string AsciiLowerCase(std::string_view text);

/// `text` with control characters, invisible / space-like Unicode characters and invalid UTF-8
/// bytes escaped (\t, \r, \n, \xNN, \u{XXXX}); printable text unchanged. For error messages that
/// show a line of a file, so a stray character that a spreadsheet hides is visible.
std::string EscapeInvisible(std::string_view text);

}  // namespace famvr
