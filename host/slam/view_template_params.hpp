// ViewTemplateParams: how a camera image becomes a view template and how templates are matched
// (OpenRatSLAM's local view cells, section [ratslam] of its INI file).
#pragma once

namespace ratslam {

struct ViewTemplateParams {
  // Crop, in pixels of the input image: [x_min, x_max) x [y_min, y_max); -1 means the full size.
  int image_crop_x_min = 0;   //!< `image_crop_x_min`
  int image_crop_x_max = -1;  //!< `image_crop_x_max`
  int image_crop_y_min = 0;   //!< `image_crop_y_min`
  int image_crop_y_max = -1;  //!< `image_crop_y_max`

  int template_x_size = 1;  //!< `template_x_size`: template columns X (block-averaged)
  int template_y_size = 1;  //!< `template_y_size`: template rows Y

  double vt_match_threshold = 0.03;  //!< `vt_match_threshold`: max mean |diff| for a match
  int vt_shift_match = 25;           //!< `vt_shift_match`: max column shift S (normal mode)
  int vt_step_match = 5;             //!< `vt_step_match`: shift step, columns
  double vt_normalisation = 0.0;     //!< `vt_normalisation`: target mean n (0 = off)
  int vt_patch_normalise = 0;        //!< `vt_patch_normalise`: patch radius r (0 = off)
  //! `vt_min_patch_normalisation_std`: below this local std a pixel becomes 0.5. OpenRatSLAM's
  //! default 0 divides 0/0 on flat patches; the effective floor is max(value, 1e-9).
  double vt_min_patch_normalisation_std = 0.0;
  bool vt_panoramic = false;  //!< `vt_panoramic`: circular column shifts, relative heading

  //! Throws ParameterError naming the key if a value is out of range.
  void validate() const;
};

}  // namespace ratslam
