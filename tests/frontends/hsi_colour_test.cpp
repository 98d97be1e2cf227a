#include "frontends/hsi_colour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ratslam::frontends {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(RgbToHsi, PrimariesAndGrey) {
  Hsi red = rgb_to_hsi(1, 0, 0);
  EXPECT_NEAR(red.h, 0.0, 1e-12);
  EXPECT_NEAR(red.s, 1.0, 1e-12);
  EXPECT_NEAR(red.i, 1.0 / 3.0, 1e-12);
  Hsi green = rgb_to_hsi(0, 1, 0);
  EXPECT_NEAR(green.h, 2.0 * kPi / 3.0, 1e-12);  // B <= G: theta
  Hsi blue = rgb_to_hsi(0, 0, 1);
  EXPECT_NEAR(blue.h, 4.0 * kPi / 3.0, 1e-12);  // B > G: 2 pi - theta
  Hsi grey = rgb_to_hsi(0.5, 0.5, 0.5);
  EXPECT_EQ(grey.h, 0.0);
  EXPECT_NEAR(grey.s, 0.0, 1e-12);
  EXPECT_NEAR(grey.i, 0.5, 1e-12);
  Hsi black = rgb_to_hsi(0, 0, 0);
  EXPECT_EQ(black.s, 0.0);
  EXPECT_EQ(black.i, 0.0);
}

TEST(RgbToHsi, KnownValueByHand) {
  // r=0.8, g=0.4, b=0.2: num = 0.5 (0.4 + 0.6) = 0.5, den = sqrt(0.16 + 0.6*0.2) = sqrt(0.28).
  Hsi p = rgb_to_hsi(0.8, 0.4, 0.2);
  EXPECT_NEAR(p.h, std::acos(0.5 / std::sqrt(0.28)), 1e-12);
  EXPECT_NEAR(p.s, 1.0 - 3.0 * 0.2 / 1.4, 1e-12);
  EXPECT_NEAR(p.i, 1.4 / 3.0, 1e-12);
  // Yellow (1, 1, 0): theta = acos(0.5 / 1) = 60 degrees.
  EXPECT_NEAR(rgb_to_hsi(1, 1, 0).h, kPi / 3.0, 1e-12);
  // Magenta (1, 0, 1): B > G, 360 - 60 degrees.
  EXPECT_NEAR(rgb_to_hsi(1, 0, 1).h, 5.0 * kPi / 3.0, 1e-12);
}

TEST(HsiToRgb, RoundTripOverRandomColours) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 10000; ++k) {
    const double r = u(rng), g = u(rng), b = u(rng);
    double r2 = 0, g2 = 0, b2 = 0;
    hsi_to_rgb(rgb_to_hsi(r, g, b), r2, g2, b2);
    EXPECT_NEAR(r2, r, 1e-9);
    EXPECT_NEAR(g2, g, 1e-9);
    EXPECT_NEAR(b2, b, 1e-9);
  }
}

TEST(HsiImage, EightBitRoundTripIsExact) {
  cv::Mat bgr(16, 16, CV_8UC3);
  cv::randu(bgr, 0, 256);
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 0};
  bgr.at<cv::Vec3b>(0, 1) = {128, 128, 128};
  const cv::Mat back = hsi_to_bgr(bgr_to_hsi(bgr));
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);
  EXPECT_THROW(bgr_to_hsi(cv::Mat(4, 4, CV_8UC1)), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::frontends
