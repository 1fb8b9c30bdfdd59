#include "runtime/report/csv_cells.h"

#include <gtest/gtest.h>

#include <cmath>

namespace srl::runtime {
namespace {

using Cells = std::vector<std::string>;

TEST(CsvCellsTest, PlainRecordsSplitAtEveryComma) {
  EXPECT_EQ(SplitCsvCells("a,b,,c"), (Cells{"a", "b", "", "c"}));
  EXPECT_EQ(SplitCsvCells(""), (Cells{""}));
  EXPECT_EQ(SplitCsvCells(","), (Cells{"", ""}));
  // A quote inside an unquoted cell is text (no writer of ours makes one).
  EXPECT_EQ(SplitCsvCells("a\"b,c"), (Cells{"a\"b", "c"}));
}

TEST(CsvCellsTest, QuotedCellsHoldCommasQuotesAndLineBreaks) {
  EXPECT_EQ(SplitCsvCells("\"a,b\",c"), (Cells{"a,b", "c"}));
  EXPECT_EQ(SplitCsvCells("x,\"say \"\"hi\"\"\""), (Cells{"x", "say \"hi\""}));
  EXPECT_EQ(SplitCsvCells("\"\",\"\""), (Cells{"", ""}));
  EXPECT_EQ(SplitCsvCells("\"two\nlines\",1"), (Cells{"two\nlines", "1"}));
}

TEST(CsvCellsTest, MalformedQuotingIsRejected) {
  EXPECT_EQ(SplitCsvCells("\"open,1"), std::nullopt);
  EXPECT_EQ(SplitCsvCells("a,\""), std::nullopt);
  EXPECT_EQ(SplitCsvCells("\"closed\"x,1"), std::nullopt);
}

TEST(CsvCellsTest, WrittenFieldsReadBackUnchanged) {
  const Cells fields = {"plain", "with,comma", "with \"quotes\"", "line\nbreak", "cr\r", "",
                        "\"", "±0.5 (3 of 5 runs)"};
  std::string record;
  for (size_t i = 0; i < fields.size(); ++i) record.append(i ? "," : "").append(CsvField(fields[i]));
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  const std::vector<std::string> lines = SplitCsvLines("h\n" + record + "\nlast\n");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "h");
  EXPECT_EQ(SplitCsvCells(lines[1]), fields);
  EXPECT_EQ(lines[2], "last");
}

TEST(CsvCellsTest, LinesDropLineEndsButKeepEmptyRecords) {
  EXPECT_EQ(SplitCsvLines(""), (Cells{}));
  EXPECT_EQ(SplitCsvLines("a\r\nb"), (Cells{"a", "b"}));
  EXPECT_EQ(SplitCsvLines("a\n\nb\n"), (Cells{"a", "", "b"}));
  // A doubled quote does not end the quoted field: the line break stays inside.
  EXPECT_EQ(SplitCsvLines("\"x\"\"\ny\",1\nz"), (Cells{"\"x\"\"\ny\",1", "z"}));
}

TEST(CsvCellsTest, NumbersAsFormatDoubleWritesThem) {
  double value = 0;
  EXPECT_TRUE(ParseCsvNumber("-1.25e-3", value));
  EXPECT_EQ(value, -1.25e-3);
  EXPECT_TRUE(ParseCsvNumber("nan", value));
  EXPECT_TRUE(std::isnan(value));
  EXPECT_TRUE(ParseCsvNumber("-inf", value));
  EXPECT_EQ(value, -INFINITY);
  EXPECT_FALSE(ParseCsvNumber("", value));
  EXPECT_FALSE(ParseCsvNumber("1.5x", value));
}

}  // namespace
}  // namespace srl::runtime
