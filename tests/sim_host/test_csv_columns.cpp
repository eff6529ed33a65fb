// read_csv_columns, split_cells and parse_finite against files and strings written here, with the
// rows and messages they must give worked out by hand.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "quv/sim/csv_columns.hpp"

namespace quv::sim {
namespace {

using Rows = std::vector<std::vector<double>>;

// A file under the test temp dir with exactly these bytes (binary: CR stays CR).
std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + "quv_csv_columns_" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  return path;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---------------------------------------------------------------- split_cells

TEST(SplitCells, PlainCells) {
  EXPECT_EQ(split_cells("a,b,c", ','), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_cells("single", ','), (std::vector<std::string>{"single"}));
}

TEST(SplitCells, TrimsSpacesAndTrailingCr) {
  EXPECT_EQ(split_cells("  a , b  ,c\r", ','), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_cells("t,U1\r", ','), (std::vector<std::string>{"t", "U1"}));
  EXPECT_EQ(split_cells(" x y ", ','), (std::vector<std::string>{"x y"}));  // inner space kept
}

TEST(SplitCells, EmptyCellsAreKept) {
  EXPECT_EQ(split_cells("a,,b", ','), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(split_cells("a,b,", ','), (std::vector<std::string>{"a", "b", ""}));
  EXPECT_EQ(split_cells(",a", ','), (std::vector<std::string>{"", "a"}));
  EXPECT_EQ(split_cells(",", ','), (std::vector<std::string>{"", ""}));
  EXPECT_EQ(split_cells("a,b,,", ','), (std::vector<std::string>{"a", "b", "", ""}));
  EXPECT_EQ(split_cells("a,b,\r", ','), (std::vector<std::string>{"a", "b", ""}));
  EXPECT_EQ(split_cells("a, ", ','), (std::vector<std::string>{"a", ""}));
}

TEST(SplitCells, EmptyLineHasNoCells) { EXPECT_TRUE(split_cells("", ',').empty()); }

TEST(SplitCells, OtherSeparator) {
  EXPECT_EQ(split_cells("1;2,5; 3", ';'), (std::vector<std::string>{"1", "2,5", "3"}));
}

// ---------------------------------------------------------------- parse_finite

TEST(ParseFinite, WholeFiniteNumbers) {
  double v = 0;
  ASSERT_TRUE(parse_finite("1.5", v));
  EXPECT_EQ(v, 1.5);
  ASSERT_TRUE(parse_finite("-2e3", v));
  EXPECT_EQ(v, -2000.0);
  ASSERT_TRUE(parse_finite("0", v));
  EXPECT_EQ(v, 0.0);
  ASSERT_TRUE(parse_finite("+.25", v));
  EXPECT_EQ(v, 0.25);
  ASSERT_TRUE(parse_finite("1E-3", v));
  EXPECT_EQ(v, 0.001);
}

TEST(ParseFinite, RejectsEmptyPartialAndNonNumeric) {
  double v = 0;
  for (const char* cell : {"", "abc", "1.5x", "1.5 ", "1,5", "--1", "e5", "."}) EXPECT_FALSE(parse_finite(cell, v)) << cell;
}

TEST(ParseFinite, RejectsNonFinite) {
  double v = 0;
  for (const char* cell : {"nan", "NaN", "inf", "-inf", "Infinity", "1e999", "-1e999"})
    EXPECT_FALSE(parse_finite(cell, v)) << cell;
}

// ---------------------------------------------------------------- read_csv_columns

TEST(ReadCsvColumns, RequiredColumnsInAnyOrderComeBackInTheRequestedOrder) {
  const std::string path = write_file("order.csv",
                                      "U3,extra,t,U1,U2\n"
                                      "3,abc,0,1,2\n"
                                      "30,x,0.5,10,20\n"
                                      "-3,,1.25,-1,-2\n");
  Rows rows;
  ASSERT_EQ(read_csv_columns(path, {"t", "U1", "U2", "U3"}, {}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 1, 2, 3}, {0.5, 10, 20, 30}, {1.25, -1, -2, -3}}));
}

TEST(ReadCsvColumns, OptionalColumnsFollowRequiredOnesAndAreZeroWhenMissing) {
  const std::string path = write_file("optional.csv",
                                      "w,t,xi\n"
                                      "0.5,0,1\n"
                                      "-0.5,2,3\n");
  Rows rows;
  ASSERT_EQ(read_csv_columns(path, {"t", "xi"}, {"zeta", "w", "psi"}, rows), "");
  // t, xi, zeta (absent: 0), w, psi (absent: 0)
  EXPECT_EQ(rows, (Rows{{0, 1, 0, 0.5, 0}, {2, 3, 0, -0.5, 0}}));
}

TEST(ReadCsvColumns, SpacesAroundHeaderAndCellsAreTrimmed) {
  const std::string path = write_file("spaces.csv", " t , U1 \n 0 , 4 \n1,  5\n");
  Rows rows;
  ASSERT_EQ(read_csv_columns(path, {"t", "U1"}, {}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 4}, {1, 5}}));
}

