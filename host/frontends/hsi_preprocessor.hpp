// The HSI front-end stage of Wu et al. 2022 (Fig. 3): BGR -> HSI, homomorphic filter on I,
// guided filter on S (S is its own guide, as the paper states under eq. 13), H unchanged,
// back to RGB, then grey for the usual template pipeline and SAD matching.
#pragma once

#include <opencv2/core.hpp>

#include "frontends/homomorphic_filter.hpp"
#include "frontends/hsi_params.hpp"

namespace ratslam::frontends {

class HsiPreprocessor {
 public:
  explicit HsiPreprocessor(const HsiPreprocessorParams& params = {});

  //! 8-bit BGR (CV_8UC3; CV_8UC1 is taken as grey BGR) -> processed 8-bit BGR.
  cv::Mat apply_colour(const cv::Mat& bgr);
  //! apply_colour, then BGR -> grey (CV_8UC1).
  cv::Mat apply(const cv::Mat& bgr);

  const HsiPreprocessorParams& params() const { return params_; }

 private:
  HsiPreprocessorParams params_;
  HomomorphicFilter homomorphic_;
  cv::Mat intensity_, saturation_, weights_;  // per-frame buffers, reused
};

}  // namespace ratslam::frontends
