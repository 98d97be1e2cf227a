// The VPR dataset forms of ground truth: the per-query list CSV, the downloaders' UTM file names,
// and VPR-Bench's .npy refused with the way to convert it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "eval/ground_truth.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

// References r0..r2 (folder "ref"), then queries q0, q1 (folder "query").
std::vector<FrameOrigin> ref_and_query() {
  return {{0, "ref", "r0.jpg"},
          {0, "ref", "r1.jpg"},
          {0, "ref", "r2.jpg"},
          {1, "query", "q0.jpg"},
          {1, "query", "q1.jpg"}};
}

std::string write(const test::TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.path() / name) << text;
  return dir.str(name);
}

constexpr const char* kHeader = "query_index,query_file,ref_indices\n";

TEST(ReferenceListCsv, ListsTrueReferencesPerQuery) {
  test::TempDir dir;
  const std::string path = write(dir, "gt.csv", std::string(kHeader) + "0,q0.jpg,0;2\n");
  const LoopGroundTruth truth = LoopGroundTruth::load(path, ref_and_query(), -1, 10);
  EXPECT_EQ(truth.kind(), LoopGroundTruth::Kind::kReferenceLists);
  EXPECT_STREQ(truth.kind_name(), "reference_lists");
  EXPECT_EQ(truth.tolerance(), 0);
  EXPECT_EQ(truth.positives(), 1u);
  EXPECT_TRUE(truth.has_true_place(3));
  EXPECT_FALSE(truth.has_true_place(4));
  EXPECT_TRUE(truth.counts(3, 1));   // any reference is a candidate of a listed query
  EXPECT_FALSE(truth.counts(4, 0));  // q1 is not in the file: not scored
  EXPECT_FALSE(truth.counts(4, 3));  // a query is never a candidate
  EXPECT_TRUE(truth.correct(3, 0));
  EXPECT_FALSE(truth.correct(3, 1));
  EXPECT_TRUE(truth.correct(3, 2));
  // Tolerance in reference indices, as for a sequence.
  EXPECT_TRUE(LoopGroundTruth::load(path, ref_and_query(), 1, 10).correct(3, 1));
  // The query file may be left empty (index only).
  const std::string bare = write(dir, "bare.csv", std::string(kHeader) + "1,,1\n");
  EXPECT_TRUE(LoopGroundTruth::load(bare, ref_and_query(), -1, 10).correct(4, 1));
}

TEST(ReferenceListCsv, BadEntriesAreNamed) {
  test::TempDir dir;
  const auto frames = ref_and_query();
  auto expect = [&](const std::string& rows, std::initializer_list<std::string> needles) {
    const std::string path = write(dir, "bad.csv", std::string(kHeader) + rows);
    test::expect_error_mentioning<GroundTruthError>(
        [&] { LoopGroundTruth::load(path, frames, -1, 10); }, needles);
  };
  expect("5,q0.jpg,0\n", {"bad.csv:2", "query_index 5", "out of range", "2 images"});
  expect("0,qX.jpg,0\n", {"bad.csv:2", "qX.jpg", "q0.jpg"});
  expect("0,q0.jpg,1;7\n", {"bad.csv:2", "reference index 7", "3 images"});
  expect("0,q0.jpg,\n", {"bad.csv:2", "empty reference list"});
  expect("0,q0.jpg, ; \n", {"bad.csv:2", "empty reference list"});
  expect("0,q0.jpg,1;x\n", {"bad.csv:2", "'x'"});
  expect("0,q0.jpg,-1\n", {"bad.csv:2", "'-1'"});
  expect("0,q0.jpg,0\n0,q0.jpg,1\n", {"bad.csv:3", "appears twice"});
  expect("0,q0.jpg\n", {"bad.csv:2", "expected 3 fields"});
  test::expect_error_mentioning<GroundTruthError>(
      [&] { read_reference_list_csv(write(dir, "empty.csv", kHeader)); }, {"no rows"});
  test::expect_error_mentioning<GroundTruthError>(
      [&] { read_reference_list_csv(write(dir, "header.csv", "query,file,refs\n0,q0.jpg,0\n")); },
      {"header.csv:1", "query_index,query_file,ref_indices"});
  // One folder, or three, is not a reference folder and a query folder.
  const std::string good = write(dir, "good.csv", std::string(kHeader) + "0,q0.jpg,0\n");
  std::vector<FrameOrigin> three = frames;
  three.push_back({2, "extra", "e0.jpg"});
  test::expect_error_mentioning<GroundTruthError>(
      [&] { LoopGroundTruth::load(good, three, -1, 10); }, {"two image folders", "extra"});
  test::expect_error_mentioning<GroundTruthError>(
      [&] {
        LoopGroundTruth::load(good, {{0, "ref", "r0.jpg"}}, -1, 10);
      },
      {"two image folders"});
}