TEST(ReadCsvColumns, MissingRequiredColumnIsNamed) {
  const std::string path = write_file("missing.csv", "t,U1,U3\n0,1,3\n");
  Rows rows;
  const std::string err = read_csv_columns(path, {"t", "U1", "U2", "U3"}, {}, rows);
  EXPECT_TRUE(contains(err, "no column U2")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
  EXPECT_TRUE(contains(err, "t,U1,U2,U3")) << err;  // what was expected
}

TEST(ReadCsvColumns, MissingOptionalColumnIsNotAnError) {
  const std::string path = write_file("opt_only.csv", "t\n0\n1\n");
  Rows rows;
  ASSERT_EQ(read_csv_columns(path, {"t"}, {"a"}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 0}, {1, 0}}));
}

TEST(ReadCsvColumns, HeaderIsCaseSensitive) {
  const std::string path = write_file("case.csv", "T,u1\n0,1\n");
  Rows rows;
  EXPECT_TRUE(contains(read_csv_columns(path, {"t", "U1"}, {}, rows), "no column t"));
}

TEST(ReadCsvColumns, NonNumericCellGivesLineAndColumn) {
  const std::string path = write_file("nonnum.csv",
                                      "t,U1\n"   // line 1
                                      "0,1\n"    // line 2
                                      "1,two\n"  // line 3
                                      "2,3\n");
  Rows rows;
  const std::string err = read_csv_columns(path, {"t", "U1"}, {}, rows);
  EXPECT_TRUE(contains(err, "line 3")) << err;
  EXPECT_TRUE(contains(err, "column U1")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
}

TEST(ReadCsvColumns, NonFiniteCellGivesLineNumber) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999"}) {
    const std::string path = write_file("nonfinite.csv", std::string("t,U1\n0,1\n1,2\n2,") + bad + "\n");
    Rows rows;
    const std::string err = read_csv_columns(path, {"t", "U1"}, {}, rows);
    EXPECT_TRUE(contains(err, "line 4")) << bad << ": " << err;
    EXPECT_TRUE(contains(err, "not a finite number")) << err;
  }
}

TEST(ReadCsvColumns, BadCellInAPresentOptionalColumnIsAnError) {
  const std::string path = write_file("badopt.csv", "t,w\n0,1\n1,x\n");
  Rows rows;
  const std::string err = read_csv_columns(path, {"t"}, {"w"}, rows);
  EXPECT_TRUE(contains(err, "line 3")) << err;
  EXPECT_TRUE(contains(err, "column w")) << err;
}

TEST(ReadCsvColumns, ShortRowAndEmptyCellAreErrors) {
  Rows rows;
  std::string err = read_csv_columns(write_file("short.csv", "t,U1,U2\n0,1,2\n1,2\n"), {"t", "U1", "U2"}, {}, rows);
  EXPECT_TRUE(contains(err, "line 3")) << err;
  EXPECT_TRUE(contains(err, "column U2")) << err;
  err = read_csv_columns(write_file("emptycell.csv", "t,U1,U2\n0,,2\n"), {"t", "U1", "U2"}, {}, rows);
  EXPECT_TRUE(contains(err, "line 2")) << err;
  EXPECT_TRUE(contains(err, "column U1")) << err;
}

