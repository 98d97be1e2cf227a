#include "slam/view_template_params.hpp"

#include <limits>
#include <string>

#include "common/parameter_check.hpp"

namespace ratslam {
namespace {

constexpr int kIntMax = std::numeric_limits<int>::max();
constexpr double kDoubleMax = std::numeric_limits<double>::max();

// A crop maximum is -1 (full image) or lies beyond its minimum.
void check_crop(const char* min_key, int min_value, const char* max_key, int max_value) {
  check_range(min_key, min_value, 0, kIntMax);
  check_rule(max_value == -1 || max_value > min_value, max_key,
             "must be -1 (full image) or greater than " + std::string(min_key) + " (" +
                 std::to_string(min_value) + "), got " + std::to_string(max_value));
}

}  // namespace

void ViewTemplateParams::validate() const {
  check_crop("image_crop_x_min", image_crop_x_min, "image_crop_x_max", image_crop_x_max);
  check_crop("image_crop_y_min", image_crop_y_min, "image_crop_y_max", image_crop_y_max);
  check_range("template_x_size", template_x_size, 1, kIntMax);
  check_range("template_y_size", template_y_size, 1, kIntMax);
  check_range("vt_match_threshold", vt_match_threshold, 0.0, kDoubleMax);
  check_range("vt_shift_match", vt_shift_match, 0, kIntMax);
  check_range("vt_step_match", vt_step_match, 1, kIntMax);
  check_range("vt_normalisation", vt_normalisation, 0.0, kDoubleMax);
  check_range("vt_patch_normalise", vt_patch_normalise, 0, kIntMax);
  check_range("vt_min_patch_normalisation_std", vt_min_patch_normalisation_std, 0.0, kDoubleMax);
  if (!vt_panoramic) {
    // Normal mode compares the X - 2S central columns, so at least one must remain.
    check_rule(static_cast<long long>(template_x_size) > 2LL * vt_shift_match, "vt_shift_match",
               "template_x_size (" + std::to_string(template_x_size) +
                   ") must exceed 2 * vt_shift_match (" + std::to_string(vt_shift_match) +
                   ") unless vt_panoramic is set");
  }
}

}  // namespace ratslam
