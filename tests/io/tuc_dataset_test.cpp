// Tests of the TUC dataset reader: every line type, and every malformed case naming its line.
#include "io/tuc_dataset.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io/frame_source.hpp"
#include "support/expect_error.hpp"
#include "support/shared_data.hpp"

namespace ratslam {
namespace {

void expect_error(const std::string& text, std::initializer_list<std::string> fragments) {
  SCOPED_TRACE("parsing:\n" + text);
  test::expect_error_mentioning<InputError>([&] { parse_tuc_dataset(text, "tuc.txt"); }, fragments);
}

TEST(TucDataset, ParsesEveryLineTypeWithTrailingBlanksAndCrlf) {
  const std::string text =
      "odom2 0 0 0 0 0.0025 0.0025 0.0001      \r\n"
      "odom2 0.1 0.4 -0.001 0.02 0.0025 0.0025 0.0001\n"
      "\n"
      "odom2 0.2 +0.5 0 -1e-2 0.0025 0.0025 0.0001\n"
      "loop 0.15 0.05 1    \n"
      "loop 0.15 0.0 0.25\n"
      "loop 0.2 0.1 0\n"
      "point2 0 -4.5 0.25 0 0 0 0\n"
      "point2 0.2 -4.25 0.5 0 0 0 0\n"
      "angle 0 -3.125 0\n";
  const TucDataset d = parse_tuc_dataset(text, "tuc.txt");
  ASSERT_EQ(d.odometry.size(), 3u);
  EXPECT_DOUBLE_EQ(d.odometry[1].time, 0.1);
  EXPECT_DOUBLE_EQ(d.odometry[1].vx, 0.4);
  EXPECT_DOUBLE_EQ(d.odometry[1].vy, -0.001);
  EXPECT_DOUBLE_EQ(d.odometry[1].omega, 0.02);
  EXPECT_DOUBLE_EQ(d.odometry[2].vx, 0.5);
  EXPECT_DOUBLE_EQ(d.odometry[2].omega, -0.01);
  ASSERT_EQ(d.loops.size(), 3u);
  EXPECT_DOUBLE_EQ(d.loops[0].t1, 0.15);
  EXPECT_DOUBLE_EQ(d.loops[0].t2, 0.05);
  EXPECT_DOUBLE_EQ(d.loops[0].similarity, 1.0);
  EXPECT_EQ(d.loops[0].line, 5);
  EXPECT_DOUBLE_EQ(d.loops[1].similarity, 0.25);  // same t1 as the one before: allowed
  EXPECT_EQ(d.loops[2].line, 7);
  ASSERT_EQ(d.positions.size(), 2u);
  EXPECT_DOUBLE_EQ(d.positions[1].time, 0.2);
  EXPECT_DOUBLE_EQ(d.positions[1].x, -4.25);
  EXPECT_DOUBLE_EQ(d.positions[1].y, 0.5);
  ASSERT_EQ(d.headings.size(), 1u);
  EXPECT_DOUBLE_EQ(d.headings[0].theta, -3.125);
  EXPECT_TRUE(parse_tuc_dataset("", "tuc.txt").odometry.empty());
}

TEST(TucDataset, UnknownTypeAndFieldCounts) {
  expect_error("odom2 0 0 0 0 0 0 0\nodom3 0.1 0 0 0 0 0 0\n", {"tuc.txt:2", "unknown", "odom3"});
  expect_error("loop 1 0\n", {"tuc.txt:1", "too few", "loop t1 t2 s"});
  expect_error("loop 1 0 0.5 7\n", {"tuc.txt:1", "too many"});
  expect_error("point2 0 1 2\n", {"tuc.txt:1", "too few", "point2"});
  expect_error("angle 0 1\n", {"tuc.txt:1", "too few"});
}

TEST(TucDataset, NonNumbersNanAndInfinity) {
  expect_error("odom2 0 fast 0 0 0 0 0\n", {"tuc.txt:1", "field 3", "fast"});
  expect_error("odom2 0 0.4x 0 0 0 0 0\n", {"tuc.txt:1", "0.4x"});
  expect_error("point2 0 nan 0 0 0 0 0\n", {"tuc.txt:1", "not finite"});
  expect_error("odom2 0 0 0 inf 0 0 0\n", {"tuc.txt:1", "field 5", "not finite"});
  expect_error("loop 2 1 +-1\n", {"tuc.txt:1", "not a number"});
}

TEST(TucDataset, TimesOutOfOrderWithinEachType) {
  expect_error("odom2 0.1 0 0 0 0 0 0\nodom2 0.1 0 0 0 0 0 0\n",
               {"tuc.txt:2", "odom2", "increase"});
  expect_error("odom2 0.2 0 0 0 0 0 0\nodom2 0.1 0 0 0 0 0 0\n", {"tuc.txt:2", "0.1"});
  expect_error("loop 5 1 1\nloop 4 1 1\n", {"tuc.txt:2", "loop"});
  expect_error("point2 1 0 0 0 0 0 0\npoint2 0.5 0 0 0 0 0 0\n", {"tuc.txt:2", "point2"});
  expect_error("angle 1 0 0\nangle 1 0 0\n", {"tuc.txt:2", "angle"});
  // Each type keeps its own clock: ground truth starting again at 0 after the positions is fine.
  const TucDataset d =
      parse_tuc_dataset("point2 0 0 0 0 0 0 0\npoint2 1 0 0 0 0 0 0\nangle 0 0 0\n", "gt");
  EXPECT_EQ(d.headings.size(), 1u);
}

TEST(TucDataset, LoopCandidatesMustPointToASeenTime) {
  expect_error("loop 1 1 0.5\n", {"tuc.txt:1", "not yet seen"});
  expect_error("loop 1 2 0.5\n", {"tuc.txt:1", "not yet seen"});
  expect_error("odom2 5 0 0 0 0 0 0\nodom2 6 0 0 0 0 0 0\nloop 6 4 0.5\n",
               {"tuc.txt:3", "before the first odometry time", "unknown"});
  // Also when the loop line comes first in the file (the fuzzer found this order): the message
  // names the loop's line, not the odometry's.
  expect_error("loop 3 0 0.5\n\nodom2 1 0 0 0 0 0 0\n",
               {"tuc.txt:1", "before the first odometry time"});
  expect_error("loop 2 1 1.5\n", {"tuc.txt:1", "similarity", "[0, 1]"});
  expect_error("loop 2 1 -0.1\n", {"tuc.txt:1", "similarity"});
}

TEST(TucDataset, MissingFileIsNamed) {
  test::expect_error_mentioning<InputError>([] { load_tuc_dataset("/no/such/tuc.txt"); },
                                            {"/no/such/tuc.txt"});
}

// The real files, where present: the counts the dataset's README gives.
TEST(TucDataset, ReadsTheShippedFiles) {
  const std::filesystem::path dir = std::filesystem::path(RATSLAM_SHARED_DATA_DIR) / "tuc_slam";
  RATSLAM_SHARED_DATA_OR_SKIP(dir / "Corridor_Input.txt");
  const TucDataset input = load_tuc_dataset((dir / "Corridor_Input.txt").string());
  EXPECT_EQ(input.odometry.size(), 22692u);
  EXPECT_EQ(input.loops.size(), 10019u);
  std::size_t strong = 0;
  for (const TucLoopCandidate& c : input.loops) strong += c.similarity >= 0.5 ? 1 : 0;
  EXPECT_EQ(strong, 798u);
  const TucDataset gt = load_tuc_dataset((dir / "Corridor_GT.txt").string());
  EXPECT_EQ(gt.positions.size(), 11346u);
  EXPECT_EQ(gt.headings.size(), 11346u);
  const TucDataset hall = load_tuc_dataset((dir / "Lecture_Hall_Input.txt").string());
  EXPECT_EQ(hall.odometry.size(), 13838u);
  EXPECT_EQ(hall.loops.size(), 5180u);
}

}  // namespace
}  // namespace ratslam
