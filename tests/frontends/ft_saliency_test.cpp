#include "frontends/ft_saliency.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace ratslam::frontends {
namespace {

TEST(FtSaliency, DistinctBlobIsMostSalient) {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(90, 120, 100));
  cv::circle(img, {110, 40}, 12, cv::Scalar(20, 30, 230), cv::FILLED);
  const cv::Mat s = ft_saliency(img);
  ASSERT_EQ(s.type(), CV_8UC1);
  cv::Point at;
  cv::minMaxLoc(s, nullptr, nullptr, nullptr, &at);
  EXPECT_LT(cv::norm(at - cv::Point(110, 40)), 12.0);
  EXPECT_EQ(s.at<uchar>(40, 110), 255);
  EXPECT_LT(s.at<uchar>(100, 20), 20);
  EXPECT_EQ(cv::norm(s, ft_saliency(img), cv::NORM_INF), 0.0);  // deterministic
}

TEST(FtSaliency, UniformImageIsAllZero) {
  const cv::Mat s = ft_saliency(cv::Mat(10, 10, CV_8UC3, cv::Scalar(5, 6, 7)));
  EXPECT_EQ(cv::countNonZero(s), 0);
  EXPECT_THROW(ft_saliency(cv::Mat(4, 4, CV_32FC1)), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::frontends
