#include "live_view/live_view_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ratslam::live_view {

namespace {

constexpr int kMapMarginPx = 20;
constexpr int kTitleHeightPx = 20;
constexpr int kPoseGridMaxPx = 340;
constexpr int kPoseGridTopPx = 30;
const cv::Scalar kTextColour{230, 230, 230};

void put_title(cv::Mat& img, const cv::Rect& panel, const std::string& text,
               const cv::Scalar& colour = kTextColour) {
  cv::putText(img, text, {panel.x + 6, panel.y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1,
              cv::LINE_AA);
}

cv::Mat as_bgr(const cv::Mat& image) {
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

// `image` scaled to fit `area` keeping its aspect, centred in it. Templates are a few dozen
// pixels: they are enlarged by a whole factor with nearest-neighbour, so each template pixel is
// a clean square; a camera frame is resized smoothly.
void draw_fitted(cv::Mat& img, const cv::Mat& image, const cv::Rect& area, bool whole_factor) {
  if (image.empty()) {
    cv::putText(img, "no image", {area.x + area.width / 2 - 36, area.y + area.height / 2 + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, kTextColour, 1, cv::LINE_AA);
    return;
  }
  const double fit = std::min(static_cast<double>(area.width) / image.cols,
                              static_cast<double>(area.height) / image.rows);
  const double scale = whole_factor && fit >= 1.0 ? std::floor(fit) : fit;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(image.cols * scale))),
                      std::max(1, static_cast<int>(std::lround(image.rows * scale))));
  cv::Mat resized;
  const int interpolation = scale < 1.0    ? cv::INTER_AREA
                            : whole_factor ? cv::INTER_NEAREST
                                           : cv::INTER_LINEAR;
  cv::resize(as_bgr(image), resized, size, 0, 0, interpolation);
  const cv::Rect target(area.x + (area.width - size.width) / 2,
                        area.y + (area.height - size.height) / 2, size.width, size.height);
  resized.copyTo(img(target));
}

cv::Rect below_title(const cv::Rect& panel) {
  return {panel.x, panel.y + kTitleHeightPx, panel.width, panel.height - kTitleHeightPx};
}

void draw_templates(cv::Mat& img, const LiveViewLayout& layout, const LiveViewScene& scene) {
  put_title(img, layout.current_template, "this frame's template");
  draw_fitted(img, scene.current_template, below_title(layout.current_template), true);
  std::string title = "no view cell";
  if (scene.view_id >= 0)
    title = (scene.view_is_new ? "new view cell #" : "matched view cell #") +
            std::to_string(scene.view_id);
  put_title(img, layout.matched_template, title);
  draw_fitted(img, scene.matched_template, below_title(layout.matched_template), true);
}

void draw_pose_cells(cv::Mat& img, const LiveViewLayout& layout, const LiveViewScene& scene) {
  put_title(img, layout.pose_xy, "pose cells: x-y (summed over th)");
  put_title(img, layout.pose_th, "pose cells: th (summed over x-y)");
  const int n = scene.dim_xy, nth = scene.dim_th;
  if (n <= 0 || nth <= 0) return;
  cv::Mat xy(n, n, CV_64F, cv::Scalar(0));
  std::vector<double> th(nth, 0.0);
  for (int t = 0; t < nth; ++t)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double a = scene.activity[x + n * (y + n * static_cast<std::size_t>(t))];
        xy.at<double>(n - 1 - y, x) += a;  // row 0 at the top: y up
        th[t] += a;
      }
  double max_xy = 0.0;
  cv::minMaxLoc(xy, nullptr, &max_xy);
  cv::Mat levels;
  xy.convertTo(levels, CV_8U, max_xy > 0.0 ? 255.0 / max_xy : 0.0);
  cv::Mat coloured;
  cv::applyColorMap(levels, coloured, kActivityColourMap);
  const cv::Rect grid = pose_xy_grid(n);
  cv::Mat grid_pixels = img(grid);  // resize writes into the picture: same size and type
  cv::resize(coloured, grid_pixels, grid.size(), 0, 0, cv::INTER_NEAREST);

  const double max_th = *std::max_element(th.begin(), th.end());
  const cv::Rect area = below_title(layout.pose_th);
  const int bar_width = std::max(1, area.width / nth);
  const int bar_space = area.height - 4;
  for (int t = 0; t < nth && max_th > 0.0; ++t) {
    const int h = static_cast<int>(std::lround(bar_space * th[t] / max_th));
    if (h > 0)
      cv::rectangle(
          img,
          cv::Rect(area.x + t * bar_width, area.y + area.height - h, std::max(1, bar_width - 1), h),
          kThProfileColour, cv::FILLED);
  }
}

