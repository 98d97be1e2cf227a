// RGB <-> HSI by the geometric derivation of Wu et al. 2022, eq. 1-4 (Gonzalez & Woods), and
// its exact inverse (the three 120-degree sectors). OpenCV has HSV and HLS but no HSI.
#pragma once

#include <opencv2/core.hpp>

namespace ratslam::frontends {

//! One HSI triple: h in [0, 2 pi) radians, s and i in [0, 1] for r, g, b in [0, 1].
struct Hsi {
  double h = 0.0;
  double s = 0.0;
  double i = 0.0;
};

//! Eq. 1-4. Undefined cases: a grey pixel (r = g = b, eq. 2's denominator is 0) gets h = 0,
//! black (r + g + b = 0, eq. 3 divides by 0) gets s = 0.
Hsi rgb_to_hsi(double r, double g, double b);

//! Exact inverse of rgb_to_hsi for s, i such that the result lies in [0, 1] (other inputs give
//! values outside [0, 1]; the image conversion clamps them). Writes r, g, b.
void hsi_to_rgb(const Hsi& hsi, double& r, double& g, double& b);

//! Planes of an HSI image, each CV_32FC1 (h radians, s and i in [0, 1]).
struct HsiImage {
  cv::Mat h;
  cv::Mat s;
  cv::Mat i;
};

//! 8-bit BGR (CV_8UC3) image to HSI planes (channels scaled by 1/255). Throws
//! std::invalid_argument for another type or an empty image.
HsiImage bgr_to_hsi(const cv::Mat& bgr);

//! HSI planes back to an 8-bit BGR image (values clamped to [0, 255], rounded). Throws
//! std::invalid_argument if the planes are not CV_32FC1 of one size.
cv::Mat hsi_to_bgr(const HsiImage& hsi);

}  // namespace ratslam::frontends
