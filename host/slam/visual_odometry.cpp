#include "slam/visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "slam/angle_constants.hpp"

namespace ratslam {

namespace {

void check_odometry_image(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("visual odometry: empty image");
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
    throw std::invalid_argument("visual odometry: image must be 8-bit grey or 3-channel colour");
}

// Resolves -1 to `size` and checks 0 <= min < max <= size, naming the INI keys on failure.
int resolve_axis(const std::string& prefix, char axis, int min_value, int max_value, int size) {
  const int resolved = max_value == -1 ? size : max_value;
  const std::string min_key = prefix + axis + "_min", max_key = prefix + axis + "_max";
  const std::string extent =
      std::string(axis == 'x' ? "width" : "height") + " of " + std::to_string(size) +
      " px (set the regions in the config, or --no-crop for the whole image)";
  if (min_value < 0 || min_value >= size)
    throw std::invalid_argument("[visual_odometry] " + min_key + " = " + std::to_string(min_value) +
                                " lies outside the image " + extent);
  if (resolved > size)
    throw std::invalid_argument("[visual_odometry] " + max_key + " = " + std::to_string(resolved) +
                                " lies outside the image " + extent);
  if (resolved <= min_value)
    throw std::invalid_argument("[visual_odometry] region " + min_key + "/" + max_key + " = " +
                                std::to_string(min_value) + "/" + std::to_string(resolved) +
                                " is empty");
  return resolved;
}

}  // namespace

VisualOdometry::VisualOdometry(const VisualOdometryParams& params) : params_(params) {
  params_.validate();
}

std::vector<double> VisualOdometry::column_profile(const cv::Mat& image, int x_min, int x_max,
                                                   int y_min, int y_max) {
  check_odometry_image(image);
  if (x_min < 0 || y_min < 0 || x_max > image.cols || y_max > image.rows || x_min >= x_max ||
      y_min >= y_max)
    throw std::invalid_argument("visual odometry: column profile region [" + std::to_string(x_min) +
                                "," + std::to_string(x_max) + ")x[" + std::to_string(y_min) + "," +
                                std::to_string(y_max) + ") is empty or outside the " +
                                std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                " image");
  const int channels = image.channels();
  const int width = x_max - x_min;
  // Integer sums are exact; rows are walked in memory order.
  std::vector<long long> sums(static_cast<std::size_t>(width), 0);
  for (int y = y_min; y < y_max; ++y) {
    const unsigned char* row = image.ptr<unsigned char>(y) + x_min * channels;
    for (int x = 0; x < width; ++x) {
      long long v = 0;
      for (int c = 0; c < channels; ++c) v += row[x * channels + c];
      sums[x] += v;
    }
  }
  // The channel sum is independent of the channel order, so BGR and RGB give the same profile.
  const double scale = 1.0 / (255.0 * channels * (y_max - y_min));
  std::vector<double> profile(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) profile[i] = static_cast<double>(sums[i]) * scale;
  return profile;
}

int VisualOdometry::best_shift(const std::vector<double>& current,
                               const std::vector<double>& previous, int max_shift, double* error) {
  if (current.empty() || current.size() != previous.size())
    throw std::invalid_argument("visual odometry: profiles must be non-empty and equally long");
  if (max_shift < 0) throw std::invalid_argument("visual odometry: max_shift must be >= 0");
  const int n = static_cast<int>(current.size());
  const int reach = std::min(max_shift, n - 1);  // |s| = n would leave no overlap

  // Mean |current[k + s] - previous[k]| over the overlapping columns.
  auto mean_diff = [&](int s) {
    const int overlap = n - std::abs(s);
    const int c0 = s > 0 ? s : 0, p0 = s < 0 ? -s : 0;
    double sum = 0.0;
    for (int k = 0; k < overlap; ++k) sum += std::fabs(current[c0 + k] - previous[p0 + k]);
    return sum / overlap;
  };

  int best = 0;
  double best_error = mean_diff(0);
  // OpenRatSLAM's order: 0, -1 ... -max, then +1 ... +max; strict < keeps the first minimum.
  auto consider = [&](int s) {
    const double e = mean_diff(s);
    if (e < best_error) {
      best_error = e;
      best = s;
    }
  };
  for (int s = 1; s <= reach; ++s) consider(-s);
  for (int s = 1; s <= reach; ++s) consider(s);
  if (error) *error = best_error;
  return best;
}

std::pair<VisualOdometry::Region, VisualOdometry::Region> VisualOdometry::resolve_regions(
    int cols, int rows) const {
  const VisualOdometryParams& p = params_;
  const Region trans{
      p.vtrans_image_x_min,
      resolve_axis("vtrans_image_", 'x', p.vtrans_image_x_min, p.vtrans_image_x_max, cols),
      p.vtrans_image_y_min,
      resolve_axis("vtrans_image_", 'y', p.vtrans_image_y_min, p.vtrans_image_y_max, rows)};
  const Region rot{p.vrot_image_x_min,
                   resolve_axis("vrot_image_", 'x', p.vrot_image_x_min, p.vrot_image_x_max, cols),
                   p.vrot_image_y_min,
                   resolve_axis("vrot_image_", 'y', p.vrot_image_y_min, p.vrot_image_y_max, rows)};
  return {trans, rot};
}

VisualOdometryState VisualOdometry::state() const {
  return {width_, height_, prev_trans_, prev_rot_};
}

void VisualOdometry::restore(const VisualOdometryState& state) {
  if (state.width < 0 || state.height < 0) {
    if (!state.previous_trans.empty() || !state.previous_rot.empty())
      throw std::invalid_argument("visual odometry state: profiles without an image size");
    *this = VisualOdometry(params_);
    return;
  }
  const auto [trans, rot] = resolve_regions(state.width, state.height);
  if (state.previous_trans.size() != static_cast<std::size_t>(trans.x_max - trans.x_min) ||
      state.previous_rot.size() != static_cast<std::size_t>(rot.x_max - rot.x_min))
    throw std::invalid_argument("visual odometry state: a profile does not match the regions");
  trans_ = trans;
  rot_ = rot;
  width_ = state.width;
  height_ = state.height;
  prev_trans_ = state.previous_trans;
  prev_rot_ = state.previous_rot;
}

Motion VisualOdometry::process(const cv::Mat& image, ChannelOrder order) {
  // Profiles sum the channels, so the channel order cannot change them.
  (void)order;
  check_odometry_image(image);
  const bool first = width_ < 0;
  if (first) {
    // Regions are resolved against the first frame (OpenRatSLAM read the image size before it
    // was known: defect 1).
    std::tie(trans_, rot_) = resolve_regions(image.cols, image.rows);
    width_ = image.cols;
    height_ = image.rows;
  } else if (image.cols != width_ || image.rows != height_) {
    throw std::invalid_argument("visual odometry: image size changed from " +
                                std::to_string(width_) + "x" + std::to_string(height_) + " to " +
                                std::to_string(image.cols) + "x" + std::to_string(image.rows));
  }

  std::vector<double> trans =
      column_profile(image, trans_.x_min, trans_.x_max, trans_.y_min, trans_.y_max);
  std::vector<double> rot = column_profile(image, rot_.x_min, rot_.x_max, rot_.y_min, rot_.y_max);

  Motion motion;
  if (!first) {
    // Each region at its own best shift: rotation from the rot region's shift, translation
    // from the trans region's remaining difference.
    double trans_error = 0.0;
    best_shift(trans, prev_trans_, params_.max_shift_px, &trans_error);
    const int shift = best_shift(rot, prev_rot_, params_.max_shift_px, nullptr);
    // One pixel spans camera_fov_deg / image width, so the full width is the right divisor
    // even though only the rot region is compared (the reference flags it as questionable;
    // the region's width would overstate the angle of a pixel).
    const double rad_per_px = params_.camera_fov_deg / width_ * kPi / 180.0;
    motion.vrot = shift * rad_per_px * params_.camera_hz;
    motion.vtrans = std::min(trans_error * params_.vtrans_scaling, params_.vtrans_max);
    motion.dt = 1.0 / params_.camera_hz;
  }
  // The first frame only stores its profiles (OpenRatSLAM compared it with zeros: defect 2).
  prev_trans_ = std::move(trans);
  prev_rot_ = std::move(rot);
  return motion;
}

}  // namespace ratslam
