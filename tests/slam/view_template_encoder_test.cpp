// ViewTemplateEncoder and ViewTemplateParams::validate: expected values are worked out by hand
// from the pipeline in the reference (§2): crop, block average, global and patch normalisation.
#include "slam/view_template_encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common/parameter_check.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

constexpr double kTol = 1e-12;

ViewTemplateParams params_for(int cells_x, int cells_y) {
  ViewTemplateParams p;
  p.template_x_size = cells_x;
  p.template_y_size = cells_y;
  p.vt_shift_match = 0;
  return p;
}

// A one-row grey image with the given values.
cv::Mat grey_row(const std::vector<int>& values) {
  cv::Mat image(1, static_cast<int>(values.size()), CV_8UC1);
  for (int x = 0; x < image.cols; ++x) image.at<std::uint8_t>(0, x) = values[x];
  return image;
}

void expect_pixels(const ViewTemplate& t, const std::vector<double>& expected) {
  ASSERT_EQ(t.pixels.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(t.pixels[i], expected[i], kTol) << "pixel " << i;
  }
}

TEST(ViewTemplateEncoder, BlockAveragesGreyImage) {
  cv::Mat image = (cv::Mat_<std::uint8_t>(2, 4) << 0, 51, 102, 153, 204, 255, 0, 51);
  const ViewTemplate t = ViewTemplateEncoder(params_for(2, 1)).encode(image);
  // Blocks are 2x2: (0+51+204+255)/4/255 = 0.5 and (102+153+0+51)/4/255 = 0.3.
  expect_pixels(t, {0.5, 0.3});
  EXPECT_NEAR(t.mean, 0.4, kTol);
}

TEST(ViewTemplateEncoder, StoresRowMajor) {
  cv::Mat image = (cv::Mat_<std::uint8_t>(2, 2) << 0, 51, 102, 255);
  const ViewTemplate t = ViewTemplateEncoder(params_for(2, 2)).encode(image);
  expect_pixels(t, {0.0, 0.2, 0.4, 1.0});  // index x + y*X
}

TEST(ViewTemplateEncoder, DropsLeftoverPixels) {
  // 5 columns into 2 blocks of 2: the last column (255) must not count.
  const ViewTemplate t =
      ViewTemplateEncoder(params_for(2, 1)).encode(grey_row({10, 20, 30, 40, 255}));
  expect_pixels(t, {15.0 / 255.0, 35.0 / 255.0});
}

TEST(ViewTemplateEncoder, CropsBeforeAveraging) {
  cv::Mat image(4, 6, CV_8UC1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) image.at<std::uint8_t>(y, x) = 10 * x + 40 * y;
  ViewTemplateParams p = params_for(2, 2);
  p.image_crop_x_min = 1;
  p.image_crop_x_max = 5;
  p.image_crop_y_min = 2;
  p.image_crop_y_max = -1;  // to the bottom (4)
  const ViewTemplate t = ViewTemplateEncoder(p).encode(image);
  // Block (0,0) holds 90 and 100; each block is 2x1 pixels.
  expect_pixels(t, {95.0 / 255, 115.0 / 255, 135.0 / 255, 155.0 / 255});
}

