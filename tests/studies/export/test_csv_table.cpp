// The CSV tables famvr export reads back (studies/export/csv_table.h) through base/csv.h:
// quoted cells as the commands write them (CsvCell), comments, CRLF, a BOM; errors name the
// file and the line.

#include "studies/export/csv_table.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/csv.h"
#include "base/input_error.h"

namespace famvr {
namespace {

TEST(CsvTable, ReadsBackWhatTheWriterQuotes) {
  const std::vector<std::string> header = {"run", "note, with comma", "IAE_rad_s"};
  const std::vector<std::vector<std::string>> rows = {
      {"batch", "say \"x\"", "0.25"}, {" padded ", "two\nlines", "nan"}, {"#3", "", "-1e-300"}};
  std::string text = "\xEF\xBB\xBF# famvr table\n" + CsvRow(header);
  for (const auto& row : rows) text += CsvRow(row);
  const CsvTable table = ParseCsvTable(text, "t.csv");
  EXPECT_EQ(table.columns, header);
  EXPECT_EQ(table.rows, rows);
  double x = 0.0;
  EXPECT_TRUE(ParseCsvNumber(table.rows[2][2], &x));
  EXPECT_EQ(x, -1e-300);
  EXPECT_FALSE(ParseCsvNumber(table.rows[0][0], &x));
}

TEST(CsvTable, ErrorsNameTheFileAndTheLine) {
  const auto error = [](const std::string& text) {
    try {
      ParseCsvTable(text, "t.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("a,b\r\n\"x\r\ny\",1\r\n2\r\n").find("t.csv:4: 1 fields, the header has 2"), std::string::npos);
  EXPECT_NE(error("a,b\n1,\"open\n").find("t.csv:2: a quoted cell is not closed"), std::string::npos);
  EXPECT_NE(error("a,,b\n").find("t.csv:1: empty column name"), std::string::npos);
  EXPECT_NE(error("a,\"a\"\n").find("t.csv:1: column \"a\" appears twice"), std::string::npos);
  EXPECT_NE(error("# only a comment\n").find("t.csv: no header row"), std::string::npos);
}

}  // namespace
}  // namespace famvr
