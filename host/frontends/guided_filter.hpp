// Guided filter (He, Sun & Tang, ECCV 2010) from box means (box_mean.hpp); used by Wu et
// al. 2022 (eq. 13-18) on the saturation plane with S as its own guide.
#pragma once

#include <opencv2/core.hpp>

namespace ratslam::frontends {

//! Filters `input` (CV_32FC1) guided by `guide` (CV_32FC1, same size): per window of
//! (2 radius + 1)^2 pixels, a_k = cov(I, p) / (var(I) + eps), b_k = mean(p) - a_k mean(I);
//! q = mean(a) I + mean(b). Box means use BORDER_REFLECT. eps is in squared pixel units:
//! for planes in [0, 1] (as the HSI front end uses) eps = 0.8 exceeds any possible variance
//! (at most 0.25), so the output leans towards the box mean; the same smoothing on [0, 255]
//! data needs eps * 255^2. Throws std::invalid_argument for bad types/sizes, radius < 1 or
//! eps < 0.
cv::Mat guided_filter(const cv::Mat& guide, const cv::Mat& input, int radius, double eps);

//! The same, writing q into `out` (reallocated only when its size or type differs; it must not
//! be `guide` or `input`). Passing one plane as both guide and input (the HSI front end's
//! case) takes half the box-filter work.
void guided_filter(const cv::Mat& guide, const cv::Mat& input, int radius, double eps,
                   cv::Mat& out);

}  // namespace ratslam::frontends
