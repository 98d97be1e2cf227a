// VisualOdometry: speeds from consecutive camera frames by matching column-intensity profiles
// of two image regions (rotation from the rot region's best shift, translation from the trans
// region's residual difference). OpenRatSLAM's method, without comparing frame 0 to zeros.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "slam/motion.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/visual_odometry_params.hpp"

namespace ratslam {

class VisualOdometry {
 public:
  explicit VisualOdometry(const VisualOdometryParams& params);

  //! Speeds between the previous frame and this one (8-bit grey or colour); the first frame
  //! gives zero speeds. dt of the result is 1/camera_hz. Throws std::invalid_argument if a
  //! region lies outside the image or the image size changes.
  Motion process(const cv::Mat& image, ChannelOrder order = ChannelOrder::kBGR);

  //! Column profile of a region: mean intensity per column, in [0,1].
  static std::vector<double> column_profile(const cv::Mat& image, int x_min, int x_max, int y_min,
                                            int y_max);
  //! Best shift of `current` against `previous` in [-max_shift, max_shift] by mean |diff| over
  //! the overlap; ties keep the first minimum found scanning from shift 0 outwards... (see cpp).
  //! Returns the shift; `error` receives the mean |diff| at it.
  static int best_shift(const std::vector<double>& current, const std::vector<double>& previous,
                        int max_shift, double* error);

 private:
  VisualOdometryParams params_;
  std::vector<double> prev_trans_, prev_rot_;
  int width_ = -1, height_ = -1;
};

}  // namespace ratslam
