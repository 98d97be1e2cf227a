// The live view on a real X display (CTest runs this under xvfb-run: tests/live_view/
// CMakeLists.txt). The demo route's frames go through LiveViewSink into a LiveViewWindow; the
// window's pixels are then read back from the X server (XGetImage), as a screenshot would, and
// checked against what each panel must show.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "live_view/live_view_sink.hpp"
#include "live_view/live_view_window.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

// Last: Xlib's macros (Bool, Status, None, ...) would clash with names in the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace ratslam::live_view {
namespace {

// The top-level window called `title` (Qt names its X window after the highgui title).
Window find_window(Display* display, Window parent, const std::string& title) {
  Window root_return, parent_return, *children = nullptr;
  unsigned count = 0;
  if (!XQueryTree(display, parent, &root_return, &parent_return, &children, &count)) return 0;
  Window found = 0;
  for (unsigned i = 0; i < count && found == 0; ++i) {
    char* name = nullptr;
    XWindowAttributes attributes;
    if (XFetchName(display, children[i], &name) && name != nullptr) {
      if (title == name && XGetWindowAttributes(display, children[i], &attributes) &&
          attributes.map_state == IsViewable)
        found = children[i];
      XFree(name);
    }
    if (found == 0) found = find_window(display, children[i], title);
  }
  if (children) XFree(children);
  return found;
}

// The window's pixels as 8-bit BGR, read from the X server.
cv::Mat screenshot(const std::string& title) {
  Display* display = XOpenDisplay(nullptr);
  if (display == nullptr) return {};
  cv::Mat shot;
  const Window window = find_window(display, DefaultRootWindow(display), title);
  XWindowAttributes attributes;
  if (window != 0 && XGetWindowAttributes(display, window, &attributes)) {
    XImage* image =
        XGetImage(display, window, 0, 0, attributes.width, attributes.height, AllPlanes, ZPixmap);
    if (image != nullptr) {
      shot.create(attributes.height, attributes.width, CV_8UC3);
      for (int y = 0; y < shot.rows; ++y)
        for (int x = 0; x < shot.cols; ++x) {
          const unsigned long p = XGetPixel(image, x, y);  // 24-bit TrueColor: 0xRRGGBB
          shot.at<cv::Vec3b>(y, x) = {static_cast<uchar>(p & image->blue_mask),
                                      static_cast<uchar>((p & image->green_mask) >> 8),
                                      static_cast<uchar>((p & image->red_mask) >> 16)};
        }
      XDestroyImage(image);
    }
  }
  XCloseDisplay(display);
  return shot;
}

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

TEST(LiveViewWindow, ShowsTheRunOnTheDisplay) {
  test::TempDir dir("live_view_xvfb");
  DemoRouteParams route_params;
  route_params.laps = 1;
  route_params.frames_per_lap = 60;  // one lap of the loop in 60 frames
  const DemoRoute route = generate_demo_route(route_params, dir.str());
  const std::vector<std::string> paths = list_image_folder(route.image_dir);
  const std::vector<OdometrySample> odometry = load_odometry_csv(route.odometry_csv);
  ASSERT_EQ(odometry.size(), paths.size());

  const std::string title = "ratslam live view test";
  auto window = std::make_unique<LiveViewWindow>(title);
  LiveViewWindow& shown = *window;
  LiveViewSink sink(std::move(window), {0.0});
  RatSlamSystem system(preset_config("demo"));
  cv::Mat last_frame;
  LiveViewScene last;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const Frame frame{read_image(paths[i]), i, paths[i], 0};
    const Motion motion{odometry[i].vtrans, odometry[i].vrot,
                        i == 0 ? 0.0 : odometry[i].time - odometry[i - 1].time};
    const FrameResult result = system.step(frame.image, ChannelOrder::kBGR, motion);
    const FrameEvent event{frame, motion, system, &result, nullptr};
    sink.add(event);
    last = scene_of(event);
    last_frame = frame.image;
  }
  ASSERT_EQ(sink.pictures(), paths.size());
  ASSERT_TRUE(shown.is_open());
  ASSERT_GE(last.experiences.size(), 3u);
  ASSERT_GE(last.links.size(), 2u);
  shown.pump(300);  // let Qt paint the last picture

  const cv::Mat shot = screenshot(title);
  ASSERT_FALSE(shot.empty()) << "no viewable window called '" << title << "' on the display";
  // To look at it: RATSLAM_LIVE_VIEW_SHOT=shot.png (written as read, before any check).
  if (const char* keep = std::getenv("RATSLAM_LIVE_VIEW_SHOT")) cv::imwrite(keep, shot);
  const LiveViewLayout layout = live_view_layout();
  ASSERT_EQ(shot.size(), layout.size);

