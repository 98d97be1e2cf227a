#include "detection/detection_file_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ratslam::detection {
namespace {

namespace fs = std::filesystem;

class DetectionFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ratslam_detfile_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // The message of the DetectionFileError that reading `text` throws.
  std::string error_of(const std::string& name, const std::string& text) {
    try {
      read_detections_file(write(name, text));
    } catch (const DetectionFileError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(DetectionFile, ReadsCsvWithAndWithoutScore) {
  const auto boxes = read_detections_file(
      write("a.csv",
            "frame,label,x,y,width,height,score\n0,person,10,20,30,40,0.5\n\n# note\n"
            "2,chair,1.5,2.5,3,4,1\n0,door,5,6,7,8,0.25\n"));
  ASSERT_EQ(boxes.size(), 2u);
  ASSERT_EQ(boxes.at(0).size(), 2u);
  EXPECT_EQ(boxes.at(0)[0].label, "person");
  EXPECT_DOUBLE_EQ(boxes.at(0)[0].x, 10);
  EXPECT_DOUBLE_EQ(boxes.at(0)[0].height, 40);
  EXPECT_DOUBLE_EQ(boxes.at(0)[1].score, 0.25);
  EXPECT_DOUBLE_EQ(boxes.at(2)[0].x, 1.5);
  const auto no_score =
      read_detections_file(write("b.csv", "frame,label,x,y,width,height\r\n3,cup,1,2,3,4\r\n"));
  EXPECT_DOUBLE_EQ(no_score.at(3)[0].score, 1.0);
}

TEST_F(DetectionFile, ReadsJsonLines) {
  DetectionFileReader reader(write(
      "a.jsonl",
      "{\"frame\": 1, \"label\": \"person\", \"x\": 3, \"y\": 4, \"width\": 5, \"height\": 6}\n\n"
      "{\"frame\": 1, \"label\": \"cup\", \"x\": 1, \"y\": 1, \"width\": 1, \"height\": 1, "
      "\"score\": 0.3}\n"));
  EXPECT_TRUE(reader.detect(cv::Mat(), 0).empty());
  const auto frame1 = reader.detect(cv::Mat(), 1);
  ASSERT_EQ(frame1.size(), 2u);
  EXPECT_EQ(frame1[1].label, "cup");
  EXPECT_DOUBLE_EQ(frame1[1].score, 0.3);
  EXPECT_DOUBLE_EQ(frame1[0].score, 1.0);
}

TEST_F(DetectionFile, MalformedCsvNamesTheLine) {
  const std::string header = "frame,label,x,y,width,height\n";
  EXPECT_NE(error_of("h.csv", "frame,label,x,y\n").find("line 1: header"), std::string::npos);
  EXPECT_NE(
      error_of("f.csv", header + "0,a,1,2,3,4\n1,a,1,2,3\n").find("line 3: expected 6 fields"),
      std::string::npos);
  EXPECT_NE(error_of("n.csv", header + "0,a,1,abc,3,4\n").find("line 2: y 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("t.csv", header + "0,a,1,2x,3,4\n").find("line 2: y '2x'"), std::string::npos);
  EXPECT_NE(error_of("w.csv", header + "\n0,a,1,2,0,4\n").find("line 3: width and height"),
            std::string::npos);
  EXPECT_NE(error_of("fr.csv", header + "-1,a,1,2,3,4\n").find("line 2: frame"), std::string::npos);
  EXPECT_NE(error_of("fi.csv", header + "1.5,a,1,2,3,4\n").find("line 2: frame"),
            std::string::npos);
  EXPECT_NE(error_of("l.csv", header + "1,,1,2,3,4\n").find("line 2: label is empty"),
            std::string::npos);
  EXPECT_NE(error_of("s.csv", "frame,label,x,y,width,height,score\n1,a,1,2,3,4,1.5\n")
                .find("line 2: score must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of("nan.csv", header + "1,a,nan,2,3,4\n").find("line 2: x and y must be finite"),
            std::string::npos);
  EXPECT_NE(error_of("e.csv", "").find("no header"), std::string::npos);
}

TEST_F(DetectionFile, MalformedJsonNamesTheLine) {
  const std::string ok = "{\"frame\":0,\"label\":\"a\",\"x\":1,\"y\":1,\"width\":1,\"height\":1}\n";
  EXPECT_NE(error_of("a.jsonl", ok + "{\"frame\":0,\n").find("line 2: not valid JSON"),
            std::string::npos);
  EXPECT_NE(error_of("b.jsonl", ok + ok + "[1,2]\n").find("line 3: expected one JSON object"),
            std::string::npos);
  EXPECT_NE(error_of("c.jsonl", "{\"frame\":0,\"x\":1,\"y\":1,\"width\":1,\"height\":1}\n")
                .find("line 1: missing string \"label\""),
            std::string::npos);
  EXPECT_NE(error_of("d.jsonl", "{\"frame\":0,\"label\":\"a\",\"x\":1,\"width\":1,\"height\":1}\n")
                .find("line 1: missing \"y\""),
            std::string::npos);
  EXPECT_NE(error_of("e.json",
                     "{\"frame\":0,\"label\":\"a\",\"x\":\"1\",\"y\":1,\"width\":1,"
                     "\"height\":1}\n")
                .find("line 1: \"x\" is not a number"),
            std::string::npos);
}

TEST_F(DetectionFile, MissingFileAndUnknownExtension) {
  EXPECT_NE(error_of("x.txt", "frame\n").find("unknown extension"), std::string::npos);
  EXPECT_THROW(read_detections_file((dir_ / "absent.csv").string()), DetectionFileError);
}

}  // namespace
}  // namespace ratslam::detection
