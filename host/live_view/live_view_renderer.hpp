// The live view's picture (`ratslam run --view`): one BGR image composed from plain inputs, with
// no window and no system behind it, so that every panel can be tested on exact pixels. The
// window (live_view_window.hpp) shows it; the sink (live_view_sink.hpp) fills the inputs.
//
// Layout, in pixels (live_view_layout() gives the rectangles):
//   +------------------------+------------------------+
//   | frame         480x240  | current template 480x120|
//   |                        | matched template 480x120|
//   +------------------------+------------------------+
//   | pose cells: x-y 480x380| experience map  480x480 |
//   |   th profile  480x100  |                        |
//   +------------------------+------------------------+
//   | status line                             960x24  |
//   +-------------------------------------------------+
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "slam/experience_map.hpp"

namespace ratslam::live_view {

//! Everything one picture shows. Empty images are drawn as "no image".
struct LiveViewScene {
  std::size_t frame_index = 0;
  cv::Mat frame;             //!< the camera frame, 8-bit grey or BGR
  cv::Mat current_template;  //!< the frame's own template, 8-bit grey or BGR
  cv::Mat matched_template;  //!< the active view cell's template, 8-bit grey or BGR
  int view_id = -1;          //!< the active view cell; -1: none
  bool view_is_new = false;  //!< the frame created view cell view_id
  //! Pose-cell activity, [th][y][x] (x fastest): dim_th * dim_xy * dim_xy values >= 0.
  std::vector<double> activity;
  int dim_xy = 0, dim_th = 0;
  std::vector<Experience> experiences;  //!< by id
  std::vector<ExperienceLink> links;
  int current_experience = -1;                          //!< -1: none
  double robot_x = 0.0, robot_y = 0.0, robot_th = 0.0;  //!< m, m, rad (map frame)
  //! false: where the robot is is not known (`localise` on a frame it placed nowhere): no robot
  //! drawn, and the map fitted to the experiences alone.
  bool robot_known = true;
};

//! Where each panel lies in the picture.
struct LiveViewLayout {
  cv::Size size{960, 744};
  cv::Rect frame{0, 0, 480, 240};
  cv::Rect current_template{480, 0, 480, 120};
  cv::Rect matched_template{480, 120, 480, 120};
  cv::Rect pose_xy{0, 240, 480, 380};
  cv::Rect pose_th{0, 620, 480, 100};
  cv::Rect map{480, 240, 480, 480};
  cv::Rect status{0, 720, 960, 24};
};
LiveViewLayout live_view_layout();

//! Colours (BGR). Lines and dots are drawn without anti-aliasing, so these values are exact.
inline const cv::Scalar kPanelBackground{32, 32, 32};
inline const cv::Scalar kMapBackground{255, 255, 255};
inline const cv::Scalar kMapLinkColour{200, 140, 40};
inline const cv::Scalar kMapExperienceColour{0, 0, 0};
inline const cv::Scalar kMapCurrentColour{0, 0, 230};
inline const cv::Scalar kMapRobotColour{0, 160, 0};
inline const cv::Scalar kThProfileColour{80, 200, 255};
//! Pose-cell activity: cv::COLORMAP_INFERNO of activity / max (0 at the bottom, max at the top).
inline constexpr cv::ColormapTypes kActivityColourMap = cv::COLORMAP_INFERNO;

//! The x-y activity grid in the pose_xy panel: N x N squares of pose_cell_pixels(N) px (the
//! largest whole number that fits N cells in 340 px, at least 1), centred across, 30 px below
//! the panel's top; cell (x, y) is column x, row N-1-y (y up, as in the map).
int pose_cell_pixels(int dim_xy);
cv::Rect pose_xy_grid(int dim_xy);

//! How map metres become map-panel pixels: the bounding box of the experiences and the robot
//! (at least 1 m each way) is centred in the panel and scaled to fill it less a 20 px margin,
//! equal scale on both axes, y up.
struct MapFit {
  double centre_x = 0.0, centre_y = 0.0;  //!< m, drawn at the panel's centre
  double pixels_per_m = 1.0;
  cv::Point2d panel_centre;                        //!< picture pixels
  cv::Point2d to_panel(double x, double y) const;  //!< picture pixels
};
MapFit fit_map(const LiveViewScene& scene);

//! The picture. Throws std::invalid_argument when activity holds other than
//! dim_th * dim_xy * dim_xy values, or a link names an experience that is not there.
cv::Mat render_live_view(const LiveViewScene& scene);

}  // namespace ratslam::live_view
