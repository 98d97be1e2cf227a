#include "eval/ground_truth.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

std::string write(const test::TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.str(name)) << text;
  return dir.str(name);
}

std::vector<FrameOrigin> stream(const std::vector<std::string>& folders, int per_folder) {
  std::vector<FrameOrigin> frames;
  for (std::size_t s = 0; s < folders.size(); ++s)
    for (int i = 0; i < per_folder; ++i)
      frames.push_back({s, folders[s], "Image00" + std::to_string(i) + ".jpg"});
  return frames;
}

const char* kGardens =
    "index,day_left,day_right,night_right\n"
    "0,day_left/Image000.jpg,day_right/Image000.jpg,night_right/Image000.jpg\n"
    "1,day_left/Image001.jpg,day_right/Image001.jpg,night_right/Image001.jpg\n"
    "2,day_left/Image002.jpg,day_right/Image002.jpg,night_right/Image002.jpg\r\n"
    "\n"
    "3,day_left/Image003.jpg,day_right/Image003.jpg,night_right/Image003.jpg\n";

TEST(CorrespondenceCsv, ReadsTraversalsAndRows) {
  test::TempDir dir;
  const auto t = read_correspondence_csv(write(dir, "gt.csv", kGardens));
  EXPECT_EQ(t.traversals, (std::vector<std::string>{"day_left", "day_right", "night_right"}));
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.rows[2].first, 2);
  EXPECT_EQ(t.rows[2].second[2], "night_right/Image002.jpg");
}

TEST(CorrespondenceCsv, MalformedFilesGiveTheLine) {
  test::TempDir dir;
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_correspondence_csv(write(dir, "a.csv", "idx,a,b\n0,x,y\n")),
                          {"a.csv:1", "header"});
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_correspondence_csv(write(dir, "b.csv", "index,a,b\n0,x,y\n1,x\n")),
                          {"b.csv:3", "expected 3 fields, got 2"});
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_correspondence_csv(write(dir, "c.csv", "index,a\nzero,x\n")),
                          {"c.csv:2", "'zero'", "not an integer"});
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_correspondence_csv(write(dir, "d.csv", "index,a\n0,x\n\n0,y\n")),
                          {"d.csv:4", "twice"});
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_correspondence_csv(write(dir, "f.csv", "index,a\n0,x\n-2,y\n")),
                          {"f.csv:3", "index -2", "negative"});
  EXPECT_ERROR_MENTIONING(GroundTruthError, read_correspondence_csv(dir.str("missing.csv")),
                          "cannot read");
  EXPECT_ERROR_MENTIONING(GroundTruthError, read_correspondence_csv(write(dir, "e.csv", "\n")),
                          "empty");
}

TEST(LoopPairCsv, MalformedFilesGiveTheLine) {
  test::TempDir dir;
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_loop_pair_csv(write(dir, "p.csv", "q,m\n41.jpg,1.jpg\n42.jpg\n")),
                          {"p.csv:3", "expected 2 fields, got 1"});
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          read_loop_pair_csv(write(dir, "r.csv", "q,m\n41.jpg, \n")),
                          {"r.csv:2", "empty image name"});
  EXPECT_ERROR_MENTIONING(GroundTruthError, read_loop_pair_csv(write(dir, "s.csv", "a,b,c\n")),
                          {"s.csv:1", "header"});
}

TEST(LoopMatrix, ReadsLowerTriangleAndRejectsNonSquare) {
  test::TempDir dir;
  cv::Mat m = cv::Mat::zeros(5, 5, CV_8UC1);
  m.at<uchar>(4, 1) = 255;
  m.at<uchar>(3, 0) = 255;
  cv::imwrite(dir.str("gt.png"), m);
  std::size_t n = 0;
  const auto pairs = read_loop_matrix(dir.str("gt.png"), &n);
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(pairs, (std::vector<std::pair<std::size_t, std::size_t>>{{3, 0}, {4, 1}}));
  cv::imwrite(dir.str("bad.png"), cv::Mat::zeros(4, 5, CV_8UC1));
  EXPECT_ERROR_MENTIONING(GroundTruthError, read_loop_matrix(dir.str("bad.png")), "not square");
  EXPECT_ERROR_MENTIONING(GroundTruthError, read_loop_matrix(dir.str("none.png")), "cannot read");
}

