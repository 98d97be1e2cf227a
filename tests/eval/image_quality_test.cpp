#include "eval/image_quality.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ratslam::eval {
namespace {

TEST(ImageEntropy, TwoEqualLevelsIsOneBit) {
  cv::Mat m(4, 4, CV_8UC1, cv::Scalar(10));
  m.rowRange(0, 2).setTo(200);
  EXPECT_DOUBLE_EQ(image_entropy(m), 1.0);
}

TEST(ImageEntropy, ConstantIsZeroAndFourLevelsTwoBits) {
  EXPECT_DOUBLE_EQ(image_entropy(cv::Mat(5, 5, CV_8UC1, cv::Scalar(7))), 0.0);
  cv::Mat m(2, 2, CV_8UC1);
  m.at<uchar>(0, 0) = 0;
  m.at<uchar>(0, 1) = 1;
  m.at<uchar>(1, 0) = 2;
  m.at<uchar>(1, 1) = 3;
  EXPECT_DOUBLE_EQ(image_entropy(m), 2.0);
}

TEST(ImageEntropy, ColourIsConvertedToGrey) {
  cv::Mat m(4, 4, CV_8UC3, cv::Scalar(50, 50, 50));
  m.colRange(0, 2).setTo(cv::Scalar(220, 220, 220));
  EXPECT_NEAR(image_entropy(m), 1.0, 1e-12);
}

TEST(ImageEntropy, RejectsEmptyAndNon8Bit) {
  EXPECT_THROW(image_entropy(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(image_entropy(cv::Mat(2, 2, CV_32F, cv::Scalar(0))), std::invalid_argument);
}

TEST(PixelStatistics, MeanAndPopulationVariance) {
  cv::Mat m = (cv::Mat_<uchar>(1, 4) << 0, 2, 4, 6);
  EXPECT_DOUBLE_EQ(pixel_mean(m), 3.0);
  EXPECT_DOUBLE_EQ(pixel_variance(m), 5.0);  // (9 + 1 + 1 + 9) / 4
  cv::Mat colour(1, 1, CV_8UC3, cv::Scalar(0, 3, 6));
  EXPECT_DOUBLE_EQ(pixel_mean(colour), 3.0);
  EXPECT_DOUBLE_EQ(pixel_variance(colour), 6.0);
}

TEST(CosineSimilarity, KnownVectors) {
  cv::Mat a = (cv::Mat_<uchar>(1, 2) << 1, 0), b = (cv::Mat_<uchar>(1, 2) << 0, 5);
  cv::Mat c = (cv::Mat_<uchar>(1, 2) << 3, 3), d = (cv::Mat_<uchar>(1, 2) << 6, 6);
  EXPECT_DOUBLE_EQ(cosine_similarity(a, b), 0.0);
  EXPECT_NEAR(cosine_similarity(c, d), 1.0, 1e-12);
  EXPECT_NEAR(cosine_similarity(a, c), 1.0 / std::sqrt(2.0), 1e-12);
  cv::Mat z = cv::Mat::zeros(1, 2, CV_8UC1);
  EXPECT_DOUBLE_EQ(cosine_similarity(z, z), 1.0);
  EXPECT_DOUBLE_EQ(cosine_similarity(z, a), 0.0);
  EXPECT_THROW(cosine_similarity(a, cv::Mat::zeros(2, 2, CV_8UC1)), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::eval
