// Parameters of the HSI front end (Wu et al. 2022): the homomorphic filter on I and the guided
// filter on S. `[hsi]` in a config file sets them (host/io/ini_config.cpp; keys = field names).
#pragma once

#include "frontends/fft_library.hpp"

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
  //! Throws ParameterError (an std::invalid_argument) naming the [hsi] key unless d0 > 0,
  //! c > 0, r_low >= 0, r_high >= 0 and stretch_sigmas > 0, or if fft is not available.
  void validate() const;
};

struct HsiPreprocessorParams {
  HomomorphicParams homomorphic;
  bool use_homomorphic = true;  //!< false: I unchanged (ablation)
  bool use_guided = true;       //!< false: S unchanged (ablation)
  //! Guided filter window radius; the paper does not give one. 2 (5x5 windows).
  int guided_radius = 2;
  //! The paper's eps = 0.8, on S in [0, 1] (see guided_filter.hpp for the scale).
  double guided_eps = 0.8;
  //! Throws ParameterError naming the [hsi] key for a bad value (guided_radius >= 1,
  //! guided_eps >= 0, and the homomorphic parameters).
  void validate() const;
};

}  // namespace ratslam::frontends