TEST(LoopGroundTruth, TraversalsMapFolderNamesOntoColumns) {
  test::TempDir dir;
  const std::string path = write(dir, "gt.csv", kGardens);
  const auto truth = LoopGroundTruth::load(path, stream({"day_left", "night_right"}, 4), 0, 10);
  EXPECT_EQ(truth.kind(), LoopGroundTruth::Kind::kTraversals);
  EXPECT_EQ(truth.positives(), 4u);  // every night frame has its place in day_left
  EXPECT_FALSE(truth.has_true_place(2));
  EXPECT_TRUE(truth.has_true_place(6));
  EXPECT_TRUE(truth.counts(6, 2));
  EXPECT_TRUE(truth.correct(6, 2));
  EXPECT_FALSE(truth.correct(6, 1));
  EXPECT_FALSE(truth.counts(2, 1));  // same traversal
  EXPECT_FALSE(truth.counts(7, 5));  // same (later) traversal
  const auto tolerant = LoopGroundTruth::load(path, stream({"day_left", "night_right"}, 4), 1, 10);
  EXPECT_TRUE(tolerant.correct(6, 1));
  EXPECT_FALSE(tolerant.correct(6, 0));
  EXPECT_EQ(LoopGroundTruth::load(path, stream({"day_left", "day_right"}, 4), -1, 10).tolerance(),
            3);
}

TEST(LoopGroundTruth, TraversalFolderNotAColumnIsNamed) {
  test::TempDir dir;
  const std::string path = write(dir, "gt.csv", kGardens);
  EXPECT_ERROR_MENTIONING(GroundTruthError,
                          LoopGroundTruth::load(path, stream({"day_left", "evening"}, 2), 0, 10),
                          {"'evening'", "day_right"});
}

TEST(LoopGroundTruth, PlacesOnlyPartlyCoveredAreNotPositives) {
  // Second traversal shows places 0..3; the first only 0 and 1; tolerance 1 reaches place 2.
  const auto t = LoopGroundTruth::traversals({0, 0, 1, 1, 1, 1}, {0, 1, 0, 1, 2, 3}, 1);
  EXPECT_EQ(t.positives(), 3u);
  EXPECT_TRUE(t.has_true_place(4));
  EXPECT_FALSE(t.has_true_place(5));
}

TEST(LoopGroundTruth, LargestPlaceIndexIsScoredWithoutOverflow) {
  // Found with the ground-truth fuzzer's sanitized build: place + tolerance overflowed.
  constexpr long long kMax = std::numeric_limits<long long>::max();
  const auto t = LoopGroundTruth::traversals({0, 0, 1, 1}, {kMax - 5, kMax, kMax, kMax - 1}, 3);
  EXPECT_EQ(t.positives(), 2u);
  EXPECT_TRUE(t.correct(2, 1));
  EXPECT_FALSE(t.correct(3, 0));  // kMax - 1 vs kMax - 5: 4 places apart
  EXPECT_TRUE(t.correct(3, 1));
}

TEST(LoopGroundTruth, SequencePairsHonourMinimumGap) {
  test::TempDir dir;
  std::vector<FrameOrigin> frames;
  for (int i = 1; i <= 10; ++i) frames.push_back({0, "images", std::to_string(i) + ".jpg"});
  const std::string path = write(
      dir, "pairs.csv", "query_image,matching_image\n9.jpg,2.jpg\n10.jpg,3.jpg\n4.jpg,3.jpg\n");
  const auto t = LoopGroundTruth::load(path, frames, -1, 3);
  EXPECT_EQ(t.kind(), LoopGroundTruth::Kind::kSequence);
  EXPECT_EQ(t.tolerance(), 0);
  EXPECT_EQ(t.positives(), 2u);  // frames 8 and 9 (0-based); 4.jpg->3.jpg is 1 frame apart
  EXPECT_TRUE(t.counts(8, 1));
  EXPECT_TRUE(t.correct(8, 1));
  EXPECT_FALSE(t.correct(8, 2));
  EXPECT_FALSE(t.counts(3, 2));
  EXPECT_TRUE(LoopGroundTruth::load(path, frames, 1, 3).correct(8, 2));
  const std::string bad =
      write(dir, "bad.csv", "query_image,matching_image\n9.jpg,2.jpg\n99.jpg,1.jpg\n");
  EXPECT_ERROR_MENTIONING(GroundTruthError, LoopGroundTruth::load(bad, frames, -1, 3),
                          {"bad.csv:3", "'99.jpg'", "not in the input"});
}

TEST(LoopGroundTruth, MatrixMustMatchTheFrameCount) {
  test::TempDir dir;
  cv::Mat m = cv::Mat::zeros(6, 6, CV_8UC1);
  m.at<uchar>(5, 0) = 255;
  cv::imwrite(dir.str("gt.bmp"), m);
  std::vector<FrameOrigin> six(6), five(5);
  const auto t = LoopGroundTruth::load(dir.str("gt.bmp"), six, -1, 2);
  EXPECT_EQ(t.positives(), 1u);
  EXPECT_TRUE(t.correct(5, 0));
  EXPECT_ERROR_MENTIONING(GroundTruthError, LoopGroundTruth::load(dir.str("gt.bmp"), five, -1, 2),
                          {"6x6", "5 frames"});
}

}  // namespace
}  // namespace ratslam::eval
