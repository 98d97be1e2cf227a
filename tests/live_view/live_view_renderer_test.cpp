// The live view's picture, pixel by pixel: each expected position below is worked out by hand
// from the layout documented in live_view_renderer.hpp.
#include "live_view/live_view_renderer.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "support/map_elements.hpp"

namespace ratslam::live_view {
namespace {

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

cv::Vec3b colour_map_of(int level) {
  cv::Mat one(1, 1, CV_8U, cv::Scalar(level)), coloured;
  cv::applyColorMap(one, coloured, kActivityColourMap);
  return coloured.at<cv::Vec3b>(0, 0);
}

TEST(LiveViewRenderer, PictureHasTheLayoutsSize) {
  const cv::Mat img = render_live_view(LiveViewScene{});
  EXPECT_EQ(img.size(), live_view_layout().size);
  EXPECT_EQ(img.type(), CV_8UC3);
}

TEST(LiveViewRenderer, MapDrawsLinksExperiencesCurrentAndRobot) {
  LiveViewScene scene;
  scene.experiences = {test::experience_at(0, 0, 0), test::experience_at(1, 10, 0)};
  scene.links = {test::link_between(0, 1)};
  scene.current_experience = 1;
  scene.robot_x = 10;  // the robot sits on experience 1, heading +x
  const cv::Mat img = render_live_view(scene);
  // Box x [0, 10] m, y [0, 0] (widened to 1 m): 440 px / 10 m = 44 px/m, centred on (5, 0) m
  // at the panel's centre (720, 480). Experience 0 at x = 720 - 5 * 44 = 500, 1 at 940.
  EXPECT_EQ(img.at<cv::Vec3b>(480, 500), bgr(kMapExperienceColour));
  EXPECT_EQ(img.at<cv::Vec3b>(480, 720), bgr(kMapLinkColour));     // the link between them
  EXPECT_EQ(img.at<cv::Vec3b>(477, 940), bgr(kMapCurrentColour));  // 3 px into the dot of 4
  EXPECT_EQ(img.at<cv::Vec3b>(486, 940), bgr(kMapRobotColour));    // its ring, radius 6
  EXPECT_EQ(img.at<cv::Vec3b>(480, 950), bgr(kMapRobotColour));    // its heading, 12 px to +x
  EXPECT_EQ(img.at<cv::Vec3b>(300, 600), bgr(kMapBackground));
  EXPECT_EQ(img.at<cv::Vec3b>(470, 720), bgr(kMapBackground));  // the link is one pixel wide
}

TEST(LiveViewRenderer, AnUnknownRobotIsNotDrawnNorFitted) {
  LiveViewScene scene;
  scene.experiences = {test::experience_at(0, 0, 0), test::experience_at(1, 10, 0)};
  scene.links = {test::link_between(0, 1)};
  scene.robot_x = 100;  // meaningless: localise placed this frame nowhere
  scene.robot_y = 100;
  scene.robot_known = false;
  const cv::Mat img = render_live_view(scene);
  // Fitted as with the robot on experience 1 (above): the experiences at x = 500 and 940.
  EXPECT_EQ(img.at<cv::Vec3b>(480, 500), bgr(kMapExperienceColour));
  EXPECT_EQ(img.at<cv::Vec3b>(480, 940), bgr(kMapExperienceColour));
  const cv::Rect panel = live_view_layout().map;
  cv::Mat robot_pixels;
  cv::inRange(img(panel), kMapRobotColour, kMapRobotColour, robot_pixels);
  EXPECT_EQ(cv::countNonZero(robot_pixels), 0);
}

TEST(LiveViewRenderer, MapHasYUpAndEqualScales) {
  LiveViewScene scene;
  scene.experiences = {test::experience_at(0, 0, 0), test::experience_at(1, 10, 0),
                       test::experience_at(2, 0, 8)};
  scene.robot_x = 10;
  scene.robot_y = 8;
  const cv::Mat img = render_live_view(scene);
  // Box 10 x 8 m: min(440 / 10, 440 / 8) = 44 px/m, centre (5, 4) m at (720, 480).
  const MapFit fit = fit_map(scene);
  EXPECT_DOUBLE_EQ(fit.pixels_per_m, 44.0);
  EXPECT_EQ(fit.to_panel(0, 8), cv::Point2d(500, 304));
  EXPECT_EQ(img.at<cv::Vec3b>(656, 500), bgr(kMapExperienceColour));  // (0, 0) m: below
  EXPECT_EQ(img.at<cv::Vec3b>(304, 500), bgr(kMapExperienceColour));  // (0, 8) m: above
  EXPECT_EQ(img.at<cv::Vec3b>(656, 940), bgr(kMapExperienceColour));  // (10, 0) m
  EXPECT_EQ(img.at<cv::Vec3b>(480, 720), bgr(kMapBackground));        // no links
}

TEST(LiveViewRenderer, PoseCellsShowTheXyAndThSums) {
  LiveViewScene scene;
  scene.dim_xy = 4;
  scene.dim_th = 3;
  scene.activity.assign(4 * 4 * 3, 0.0);
  const auto at = [&](int x, int y, int th) -> double& {
    return scene.activity[x + 4 * (y + 4 * th)];
  };
  at(1, 0, 0) = 1.0;
  at(1, 0, 2) = 1.0;  // x-y sum 2 at (1, 0)
  at(3, 3, 1) = 0.5;  // x-y sum 0.5 at (3, 3)
  const cv::Mat img = render_live_view(scene);
  // 340 / 4 = 85 px cells; the 340 px grid starts at x = (480 - 340) / 2 = 70, y = 240 + 30.
  EXPECT_EQ(pose_cell_pixels(4), 85);
  EXPECT_EQ(pose_xy_grid(4), cv::Rect(70, 270, 340, 340));
  // Cell (x, y) is column x, row 3 - y; sample each cell's centre.
  const auto cell = [&](int x, int y) {
    return img.at<cv::Vec3b>(270 + (3 - y) * 85 + 42, 70 + x * 85 + 42);
  };
  EXPECT_EQ(cell(1, 0), colour_map_of(255));  // the maximum
  EXPECT_EQ(cell(3, 3), colour_map_of(64));   // 0.5 / 2 * 255 = 63.75
  EXPECT_EQ(cell(0, 0), colour_map_of(0));
  EXPECT_EQ(cell(2, 1), colour_map_of(0));
  // th sums 1, 0.5, 1: bars 160 px apart, 159 wide, in 76 px ending at y = 720.
  const cv::Vec3b bar = bgr(kThProfileColour), none = bgr(kPanelBackground);
  EXPECT_EQ(img.at<cv::Vec3b>(650, 80), bar);    // th 0: full height (y 644..719)
  EXPECT_EQ(img.at<cv::Vec3b>(643, 80), none);   // just above it
  EXPECT_EQ(img.at<cv::Vec3b>(650, 240), none);  // th 1: half height (y 682..719)
  EXPECT_EQ(img.at<cv::Vec3b>(690, 240), bar);
  EXPECT_EQ(img.at<cv::Vec3b>(650, 400), bar);   // th 2
  EXPECT_EQ(img.at<cv::Vec3b>(700, 159), none);  // the gap between bars 0 and 1
}

TEST(LiveViewRenderer, TemplatesAreEnlargedByAWholeFactor) {
  LiveViewScene scene;
  scene.current_template = (cv::Mat_<uchar>(2, 4) << 0, 40, 80, 120, 160, 200, 240, 255);
  scene.matched_template = 255 - scene.current_template;
  scene.view_id = 3;
  const cv::Mat img = render_live_view(scene);
  // Below a 20 px title: 480 x 100 px; min(480 / 4, 100 / 2) = 50 px per template pixel, the
  // 200 x 100 px template at x = 480 + (480 - 200) / 2 = 620.
  const auto current = [&](int x, int y) {
    return img.at<cv::Vec3b>(20 + y * 50 + 25, 620 + x * 50 + 25);
  };
  const auto matched = [&](int x, int y) {
    return img.at<cv::Vec3b>(140 + y * 50 + 25, 620 + x * 50 + 25);
  };
  EXPECT_EQ(current(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(current(2, 1), cv::Vec3b(240, 240, 240));
  EXPECT_EQ(current(3, 0), cv::Vec3b(120, 120, 120));
  EXPECT_EQ(matched(2, 1), cv::Vec3b(15, 15, 15));
  // Square pixels: the corners of one template pixel have its value too.
  EXPECT_EQ(img.at<cv::Vec3b>(20 + 50, 620 + 100), cv::Vec3b(240, 240, 240));
  EXPECT_EQ(img.at<cv::Vec3b>(20 + 99, 620 + 149), cv::Vec3b(240, 240, 240));
  EXPECT_EQ(img.at<cv::Vec3b>(60, 619), bgr(kPanelBackground));
}

TEST(LiveViewRenderer, MissingTemplateSaysNoImage) {
  LiveViewScene scene;
  scene.current_template = cv::Mat(2, 4, CV_8U, cv::Scalar(128));
  const cv::Mat img = render_live_view(scene);
  // The matched panel holds only text (anti-aliased, never the template's grey 128 block).
  const cv::Mat area = img(cv::Rect(480, 140, 480, 100));
  cv::Mat differs;
  cv::inRange(area, bgr(kPanelBackground), bgr(kPanelBackground), differs);
  const int text = area.rows * area.cols - cv::countNonZero(differs);
  EXPECT_GT(text, 50);
  EXPECT_LT(text, 2000);
  EXPECT_EQ(img.at<cv::Vec3b>(190, 720), bgr(kPanelBackground));  // where a template would be
}

TEST(LiveViewRenderer, FrameIsFittedKeepingItsAspect) {
  cv::Mat frame(120, 320, CV_8UC3, cv::Scalar(0, 0, 255));
  frame(cv::Rect(160, 0, 160, 120)).setTo(cv::Scalar(0, 255, 0));
  LiveViewScene scene;
  scene.frame = frame;
  const cv::Mat img = render_live_view(scene);
  // min(480 / 320, 240 / 120) = 1.5: 480 x 180 px, y 30..209.
  EXPECT_EQ(img.at<cv::Vec3b>(120, 120), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(200, 360), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(31, 5), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(25, 120), bgr(kPanelBackground));
  EXPECT_EQ(img.at<cv::Vec3b>(215, 360), bgr(kPanelBackground));
}

TEST(LiveViewRenderer, GreyFrameIsShownGrey) {
  LiveViewScene scene;
  scene.frame = cv::Mat(120, 160, CV_8UC1, cv::Scalar(77));
  const cv::Mat img = render_live_view(scene);
  EXPECT_EQ(img.at<cv::Vec3b>(120, 240), cv::Vec3b(77, 77, 77));
}

TEST(LiveViewRenderer, RejectsActivityOfTheWrongSize) {
  LiveViewScene scene;
  scene.dim_xy = 4;
  scene.dim_th = 3;
  scene.activity.assign(47, 0.0);
  try {
    render_live_view(scene);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("47 values, not 48"), std::string::npos) << e.what();
  }
}

TEST(LiveViewRenderer, RejectsALinkToAMissingExperience) {
  LiveViewScene scene;
  scene.experiences = {test::experience_at(0, 0, 0)};
  scene.links = {test::link_between(0, 1)};
  EXPECT_THROW(render_live_view(scene), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::live_view
