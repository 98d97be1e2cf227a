#include "frontends/box_mean.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace ratslam::frontends {
namespace {

// box_mean against cv::boxFilter (normalised, BORDER_REFLECT) on random data: 1 to 4
// channels, odd and even sizes, radii up to and beyond the image size (the reflection then
// wraps more than once).
TEST(BoxMean, EqualsOpenCvsBoxFilterWithReflectedBorders) {
  cv::RNG rng(5);
  const struct {
    int rows, cols, radius;
  } cases[] = {{37, 53, 1}, {36, 64, 2}, {20, 17, 5}, {5, 7, 6}, {1, 9, 2}, {9, 1, 3}};
  for (int channels = 1; channels <= 4; ++channels) {
    for (const auto& c : cases) {
      cv::Mat src(c.rows, c.cols, CV_32FC(channels));
      rng.fill(src, cv::RNG::UNIFORM, -1.0, 3.0);
      cv::Mat expected, got;
      const int w = 2 * c.radius + 1;
      cv::boxFilter(src, expected, CV_32F, cv::Size(w, w), cv::Point(-1, -1), true,
                    cv::BORDER_REFLECT);
      box_mean(src, got, c.radius);
      ASSERT_EQ(got.type(), src.type());
      ASSERT_EQ(got.size(), src.size());
      EXPECT_LT(cv::norm(got, expected, cv::NORM_INF), 1e-5)
          << channels << " channels, " << c.rows << "x" << c.cols << ", radius " << c.radius;
    }
  }
}

TEST(BoxMean, HandComputedCornerAndReusedOutput) {
  // 3x3 of 0..8, radius 1: the top-left window reflects to rows {0, 0, 1} and columns
  // {0, 0, 1}, so its mean is (4*0 + 2*1 + 2*3 + 4) / 9 = 12 / 9.
  cv::Mat src = (cv::Mat_<float>(3, 3) << 0, 1, 2, 3, 4, 5, 6, 7, 8);
  cv::Mat out(3, 3, CV_32F, cv::Scalar(99));  // stale contents must not leak into the result
  box_mean(src, out, 1);
  EXPECT_NEAR(out.at<float>(0, 0), 12.0f / 9.0f, 1e-6);
  EXPECT_NEAR(out.at<float>(1, 1), 4.0f, 1e-6);
  EXPECT_THROW(box_mean(src, out, 0), std::invalid_argument);
  EXPECT_THROW(box_mean(cv::Mat(3, 3, CV_8UC1), out, 1), std::invalid_argument);
  EXPECT_THROW(box_mean(src, src, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::frontends
