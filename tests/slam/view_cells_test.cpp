// TemplateViewCells: the match-or-create decision of the local view cells (reference §3).
#include "slam/view_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace ratslam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ViewTemplateParams small_params() {
  ViewTemplateParams p;
  p.template_x_size = 4;
  p.template_y_size = 2;
  p.vt_shift_match = 1;
  p.vt_step_match = 1;
  p.vt_match_threshold = 0.03;
  return p;
}

ViewTemplate make_template(std::vector<double> pixels) {
  ViewTemplate t;
  t.mean = std::accumulate(pixels.begin(), pixels.end(), 0.0) / pixels.size();
  t.pixels = std::move(pixels);
  return t;
}

void expect_match(const ViewMatch& m, int id, bool is_new, double error) {
  SCOPED_TRACE(::testing::PrintToString(m));
  EXPECT_EQ(m.id, id);
  EXPECT_EQ(m.is_new, is_new);
  if (std::isinf(error)) {
    EXPECT_EQ(m.error, error);
  } else {
    EXPECT_NEAR(m.error, error, 1e-12);
  }
  EXPECT_EQ(m.relative_rad, 0.0);
}

// 8x4 grey images made of 2x2 blocks: vertical stripes, template (1,0,1,0 / 1,0,1,0), or
// a white top half, template (1,1,1,1 / 0,0,0,0). Both have mean 0.5.
cv::Mat stripes() {
  cv::Mat image(4, 8, CV_8UC1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) image.at<std::uint8_t>(y, x) = (x / 2) % 2 == 0 ? 255 : 0;
  return image;
}

cv::Mat top_half() {
  cv::Mat image(4, 8, CV_8UC1, cv::Scalar(0));
  image.rowRange(0, 2).setTo(255);
  return image;
}

TEST(TemplateViewCells, FirstFrameCreatesCellZero) {
  TemplateViewCells cells(small_params());
  EXPECT_EQ(cells.size(), 0u);
  expect_match(cells.process(stripes(), ChannelOrder::kBGR), 0, true, kInf);
  EXPECT_EQ(cells.size(), 1u);
}

TEST(TemplateViewCells, SameImageMatchesAndDifferentImageCreates) {
  TemplateViewCells cells(small_params());
  cells.process(stripes(), ChannelOrder::kBGR);
  expect_match(cells.process(stripes(), ChannelOrder::kBGR), 0, false, 0.0);
  // Central columns (1,1 / 0,0) against any window of two stored columns (1,0 or 0,1 in each
  // row): two of the four pixels differ by 1, so the best error is 0.5.
  expect_match(cells.process(top_half(), ChannelOrder::kBGR), 1, true, 0.5);
  EXPECT_EQ(cells.size(), 2u);
  expect_match(cells.process(top_half(), ChannelOrder::kBGR), 1, false, 0.0);
  expect_match(cells.process(stripes(), ChannelOrder::kBGR), 0, false, 0.0);
}

TEST(TemplateViewCells, StoresTheEncodedTemplate) {
  TemplateViewCells cells(small_params());
  cells.process(stripes(), ChannelOrder::kBGR);
  const std::vector<double> expected = {1, 0, 1, 0, 1, 0, 1, 0};
  EXPECT_EQ(cells.matcher().at(0).pixels, expected);
  EXPECT_EQ(cells.matcher().at(0).mean, 0.5);
}

// Templates are matched on 8-bit levels: one pixel at level 128 against all zeros is an 8-bit
// SAD of 128 over 8 pixels, an error of exactly 128 / (255 * 8). (The mean filter's limit,
// floor((threshold + 0.005) * 255 * 8) = 138, keeps the template.)
const double kOnePixelError = 128 / (255.0 * 8);
const std::vector<double> kOnePixelQuery = {128 / 255.0, 0, 0, 0, 0, 0, 0, 0};

TEST(TemplateViewCells, ErrorAtThresholdMatches) {
  ViewTemplateParams p = small_params();
  p.vt_shift_match = 0;
  p.vt_match_threshold = kOnePixelError;  // error equal to the threshold
  TemplateViewCells cells(p);
  cells.process_template(make_template(std::vector<double>(8, 0.0)));
  expect_match(cells.process_template(make_template(kOnePixelQuery)), 0, false, kOnePixelError);
  EXPECT_EQ(cells.size(), 1u);
}