  // The frame panel shows the last (grey) frame, fitted (320 x 120 -> 480 x 180 px at y 30).
  ASSERT_EQ(last_frame.size(), cv::Size(320, 120));
  ASSERT_EQ(last_frame.type(), CV_8UC1);
  cv::Mat resized_frame, expected_frame;
  cv::resize(last_frame, resized_frame, {480, 180}, 0, 0, cv::INTER_LINEAR);
  cv::cvtColor(resized_frame, expected_frame, cv::COLOR_GRAY2BGR);
  const cv::Mat shown_frame = shot(cv::Rect(0, 30, 480, 180));
  EXPECT_LT(cv::norm(shown_frame, expected_frame, cv::NORM_L1) / shown_frame.total(), 3.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(shown_frame, mean, stddev);
  EXPECT_GT(stddev[0], 10.0) << "the frame panel is flat: the frame's texture is not shown";

  // The map panel: every experience is a dot where the map fit puts it, and links were drawn.
  const cv::Mat map = shot(layout.map);
  const MapFit fit = fit_map(last);
  for (const Experience& e : last.experiences) {
    const cv::Point2d p = fit.to_panel(e.x, e.y);
    const cv::Vec3b pixel =
        shot.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
    EXPECT_TRUE(pixel == bgr(kMapExperienceColour) || pixel == bgr(kMapCurrentColour) ||
                pixel == bgr(kMapRobotColour))
        << "experience " << e.id << " at " << p << ": " << pixel;
  }
  cv::Mat link_pixels;
  cv::inRange(map, kMapLinkColour, kMapLinkColour, link_pixels);
  EXPECT_GT(cv::countNonZero(link_pixels), 20);
  cv::Mat white;
  cv::inRange(map, kMapBackground, kMapBackground, white);
  EXPECT_GT(cv::countNonZero(white), map.total() * 8 / 10);

  // The pose-cell panel: the packet's strongest x-y cell has the colour map's top colour.
  cv::Mat one(1, 1, CV_8U, cv::Scalar(255)), top;
  cv::applyColorMap(one, top, kActivityColourMap);
  cv::Mat packet;
  cv::inRange(shot(pose_xy_grid(last.dim_xy)), top.at<cv::Vec3b>(0, 0), top.at<cv::Vec3b>(0, 0),
              packet);
  EXPECT_GE(cv::countNonZero(packet),
            pose_cell_pixels(last.dim_xy) * pose_cell_pixels(last.dim_xy));

  // And the whole window is the picture the renderer made, pixel for pixel.
  EXPECT_EQ(cv::norm(shot, render_live_view(last), cv::NORM_INF), 0.0);

  // Closed (as by its close button): the sink stops drawing, and no new window appears.
  cv::destroyWindow(title);
  shown.pump(100);
  EXPECT_FALSE(shown.is_open());
  const Frame frame{last_frame, paths.size(), "again", 0};
  const Motion still{0.0, 0.0, 0.1};
  const FrameResult result = system.step(frame.image, ChannelOrder::kBGR, still);
  sink.add(FrameEvent{frame, still, system, &result, nullptr});
  shown.pump(100);
  EXPECT_EQ(sink.pictures(), paths.size());
  EXPECT_TRUE(screenshot(title).empty());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `ratslam run --view` and `ratslam localise --view` on the display: they finish, and the
// window changes none of their outputs.
TEST(LiveViewCli, ViewChangesNoOutput) {
  test::TempDir dir("live_view_cli_xvfb");
  DemoRouteParams p;
  p.laps = 2;
  p.frames_per_lap = 30;
  const DemoRoute route = generate_demo_route(p, dir.str("route"));
  const std::string input =
      " --preset demo --images " + route.image_dir + " --odometry " + route.odometry_csv;
  for (const std::string view : {"", " --view"}) {
    const std::string out = dir.str(view.empty() ? "plain" : "view");
    const test::CommandResult run = test::run_cli(
        "run" + input + " --out " + out + " --map " + out + ".db --no-progress" + view, dir);
    ASSERT_EQ(run.status, 0) << run.err;
    const test::CommandResult localise =
        test::run_cli("localise --map " + out + ".db --images " + route.image_dir + " --odometry " +
                          route.odometry_csv + " --out " + out + "-localise --no-progress" + view,
                      dir);
    ASSERT_EQ(localise.status, 0) << localise.err;
  }
  for (const std::string file :
       {"/frames.csv", "/experience_map.json", "-localise/localisation.csv"})
    EXPECT_EQ(read_file(dir.str("view") + file), read_file(dir.str("plain") + file)) << file;
  EXPECT_FALSE(read_file(dir.str("plain") + "/frames.csv").empty());
}

TEST(LiveViewWindow, RefusesWithoutADisplay) {
  const std::string saved = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
  unsetenv("DISPLAY");
  EXPECT_THROW(LiveViewWindow("no display"), LiveViewUnavailable);
  setenv("DISPLAY", ":12345", 1);  // nothing listens there
  EXPECT_THROW(LiveViewWindow("no display"), LiveViewUnavailable);
  setenv("DISPLAY", saved.c_str(), 1);
}

}  // namespace
}  // namespace ratslam::live_view
