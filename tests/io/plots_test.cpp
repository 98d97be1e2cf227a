#include "io/plots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "support/map_elements.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using ratslam::Experience;
using ratslam::ExperienceLink;
using ratslam::TemplatePoint;
using ratslam::test::experience_at;
using ratslam::test::link_between;
using ratslam::test::TempDir;

namespace {

// True if an unfinished atomic write (a *.partial file) was left in dir.
bool has_partial(const TempDir& dir) {
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().string().find(".partial") != std::string::npos) return true;
  return false;
}

cv::Mat load(const std::string& path) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << path;
  return img;
}

int non_white(const cv::Mat& img) {
  int n = 0;
  for (auto it = img.begin<cv::Vec3b>(); it != img.end<cv::Vec3b>(); ++it)
    if ((*it)[0] < 250 || (*it)[1] < 250 || (*it)[2] < 250) ++n;
  return n;
}

// Where plots.cpp draws (x, y) metres on a size x size map of experiences spanning
// [x0, x1] x [y0, y1]: the plot area (72..size-24, 58..size-56) centred on the extent, equal
// aspect, the extent (at least 1 m) padded by 8 %.
cv::Point expected_px(double x, double y, double x0, double x1, double y0, double y1,
                      int size = 800) {
  const double w = size - 72 - 24, h = size - 58 - 56;
  const double px_per_m =
      std::min(w / (std::max(1.0, x1 - x0) * 1.08), h / (std::max(1.0, y1 - y0) * 1.08));
  return {static_cast<int>(std::lround(72 + 0.5 * w + (x - 0.5 * (x0 + x1)) * px_per_m)),
          static_cast<int>(std::lround(58 + 0.5 * h - (y - 0.5 * (y0 + y1)) * px_per_m))};
}

bool near(const cv::Vec3b& p, const cv::Vec3b& want, int tolerance) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(p[c] - want[c]) > tolerance) return false;
  return true;
}

// plots.cpp's colours (BGR): experiences dark red, links light steel blue, the start green.
const cv::Vec3b kExperienceRed(40, 40, 190), kLinkBlue(200, 150, 90), kStartGreen(40, 160, 40);

// Pixels of `colour` (within `tolerance`) in the plot area of a size x size map.
std::vector<cv::Point> pixels_coloured(const cv::Mat& img, const cv::Vec3b& colour, int tolerance,
                                       int size = 800) {
  std::vector<cv::Point> found;
  for (int y = 58; y < size - 56; ++y)
    for (int x = 72; x < size - 24; ++x)
      if (near(img.at<cv::Vec3b>(y, x), colour, tolerance)) found.push_back({x, y});
  return found;
}