TEST(VprBenchNpy, IsRefusedWithTheWayToConvertIt) {
  test::TempDir dir;
  const std::string path = write(dir, "ground_truth_new.npy", "\x93NUMPY");
  test::expect_error_mentioning<GroundTruthError>(
      [&] { LoopGroundTruth::load(path, ref_and_query(), -1, 10); },
      {"ground_truth_new.npy", "tools/vprbench_ground_truth.py", "pickled"});
}

// The downloaders' layout: dataset/database and dataset/queries, UTM in the names.
std::vector<FrameOrigin> utm_frames() {
  return {{0, "database", "@0.00@0.00@17@T@.jpg"},
          {0, "database", "@20.00@0.00@17@T@.jpg"},
          {0, "database", "@100.00@0.00@17@T@.jpg"},
          {1, "queries", "@10.00@0.00@17@T@.jpg"},
          {1, "queries", "@500.00@500.00@17@T@.jpg"}};
}

TEST(UtmFolder, TrueReferencesLieWithinThePositiveRadius) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "database");
  fs::create_directories(dir.path() / "queries");
  const LoopGroundTruth truth = LoopGroundTruth::load(dir.str(), utm_frames(), -1, 10);
  EXPECT_EQ(truth.kind(), LoopGroundTruth::Kind::kReferenceLists);
  EXPECT_TRUE(truth.correct(3, 0));   // 10 m
  EXPECT_TRUE(truth.correct(3, 1));   // 10 m
  EXPECT_FALSE(truth.correct(3, 2));  // 90 m
  EXPECT_EQ(truth.positives(), 1u);
  EXPECT_TRUE(truth.counts(4, 0));  // far from everything, but its match is still judged (false)
  // A 5 m radius leaves query 3 without a true place.
  EXPECT_EQ(LoopGroundTruth::load(dir.str(), utm_frames(), -1, 10, 5.0).positives(), 0u);
  EXPECT_EQ(LoopGroundTruth::load(dir.str(), utm_frames(), -1, 10, 90.0).positives(), 1u);
}

TEST(UtmFolder, BadLayoutsAndNamesAreNamed) {
  test::TempDir dir;
  test::expect_error_mentioning<GroundTruthError>(
      [&] { LoopGroundTruth::load(dir.str(), utm_frames(), -1, 10); }, {"database", "queries"});
  fs::create_directories(dir.path() / "database");
  fs::create_directories(dir.path() / "queries");
  auto frames = utm_frames();
  frames[3].file = "query3.jpg";
  test::expect_error_mentioning<GroundTruthError>(
      [&] { LoopGroundTruth::load(dir.str(), frames, -1, 10); }, {"query3.jpg", "UTM"});
  frames = utm_frames();
  for (std::size_t f = 3; f < frames.size(); ++f) frames[f].folder = "night";
  test::expect_error_mentioning<GroundTruthError>(
      [&] { LoopGroundTruth::load(dir.str(), frames, -1, 10); }, {"'queries'", "night"});
  EXPECT_DOUBLE_EQ(utm_of_file_name("x@551.5@4178.25@10@S@.png").second, 4178.25);
  for (const char* bad : {"@1@.jpg", "@a@2@.jpg", "@1@inf@.jpg", "plain.jpg"})
    test::expect_error_mentioning<GroundTruthError>([&] { utm_of_file_name(bad); }, {bad});
}

}  // namespace
}  // namespace ratslam::eval
