// The trace CSV reader: header detection, separators, comments, and the
// errors with their line.
#include "sting/io/csv_reader.h"
#include "sting/io/results.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sting/core/errors.h"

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

TEST(Csv, AByteOrderMarkIsSkipped) {
  // Spreadsheets write a UTF-8 BOM; it used to become part of the first
  // header name ("\xEF\xBB\xBFt"), so the column "t" was not found.
  const CsvTable t = ParseCsvText("\xEF\xBB\xBFt,q\n0,1\n1,2\n", "bom.csv");
  ASSERT_EQ(t.names.size(), 2u);
  EXPECT_EQ(t.names[0], "t");
  EXPECT_EQ(t.Column("t"), 0u);
  EXPECT_EQ(t.rows(), 2u);
  // Without a header, the first cell is a number.
  const CsvTable n = ParseCsvText("\xEF\xBB\xBF" "0.5,1\n1,2\n", "bom.csv");
  EXPECT_DOUBLE_EQ(n.columns[0][0], 0.5);
}

TEST(Csv, LinesEndInLfCrLfOrCr) {
  // A lone CR (classic Mac OS exports) used to make the file one line: a
  // header and "no data rows".
  const CsvTable cr = ParseCsvText("t,q\r0,1\r1,2\r2,4", "cr.csv");
  ASSERT_EQ(cr.rows(), 3u);
  EXPECT_DOUBLE_EQ(cr.columns[1][2], 4.0);
  EXPECT_EQ(cr.lines, (std::vector<int>{2, 3, 4}));
  // Mixed: CR LF counts as one line end, LF CR as two (a blank line).
  const CsvTable mixed = ParseCsvText("t,q\r\n0,1\n\r1,2\r2,4\r\n", "m.csv");
  ASSERT_EQ(mixed.rows(), 3u);
  EXPECT_EQ(mixed.lines, (std::vector<int>{2, 4, 5}));
  try {
    ParseCsvText("t,q\r0,1\r1,x\r", "cr.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "line 3");
  }
}

TEST(Csv, EchoedCellsAreEscapedAndCut) {
  using namespace std::string_literals;
  try {
    ParseCsvText("t,q\n0,1\n1,2\0\x1b[2J\n"s, "nul.csv");
    FAIL();
  } catch (const InputError& e) {
    // The whole message survives printing as a C string.
    EXPECT_EQ(std::string(e.what()),
              "nul.csv: line 3: column 'q': '2\\0\\x1b[2J' is not a finite decimal number");
  }
  try {
    ParseCsvText("t,q\n0," + std::string(10000000, '9') + "x\n", "long.csv");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_LT(what.size(), 200u);
    EXPECT_NE(what.find("'" + std::string(80, '9') + "...' is not a finite decimal number"),
              std::string::npos)
        << what.substr(0, 300);
  }
  // A long header name asked for: cut in the message too.
  const CsvTable t = ParseCsvText("t," + std::string(1000, 'q') + "\n0,1\n", "h.csv");
  try {
    t.Column(std::string(5000, 'z'));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_LT(std::string(e.what()).size(), 400u) << e.what();
  }
}

}  // namespace
// The header style of the CSVs the program writes (results.h CsvName): the
// unit as an identifier, whatever spelling of it the unit parser accepts.
TEST(CsvName, SpellsTheUnitAsAnIdentifier) {
  EXPECT_EQ(CsvName("x", "in"), "x_in");
  EXPECT_EQ(CsvName("strain", ""), "strain");
  EXPECT_EQ(CsvName("mass", "lbf*s^2/in"), "mass_lbf_s2_per_in");
  EXPECT_EQ(CsvName("Iy", "lbf*in*s^2"), "Iy_lbf_in_s2");
  EXPECT_EQ(CsvName("Iy", "lbf in s^2"), "Iy_lbf_in_s2");
  EXPECT_EQ(CsvName("Iy", "kg\u00b7m^2"), "Iy_kg_m2");
  EXPECT_EQ(CsvName("rate", "1/s"), "rate_per_s");
  EXPECT_EQ(CsvName("k", "in^-1"), "k_per_in");
  EXPECT_EQ(CsvName("CAM", "rad/(lbf*in)"), "CAM_rad_per_lbf_in");
  EXPECT_EQ(CsvName("moment", "N*m"), "moment_N_m");
  EXPECT_EQ(CsvName("/masses/0/weight", "lbf"), "/masses/0/weight_lbf");
}

}  // namespace sting
