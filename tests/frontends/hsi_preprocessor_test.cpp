#include "frontends/hsi_preprocessor.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/image_quality.hpp"
#include "frontends/guided_filter.hpp"
#include "frontends/hsi_colour.hpp"

namespace ratslam::frontends {
namespace {

cv::Mat synthetic_scene() {
  cv::Mat img(90, 160, CV_8UC3);
  cv::RNG rng(11);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 0);
  return img;
}

TEST(HsiPreprocessor, OutputsGreyOfTheInputSizeDeterministically) {
  HsiPreprocessor stage;
  const cv::Mat img = synthetic_scene();
  const cv::Mat a = stage.apply(img);
  const cv::Mat b = stage.apply(img);
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(a.size(), img.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  HsiPreprocessor other;  // a fresh stage gives the same too
  EXPECT_EQ(cv::norm(a, other.apply(img), cv::NORM_INF), 0.0);
  EXPECT_EQ(stage.apply(cv::Mat(20, 30, CV_8UC1, cv::Scalar(40))).type(), CV_8UC1);
  EXPECT_THROW(stage.apply(cv::Mat(4, 4, CV_32FC3)), std::invalid_argument);
}

TEST(HsiPreprocessor, WithBothFiltersOffItIsTheHsiRoundTrip) {
  HsiPreprocessorParams p;
  p.use_guided = false;
  p.use_homomorphic = false;
  HsiPreprocessor stage(p);
  const cv::Mat img = synthetic_scene();
  EXPECT_EQ(cv::norm(stage.apply_colour(img), img, cv::NORM_INF), 0.0);
}

TEST(HsiPreprocessor, FastInverseEqualsTheExplicitHsiPath) {
  // The stage's trig-free inverse against bgr_to_hsi / hsi_to_bgr with the same filters.
  const cv::Mat img = synthetic_scene();
  HsiPreprocessor stage;
  HsiImage hsi = bgr_to_hsi(img);
  HomomorphicFilter hf;
  hsi.i = hf.apply(hsi.i);
  hsi.s = guided_filter(hsi.s, hsi.s, 2, 0.8);
  EXPECT_LE(cv::norm(stage.apply_colour(img), hsi_to_bgr(hsi), cv::NORM_INF), 1.0);
}

TEST(HsiPreprocessor, DarkenedCopyMovesCloserToTheOriginal) {
  // Illumination robustness in miniature: a darker, gamma-changed copy of the scene differs
  // less from the original after the stage than before it (mean absolute grey difference).
  const cv::Mat img = synthetic_scene();
  cv::Mat dark;
  img.convertTo(dark, CV_32F, 1.0 / 255.0);
  cv::pow(dark, 1.5, dark);
  dark.convertTo(dark, CV_8U, 0.6 * 255.0);
  cv::Mat g0, g1;
  cv::cvtColor(img, g0, cv::COLOR_BGR2GRAY);
  cv::cvtColor(dark, g1, cv::COLOR_BGR2GRAY);
  HsiPreprocessor stage;
  const double before = cv::norm(g0, g1, cv::NORM_L1);
  const double after = cv::norm(stage.apply(img), stage.apply(dark), cv::NORM_L1);
  EXPECT_LT(after, before);
}

}  // namespace
}  // namespace ratslam::frontends
