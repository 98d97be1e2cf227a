// Homomorphic filter of Wu et al. 2022, eq. 5-12: ln, DFT, the modified Gaussian high-pass
// H(u,v) = (R_h - R_l) [1 - exp(-c D(u,v)^2 / D_0^2)] + R_l, inverse DFT, exp.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "frontends/fft_library.hpp"
#include "frontends/real_even_filter.hpp"

namespace ratslam::frontends {

//! Defaults: the Table 1 row with the highest information entropy (6.87): R_l = 0.5, R_h = 2,
//! c = 1, D_0 = 10. The paper does not say which row it finally uses; the constraints it states
//! (R_h > 1, R_l < 1, D_0 around 10) all hold. D is measured in DFT bins from the zero
//! frequency (so D_0 = 10 means 10 cycles per image width/height), as in the textbook filter.
struct HomomorphicParams {
  double r_low = 0.5;   //!< R_l: gain at D = 0 (illumination), < 1
  double r_high = 2.0;  //!< R_h: gain as D -> infinity (reflectance), > 1
  double c = 1.0;       //!< sharpness of the transition
  double d0 = 10.0;     //!< cutoff D_0 in DFT bins
  //! Stretch the result linearly so that mean -/+ stretch_sigmas standard deviations map to
  //! 0 / 1 (then clamp). The paper's filtered images are brighter than the input (Table 2:
  //! mean 77.6 -> 116.6), which the bare exp of eq. 12 with R_l < 1 cannot give (it darkens),
  //! so a display stretch must follow; false: only clamp to [0, 1].
  bool stretch = true;
  double stretch_sigmas = 2.5;
  //! The DFT library (fft_library.hpp): FFTW when the build has it, else cv::dft.
  FftLibrary fft = default_fft_library();
  //! Throws std::invalid_argument unless d0 > 0, c > 0, r_low >= 0 and r_high >= 0, and fft
  //! is available.
  void validate() const;
};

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

  //! The transfer function H for a rows x cols DFT, CV_32FC1, unshifted (zero frequency at
  //! (0, 0), distances taken with wrap-around).
  cv::Mat transfer_function(int rows, int cols) const;

  const HomomorphicParams& params() const { return params_; }

 private:
  HomomorphicParams params_;
  cv::Mat log_;                             // per-frame buffer, reused
  std::unique_ptr<RealEvenFilter> filter_;  // H for the last image size
};

}  // namespace ratslam::frontends
