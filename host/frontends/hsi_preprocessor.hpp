// The HSI front-end stage of Wu et al. 2022 (Fig. 3): BGR -> HSI, homomorphic filter on I,
// guided filter on S (S is its own guide, as the paper states under eq. 13), H unchanged,
// back to RGB, then grey for the usual template pipeline and SAD matching.
#pragma once

#include <opencv2/core.hpp>

#include "frontends/homomorphic_filter.hpp"

namespace ratslam::frontends {

struct HsiPreprocessorParams {
  HomomorphicParams homomorphic;
  bool use_homomorphic = true;  //!< false: I unchanged (ablation)
  bool use_guided = true;       //!< false: S unchanged (ablation)
  //! Guided filter window radius; the paper does not give one. 2 (5x5 windows).
  int guided_radius = 2;
  //! The paper's eps = 0.8, on S in [0, 1] (see guided_filter.hpp for the scale).
  double guided_eps = 0.8;
};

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
