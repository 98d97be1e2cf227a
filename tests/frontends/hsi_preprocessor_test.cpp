#include "frontends/hsi_preprocessor.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/image_quality.hpp"
#include "frontends/guided_filter.hpp"
#include "frontends/hsi_colour.hpp"
#include "frontends/hsi_reference.hpp"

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

// The optimised stage (fused passes, integer-unit weights, own box filter, FFTW) against the
// reference computation written out plane by plane in hsi_reference.hpp, on a random image
// with grey, black and white patches (the S = 0 cases). 8-bit rounding of values within float
// rounding of a .5 boundary may go either way, so: at most 1 apart, and almost every value equal.
TEST(HsiPreprocessor, EqualsTheReferenceComputation) {
  cv::RNG rng(17);
  for (const cv::Size size : {cv::Size(640, 360), cv::Size(101, 57)}) {
    cv::Mat img(size, CV_8UC3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(img, img, cv::Size(3, 3), 0);
    img(cv::Rect(0, 0, 20, 10)).setTo(cv::Scalar(90, 90, 90));
    img(cv::Rect(20, 0, 20, 10)).setTo(cv::Scalar(0, 0, 0));
    img(cv::Rect(40, 0, 20, 10)).setTo(cv::Scalar(255, 255, 255));
    // Each filter on and off at the odd size; both on (the default) at 640x360.
    for (int filters = size.width == 640 ? 3 : 0; filters < 4; ++filters) {
      HsiPreprocessorParams p;
      p.use_homomorphic = filters & 1;
      p.use_guided = filters & 2;
      HsiPreprocessor stage(p);
      const cv::Mat got = stage.apply_colour(img);
      const cv::Mat expected = reference::hsi_stage(img, p);
      EXPECT_LE(cv::norm(got, expected, cv::NORM_INF), 1.0) << size << " filters " << filters;
      cv::Mat differ;
      cv::compare(got, expected, differ, cv::CMP_NE);
      EXPECT_LT(cv::countNonZero(differ.reshape(1)), 0.001 * got.total() * 3)
          << size << " filters " << filters;
    }
  }
}

// apply() fuses the grey conversion into the last pass: it must equal cvtColor of
// apply_colour's image exactly.
TEST(HsiPreprocessor, GreyEqualsCvtColorOfTheColourResult) {
  cv::Mat img(90, 160, CV_8UC3);
  cv::RNG(23).fill(img, cv::RNG::UNIFORM, 0, 256);  // unblurred: all channel combinations
  for (int filters = 0; filters < 4; ++filters) {
    HsiPreprocessorParams p;
    p.use_homomorphic = filters & 1;
    p.use_guided = filters & 2;
    HsiPreprocessor stage(p);
    cv::Mat grey;
    cv::cvtColor(stage.apply_colour(img), grey, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::norm(stage.apply(img), grey, cv::NORM_INF), 0.0) << "filters " << filters;
  }
}

// With both filters off the stage is the identity on BGR, and its grey is cvtColor's: on every
// one of the 2^24 colours (a 256x256 image per blue level).
TEST(HsiPreprocessor, IdentityAndGreyOnEveryColour) {
  HsiPreprocessorParams off;
  off.use_homomorphic = off.use_guided = false;
  HsiPreprocessor identity(off);
  cv::Mat img(256, 256, CV_8UC3), grey;
  for (int b = 0; b < 256; ++b) {
    for (int g = 0; g < 256; ++g)
      for (int r = 0; r < 256; ++r) img.at<cv::Vec3b>(g, r) = cv::Vec3b(b, g, r);
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    ASSERT_EQ(cv::norm(identity.apply_colour(img), img, cv::NORM_INF), 0.0) << "blue " << b;
    ASSERT_EQ(cv::norm(identity.apply(img), grey, cv::NORM_INF), 0.0) << "blue " << b;
  }
}

}  // namespace
}  // namespace ratslam::frontends
