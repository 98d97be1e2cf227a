// Homomorphic filter of Wu et al. 2022, eq. 5-12: ln, DFT, the modified Gaussian high-pass
// H(u,v) = (R_h - R_l) [1 - exp(-c D(u,v)^2 / D_0^2)] + R_l, inverse DFT, exp.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "frontends/hsi_params.hpp"
#include "frontends/real_even_filter.hpp"

namespace ratslam::frontends {

//! H(u,v) of eq. 9 at distance d from the zero frequency.
double homomorphic_gain(const HomomorphicParams& params, double d);

class HomomorphicFilter {
 public:
  explicit HomomorphicFilter(const HomomorphicParams& params = {});

  //! Filters one intensity plane (CV_32FC1, values in [0, 1]); returns CV_32FC1 in [0, 1].
  //! Works on 255 * I: ln(1 + 255 I), DFT, multiply by H, inverse DFT, exp(.) - 1, / 255, then
  //! stretch or clamp. Throws std::invalid_argument for another type or an empty plane.
  //! The transfer function is cached per image size (not thread-safe).
  cv::Mat apply(const cv::Mat& intensity);

  //! The map from the filter's linear output to the returned plane: stretch (or not), clamp.
  struct OutputMap {
    float scale = 1.0f;
    float offset = 0.0f;
    float operator()(float v) const {
      const float w = scale * v + offset;
      return w < 0.0f ? 0.0f : (w > 1.0f ? 1.0f : w);
    }
  };

  //! eq. 6 for a row of n intensities: z = ln(1 + 255 i) (ln stays finite at i = 0).
  static void log_intensity(const float* intensity, float* z, int n);

  //! apply() in parts, for a caller that fuses the per-pixel passes with its own: from the
  //! plane of log_intensity values, writes (exp(filtered) - 1) / 255 (eq. 7-12) into `linear`
  //! (reused when it has the right size) and returns the map that turns those values into
  //! apply()'s output. Same throws as apply().
  OutputMap filter_log(const cv::Mat& log_intensity, cv::Mat& linear);

  //! The transfer function H for a rows x cols DFT, CV_32FC1, unshifted (zero frequency at
  //! (0, 0), distances taken with wrap-around).
  cv::Mat transfer_function(int rows, int cols) const;

  const HomomorphicParams& params() const { return params_; }

 private:
  HomomorphicParams params_;
  cv::Mat log_, linear_;                    // per-frame buffers, reused
  std::unique_ptr<RealEvenFilter> filter_;  // H for the last image size
};

}  // namespace ratslam::frontends
