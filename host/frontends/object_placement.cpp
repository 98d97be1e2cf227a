#include "frontends/object_placement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/parameter_check.hpp"
#include "slam/angle_constants.hpp"

namespace ratslam::frontends {
namespace {

double focal_px(int width, const ObjectPlacementParams& p) {
  return (width / 2.0) / std::tan(p.horizontal_fov_deg * kPi / 360.0);
}

}  // namespace

void ObjectPlacementParams::validate() const {
  check_rule(horizontal_fov_deg > 0 && horizontal_fov_deg < 180, "horizontal_fov_deg",
             "must be in (0, 180) degrees");
  check_rule(depth_scale_m > 0 && std::isfinite(depth_scale_m), "depth_scale_m",
             "must be positive");
  check_rule(min_depth_m >= 0 && max_depth_m > min_depth_m && std::isfinite(max_depth_m),
             "min_depth_m/max_depth_m", "need 0 <= min_depth_m < max_depth_m");
  check_rule(cluster_tolerance_m > 0 && std::isfinite(cluster_tolerance_m), "cluster_tolerance_m",
             "must be positive");
}

MapObject place_from_bearing(const detection::Detection& box, cv::Size image_size,
                             const ObjectPlacementParams& params) {
  MapObject o;
  o.label = box.label;
  o.score = box.score;
  o.bearing_rad = std::atan((image_size.width / 2.0 - box.x) / focal_px(image_size.width, params));
  return o;
}

MapObject place_from_depth(const detection::Detection& box, cv::Size image_size,
                           const cv::Mat& depth, const ObjectPlacementParams& params) {
  if (depth.empty()) return place_from_bearing(box, image_size, params);
  if (depth.channels() != 1 || (depth.depth() != CV_16U && depth.depth() != CV_32F))
    throw std::invalid_argument("depth image must be single-channel 16-bit or 32-bit float");
  // The box in depth pixels.
  const double sx = static_cast<double>(depth.cols) / image_size.width;
  const double sy = static_cast<double>(depth.rows) / image_size.height;
  const int x0 = std::max(0, static_cast<int>(std::floor((box.x - box.width / 2) * sx)));
  const int x1 = std::min(depth.cols, static_cast<int>(std::ceil((box.x + box.width / 2) * sx)));
  const int y0 = std::max(0, static_cast<int>(std::floor((box.y - box.height / 2) * sy)));
  const int y1 = std::min(depth.rows, static_cast<int>(std::ceil((box.y + box.height / 2) * sy)));
  const double f = focal_px(depth.cols, params);
  const double cx = depth.cols / 2.0;
  struct Point {
    double x, z;  // camera frame: x right, z forward, m
  };
  std::vector<Point> points;
  for (int v = y0; v < y1; ++v)
    for (int u = x0; u < x1; ++u) {
      const double z = depth.depth() == CV_16U
                           ? depth.at<std::uint16_t>(v, u) * params.depth_scale_m
                           : static_cast<double>(depth.at<float>(v, u));
      if (!std::isfinite(z) || z < params.min_depth_m || z > params.max_depth_m || z <= 0) continue;
      points.push_back({(u + 0.5 - cx) * z / f, z});
    }
  if (points.empty()) return place_from_bearing(box, image_size, params);
  std::vector<double> zs;
  zs.reserve(points.size());
  for (const Point& p : points) zs.push_back(p.z);
  std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
  const double median = zs[zs.size() / 2];
  double sum_x = 0, sum_z = 0, min_x = 1e300, max_x = -1e300;
  std::size_t n = 0;
  for (const Point& p : points) {
    if (std::abs(p.z - median) > params.cluster_tolerance_m) continue;
    sum_x += p.x;
    sum_z += p.z;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    ++n;
  }
  MapObject o;
  o.label = box.label;
  o.score = box.score;
  const double xc = sum_x / n, zc = sum_z / n;
  o.has_range = true;
  o.range_m = std::hypot(xc, zc);
  o.bearing_rad = std::atan2(-xc, zc);  // camera x is to the right; map bearings are left +
  o.extent_m = max_x - min_x;
  return o;
}

}  // namespace ratslam::frontends
