// Visual odometry: column profiles, shift matching (sign and tie order), speeds.
#include "slam/visual_odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/parameter_check.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 100x4 grey image whose column x has intensity pattern(x - offset): content moved right by
// `offset` columns. The pattern is irregular so that only the true shift matches exactly.
cv::Mat pattern_image(int offset, int width = 100, int height = 4) {
  cv::Mat image(height, width, CV_8UC1);
  for (int x = 0; x < width; ++x) {
    const int u = x - offset;
    const int v = (u * 37 + (u * u) % 23 + 1000) % 200 + 20;
    for (int y = 0; y < height; ++y) image.at<unsigned char>(y, x) = static_cast<unsigned char>(v);
  }
  return image;
}

VisualOdometryParams small_params() {
  VisualOdometryParams p;
  p.camera_fov_deg = 50.0;
  p.camera_hz = 10.0;
  p.vtrans_scaling = 100.0;
  p.vtrans_max = 20.0;
  p.max_shift_px = 10;
  return p;
}

// ---- column profile -------------------------------------------------------------------------

TEST(ColumnProfile, MeanPerColumnOverTheRegion) {
  cv::Mat grey = (cv::Mat_<unsigned char>(3, 3) << 0, 255, 10,  //
                  51, 255, 20,                                  //
                  102, 0, 30);
  // Rows 1..2, columns 0..1: (51 + 102) / 2 / 255 = 0.3; (255 + 0) / 2 / 255 = 0.5.
  const std::vector<double> p = VisualOdometry::column_profile(grey, 0, 2, 1, 3);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0], 0.3);
  EXPECT_DOUBLE_EQ(p[1], 0.5);
}

TEST(ColumnProfile, ColourSumsChannelsLikeGrey) {
  // (30, 60, 90) sums to 180 = 3 * 60: the same profile as grey 60, whatever the order.
  cv::Mat colour(2, 4, CV_8UC3, cv::Scalar(30, 60, 90));
  colour.at<cv::Vec3b>(1, 2) = cv::Vec3b(255, 0, 0);  // sum 255 = 3 * 85
  cv::Mat grey(2, 4, CV_8UC1, cv::Scalar(60));
  grey.at<unsigned char>(1, 2) = 85;
  const std::vector<double> pc = VisualOdometry::column_profile(colour, 0, 4, 0, 2);
  const std::vector<double> pg = VisualOdometry::column_profile(grey, 0, 4, 0, 2);
  ASSERT_EQ(pc.size(), pg.size());
  for (std::size_t i = 0; i < pc.size(); ++i) EXPECT_NEAR(pc[i], pg[i], 1e-15) << i;
  EXPECT_NEAR(pc[2], (60 + 85) / 2.0 / 255.0, 1e-15);
}