double distance(cv::Point a, cv::Point b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

// A 10 m x 5 m rectangle of four experiences joined in a ring: each experience is a red dot at its
// place, each link's middle is link blue, the first experience is ringed green, and nothing red
// or green is drawn anywhere else.
TEST(ExperienceMapPng, DrawsExperiencesWhereTheyAreAndLinksBetweenThem) {
  TempDir dir;
  const std::vector<Experience> exps{experience_at(0, 0, 0), experience_at(1, 10, 0),
                                     experience_at(2, 10, 5), experience_at(3, 0, 5)};
  const std::vector<ExperienceLink> links{link_between(0, 1), link_between(1, 2),
                                          link_between(2, 3), link_between(3, 0)};
  ratslam::write_experience_map_png(exps, links, dir.str("map.png"));
  const cv::Mat img = load(dir.str("map.png"));
  std::vector<cv::Point> at;
  for (const Experience& e : exps) at.push_back(expected_px(e.x, e.y, 0, 10, 0, 5));
  for (std::size_t i = 0; i < at.size(); ++i)
    EXPECT_TRUE(near(img.at<cv::Vec3b>(at[i]), kExperienceRed, 10))
        << "experience " << i << " at " << at[i];
  for (const ExperienceLink& l : links) {
    const cv::Point mid = (at[l.from] + at[l.to]) / 2;
    int blue = 0;  // a 1 px anti-aliased line: at least one pixel across it is the link colour
    for (int d = -1; d <= 1; ++d)
      for (int e = -1; e <= 1; ++e)
        blue += near(img.at<cv::Vec3b>(mid + cv::Point(d, e)), kLinkBlue, 25);
    EXPECT_GT(blue, 0) << "link " << l.from << "-" << l.to << " at " << mid;
  }
  for (const cv::Point& p : pixels_coloured(img, kExperienceRed, 10)) {
    double nearest = 1e9;
    for (const cv::Point& a : at) nearest = std::min(nearest, distance(p, a));
    EXPECT_LE(nearest, 4.0) << "red at " << p << " far from every experience";
  }
  const std::vector<cv::Point> green = pixels_coloured(img, kStartGreen, 20);
  EXPECT_GT(green.size(), 20u);
  for (const cv::Point& p : green) EXPECT_LE(distance(p, at[0]), 8.0) << p;
}

TEST(ExperienceMapPng, WritesPngOfRequestedSize) {
  TempDir dir;
  const std::vector<Experience> exps{experience_at(0, 0, 0), experience_at(1, 10, 0),
                                     experience_at(2, 10, 5), experience_at(3, 0, 5)};
  const std::vector<ExperienceLink> links{link_between(0, 1), link_between(1, 2),
                                          link_between(2, 3), link_between(3, 0)};
  ratslam::write_experience_map_png(exps, links, dir.str("map.png"));
  EXPECT_EQ(load(dir.str("map.png")).size(), cv::Size(800, 800));
  ratslam::write_experience_map_png(exps, links, dir.str("small.png"), 300);
  EXPECT_EQ(load(dir.str("small.png")).size(), cv::Size(300, 300));
  EXPECT_FALSE(has_partial(dir));
}

TEST(ExperienceMapPng, LinkIsDrawnBetweenItsExperiences) {
  TempDir dir;
  // Two experiences on a horizontal line: the link adds non-white pixels along one row band.
  const std::vector<Experience> exps{experience_at(0, -20, 3), experience_at(1, 20, 3)};
  ratslam::write_experience_map_png(exps, {}, dir.str("no_link.png"));
  ratslam::write_experience_map_png(exps, {link_between(0, 1)}, dir.str("link.png"));
  const cv::Mat without = load(dir.str("no_link.png"));
  const cv::Mat with = load(dir.str("link.png"));
  cv::Mat diff;
  cv::absdiff(with, without, diff);
  std::vector<cv::Point> changed;
  cv::Mat grey;
  cv::extractChannel(diff, grey, 0);
  // Below the title (whose link count changes too).
  cv::findNonZero(grey(cv::Rect(0, 50, grey.cols, grey.rows - 50)) > 30, changed);
  for (cv::Point& p : changed) p.y += 50;
  ASSERT_GT(changed.size(), 300u) << "a 40 m link spans most of the plot width";
  const cv::Rect box = cv::boundingRect(changed);
  EXPECT_GT(box.width, 500);
  EXPECT_LT(box.height, 12);
  for (const cv::Point& p : changed) {
    const cv::Vec3b c = with.at<cv::Vec3b>(p);
    EXPECT_TRUE(c[0] < 250 || c[1] < 250 || c[2] < 250);
  }
  // A link naming an unknown experience is skipped, not a crash.
  EXPECT_NO_THROW(
      ratslam::write_experience_map_png(exps, {link_between(0, 7)}, dir.str("bad.png")));
}

TEST(ExperienceMapPng, EmptyAndSingleExperience) {
  TempDir dir;
  ratslam::write_experience_map_png({}, {}, dir.str("empty.png"));
  const cv::Mat empty = load(dir.str("empty.png"));
  EXPECT_EQ(empty.size(), cv::Size(800, 800));
  EXPECT_GT(non_white(empty), 0) << "title and axes are drawn";
  EXPECT_TRUE(pixels_coloured(empty, kExperienceRed, 10).empty()) << "no experience drawn";
  EXPECT_TRUE(pixels_coloured(empty, kStartGreen, 20).empty()) << "no start drawn";
  // One experience: a red dot ringed green in the middle of the plot, nothing red elsewhere.
  ratslam::write_experience_map_png({experience_at(0, 5, -2)}, {}, dir.str("one.png"));
  const cv::Mat one = load(dir.str("one.png"));
  EXPECT_EQ(one.size(), cv::Size(800, 800));
  const cv::Point centre = expected_px(5, -2, 5, 5, -2, -2);
  EXPECT_EQ(centre, cv::Point(72 + 352, 58 + 343));
  EXPECT_TRUE(near(one.at<cv::Vec3b>(centre), kExperienceRed, 10)) << one.at<cv::Vec3b>(centre);
  const std::vector<cv::Point> red = pixels_coloured(one, kExperienceRed, 10);
  EXPECT_FALSE(red.empty());
  for (const cv::Point& p : red) EXPECT_LE(distance(p, centre), 4.0) << p;
  const std::vector<cv::Point> green = pixels_coloured(one, kStartGreen, 20);
  EXPECT_GT(green.size(), 20u);
  for (const cv::Point& p : green) EXPECT_LE(distance(p, centre), 8.0) << p;
  EXPECT_FALSE(has_partial(dir));
}

TEST(ExperienceMapPng, UnwritablePathThrows) {
  TempDir dir;
  EXPECT_THROW(ratslam::write_experience_map_png({}, {}, dir.str("missing/dir/map.png")),
               std::runtime_error);
}

TEST(TemplatePlotPng, DrawsNewAndMatchedInDifferentColours) {
  TempDir dir;
  std::vector<TemplatePoint> points;
  for (std::size_t f = 0; f < 100; ++f) points.push_back({f, static_cast<int>(f), true});
  for (std::size_t f = 100; f < 200; ++f) points.push_back({f, static_cast<int>(f - 100), false});
  ratslam::write_template_plot_png(points, dir.str("templates.png"));
  const cv::Mat img = load(dir.str("templates.png"));
  EXPECT_EQ(img.size(), cv::Size(900, 500));
  int blueish = 0, reddish = 0;
  for (auto it = img.begin<cv::Vec3b>(); it != img.end<cv::Vec3b>(); ++it) {
    const cv::Vec3b c = *it;
    if (c[0] > 150 && c[2] < 100) ++blueish;
    if (c[2] > 180 && c[0] < 100) ++reddish;
  }
  EXPECT_GT(blueish, 200);
  EXPECT_GT(reddish, 200);
  ratslam::write_template_plot_png(points, dir.str("small.png"), 400, 300);
  EXPECT_EQ(load(dir.str("small.png")).size(), cv::Size(400, 300));
  EXPECT_FALSE(has_partial(dir));
}

TEST(TemplatePlotPng, EmptyInputIsFine) {
  TempDir dir;
  ratslam::write_template_plot_png({}, dir.str("empty.png"));
  const cv::Mat img = load(dir.str("empty.png"));
  EXPECT_EQ(img.size(), cv::Size(900, 500));
  EXPECT_GT(non_white(img), 0);
  EXPECT_FALSE(has_partial(dir));
}

TEST(TemplatePlotPng, UnwritablePathThrows) {
  TempDir dir;
  EXPECT_THROW(ratslam::write_template_plot_png({}, dir.str("missing/t.png")), std::runtime_error);
}

namespace {

// Near the ground-truth orange (BGR 0, 160, 255), which nothing else on a map without objects is.
bool truth_coloured(const cv::Vec3b& p) {
  return p[0] <= 40 && std::abs(p[1] - 160) <= 40 && p[2] >= 215;
}

}  // namespace

// A 10 m square of experiences; the ground truth crosses its middle along y = 5, where the map
// has nothing. The plot centres on (5, 5), so the line runs along the plot area's middle row.
TEST(ExperienceMapPng, GroundTruthIsDrawnWhereItPassesAndNowhereElse) {
  TempDir dir;
  const std::vector<Experience> exps = {experience_at(0, 0, 0), experience_at(1, 10, 0),
                                        experience_at(2, 10, 10), experience_at(3, 0, 10)};
  const std::vector<ExperienceLink> links = {link_between(0, 1), link_between(1, 2),
                                             link_between(2, 3), link_between(3, 0)};
  const std::vector<ratslam::PlottedPoint> truth = {{2, 5}, {8, 5}};
  ratslam::write_experience_map_png(exps, links, dir.str("plain.png"));
  ratslam::write_experience_map_png(exps, links, dir.str("gt.png"), 800, {}, truth);
  const cv::Mat plain = load(dir.str("plain.png"));
  const cv::Mat gt = load(dir.str("gt.png"));
  // Plot area of an 800 px map: x 72..776, y 58..744; its centre is (424, 401).
  const int cx = 72 + (800 - 72 - 24) / 2, cy = 58 + (800 - 58 - 56) / 2;
  EXPECT_TRUE(truth_coloured(gt.at<cv::Vec3b>(cy, cx)));
  int on_line = 0, elsewhere = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x) {
      EXPECT_FALSE(truth_coloured(plain.at<cv::Vec3b>(y, x))) << x << "," << y;
      if (!truth_coloured(gt.at<cv::Vec3b>(y, x))) continue;
      const bool in_legend = x >= 72 + 8 && x <= 72 + 158 && y >= 58 + 8 && y <= 58 + 50;
      if (std::abs(y - cy) <= 2 && x > cx - 260 && x < cx + 260)
        ++on_line;
      else if (!in_legend)
        ++elsewhere;
    }
  EXPECT_GT(on_line, 400);  // 6 m of line at about 64 px/m
  EXPECT_EQ(elsewhere, 0);
  // The map itself is where it was: the ground truth lies inside its extent, so the scale is
  // the same, and the experiences are drawn over it.
  // In pixels: 63.5 px/m (704 px over 10.8 m), the view from x = -0.54, y = -0.40 m.
  const int corner_x = 106, corner_y = 719;  // experience 0 at (0, 0)
  int same = 0, map_pixels = 0;
  for (int y = corner_y - 5; y <= corner_y + 5; ++y)
    for (int x = corner_x - 5; x <= corner_x + 5; ++x) {
      const cv::Vec3b p = plain.at<cv::Vec3b>(y, x);
      if (p[2] > 150 && p[1] < 80 && p[0] < 80) {  // experience red
        ++map_pixels;
        same += p == gt.at<cv::Vec3b>(y, x) ? 1 : 0;
      }
    }
  EXPECT_GT(map_pixels, 5);
  EXPECT_EQ(same, map_pixels);
}
