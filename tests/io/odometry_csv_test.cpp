// Tests of the odometry CSV reader: a good file, and every malformed case naming its line.
#include "io/odometry_csv.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/frame_source.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

void expect_error(const std::string& text, std::initializer_list<std::string> fragments) {
  SCOPED_TRACE("parsing:\n" + text);
  test::expect_error_mentioning<InputError>([&] { parse_odometry_csv(text, "odo.csv"); },
                                            fragments);
}

TEST(OdometryCsv, ParsesHeaderRowsCrlfAndBlankLines) {
  const std::string text =
      " time , vtrans ,vrot\r\n0.0,1.5,0.1\r\n\r\n0.1, 2.0 ,-0.25\r\n  \r\n0.2,-1e-1,+0\r\n";
  const auto rows = parse_odometry_csv(text, "odo.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(rows[0].time, 0.0);
  EXPECT_DOUBLE_EQ(rows[0].vtrans, 1.5);
  EXPECT_DOUBLE_EQ(rows[0].vrot, 0.1);
  EXPECT_DOUBLE_EQ(rows[1].time, 0.1);
  EXPECT_DOUBLE_EQ(rows[1].vtrans, 2.0);
  EXPECT_DOUBLE_EQ(rows[1].vrot, -0.25);
  EXPECT_DOUBLE_EQ(rows[2].vtrans, -0.1);
  EXPECT_DOUBLE_EQ(rows[2].vrot, 0.0);
}

TEST(OdometryCsv, HeaderIsOptionalAndEmptyTextGivesNoRows) {
  const auto rows = parse_odometry_csv("5,1,0\n6,1,0", "odo.csv");  // no final newline
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[1].time, 6.0);
  EXPECT_TRUE(parse_odometry_csv("", "odo.csv").empty());
  EXPECT_TRUE(parse_odometry_csv("time,vtrans,vrot\n", "odo.csv").empty());
}

TEST(OdometryCsv, WrongColumnCount) {
  expect_error("time,vtrans,vrot\n0,1,0\n0.1,1\n", {"odo.csv:3", "3 columns"});
  expect_error("0,1,0,4\n", {"odo.csv:1", "3 columns"});
  expect_error("0,1,0\n0.1,1,0,\n", {"odo.csv:2"});  // trailing comma = a fourth, empty column
}

TEST(OdometryCsv, NonNumbers) {
  expect_error("0,1,0\n0.1,fast,0\n", {"odo.csv:2", "vtrans", "fast"});
  expect_error("0,1,0\n0.1,1,0.2rad\n", {"odo.csv:2", "vrot", "0.2rad"});
  expect_error("0,,0\n", {"odo.csv:1", "vtrans"});
  // A header that is not exactly time,vtrans,vrot is data, and fails as a non-number.
  expect_error("t,v,w\n0,1,0\n", {"odo.csv:1", "time"});
  // A header row after the first is not skipped.
  expect_error("0,1,0\ntime,vtrans,vrot\n", {"odo.csv:2"});
}

TEST(OdometryCsv, NanAndInfinity) {
  expect_error("0,1,0\n0.1,nan,0\n", {"odo.csv:2", "vtrans"});
  expect_error("0,1,inf\n", {"odo.csv:1", "vrot"});
  expect_error("0,1,-infinity\n", {"odo.csv:1", "vrot"});
  expect_error("0,1,1e999\n", {"odo.csv:1", "vrot"});  // overflows to infinity
}

TEST(OdometryCsv, TimeMustStrictlyIncrease) {
  expect_error("0,1,0\n0.1,1,0\n0.1,1,0\n", {"odo.csv:3", "strictly increase"});
  expect_error("0,1,0\n0.2,1,0\n\n0.1,1,0\n", {"odo.csv:4", "negative time step"});
}

TEST(OdometryCsv, LoadFileAndMissingFile) {
  const test::TempDir dir("ratslam_odometry_csv_test");
  const std::string path = dir.str("odometry.csv");
  {
    std::ofstream out(path, std::ios::binary);
    out << "time,vtrans,vrot\r\n0,1,0\r\n0.1,1,x\r\n";
  }
  EXPECT_ERROR_MENTIONING(InputError, load_odometry_csv(path), path + ":3");
  {
    std::ofstream out(path, std::ios::binary);
    out << "time,vtrans,vrot\n0,1,0\n0.1,1,0.5\n";
  }
  EXPECT_EQ(load_odometry_csv(path).size(), 2u);

  const std::string missing = "/nonexistent/odometry.csv";
  EXPECT_ERROR_MENTIONING(InputError, load_odometry_csv(missing), missing);
}

}  // namespace
}  // namespace ratslam
