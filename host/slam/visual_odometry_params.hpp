// VisualOdometryParams: OpenRatSLAM's scan-line intensity profile odometry
// (section [visual_odometry]).
#pragma once

namespace ratslam {

struct VisualOdometryParams {
  // Regions in pixels, [min, max); -1 means the full image size (resolved on the first frame).
  int vtrans_image_x_min = 0, vtrans_image_x_max = -1;  //!< `vtrans_image_x_min/_max`
  int vtrans_image_y_min = 0, vtrans_image_y_max = -1;  //!< `vtrans_image_y_min/_max`
  int vrot_image_x_min = 0, vrot_image_x_max = -1;      //!< `vrot_image_x_min/_max`
  int vrot_image_y_min = 0, vrot_image_y_max = -1;      //!< `vrot_image_y_min/_max`
  double camera_fov_deg = 50.0;   //!< `camera_fov_deg`: horizontal field of view of the image
  double camera_hz = 10.0;        //!< `camera_hz`: frame rate, used to turn shifts into speeds
  double vtrans_scaling = 100.0;  //!< `vtrans_scaling`: m/s per unit profile difference
  double vtrans_max = 20.0;       //!< `vtrans_max`: m/s cap
  int max_shift_px = 39;          //!< profile shifts tried: -max..+max (OpenRatSLAM: slen-1 = 39)

  //! Throws ParameterError naming the key if a value is out of range.
  void validate() const;
};

}  // namespace ratslam
