// Frequency-tuned saliency (Achanta et al., CVPR 2009), the comparison model of Wu et al. 2022
// (Fig. 5c): S(x, y) = || mean Lab vector - Lab of the Gaussian-blurred image at (x, y) ||.
#pragma once

#include <opencv2/core.hpp>

namespace ratslam::frontends {

//! 8-bit BGR (CV_8UC3; CV_8UC1 is taken as grey) -> saliency map CV_8UC1, stretched min..max
//! to 0..255 (all zero for a uniform image). Lab is computed from BGR in [0, 1] floats (L in
//! 0..100), the blur is a 5x5 Gaussian (sigma from the size, as the binomial kernel of the
//! paper). Throws std::invalid_argument for other types.
cv::Mat ft_saliency(const cv::Mat& bgr);

}  // namespace ratslam::frontends