TEST(ReadCsvColumns, FirstNamedColumnMustStrictlyIncrease) {
  Rows rows;
  std::string err = read_csv_columns(write_file("equal.csv", "t,U1\n0,1\n0.5,1\n0.5,2\n"), {"t", "U1"}, {}, rows);
  EXPECT_TRUE(contains(err, "line 4")) << err;
  EXPECT_TRUE(contains(err, "does not increase")) << err;
  EXPECT_TRUE(contains(err, "t = 0.5")) << err;
  err = read_csv_columns(write_file("decrease.csv", "t,U1\n1,1\n0,1\n"), {"t", "U1"}, {}, rows);
  EXPECT_TRUE(contains(err, "line 3")) << err;
  EXPECT_TRUE(contains(err, "does not increase")) << err;
}

TEST(ReadCsvColumns, TimeIsTheFirstColumnNamedNotTheFirstInTheFile) {
  // x decreases (it is the file's first column) but t, the first one asked for, increases.
  const std::string path = write_file("timecol.csv", "x,t\n3,0\n2,1\n1,2\n");
  Rows rows;
  ASSERT_EQ(read_csv_columns(path, {"t", "x"}, {}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 3}, {1, 2}, {2, 1}}));
  EXPECT_TRUE(contains(read_csv_columns(path, {"x", "t"}, {}, rows), "x = 2 does not increase"));
}

TEST(ReadCsvColumns, EmptyFile) {
  Rows rows;
  const std::string path = write_file("empty.csv", "");
  const std::string err = read_csv_columns(path, {"t", "U1"}, {}, rows);
  EXPECT_TRUE(contains(err, "is empty")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
  EXPECT_TRUE(contains(err, "t,U1")) << err;
}

TEST(ReadCsvColumns, HeaderOnlyGivesNoRows) {
  Rows rows{{1, 2}};
  ASSERT_EQ(read_csv_columns(write_file("header_only.csv", "t,U1\n"), {"t", "U1"}, {}, rows), "");
  EXPECT_TRUE(rows.empty());
}

TEST(ReadCsvColumns, MissingFile) {
  Rows rows;
  const std::string path = ::testing::TempDir() + "quv_csv_columns_does_not_exist.csv";
  std::remove(path.c_str());
  const std::string err = read_csv_columns(path, {"t"}, {}, rows);
  EXPECT_TRUE(contains(err, "cannot open")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
}

TEST(ReadCsvColumns, CrlfLineEnds) {
  const std::string path = write_file("crlf.csv", "t,U1,U2\r\n0,1,2\r\n1,3,4\r\n");
  Rows rows;
  ASSERT_EQ(read_csv_columns(path, {"t", "U1", "U2"}, {}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 1, 2}, {1, 3, 4}}));
}

TEST(ReadCsvColumns, NoFinalNewline) {
  Rows rows;
  ASSERT_EQ(read_csv_columns(write_file("nofinal.csv", "t,U1\n0,1\n1,2"), {"t", "U1"}, {}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 1}, {1, 2}}));
}

TEST(ReadCsvColumns, BlankLinesAreSkippedButStillCounted) {
  // LF and CRLF blank lines in between and at the end; the bad cell is on line 6 of the file.
  const std::string path = write_file("blank.csv", "t,U1\n0,1\n\n\r\n1,2\nx,3\n\n");
  Rows rows;
  const std::string err = read_csv_columns(path, {"t", "U1"}, {}, rows);
  EXPECT_TRUE(contains(err, "line 6")) << err;
  EXPECT_TRUE(contains(err, "column t")) << err;

  ASSERT_EQ(read_csv_columns(write_file("blank_ok.csv", "t,U1\r\n\r\n0,1\r\n\n1,2\r\n\r\n"), {"t", "U1"}, {}, rows), "");
  EXPECT_EQ(rows, (Rows{{0, 1}, {1, 2}}));
}

}  // namespace
}  // namespace quv::sim
