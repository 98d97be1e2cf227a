#include "eval/perturbation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/expect_error.hpp"

namespace ratslam::eval {
namespace {

cv::Mat grey(int value, int size = 200) { return cv::Mat(size, size, CV_8UC1, cv::Scalar(value)); }

bool same(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF) == 0.0; }

TEST(Perturbation, NoiseIsDeterministicForSeedAndFrame) {
  const Perturbation p = parse_perturbation("noise:sigma=0.05,seed=3");
  const cv::Mat image = grey(128, 64);
  EXPECT_TRUE(same(p.apply(image, 7), p.apply(image, 7)));
  EXPECT_FALSE(same(p.apply(image, 7), p.apply(image, 8)));
  EXPECT_FALSE(
      same(p.apply(image, 7), parse_perturbation("noise:sigma=0.05,seed=4").apply(image, 7)));
  // Parsing the same spec again gives the same perturbation.
  EXPECT_TRUE(
      same(p.apply(image, 2), parse_perturbation("noise:sigma=0.05,seed=3").apply(image, 2)));
}

TEST(Perturbation, NoiseHasTheRequestedStandardDeviation) {
  const cv::Mat image = grey(128, 300);
  cv::Mat out;
  parse_perturbation("noise:sigma=0.05,seed=1").apply(image, 0).convertTo(out, CV_64F);
  cv::Scalar mean, sd;
  cv::meanStdDev(out, mean, sd);
  EXPECT_NEAR(mean[0], 128.0, 0.2);
  EXPECT_NEAR(sd[0], 0.05 * 255.0, 0.3);  // 12.75 (rounding adds 1/12 in variance)
}

TEST(Perturbation, NoiseSigmaDrawnFromSeedLiesInRange) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const double s = noise_sigma_from_seed(seed);
    EXPECT_GE(s, 0.01);
    EXPECT_LT(s, 0.1);
  }
  EXPECT_EQ(noise_sigma_from_seed(5), noise_sigma_from_seed(5));
  EXPECT_NE(noise_sigma_from_seed(5), noise_sigma_from_seed(6));
  const Perturbation p = parse_perturbation("noise:seed=5");
  EXPECT_DOUBLE_EQ(p.steps()[0].sigma, noise_sigma_from_seed(5));
  EXPECT_NE(p.describe().find("sigma="), std::string::npos);
}

TEST(Perturbation, BrightnessShiftsAndSaturates) {
  const cv::Mat up = parse_perturbation("brightness:offset=10").apply(grey(100, 8), 0);
  EXPECT_EQ(cv::mean(up)[0], 110.0);
  EXPECT_EQ(cv::mean(parse_perturbation("brightness:offset=-10").apply(grey(5, 8), 0))[0], 0.0);
  EXPECT_EQ(cv::mean(parse_perturbation("brightness:offset=10").apply(grey(250, 8), 0))[0], 255.0);
  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat c = parse_perturbation("brightness:offset=10").apply(colour, 0);
  EXPECT_EQ(c.at<cv::Vec3b>(1, 1), cv::Vec3b(20, 30, 40));
}

TEST(Perturbation, GammaOnKnownValues) {
  const Perturbation p = parse_perturbation("gamma:g=2");
  // 255 * (128/255)^2 = 64.25
  EXPECT_EQ(p.apply(grey(128, 4), 0).at<uchar>(0, 0), 64);
  EXPECT_EQ(p.apply(grey(255, 4), 0).at<uchar>(0, 0), 255);
  EXPECT_EQ(p.apply(grey(0, 4), 0).at<uchar>(0, 0), 0);
  // 255 * (64/255)^0.5 = 127.75
  EXPECT_EQ(parse_perturbation("gamma:g=0.5").apply(grey(64, 4), 0).at<uchar>(0, 0), 128);
}

TEST(Perturbation, MotionBlurKernelAndEffect) {
  const cv::Mat k = motion_blur_kernel(9, 0);
  EXPECT_EQ(k.rows, 9);
  EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-6);
  EXPECT_NEAR(cv::sum(k.row(4))[0], 1.0, 1e-6);  // horizontal line through the centre
  EXPECT_NEAR(cv::sum(motion_blur_kernel(9, 90).col(4))[0], 1.0, 1e-6);
  EXPECT_EQ(motion_blur_kernel(4, 0).rows, 5);  // even lengths get an odd kernel
  // A vertical edge: horizontal blur spreads it, vertical blur leaves it.
  cv::Mat edge = grey(0, 40);
  edge.colRange(20, 40).setTo(200);
  const cv::Mat h = parse_perturbation("blur:length=9,angle=0").apply(edge, 0);
  const cv::Mat v = parse_perturbation("blur:length=9,angle=90").apply(edge, 0);
  EXPECT_GT(h.at<uchar>(20, 18), 0);
  EXPECT_LT(h.at<uchar>(20, 21), 200);
  EXPECT_TRUE(same(v, edge));
  EXPECT_TRUE(same(parse_perturbation("blur:length=1").apply(edge, 0), edge));
}

TEST(Perturbation, ChainAppliesInOrder) {
  // brightness then gamma: 255 * (138/255)^2 = 74.68; gamma then brightness: 64.25 + 10 = 74.25
  EXPECT_EQ(
      parse_perturbation("brightness:offset=10+gamma:g=2").apply(grey(128, 2), 0).at<uchar>(0, 0),
      75);
  EXPECT_EQ(
      parse_perturbation("gamma:g=2+brightness:offset=10").apply(grey(128, 2), 0).at<uchar>(0, 0),
      74);
  EXPECT_EQ(parse_perturbation("gamma:g=2+brightness:offset=10").describe(),
            "gamma:g=2+brightness:offset=10");
}

TEST(Perturbation, EmptySpecIsIdentity) {
  const Perturbation p = parse_perturbation("");
  EXPECT_TRUE(p.empty());
  EXPECT_TRUE(same(p.apply(grey(9, 3), 0), grey(9, 3)));
}

TEST(Perturbation, MalformedSpecsNameTheProblem) {
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("fog:d=1"), {"fog", "valid"});
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("noise:sd=1"), "'sd'");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("noise:sigma=abc"), "abc");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("noise:sigma"), "KEY=VALUE");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("gamma:g=0"), "g must be");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("gamma"), "g=VALUE");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("blur:length=0"), "length");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("noise:seed=-2"), "seed");
  EXPECT_ERROR_MENTIONING(PerturbationError, parse_perturbation("gamma:g=2+"), "empty step");
}

}  // namespace
}  // namespace ratslam::eval
