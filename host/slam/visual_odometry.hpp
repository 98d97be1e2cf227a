// VisualOdometry: speeds from consecutive camera frames by matching column-intensity profiles
// of two image regions (rotation from the rot region's best shift, translation from the trans
// region's residual difference). OpenRatSLAM's method, without comparing frame 0 to zeros.
#pragma once

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "slam/motion.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/visual_odometry_params.hpp"

namespace ratslam {

//! What a VisualOdometry carries from one frame to the next (the map store saves it).
struct VisualOdometryState {
  int width = -1, height = -1;         //!< px of the first frame; -1 before it
  std::vector<double> previous_trans;  //!< the last frame's trans-region column profile
  std::vector<double> previous_rot;    //!< the last frame's rot-region column profile
};

class VisualOdometry {
 public:
  explicit VisualOdometry(const VisualOdometryParams& params);

  //! Speeds between the previous frame and this one (8-bit grey or colour). The first frame
  //! gives zero speeds and dt 0 (nothing to compare with, as Motion's contract for frame 0);
  //! later frames dt = 1/camera_hz. vrot > 0 (counter-clockwise) when the image content moves
  //! right (to higher columns). Region maxima of -1 are resolved to the first frame's size.
  //! Throws std::invalid_argument if the image is empty or not CV_8UC1/CV_8UC3, a region lies
  //! outside the image or is empty, or the image size changes.
  Motion process(const cv::Mat& image, ChannelOrder order = ChannelOrder::kBGR);

  //! Column profile of the region [x_min, x_max) x [y_min, y_max) of an 8-bit grey or colour
  //! image: mean intensity per column, /255 (grey) or channel sum /765 (colour), in [0,1].
  //! Throws std::invalid_argument for an empty region, one outside the image, or another type.
  static std::vector<double> column_profile(const cv::Mat& image, int x_min, int x_max, int y_min,
                                            int y_max);
  //! Best shift s of `current` against `previous` (same length) in [-max_shift, max_shift],
  //! minimising the mean |current[k + s] - previous[k]| over the overlap (width - |s| columns;
  //! shifts without overlap are skipped). s > 0: the content moved to higher indices. Scan
  //! order is OpenRatSLAM's, 0, -1, ..., -max, +1, ..., +max, and a strictly smaller error is
  //! needed to replace the best, so ties go to the first in that order: 0 beats every shift,
  //! any negative shift beats any positive one, and among shifts of one sign the smaller |s|
  //! wins. Returns the shift; `error` (if not null) receives the mean |diff| at it. Throws
  //! std::invalid_argument for empty or unequal profiles or a negative max_shift.
  static int best_shift(const std::vector<double>& current, const std::vector<double>& previous,
                        int max_shift, double* error);

  VisualOdometryState state() const;
  //! Continues from a saved state. Throws std::invalid_argument (leaving this unchanged) when
  //! the regions do not fit the saved image size or a profile has the wrong length.
  void restore(const VisualOdometryState& state);

 private:
  struct Region {
    int x_min, x_max, y_min, y_max;
  };
  //! The trans and rot regions of params_ on an image of this size (throws naming the key).
  std::pair<Region, Region> resolve_regions(int cols, int rows) const;

  VisualOdometryParams params_;
  Region trans_{}, rot_{};  // resolved on the first frame
  std::vector<double> prev_trans_, prev_rot_;
  int width_ = -1, height_ = -1;  // -1 until the first frame
};

}  // namespace ratslam
