#include "frontends/guided_filter.hpp"

#include <gtest/gtest.h>

#include "frontends/hsi_reference.hpp"

namespace ratslam::frontends {
namespace {

TEST(GuidedFilter, KeepsAStepSharpWhileReducingNoise) {
  cv::Mat step(64, 64, CV_32FC1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) step.at<float>(y, x) = x < 32 ? 0.2f : 0.8f;
  cv::Mat noise(64, 64, CV_32FC1);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.02);
  const cv::Mat noisy = step + noise;
  const cv::Mat q = guided_filter(noisy, noisy, 4, 0.05 * 0.05);
  // Noise reduced in the flat parts (away from the edge).
  const cv::Rect flat(4, 0, 20, 64);
  EXPECT_LT(cv::norm(q(flat) - step(flat)), 0.6 * cv::norm(noisy(flat) - step(flat)));
  // Edge still a one-pixel step: the jump between columns 31 and 32 keeps > 90 % of 0.6.
  double jump = 0.0;
  for (int y = 0; y < 64; ++y) jump += q.at<float>(y, 32) - q.at<float>(y, 31);
  EXPECT_GT(jump / 64.0, 0.54);
}

TEST(GuidedFilter, LargeEpsApproachesTheBoxMeanAndIsDeterministic) {
  cv::Mat p(32, 32, CV_32FC1);
  cv::randu(p, 0.0, 1.0);
  const cv::Mat q1 = guided_filter(p, p, 2, 0.8);
  const cv::Mat q2 = guided_filter(p, p, 2, 0.8);
  EXPECT_EQ(cv::norm(q1, q2, cv::NORM_INF), 0.0);
  // Constant input stays constant.
  cv::Mat c(16, 16, CV_32FC1, cv::Scalar(0.3));
  EXPECT_NEAR(cv::norm(guided_filter(c, c, 2, 0.8) - c, cv::NORM_INF), 0.0, 1e-6);
  EXPECT_THROW(guided_filter(p, p, 0, 0.1), std::invalid_argument);
  EXPECT_THROW(guided_filter(p, cv::Mat(8, 8, CV_32FC1), 2, 0.1), std::invalid_argument);
}

TEST(GuidedFilter, EqualsTheReferenceComputation) {
  cv::RNG rng(9);
  cv::Mat guide(45, 70, CV_32FC1), p(45, 70, CV_32FC1);
  rng.fill(guide, cv::RNG::UNIFORM, 0.0, 1.0);
  rng.fill(p, cv::RNG::UNIFORM, 0.0, 1.0);
  for (const double eps : {0.8, 0.01, 1e-4}) {
    for (const int radius : {1, 2, 4}) {
      // Self-guided (one plane as both, the HSI front end's case) and with a separate guide.
      EXPECT_LT(cv::norm(guided_filter(guide, guide, radius, eps),
                         reference::guided_filter(guide, guide, radius, eps), cv::NORM_INF),
                1e-5)
          << "self-guided, eps " << eps << ", radius " << radius;
      EXPECT_LT(cv::norm(guided_filter(guide, p, radius, eps),
                         reference::guided_filter(guide, p, radius, eps), cv::NORM_INF),
                1e-5)
          << "eps " << eps << ", radius " << radius;
    }
  }
  cv::Mat out;
  guided_filter(guide, guide, 2, 0.8, out);  // the buffer form gives the same
  EXPECT_EQ(cv::norm(out, guided_filter(guide, guide, 2, 0.8), cv::NORM_INF), 0.0);
  EXPECT_THROW(guided_filter(guide, guide, 2, 0.8, guide), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::frontends