void draw_map(cv::Mat& img, const LiveViewLayout& layout, const LiveViewScene& scene) {
  img(layout.map).setTo(kMapBackground);
  const MapFit fit = fit_map(scene);
  const auto px = [&](double x, double y) {
    const cv::Point2d p = fit.to_panel(x, y);
    return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  };
  // Clipped to the panel: a point off it (none, with this fit) must not draw on a neighbour.
  cv::Mat map = img(layout.map);
  const cv::Point offset = layout.map.tl();
  for (const ExperienceLink& link : scene.links)
    cv::line(map, px(scene.experiences[link.from].x, scene.experiences[link.from].y) - offset,
             px(scene.experiences[link.to].x, scene.experiences[link.to].y) - offset,
             kMapLinkColour, 1, cv::LINE_8);
  for (const Experience& e : scene.experiences)
    cv::circle(map, px(e.x, e.y) - offset, 2, kMapExperienceColour, cv::FILLED, cv::LINE_8);
  if (scene.current_experience >= 0 &&
      static_cast<std::size_t>(scene.current_experience) < scene.experiences.size()) {
    const Experience& e = scene.experiences[scene.current_experience];
    cv::circle(map, px(e.x, e.y) - offset, 4, kMapCurrentColour, cv::FILLED, cv::LINE_8);
  }
  if (scene.robot_known) {
    const cv::Point robot = px(scene.robot_x, scene.robot_y) - offset;
    const cv::Point heading(static_cast<int>(std::lround(12.0 * std::cos(scene.robot_th))),
                            static_cast<int>(std::lround(-12.0 * std::sin(scene.robot_th))));
    cv::circle(map, robot, 6, kMapRobotColour, 2, cv::LINE_8);
    cv::line(map, robot, robot + heading, kMapRobotColour, 2, cv::LINE_8);
  }
  put_title(img, layout.map, "experience map", cv::Scalar(60, 60, 60));
}

void draw_status(cv::Mat& img, const LiveViewLayout& layout, const LiveViewScene& scene) {
  std::string text = "frame " + std::to_string(scene.frame_index) + "   experience ";
  text += scene.current_experience >= 0 ? "#" + std::to_string(scene.current_experience) : "none";
  text += "   experiences " + std::to_string(scene.experiences.size()) + "   links " +
          std::to_string(scene.links.size());
  cv::putText(img, text, {layout.status.x + 6, layout.status.y + 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              kTextColour, 1, cv::LINE_AA);
}

void check(const LiveViewScene& scene) {
  const std::size_t cells = static_cast<std::size_t>(std::max(scene.dim_xy, 0)) *
                            std::max(scene.dim_xy, 0) * std::max(scene.dim_th, 0);
  if (scene.activity.size() != cells)
    throw std::invalid_argument("live view: pose-cell activity holds " +
                                std::to_string(scene.activity.size()) + " values, not " +
                                std::to_string(cells) + " (dim_xy " + std::to_string(scene.dim_xy) +
                                ", dim_th " + std::to_string(scene.dim_th) + ")");
  const int count = static_cast<int>(scene.experiences.size());
  for (const ExperienceLink& link : scene.links)
    if (link.from < 0 || link.from >= count || link.to < 0 || link.to >= count)
      throw std::invalid_argument("live view: link " + std::to_string(link.from) + " -> " +
                                  std::to_string(link.to) + " names an experience of none of " +
                                  std::to_string(count));
}

}  // namespace

LiveViewLayout live_view_layout() { return {}; }

int pose_cell_pixels(int dim_xy) { return std::max(1, kPoseGridMaxPx / std::max(dim_xy, 1)); }

cv::Rect pose_xy_grid(int dim_xy) {
  const cv::Rect panel = live_view_layout().pose_xy;
  const int side = pose_cell_pixels(dim_xy) * std::max(dim_xy, 1);
  return {panel.x + (panel.width - side) / 2, panel.y + kPoseGridTopPx, side, side};
}

cv::Point2d MapFit::to_panel(double x, double y) const {
  return {panel_centre.x + (x - centre_x) * pixels_per_m,
          panel_centre.y - (y - centre_y) * pixels_per_m};
}

MapFit fit_map(const LiveViewScene& scene) {
  // The box starts at the robot, or without one at the first experience (else the origin).
  const bool anchor_robot = scene.robot_known || scene.experiences.empty();
  const double x0 =
      anchor_robot ? (scene.robot_known ? scene.robot_x : 0.0) : scene.experiences.front().x;
  const double y0 =
      anchor_robot ? (scene.robot_known ? scene.robot_y : 0.0) : scene.experiences.front().y;
  double min_x = x0, max_x = x0, min_y = y0, max_y = y0;
  for (const Experience& e : scene.experiences) {
    min_x = std::min(min_x, e.x);
    max_x = std::max(max_x, e.x);
    min_y = std::min(min_y, e.y);
    max_y = std::max(max_y, e.y);
  }
  const cv::Rect panel = live_view_layout().map;
  MapFit fit;
  fit.centre_x = 0.5 * (min_x + max_x);
  fit.centre_y = 0.5 * (min_y + max_y);
  fit.pixels_per_m = std::min((panel.width - 2.0 * kMapMarginPx) / std::max(max_x - min_x, 1.0),
                              (panel.height - 2.0 * kMapMarginPx) / std::max(max_y - min_y, 1.0));
  fit.panel_centre = {panel.x + 0.5 * panel.width, panel.y + 0.5 * panel.height};
  return fit;
}

cv::Mat render_live_view(const LiveViewScene& scene) {
  check(scene);
  const LiveViewLayout layout = live_view_layout();
  cv::Mat img(layout.size, CV_8UC3, kPanelBackground);
  draw_fitted(img, scene.frame, layout.frame, false);
  draw_templates(img, layout, scene);
  draw_pose_cells(img, layout, scene);
  draw_map(img, layout, scene);
  draw_status(img, layout, scene);
  return img;
}

}  // namespace ratslam::live_view
