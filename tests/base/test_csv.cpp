// The one CSV module (base/csv.h): hostile cells (separators, quotes, line breaks, blanks at
// the ends, `#`, a byte-order mark, empty cells) written by CsvCell / CsvRow read back as they
// were, with LF or CRLF record ends and a BOM in front; RFC 4180 forms of other tools; every
// syntax error names the file and the line (line breaks inside quotes counted).

#include "base/csv.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace famvr {
namespace {

using Rows = std::vector<std::vector<std::string>>;

/// The cells of every record of `text`.
Rows CellsOf(const std::string& text, char separator = ',') {
  Rows rows;
  for (const CsvRecord& r : ParseCsvRecords(text, "t.csv", separator)) rows.push_back(r.cells);
  return rows;
}

/// The rows as CsvRow writes them, each record ended by `eol`.
std::string Write(const Rows& rows, const std::string& eol) {
  std::string text;
  for (const auto& row : rows) {
    std::string line = CsvRow(row);
    line.pop_back();  // CsvRow's "\n"
    text += line + eol;
  }
  return text;
}

std::string ErrorOf(const std::string& text, char separator = ',') {
  try {
    ParseCsvRecords(text, "lab.csv", separator);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::vector<std::string> kHostile = {
    "",
    "plain",
    "a,b",
    "say \"hi\"",
    "\"",
    "\"\"",
    "\"quoted\"",
    "two\nlines",
    "cr\ronly",
    "crlf\r\nx",
    " lead",
    "trail ",
    "  ",
    "\ttab",
    "tab\t",
    "#not a comment",
    " #x",
    ",",
    "a\"b,c\nd\"e",
    "\xEF\xBB\xBF"
    "bom",
    "\xCE\xB5 = 0.25",
    "1.5e-3",
    "in\"side",
    "x;y",
    "in\ttab",
    "nan",
    "-inf",
    "\n",
    "\r",
    "\r\n",
};

TEST(Csv, HostileCellsRoundTripWithLfCrlfAndABom) {
  Rows rows;
  for (const std::string& cell : kHostile) rows.push_back({cell});                   // alone in a record
  for (const std::string& cell : kHostile) rows.push_back({cell, "mid", cell, ""});  // first, middle, last
  rows.push_back(kHostile);                                                          // all in one record
  rows.push_back({"", ""});
  rows.push_back({"", "", ""});
  for (const std::string& eol : {std::string("\n"), std::string("\r\n")}) {
    const std::string text = Write(rows, eol);
    EXPECT_EQ(CellsOf(text), rows) << "eol " << (eol == "\n" ? "LF" : "CRLF");
    EXPECT_EQ(CellsOf("\xEF\xBB\xBF" + text), rows) << "BOM, eol " << (eol == "\n" ? "LF" : "CRLF");
  }
  // A byte-order mark that is a cell's text, first in the file.
  const Rows bom_first = {{"\xEF\xBB\xBF"
                           "x",
                           "y"},
                          {"z", ""}};
  EXPECT_EQ(CellsOf(Write(bom_first, "\n")), bom_first);
  // Without a final line end.
  std::string text = Write(rows, "\n");
  text.pop_back();
  EXPECT_EQ(CellsOf(text), rows);
}

TEST(Csv, RandomCellsOfHostileCharactersRoundTrip) {
  // Cells drawn from the characters that need care: any slip of the quoting rule shows here.
  const std::string alphabet = std::string(",\"\n\r \t#;ab") + "\xEF\xBB\xBF";
  std::mt19937 rng(20261218);
  std::uniform_int_distribution<size_t> length(0, 6), pick(0, alphabet.size() - 1), width(1, 4);
  Rows rows;
  for (int r = 0; r < 3000; ++r) {
    std::vector<std::string> row(width(rng));
    for (std::string& cell : row) {
      for (size_t k = length(rng); k > 0; --k) cell += alphabet[pick(rng)];
    }
    rows.push_back(row);
  }
  EXPECT_EQ(CellsOf(Write(rows, "\n")), rows);
  EXPECT_EQ(CellsOf("\xEF\xBB\xBF" + Write(rows, "\r\n")), rows);
}

TEST(Csv, CellsNeedingNoQuotesAreWrittenAsTheyAre) {
  // The bytes of famvr's tables: plain text and numbers unquoted, so outputs keep their bytes.
  EXPECT_EQ(CsvCell("IAE_rad_s"), "IAE_rad_s");
  EXPECT_EQ(CsvCell("-1.25e-07"), "-1.25e-07");
  EXPECT_EQ(CsvCell("controller.c_SF"), "controller.c_SF");
  EXPECT_EQ(CsvCell("a b"), "a b");
  EXPECT_EQ(CsvCell("x;y"), "x;y");
  EXPECT_EQ(CsvCell(""), "");
  EXPECT_EQ(CsvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvCell("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvCell(" lead"), "\" lead\"");
  EXPECT_EQ(CsvCell("trail "), "\"trail \"");
  EXPECT_EQ(CsvCell("#1"), "\"#1\"");
  EXPECT_EQ(CsvCell("a#1"), "a#1");
  EXPECT_EQ(CsvRow({"a", "b,c", ""}), "a,\"b,c\",\n");
  EXPECT_EQ(CsvRow({""}), "\"\"\n");
  EXPECT_EQ(CsvRow({"", ""}), ",\n");
}

TEST(Csv, ReadsRfc4180AndWhatSpreadsheetsWrite) {
  const std::string text =
      "\xEF\xBB\xBF"
      "name,\"value, in N\",note\r\n"
      "\"multi\r\nline\",\"1\",\"say \"\"x\"\"\"\r\n"
      "# a comment, with \"quotes\r\n"
      "\r\n"
      "   \t \r\n"
      "  padded  ,  \" kept \"  ,\r\n"
      "   # an indented comment\n"
      "5\" tube,2,\"\"\r"
      "last,3,x";
  const std::vector<CsvRecord> records = ParseCsvRecords(text, "t.csv");
  ASSERT_EQ(records.size(), 5u);
  EXPECT_EQ(records[0].cells, (std::vector<std::string>{"name", "value, in N", "note"}));
  EXPECT_EQ(records[0].line, 1);
  EXPECT_EQ(records[0].text, "name,\"value, in N\",note");
  EXPECT_EQ(records[1].cells, (std::vector<std::string>{"multi\r\nline", "1", "say \"x\""}));
  EXPECT_EQ(records[1].line, 2);
  EXPECT_EQ(records[2].cells, (std::vector<std::string>{"padded", " kept ", ""}));
  EXPECT_EQ(records[2].line, 7);
  EXPECT_EQ(records[3].cells, (std::vector<std::string>{"5\" tube", "2", ""}));  // a lone quote inside is text
  EXPECT_EQ(records[3].line, 9);
  EXPECT_EQ(records[4].cells, (std::vector<std::string>{"last", "3", "x"}));
  EXPECT_EQ(records[4].line, 10);  // after a CR line end
  CsvReader reader(text, "t.csv");
  CsvRecord record;
  while (reader.Next(&record)) {
  }
  EXPECT_EQ(reader.lines_read(), 10);
  EXPECT_TRUE(ParseCsvRecords("", "empty.csv").empty());
  EXPECT_TRUE(ParseCsvRecords("\xEF\xBB\xBF", "bom.csv").empty());
  EXPECT_TRUE(ParseCsvRecords("# only\n\n", "c.csv").empty());
}

TEST(Csv, DetectsTheSeparatorOfTheFirstRecord) {
  const auto detected = [](const std::string& text) {
    CsvReader reader(text, "s.csv", CsvReader::kDetectSeparator);
    CsvRecord record;
    EXPECT_TRUE(reader.Next(&record));
    return reader.separator();
  };
  EXPECT_EQ(detected("# a;b\na,b;c\n"), ',');
  EXPECT_EQ(detected("a;b\t\n"), ';');
  EXPECT_EQ(detected("\"a,b\";c\n"), ';');  // the comma is quoted
  EXPECT_EQ(detected("a\tb\n"), '\t');
  EXPECT_EQ(detected("a\n"), ',');
  EXPECT_EQ(CellsOf("p;\"1;5\" ; x\n", ';'), (Rows{{"p", "1;5", "x"}}));
  EXPECT_EQ(CellsOf("a\t\tb\t\" c\"\n", '\t'), (Rows{{"a", "", "b", " c"}}));  // a tab separates, never trimmed
}

TEST(Csv, SyntaxErrorsNameTheFileAndTheLine) {
  // A quote not closed: the line where it opened, that line shown.
  std::string m = ErrorOf("a,b\n1,2\n3,\"open\n4,5\n");
  EXPECT_NE(m.find("lab.csv:3: a quoted cell is not closed"), std::string::npos) << m;
  EXPECT_NE(m.find("(line: \"3,\"open\")"), std::string::npos) << m;
  // Text after a closing quote, after a record whose quoted cell spans two lines (CRLF).
  m = ErrorOf("a,b\r\n\"x\r\ny\",1\r\n\"z\"q,2\r\n");
  EXPECT_NE(m.find("lab.csv:4: text after the closing quote of cell 1"), std::string::npos) << m;
  // ... and on the second line of a quoted cell.
  m = ErrorOf("a,b\n\"x\ny\"q,1\n");
  EXPECT_NE(m.find("lab.csv:3: text after the closing quote"), std::string::npos) << m;
  EXPECT_NE(m.find("(line: \"y\"q,1\")"), std::string::npos) << m;
  // Invisible characters of the shown line are escaped.
  m = ErrorOf("a,b\n\"x\"\xC2\xA0,1\n");
  EXPECT_NE(m.find("lab.csv:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("\\u{00A0}"), std::string::npos) << m;
  try {
    ThrowCsvError("f.csv", 7, "bad");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.csv:7: bad");
  }
  try {
    ReadCsvFile("/nonexistent/famvr.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/famvr.csv: cannot open: No such file or directory");
  }
}

}  // namespace
}  // namespace famvr
