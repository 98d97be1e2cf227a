// The HSI front-end stage of Wu et al. 2022 (Fig. 3): BGR -> HSI, homomorphic filter on I,
// guided filter on S (S is its own guide, as the paper states under eq. 13), H unchanged,
// back to RGB, then grey for the usual template pipeline and SAD matching.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "frontends/homomorphic_filter.hpp"
#include "frontends/hsi_params.hpp"

namespace ratslam::frontends {

class HsiPreprocessor {
 public:
  explicit HsiPreprocessor(const HsiPreprocessorParams& params = {});

  //! 8-bit BGR (CV_8UC3; CV_8UC1 is taken as grey BGR) -> processed 8-bit BGR.
  cv::Mat apply_colour(const cv::Mat& bgr);
  //! apply_colour, then BGR -> grey (CV_8UC1): equal to cv::cvtColor(COLOR_BGR2GRAY) of it,
  //! computed in the same last pass.
  cv::Mat apply(const cv::Mat& bgr);

  const HsiPreprocessorParams& params() const { return params_; }

 private:
  //! Both passes over the image around the two filters; writes a fresh `out` of out_type
  //! (CV_8UC3: the processed BGR image, CV_8UC1: its grey).
  void run(const cv::Mat& image, int out_type, cv::Mat& out);

  HsiPreprocessorParams params_;
  HomomorphicFilter homomorphic_;
  // Per-frame planes (CV_32FC1), reused: S, ln(1 + 255 I), the filters' outputs.
  cv::Mat saturation_, log_intensity_, filtered_i_, filtered_s_;
  std::array<float, 766> log_of_sum_{};  // ln(1 + 255 I) for I = (b + g + r) / 765
};

}  // namespace ratslam::frontends