TEST(TemplateViewCells, ErrorJustAboveThresholdCreates) {
  ViewTemplateParams p = small_params();
  p.vt_shift_match = 0;
  p.vt_match_threshold = std::nextafter(kOnePixelError, 0.0);
  TemplateViewCells cells(p);
  cells.process_template(make_template(std::vector<double>(8, 0.0)));
  // The reported error is the best one found, although it did not match.
  expect_match(cells.process_template(make_template(kOnePixelQuery)), 1, true, kOnePixelError);
  EXPECT_EQ(cells.size(), 2u);
}

TEST(TemplateViewCells, AllPrefilteredCreatesWithInfiniteError) {
  TemplateViewCells cells(small_params());
  cells.process_template(make_template(std::vector<double>(8, 0.0)));
  expect_match(cells.process_template(make_template(std::vector<double>(8, 1.0))), 1, true, kInf);
}

TEST(TemplateViewCells, PanoramicMatchReportsRelativeHeading) {
  ViewTemplateParams p = small_params();
  p.vt_panoramic = true;
  p.vt_shift_match = 25;  // ignored when panoramic
  TemplateViewCells cells(p);
  const ViewMatch first = cells.process_template(make_template({0, 1, 0, 0, 0, 1, 0, 0}));
  EXPECT_EQ(first.relative_rad, 0.0);
  // Query column c equals stored column c + 1: a quarter turn.
  const ViewMatch m = cells.process_template(make_template({1, 0, 0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(m.id, 0);
  EXPECT_FALSE(m.is_new);
  EXPECT_EQ(m.error, 0.0);
  EXPECT_NEAR(m.relative_rad, std::acos(-1.0) / 2, 1e-12);
}

TEST(TemplateViewCells, WorksThroughTheViewCellsInterface) {
  TemplateViewCells concrete(small_params());
  ViewCells& cells = concrete;
  cv::Mat colour;
  cv::cvtColor(stripes(), colour, cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(cells.process(colour, ChannelOrder::kRGB).is_new);
  // A colour image with equal channels encodes like the grey one.
  expect_match(cells.process(stripes(), ChannelOrder::kBGR), 0, false, 0.0);
  EXPECT_EQ(cells.size(), 1u);
}

// The live view's images: stored cells and the current frame's template as X x Y grey images.
TEST(TemplateViewCells, TemplateImagesAreTheTemplatesBytes) {
  TemplateViewCells cells(small_params());
  const ViewCells& view = cells;
  EXPECT_TRUE(view.template_image(0).empty());  // no cell yet
  cells.process(stripes(), ChannelOrder::kBGR);
  const cv::Mat stored = view.template_image(0);
  ASSERT_EQ(stored.size(), cv::Size(4, 2));
  ASSERT_EQ(stored.type(), CV_8UC1);
  const cv::Mat expected = (cv::Mat_<uchar>(2, 4) << 255, 0, 255, 0, 255, 0, 255, 0);
  EXPECT_EQ(cv::countNonZero(stored != expected), 0);
  EXPECT_TRUE(view.template_image(1).empty());
  EXPECT_TRUE(view.template_image(-1).empty());
  // The frame's own template, encoded without learning: nothing is stored.
  const cv::Mat current = view.frame_template_image(top_half(), ChannelOrder::kBGR);
  ASSERT_EQ(current.size(), cv::Size(4, 2));
  // Rows 1,1,1,1 / 0,0,0,0 against the stripes 1,0,1,0 / 1,0,1,0: four pixels differ.
  EXPECT_EQ(cv::countNonZero(current != view.template_image(0)), 4);
  EXPECT_EQ(cells.size(), 1u);
  const cv::Mat same = view.frame_template_image(stripes(), ChannelOrder::kBGR);
  EXPECT_EQ(cv::countNonZero(same != stored), 0);
}

}  // namespace
}  // namespace ratslam