TEST(ColumnProfile, RejectsBadRegionsAndTypes) {
  cv::Mat grey(4, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(VisualOdometry::column_profile(grey, 0, 11, 0, 4), std::invalid_argument);
  EXPECT_THROW(VisualOdometry::column_profile(grey, 5, 5, 0, 4), std::invalid_argument);
  EXPECT_THROW(VisualOdometry::column_profile(grey, 0, 10, -1, 4), std::invalid_argument);
  EXPECT_THROW(VisualOdometry::column_profile(cv::Mat(4, 10, CV_32FC1), 0, 10, 0, 4),
               std::invalid_argument);
}

// ---- best shift -----------------------------------------------------------------------------

TEST(BestShift, FindsTheShiftAndItsSign) {
  const std::vector<double> previous = {0.1, 0.5, 0.9, 0.3, 0.7, 0.2, 0.8, 0.4};
  // Content moved right by 2: current[k + 2] = previous[k].
  const std::vector<double> right = {0.6, 0.6, 0.1, 0.5, 0.9, 0.3, 0.7, 0.2};
  double error = -1.0;
  EXPECT_EQ(VisualOdometry::best_shift(right, previous, 3, &error), 2);
  EXPECT_EQ(error, 0.0);
  // Moved left by 1: current[k] = previous[k + 1].
  const std::vector<double> left = {0.5, 0.9, 0.3, 0.7, 0.2, 0.8, 0.4, 0.0};
  EXPECT_EQ(VisualOdometry::best_shift(left, previous, 3, &error), -1);
  EXPECT_EQ(error, 0.0);
  // Out of reach: a shift of 2 is not tried with max_shift 1.
  EXPECT_NE(VisualOdometry::best_shift(right, previous, 1, nullptr), 2);
}

TEST(BestShift, ErrorIsTheMeanOverTheOverlap) {
  const std::vector<double> previous = {0.0, 0.0, 0.0, 0.0};
  const std::vector<double> current = {0.4, 0.4, 0.4, 0.4};
  double error = 0.0;
  EXPECT_EQ(VisualOdometry::best_shift(current, previous, 3, &error), 0);  // all tie at 0.4
  EXPECT_DOUBLE_EQ(error, 0.4);
  // Shifts beyond the profile length have no overlap and are skipped, not divided by zero.
  EXPECT_EQ(VisualOdometry::best_shift({0.2}, {0.7}, 5, &error), 0);
  EXPECT_DOUBLE_EQ(error, 0.5);
}

TEST(BestShift, TiesFollowTheScanOrder) {
  // Order 0, -1 ... -max, +1 ... +max with strict <.
  double error = 0.0;
  // Period 2: shifts -1, +1 (and odd others) match exactly; -1 comes first.
  EXPECT_EQ(VisualOdometry::best_shift({1, 0, 1, 0, 1, 0}, {0, 1, 0, 1, 0, 1}, 2, &error), -1);
  EXPECT_EQ(error, 0.0);
  // Here errors are -2: 4/4, -1: 7/5, 0: 7/6, +1: 5/5, +2: 5/4. The tie -2 / +1 goes to -2
  // (an order alternating 0, -1, +1, -2, ... would pick +1).
  EXPECT_EQ(VisualOdometry::best_shift({1, 0, 2, 2, 2, 2}, {0, 1, 2, 0, 0, 1}, 2, &error), -2);
  EXPECT_DOUBLE_EQ(error, 1.0);
  // A flat profile matches everywhere: shift 0 wins.
  EXPECT_EQ(VisualOdometry::best_shift({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, 2, &error), 0);
}

TEST(BestShift, RejectsBadInput) {
  EXPECT_THROW(VisualOdometry::best_shift({}, {}, 2, nullptr), std::invalid_argument);
  EXPECT_THROW(VisualOdometry::best_shift({1, 2}, {1}, 2, nullptr), std::invalid_argument);
  EXPECT_THROW(VisualOdometry::best_shift({1}, {1}, -1, nullptr), std::invalid_argument);
}

// ---- process --------------------------------------------------------------------------------

TEST(VisualOdometry, FirstFrameGivesZero) {
  VisualOdometry vo(small_params());
  // A bright first frame would read as fast motion if compared with zeros.
  const Motion m = vo.process(cv::Mat(4, 100, CV_8UC1, cv::Scalar(200)));
  EXPECT_EQ(m.vtrans, 0.0);
  EXPECT_EQ(m.vrot, 0.0);
  EXPECT_EQ(m.dt, 0.0);
}

TEST(VisualOdometry, IdenticalFramesGiveZero) {
  VisualOdometry vo(small_params());
  vo.process(pattern_image(0));
  const Motion m = vo.process(pattern_image(0));
  EXPECT_EQ(m.vtrans, 0.0);
  EXPECT_EQ(m.vrot, 0.0);
  EXPECT_DOUBLE_EQ(m.dt, 0.1);
}

TEST(VisualOdometry, ShiftGivesRotationSpeed) {
  VisualOdometry vo(small_params());
  vo.process(pattern_image(0));
  // Content 3 px to the right: 3 px * 50 deg / 100 px * 10 Hz = 15 deg/s, counter-clockwise.
  Motion m = vo.process(pattern_image(3));
  EXPECT_NEAR(m.vrot, 15.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(m.vtrans, 0.0, 1e-12);  // exact match at the best shift
  // Back 5 px to the left of that: -25 deg/s.
  m = vo.process(pattern_image(-2));
  EXPECT_NEAR(m.vrot, -25.0 * kPi / 180.0, 1e-12);
}

TEST(VisualOdometry, RotationUsesTheFullImageWidth) {
  VisualOdometryParams p = small_params();
  p.vrot_image_x_min = 20;
  p.vrot_image_x_max = 70;  // a 50 px region of the 100 px image
  VisualOdometry vo(p);
  vo.process(pattern_image(0));
  const Motion m = vo.process(pattern_image(2));
  EXPECT_NEAR(m.vrot, 2 * 50.0 / 100.0 * 10.0 * kPi / 180.0, 1e-12);
}

TEST(VisualOdometry, TranslationFromTheTransRegionsOwnBestShift) {
  VisualOdometryParams p = small_params();
  p.vtrans_image_y_min = 0;
  p.vtrans_image_y_max = 2;
  p.vrot_image_y_min = 2;
  p.vrot_image_y_max = 4;
  VisualOdometry vo(p);
  // Top rows (trans) carry the pattern and move by 4 px; bottom rows (rot) stay flat.
  auto frame = [](int offset) {
    cv::Mat image = pattern_image(offset);
    image.rowRange(2, 4).setTo(cv::Scalar(90));
    return image;
  };
  vo.process(frame(0));
  const Motion m = vo.process(frame(4));
  EXPECT_EQ(m.vrot, 0.0);             // rot region: all shifts tie, 0 wins
  EXPECT_NEAR(m.vtrans, 0.0, 1e-12);  // trans region matches exactly at its own shift of 4
}

TEST(VisualOdometry, TranslationIsScaledAndCapped) {
  VisualOdometryParams p = small_params();
  p.vtrans_max = 50.0;
  VisualOdometry vo(p);
  vo.process(cv::Mat(4, 100, CV_8UC1, cv::Scalar(0)));
  // Brightness 51 = 0.2 everywhere: mean |diff| 0.2 at every shift, 0.2 * 100 = 20 m/s.
  Motion m = vo.process(cv::Mat(4, 100, CV_8UC1, cv::Scalar(51)));
  EXPECT_NEAR(m.vtrans, 20.0, 1e-12);
  EXPECT_EQ(m.vrot, 0.0);
  // 0.2 -> 1.0: 0.8 * 100 = 80, capped at 50.
  m = vo.process(cv::Mat(4, 100, CV_8UC1, cv::Scalar(255)));
  EXPECT_DOUBLE_EQ(m.vtrans, 50.0);
}

TEST(VisualOdometry, ColourAndGreyGiveTheSameSpeeds) {
  VisualOdometry grey(small_params()), colour(small_params());
  for (int offset : {0, 3, 1}) {
    const cv::Mat g = pattern_image(offset);
    cv::Mat c;
    cv::Mat channels[] = {g, g, g};
    cv::merge(channels, 3, c);
    const Motion mg = grey.process(g);
    const Motion mc = colour.process(c, ChannelOrder::kRGB);
    EXPECT_DOUBLE_EQ(mc.vrot, mg.vrot);
    EXPECT_NEAR(mc.vtrans, mg.vtrans, 1e-12);
  }
}

TEST(VisualOdometry, SizeChangeIsAnError) {
  VisualOdometry vo(small_params());
  vo.process(pattern_image(0, 100, 4));
  EXPECT_ERROR_MENTIONING(std::invalid_argument, vo.process(pattern_image(0, 101, 4)), "size");
}

void expect_process_error(const VisualOdometryParams& p, const std::string& key) {
  VisualOdometry vo(p);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, vo.process(pattern_image(0, 100, 4)), key);
}

TEST(VisualOdometry, RegionsAreCheckedAgainstTheFirstFrame) {
  VisualOdometryParams p = small_params();
  p.vtrans_image_x_max = 101;
  expect_process_error(p, "vtrans_image_x_max");
  p = small_params();
  p.vrot_image_x_min = 100;  // -1 resolves to 100: empty / outside
  expect_process_error(p, "vrot_image_x_min");
  p = small_params();
  p.vrot_image_y_max = 5;
  expect_process_error(p, "vrot_image_y_max");
  VisualOdometry vo(small_params());
  EXPECT_THROW(vo.process(cv::Mat()), std::invalid_argument);
}

// ---- parameters -----------------------------------------------------------------------------

TEST(VisualOdometryParams, Validate) {
  EXPECT_NO_THROW(VisualOdometryParams().validate());
  VisualOdometryParams p;
  p.vtrans_image_x_min = -1;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "vtrans_image_x_min");
  p = VisualOdometryParams();
  p.vtrans_image_y_min = 10;
  p.vtrans_image_y_max = 10;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "vtrans_image_y_max");
  p = VisualOdometryParams();
  p.vrot_image_x_max = -2;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "vrot_image_x_max");
  p = VisualOdometryParams();
  p.camera_fov_deg = 0.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "camera_fov_deg");
  p = VisualOdometryParams();
  p.camera_hz = std::nan("");
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "camera_hz");
  p = VisualOdometryParams();
  p.vtrans_scaling = -1.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "vtrans_scaling");
  p = VisualOdometryParams();
  p.vtrans_max = HUGE_VAL;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "vtrans_max");
  p = VisualOdometryParams();
  p.max_shift_px = -1;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "max_shift_px");
  EXPECT_THROW(VisualOdometry{p}, ParameterError);
}

}  // namespace
}  // namespace ratslam
