#include "seedbed/io/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "seedbed/core/error.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::io {
namespace {

using testing::TempDir;

std::string ErrorOf(const std::string& text, const CsvOptions& options = {}) {
  try {
    ParseCsv(text, "bed.csv", options);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Csv, ReadsTheReferenceBedWithCommentLines) {
  // The settled 20 000-sphere bed of bench scene (a).
  const std::string path = SEEDBED_SOURCE_DIR "/bench/data/bed20k_spheres.csv";
  const CsvTable t = ReadCsv(path, {.required = {"x_m", "y_m", "z_m", "radius_m"}});
  ASSERT_EQ(t.Rows(), 20000u);
  EXPECT_EQ(t.Header(), (std::vector<std::string>{"x_m", "y_m", "z_m", "radius_m"}));
  EXPECT_EQ(t.Numbers("x_m")[0], 3.905476243e-03);
  EXPECT_EQ(t.Numbers("radius_m")[1], 3.868644990e-03);
  EXPECT_EQ(t.LineOf(0), 4u);  // two comment lines and the header come first
  for (double r : t.Numbers("radius_m")) {
    EXPECT_GE(r, 3e-3 - 1e-12);
    EXPECT_LE(r, 7.5e-3 + 1e-12);
  }
  for (double y : t.Numbers("y_m")) {
    EXPECT_GE(y, 0.0);
    EXPECT_LE(y, 0.30);
  }
}

TEST(Csv, ParsesCommentsBlankLinesQuotesAndStringColumns) {
  const std::string text =
      "# exported by another DEM code\r\n"
      "\n"
      "  name , x_m,radius_m\r\n"
      "round, 1.5, +2e-3\r\n"
      "   # a comment between rows\n"
      "\"bent, clod\", -0.25 ,3E-3\n"
      "\"say \"\"hi\"\"\",0,4e-3";
  const CsvTable t = ParseCsv(text, "mem.csv", {.string_columns = {"name"}});
  ASSERT_EQ(t.Rows(), 3u);
  EXPECT_EQ(t.Strings("name"), (std::vector<std::string>{"round", "bent, clod", "say \"hi\""}));
  EXPECT_EQ(t.Numbers("x_m"), (std::vector<double>{1.5, -0.25, 0}));
  EXPECT_EQ(t.Numbers("radius_m"), (std::vector<double>{2e-3, 3e-3, 4e-3}));
  EXPECT_EQ(t.LineOf(1), 6u);
  EXPECT_TRUE(t.Has("name"));
  EXPECT_FALSE(t.Has("y_m"));
  EXPECT_THROW(t.Numbers("name"), Error);
  EXPECT_THROW(t.Strings("x_m"), Error);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  const std::string head = "# c1\n# c2\nx_m,y_m,z_m,radius_m\n";
  std::string text = head;
  for (int i = 4; i < 17; ++i) text += "0,0,0,0.004\n";
  EXPECT_EQ(ErrorOf(text + "0,0,0,abc\n"), "bed.csv:17: column 'radius_m': 'abc' is not a number");
  EXPECT_EQ(ErrorOf(head + "0,0,0,4e-3x\n"),
            "bed.csv:4: column 'radius_m': '4e-3x' is not a number");
  EXPECT_EQ(ErrorOf(head + "0,0,,0.004\n"), "bed.csv:4: column 'z_m': empty, expected a number");
  EXPECT_EQ(ErrorOf(head + "0,0,nan,0.004\n"),
            "bed.csv:4: column 'z_m': 'nan' is not a finite number");
  EXPECT_EQ(ErrorOf(head + "0,0,1e999,0.004\n"),
            "bed.csv:4: column 'z_m': '1e999' is out of the range of double");
  EXPECT_EQ(ErrorOf(head + "0,0,0\n"), "bed.csv:4: 3 fields, the header (line 3) has 4");
  EXPECT_EQ(ErrorOf("x,y,r\n1,2,3\n", {.required = {"x", "y", "z", "r"}}),
            "bed.csv: missing column 'z' (header at line 1: x, y, r)");
  EXPECT_EQ(ErrorOf("x,y,x\n"), "bed.csv:1: header names column 'x' twice");
  EXPECT_EQ(ErrorOf("x,,y\n"), "bed.csv:1: header column 2 has no name");
  EXPECT_EQ(ErrorOf("# only a comment\n\n"),
            "bed.csv: no header line (the file is empty or all comments)");
  EXPECT_EQ(ErrorOf("a\n\"open\n", {.string_columns = {"a"}}),
            "bed.csv:2: unterminated quoted field");
  const CsvTable ok = ParseCsv("x\n1\n", "bed.csv");
  try {
    ok.Numbers("radius_m");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "bed.csv: missing column 'radius_m' (header: x)");
  }
  const CsvTable inf = ParseCsv("x\ninf\n", "bed.csv", {.allow_non_finite = true});
  EXPECT_TRUE(std::isinf(inf.Numbers("x")[0]));
  EXPECT_THROW(ReadCsv("/nonexistent/bed.csv"), Error);
}

TEST(Csv, WriterRoundTripsDoublesExactly) {
  TempDir dir;
  const std::string path = dir.File("out.csv");
  const std::vector<double> values{0.1,
                                   1.0 / 3.0,
                                   -2.0 / 7.0,
                                   1e-300,
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max(),
                                   123456789.123456789,
                                   -0.0};
  {
    CsvWriter w(path, {"value", "square"}, {"fit results", "seed 42"});
    for (double v : values) w.Row({v, v * v});
    w.Close();
  }
  const CsvTable t = ReadCsv(path, {.allow_non_finite = true});
  ASSERT_EQ(t.Rows(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(t.Numbers("value")[i], values[i]) << FormatDouble(values[i]);
    EXPECT_EQ(t.Numbers("square")[i], values[i] * values[i]);
  }
  EXPECT_TRUE(std::signbit(t.Numbers("value").back()));
  EXPECT_EQ(FormatDouble(0.1), "0.10000000000000001");
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# fit results");
}

TEST(Csv, WriterQuotesTextAndKeepsEarlierFileOnFailure) {
  TempDir dir;
  const std::string path = dir.File("t.csv");
  {
    CsvWriter w(path, {"name", "note"});
    w.TextRow({"round", "a, b"});
    w.TextRow({"#hash", "say \"hi\""});
    EXPECT_THROW(w.Row({1.0}), Error);
    EXPECT_THROW(w.TextRow({"one"}), Error);
    w.Close();
  }
  const CsvTable t = ReadCsv(path, {.string_columns = {"name", "note"}});
  EXPECT_EQ(t.Strings("name"), (std::vector<std::string>{"round", "#hash"}));
  EXPECT_EQ(t.Strings("note"), (std::vector<std::string>{"a, b", "say \"hi\""}));
  {
    // Unwinding before Close(): the earlier file stays as it was.
    CsvWriter w(path, {"name", "note"});
    w.TextRow({"partial", "row"});
  }
  EXPECT_EQ(ReadCsv(path, {.string_columns = {"name", "note"}}).Rows(), 2u);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

}  // namespace
}  // namespace seedbed::io
