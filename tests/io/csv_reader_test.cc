// The trace CSV reader: header detection, separators, comments, and the
// errors with their line.
#include "sting/io/csv_reader.h"

#include <gtest/gtest.h>

#include "sting/model/errors.h"

namespace sting {
namespace {

TEST(Csv, HeaderSeparatorsAndComments) {
  const CsvTable a = ParseCsvText("# trace\nt, q\n0, 1\n0.5, 2.5\n\n1.0, 4\n", "a.csv");
  ASSERT_EQ(a.names.size(), 2u);
  EXPECT_EQ(a.names[1], "q");
  EXPECT_EQ(a.rows(), 3u);
  EXPECT_DOUBLE_EQ(a.columns[1][1], 2.5);
  EXPECT_EQ(a.lines[2], 6);
  EXPECT_EQ(a.Column("2"), 1u);
  const CsvTable b = ParseCsvText("0 1\n1\t2\n", "b.csv");  // no header, spaces and a tab
  EXPECT_EQ(b.names[0], "1");
  EXPECT_DOUBLE_EQ(b.columns[1][1], 2.0);
  const CsvTable c = ParseCsvText("t;N\r\n0;5\r\n", "c.csv");
  EXPECT_DOUBLE_EQ(c.columns[1][0], 5.0);
}

TEST(Csv, LinesOfControlWhitespaceAreBlank) {
  // A fuzzer finding: a line of vertical tab and form feeds used to become a
  // header of no columns.
  const CsvTable t = ParseCsvText("\v\nt,q\n\f\f\n0,1\n1,2\n", "t.csv");
  EXPECT_EQ(t.names.size(), 2u);
  EXPECT_EQ(t.rows(), 2u);
}

TEST(Csv, ErrorsNameTheLine) {
  try {
    ParseCsvText("t,q\n0,1\n1,x\n", "e.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "line 3");
  }
  EXPECT_THROW(ParseCsvText("t,q\n0,1,2\n", "e.csv"), InputError);
  EXPECT_THROW(ParseCsvText("t,q\n", "e.csv"), InputError);
  EXPECT_THROW(ParseCsvText("t,q\n0,nan\n", "e.csv"), InputError);
  EXPECT_THROW(ParseCsvText("t,q\n0,1e999\n", "e.csv"), InputError);
}

}  // namespace
}  // namespace sting
