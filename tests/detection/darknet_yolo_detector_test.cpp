// The YOLOv2 path end to end on a Darknet network the test writes itself: input 2x2, one 1x1
// convolution with hand-chosen weights (7 filters = 1 anchor x (4 coords + objectness + 2
// classes)), then a [region] layer. Expected boxes follow YOLOv2's decoding by hand:
// x = (col + sigmoid(tx)) / 2, w = exp(tw) * anchor_w / 2, objectness sigmoid(to),
// class score = objectness * softmax(c)_k.
#include "detection/darknet_yolo_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <vector>

namespace ratslam::detection {
namespace {

namespace fs = std::filesystem;

double sigmoid(double v) { return 1.0 / (1.0 + std::exp(-v)); }

class TinyYolo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("ratslam_tiny_yolo_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.cfg") << "[net]\nbatch=1\nwidth=2\nheight=2\nchannels=3\n\n"
                                        "[convolutional]\nfilters=7\nsize=1\nstride=1\npad=0\n"
                                        "activation=linear\n\n"
                                        "[region]\nanchors=1,1\nclasses=2\ncoords=4\nnum=1\n"
                                        "softmax=1\nthresh=0.01\n";
    std::ofstream(dir_ / "tiny.names") << "apple\nplum\n";
    // Filter rows: tx, ty, tw, th, objectness, class apple, class plum; columns: input R, G, B
    // (blobFromImage swaps BGR to RGB) on values scaled to [0, 1].
    const float bias[7] = {0, 0, 0, 0, -10, 0, 0};
    const float w[7][3] = {{0, 0, 0},   {0, 0, 0}, {0, 0, 0}, {0, 0, 0},
                           {20, 0, 20}, {4, 0, 0}, {0, 0, 4}};
    std::ofstream out(dir_ / "tiny.weights", std::ios::binary);
    const std::int32_t header[3] = {0, 2, 0};  // major, minor, revision: 64-bit "seen" follows
    const std::uint64_t seen = 0;
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    out.write(reinterpret_cast<const char*>(&seen), sizeof seen);
    out.write(reinterpret_cast<const char*>(bias), sizeof bias);
    out.write(reinterpret_cast<const char*>(w), sizeof w);
  }
  void TearDown() override { fs::remove_all(dir_); }

  YoloParams params() const {
    YoloParams p;
    p.cfg_path = (dir_ / "tiny.cfg").string();
    p.weights_path = (dir_ / "tiny.weights").string();
    p.names_path = (dir_ / "tiny.names").string();
    return p;
  }
  fs::path dir_;
};

TEST_F(TinyYolo, DecodesHandChosenWeightsIntoTheExpectedBoxes) {
  DarknetYoloDetector yolo(params());
  ASSERT_EQ(yolo.class_names(), (std::vector<std::string>{"apple", "plum"}));
  // 100x100 BGR quadrants; resizing to the 2x2 input samples inside each quadrant.
  cv::Mat image(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  image(cv::Rect(0, 0, 50, 50)).setTo(cv::Scalar(0, 0, 255));    // top-left red: apple
  image(cv::Rect(50, 50, 50, 50)).setTo(cv::Scalar(255, 0, 0));  // bottom-right blue: plum
  image(cv::Rect(50, 0, 50, 50)).setTo(cv::Scalar(0, 0, 128));   // top-right dim red: apple
  const std::vector<Detection> boxes = yolo.detect(image, 0);
  ASSERT_EQ(boxes.size(), 3u);
  const double strong = sigmoid(10.0) * std::exp(4.0) / (std::exp(4.0) + 1.0);
  const double r = 128.0 / 255.0;
  const double weak = sigmoid(20 * r - 10) * std::exp(4 * r) / (std::exp(4 * r) + 1.0);
  // Best score first; the two strong boxes tie, so check by label.
  for (const Detection& d : boxes) {
    EXPECT_NEAR(d.width, 50.0, 1e-3);  // exp(0) * anchor 1 / grid 2 of 100 px
    EXPECT_NEAR(d.height, 50.0, 1e-3);
    if (d.label == "plum") {
      EXPECT_NEAR(d.x, 75.0, 1e-3);  // (1 + sigmoid(0)) / 2
      EXPECT_NEAR(d.y, 75.0, 1e-3);
      EXPECT_NEAR(d.score, strong, 1e-4);
    } else {
      ASSERT_EQ(d.label, "apple");
      EXPECT_NEAR(d.y, 25.0, 1e-3);
      if (d.x < 50) {
        EXPECT_NEAR(d.x, 25.0, 1e-3);
        EXPECT_NEAR(d.score, strong, 1e-4);
      } else {
        EXPECT_NEAR(d.x, 75.0, 1e-3);
        EXPECT_NEAR(d.score, weak, 1e-4);
      }
    }
  }
  EXPECT_NEAR(boxes.back().score, weak, 1e-4);
}

TEST_F(TinyYolo, ConfidenceThresholdDropsTheWeakBox) {
  YoloParams p = params();
  p.confidence_threshold = 0.6;  // the weak apple scores about 0.449
  DarknetYoloDetector yolo(p);
  cv::Mat image(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  image(cv::Rect(0, 0, 50, 50)).setTo(cv::Scalar(0, 0, 255));
  image(cv::Rect(50, 0, 50, 50)).setTo(cv::Scalar(0, 0, 128));
  const std::vector<Detection> boxes = yolo.detect(image, 0);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].label, "apple");
  EXPECT_NEAR(boxes[0].x, 25.0, 1e-3);
}

