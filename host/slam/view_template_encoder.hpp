// ViewTemplateEncoder: turns one camera image into a view template (crop, block average,
// global and patch normalisation). First stage of the raw SAD front end.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "slam/view_template_params.hpp"

namespace ratslam {

//! Colour channel order of a 3- or 4-channel input image.
enum class ChannelOrder { kBGR, kRGB };

//! A processed template: X*Y values in [0,1], row-major (index x + y*X), and their mean.
struct ViewTemplate {
  std::vector<double> pixels;
  double mean = 0.0;
};

class ViewTemplateEncoder {
 public:
  //! params must be valid (validate() is called; throws ParameterError otherwise).
  explicit ViewTemplateEncoder(const ViewTemplateParams& params);

  //! Encodes an 8-bit image (CV_8UC1, CV_8UC3 or CV_8UC4; 3/4-channel in the given order).
  //! Grey pixels are v/255, colour ones (c0+c1+c2)/765 (order does not change this sum, but a
  //! 4th alpha channel is ignored). Crop maxima of -1 become the image size. Throws
  //! std::invalid_argument if the image is empty, of another type, or smaller than the crop /
  //! template size requires.
  ViewTemplate encode(const cv::Mat& image, ChannelOrder order = ChannelOrder::kBGR) const;

  const ViewTemplateParams& params() const { return params_; }

 private:
  ViewTemplateParams params_;
};

}  // namespace ratslam
