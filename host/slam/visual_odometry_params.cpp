#include "slam/visual_odometry_params.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "common/parameter_check.hpp"

namespace ratslam {

namespace {

// One axis of a region: min >= 0 and max either -1 (the full image, resolved on the first frame)
// or greater than min. Whether the region fits the image is checked on the first frame.
void check_axis(const char* min_key, int min_value, const char* max_key, int max_value) {
  check_range(min_key, min_value, 0, std::numeric_limits<int>::max());
  check_rule(max_value == -1 || max_value > min_value, max_key,
             "must be -1 (full image) or greater than " + std::string(min_key) + " (" +
                 std::to_string(max_value) + " <= " + std::to_string(min_value) + ")");
}

}  // namespace

void VisualOdometryParams::validate() const {
  check_axis("vtrans_image_x_min", vtrans_image_x_min, "vtrans_image_x_max", vtrans_image_x_max);
  check_axis("vtrans_image_y_min", vtrans_image_y_min, "vtrans_image_y_max", vtrans_image_y_max);
  check_axis("vrot_image_x_min", vrot_image_x_min, "vrot_image_x_max", vrot_image_x_max);
  check_axis("vrot_image_y_min", vrot_image_y_min, "vrot_image_y_max", vrot_image_y_max);

  check_rule(camera_fov_deg > 0.0 && camera_fov_deg <= 360.0, "camera_fov_deg",
             "must be in (0, 360] (got " + std::to_string(camera_fov_deg) + ")");
  check_rule(camera_hz > 0.0 && std::isfinite(camera_hz), "camera_hz",
             "must be positive and finite (got " + std::to_string(camera_hz) + ")");
  check_range("vtrans_scaling", vtrans_scaling, 0.0, std::numeric_limits<double>::max());
  check_range("vtrans_max", vtrans_max, 0.0, std::numeric_limits<double>::max());
  check_range("max_shift_px", max_shift_px, 0, std::numeric_limits<int>::max());
}

}  // namespace ratslam