TEST_F(TinyYolo, BlackImageHasNoBoxes) {
  DarknetYoloDetector yolo(params());
  EXPECT_TRUE(yolo.detect(cv::Mat(40, 60, CV_8UC3, cv::Scalar(0, 0, 0)), 0).empty());
}

TEST_F(TinyYolo, NamesFileThatDoesNotMatchTheNetworkIsRejected) {
  std::ofstream(dir_ / "tiny.names") << "apple\nplum\npear\n";
  DarknetYoloDetector yolo(params());
  cv::Mat image(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(yolo.detect(image, 0), std::runtime_error);
}

TEST_F(TinyYolo, MissingFilesAreNamed) {
  YoloParams p = params();
  p.weights_path = (dir_ / "absent.weights").string();
  try {
    DarknetYoloDetector yolo(p);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.weights"), std::string::npos) << e.what();
  }
}

// Hand-made region rows: NMS within a class, not across classes.
TEST(DecodeRegionOutput, SuppressesOverlapsWithinAClassOnly) {
  const std::vector<std::string> names{"a", "b"};
  // x, y, w, h, objectness, p_a, p_b (relative to a 200x100 image)
  const float data[4][7] = {{0.50f, 0.5f, 0.4f, 0.4f, 0.9f, 0.90f, 0.00f},
                            {0.52f, 0.5f, 0.4f, 0.4f, 0.8f, 0.80f, 0.00f},   // IoU 0.9 with row 0
                            {0.51f, 0.5f, 0.4f, 0.4f, 0.7f, 0.00f, 0.70f},   // other class
                            {0.10f, 0.1f, 0.1f, 0.1f, 0.1f, 0.10f, 0.05f}};  // below threshold
  const cv::Mat rows(4, 7, CV_32F, const_cast<float*>(&data[0][0]));
  const std::vector<Detection> boxes =
      DarknetYoloDetector::decode_region_output(rows, names, cv::Size(200, 100), 0.25, 0.45);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].label, "a");
  EXPECT_NEAR(boxes[0].score, 0.9, 1e-6);
  EXPECT_NEAR(boxes[0].x, 100.0, 1e-4);
  EXPECT_NEAR(boxes[0].y, 50.0, 1e-4);
  EXPECT_NEAR(boxes[0].width, 80.0, 1e-4);
  EXPECT_NEAR(boxes[0].height, 40.0, 1e-4);
  EXPECT_EQ(boxes[1].label, "b");
  EXPECT_NEAR(boxes[1].x, 102.0, 1e-4);
  // A looser NMS keeps both "a" boxes.
  EXPECT_EQ(
      DarknetYoloDetector::decode_region_output(rows, names, cv::Size(200, 100), 0.25, 0.95).size(),
      3u);
}

}  // namespace
}  // namespace ratslam::detection