TEST(ViewTemplateEncoder, ColourSumsThreeChannels) {
  cv::Mat image(1, 2, CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(255, 0, 0);
  image.at<cv::Vec3b>(0, 1) = cv::Vec3b(10, 20, 30);
  const ViewTemplate t = ViewTemplateEncoder(params_for(2, 1)).encode(image);
  expect_pixels(t, {255.0 / 765, 60.0 / 765});
}

TEST(ViewTemplateEncoder, RgbAndBgrGiveTheSameTemplate) {
  cv::Mat bgr(4, 6, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  ViewTemplateParams p = params_for(3, 2);
  p.vt_patch_normalise = 1;
  const ViewTemplateEncoder encoder(p);
  const ViewTemplate a = encoder.encode(bgr, ChannelOrder::kBGR);
  const ViewTemplate b = encoder.encode(rgb, ChannelOrder::kRGB);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.mean, b.mean);
}

TEST(ViewTemplateEncoder, IgnoresAlphaChannel) {
  cv::Mat opaque(1, 1, CV_8UC4, cv::Scalar(30, 60, 90, 255));
  cv::Mat clear(1, 1, CV_8UC4, cv::Scalar(30, 60, 90, 0));
  const ViewTemplateEncoder encoder(params_for(1, 1));
  expect_pixels(encoder.encode(opaque), {180.0 / 765});
  expect_pixels(encoder.encode(clear), {180.0 / 765});
}

TEST(ViewTemplateEncoder, GlobalNormalisationScalesToTargetMean) {
  ViewTemplateParams p = params_for(2, 1);
  p.vt_normalisation = 0.5;
  // 0.2 and 0.6 (mean 0.4) scaled by 0.5/0.4.
  const ViewTemplate t = ViewTemplateEncoder(p).encode(grey_row({51, 153}));
  expect_pixels(t, {0.25, 0.75});
  EXPECT_NEAR(t.mean, 0.5, kTol);
}

TEST(ViewTemplateEncoder, GlobalNormalisationClipsAtOne) {
  ViewTemplateParams p = params_for(2, 1);
  p.vt_normalisation = 1.0;
  const ViewTemplate t = ViewTemplateEncoder(p).encode(grey_row({51, 153}));
  expect_pixels(t, {0.5, 1.0});  // 0.6 * 2.5 = 1.5 clipped
  EXPECT_NEAR(t.mean, 0.75, kTol);
}

TEST(ViewTemplateEncoder, GlobalNormalisationOfBlackImageStaysBlack) {
  ViewTemplateParams p = params_for(2, 1);
  p.vt_normalisation = 0.4;
  const ViewTemplate t = ViewTemplateEncoder(p).encode(grey_row({0, 0}));
  expect_pixels(t, {0.0, 0.0});
}

TEST(ViewTemplateEncoder, PatchNormalisationUsesClampedNeighbourhood) {
  ViewTemplateParams p = params_for(3, 1);
  p.vt_patch_normalise = 1;
  // Values 0, 0.2, 1. With clamping the 3x3 neighbourhoods hold {0,0,0.2}, {0,0.2,1} and
  // {0.2,1,1}, each three times. For {u,u,v} the z-score of u is -sign(v-u)/sqrt(2).
  const ViewTemplate t = ViewTemplateEncoder(p).encode(grey_row({0, 51, 255}));
  const double centre_z = (0.2 - 0.4) / std::sqrt(0.56 / 3.0);  // mean 0.4, variance 0.56/3
  const std::vector<double> expected = {(3.0 - 1.0 / std::sqrt(2.0)) / 6.0, (centre_z + 3.0) / 6.0,
                                        (3.0 + 1.0 / std::sqrt(2.0)) / 6.0};
  expect_pixels(t, expected);
  EXPECT_NEAR(t.mean, (expected[0] + expected[1] + expected[2]) / 3.0, kTol);
}

TEST(ViewTemplateEncoder, PatchNormalisationClipsOutliers) {
  ViewTemplateParams p = params_for(5, 5);
  p.vt_patch_normalise = 2;
  cv::Mat image(5, 5, CV_8UC1, cv::Scalar(0));
  image.at<std::uint8_t>(2, 2) = 255;
  const ViewTemplate t = ViewTemplateEncoder(p).encode(image);
  // The centre's neighbourhood is the whole template: z = sqrt(24) > 3, so it clips to 1.
  EXPECT_DOUBLE_EQ(t.pixels[2 + 2 * 5], 1.0);
}

TEST(ViewTemplateEncoder, FlatPatchBecomesHalf) {
  ViewTemplateParams p = params_for(3, 2);
  p.vt_patch_normalise = 1;  // min std 0: OpenRatSLAM would give 0/0 here
  cv::Mat image(2, 3, CV_8UC1, cv::Scalar(128));
  const ViewTemplate t = ViewTemplateEncoder(p).encode(image);
  expect_pixels(t, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  EXPECT_DOUBLE_EQ(t.mean, 0.5);
}

TEST(ViewTemplateEncoder, PatchBelowMinimumStdBecomesHalf) {
  ViewTemplateParams p = params_for(3, 1);
  p.vt_patch_normalise = 1;
  p.vt_min_patch_normalisation_std = 0.1;
  // Local stds are sqrt(2)*0.2/3 = 0.094 (below 0.1), 0.432 and sqrt(2)*0.8/3 = 0.377.
  const ViewTemplate t = ViewTemplateEncoder(p).encode(grey_row({0, 51, 255}));
  const double centre_z = (0.2 - 0.4) / std::sqrt(0.56 / 3.0);
  expect_pixels(t, {0.5, (centre_z + 3.0) / 6.0, (3.0 + 1.0 / std::sqrt(2.0)) / 6.0});
}

TEST(ViewTemplateEncoder, GlobalRunsBeforePatchNormalisation) {
  ViewTemplateParams p = params_for(3, 1);
  p.vt_normalisation = 1.0;  // 0, 0.2, 1 (mean 0.4) -> 0, 0.5, 1
  p.vt_patch_normalise = 1;
  const ViewTemplate t = ViewTemplateEncoder(p).encode(grey_row({0, 51, 255}));
  // Centre neighbourhood {0, 0.5, 1}: mean 0.5, so z = 0; the edges are {u,u,v} as before.
  expect_pixels(t, {(3.0 - 1.0 / std::sqrt(2.0)) / 6.0, 0.5, (3.0 + 1.0 / std::sqrt(2.0)) / 6.0});
}

TEST(ViewTemplateEncoder, RejectsBadImages) {
  const ViewTemplateEncoder encoder(params_for(2, 1));
  EXPECT_THROW(encoder.encode(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(encoder.encode(cv::Mat(2, 2, CV_16UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encoder.encode(cv::Mat(2, 2, CV_32FC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encoder.encode(cv::Mat(2, 2, CV_8UC2, cv::Scalar(0))), std::invalid_argument);
}

TEST(ViewTemplateEncoder, RejectsCropOutsideImage) {
  ViewTemplateParams p = params_for(2, 1);
  p.image_crop_x_max = 5;
  EXPECT_THROW(ViewTemplateEncoder(p).encode(grey_row({1, 2, 3, 4})), std::invalid_argument);
  // The message names the INI keys a user sets, with their values and the image's extent.
  test::expect_error_mentioning<std::invalid_argument>(
      [&] {
        ViewTemplateEncoder(p).encode(grey_row({1, 2, 3, 4}));
      },
      {"[ratslam] image_crop_x_min/image_crop_x_max = 0/5", "width of 4 px", "--no-crop"});
  p.image_crop_x_max = -1;
  p.image_crop_x_min = 4;
  EXPECT_THROW(ViewTemplateEncoder(p).encode(grey_row({1, 2, 3, 4})), std::invalid_argument);
}

TEST(ViewTemplateEncoder, RejectsCropSmallerThanTemplate) {
  ViewTemplateParams p = params_for(4, 1);
  test::expect_error_mentioning<std::invalid_argument>(
      [&] {
        ViewTemplateEncoder(p).encode(grey_row({1, 2, 3}));
      },
      {"crops 3 px, fewer than template_x_size = 4"});
  p = params_for(2, 2);  // one row cannot make two template rows
  EXPECT_THROW(ViewTemplateEncoder(p).encode(grey_row({1, 2, 3})), std::invalid_argument);
}

TEST(ViewTemplateParams, StLuciaSettingsAreValid) {
  ViewTemplateParams p;
  p.image_crop_x_min = 40;
  p.image_crop_x_max = 600;
  p.image_crop_y_min = 150;
  p.image_crop_y_max = 300;
  p.template_x_size = 60;
  p.template_y_size = 10;
  p.vt_match_threshold = 0.085;
  p.vt_shift_match = 5;
  p.vt_step_match = 1;
  p.vt_normalisation = 0.4;
  EXPECT_NO_THROW(p.validate());
}

TEST(ViewTemplateParams, ErrorsNameTheKey) {
  auto expect_key = [](const ViewTemplateParams& p, const char* key) {
    test::expect_error_mentioning<ParameterError>([&] { p.validate(); }, key);
  };
  ViewTemplateParams p = params_for(4, 2);
  auto with = [&](auto change) {
    ViewTemplateParams q = p;
    change(q);
    return q;
  };
  expect_key(with([](auto& q) { q.template_x_size = 0; }), "template_x_size");
  expect_key(with([](auto& q) { q.template_y_size = 0; }), "template_y_size");
  expect_key(with([](auto& q) { q.vt_match_threshold = -0.1; }), "vt_match_threshold");
  expect_key(with([](auto& q) { q.vt_match_threshold = std::nan(""); }), "vt_match_threshold");
  expect_key(with([](auto& q) { q.vt_match_threshold = INFINITY; }), "vt_match_threshold");
  expect_key(with([](auto& q) { q.vt_shift_match = -1; }), "vt_shift_match");
  expect_key(with([](auto& q) { q.vt_step_match = 0; }), "vt_step_match");
  expect_key(with([](auto& q) { q.vt_normalisation = -1.0; }), "vt_normalisation");
  expect_key(with([](auto& q) { q.vt_patch_normalise = -1; }), "vt_patch_normalise");
  expect_key(with([](auto& q) { q.vt_min_patch_normalisation_std = -1e-3; }),
             "vt_min_patch_normalisation_std");
  expect_key(with([](auto& q) { q.image_crop_x_min = -1; }), "image_crop_x_min");
  expect_key(with([](auto& q) { q.image_crop_y_min = -2; }), "image_crop_y_min");
  expect_key(with([](auto& q) { q.image_crop_x_min = 5, q.image_crop_x_max = 5; }),
             "image_crop_x_max");
  expect_key(with([](auto& q) { q.image_crop_y_max = 0; }), "image_crop_y_max");
  expect_key(with([](auto& q) { q.vt_shift_match = 2; }), "vt_shift_match");  // 4 <= 2*2
}

TEST(ViewTemplateParams, PanoramicAllowsLargeShift) {
  ViewTemplateParams p = params_for(4, 2);
  p.vt_shift_match = 25;  // unused when panoramic
  p.vt_panoramic = true;
  EXPECT_NO_THROW(p.validate());
  p.vt_panoramic = false;
  EXPECT_THROW(p.validate(), ParameterError);
  p.vt_shift_match = 1;  // 4 > 2
  EXPECT_NO_THROW(p.validate());
}

TEST(ViewTemplateEncoder, ConstructorValidates) {
  ViewTemplateParams p = params_for(2, 1);
  p.vt_step_match = 0;
  EXPECT_THROW(ViewTemplateEncoder{p}, ParameterError);
}

}  // namespace
}  // namespace ratslam
