// Normalised box filter (the mean over a (2 radius + 1)^2 window, BORDER_REFLECT) for float
// planes with any number of interleaved channels: the guided filter's building block. Gives
// cv::boxFilter's result to float rounding in a fraction of its time on float data (OpenCV
// sums rows serially in double; here the vertical pass runs along whole rows at once and the
// horizontal one is a short direct sum the compiler vectorises).
#pragma once

#include <opencv2/core.hpp>

namespace ratslam::frontends {

//! dst = the mean of src over the (2 radius + 1) x (2 radius + 1) window around each pixel,
//! per channel, with BORDER_REFLECT (fedcba|abcdefgh|hgfedcb). src: non-empty CV_32FC(n);
//! dst is (re)allocated to src's size and type and must not share its data. Cost per pixel:
//! O(1) vertically (running sums in double), O(radius) horizontally. Throws
//! std::invalid_argument for another type, an empty src, radius < 1, or dst aliasing src.
void box_mean(const cv::Mat& src, cv::Mat& dst, int radius);

}  // namespace ratslam::frontends
