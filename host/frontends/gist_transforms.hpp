// GistTransforms: the DFTs of the Gist descriptor for one image size: the prefilter on the
// padded grid (a RealEvenFilter) and the Gabor bank's complex transforms on the image grid,
// through FFTW or cv::dft (fft_library.hpp).
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "frontends/fft_library.hpp"
#include "frontends/real_even_filter.hpp"

namespace ratslam::frontends {

//! The const members are safe to call from several threads at once.
class GistTransforms {
 public:
  //! prefilter: the prefilter's transfer function on the padded grid (see RealEvenFilter);
  //! image: the image grid. Throws std::invalid_argument for kFftw in a build without FFTW, or
  //! for an empty grid.
  GistTransforms(const cv::Mat& prefilter, cv::Size image, FftLibrary library);
  ~GistTransforms();
  GistTransforms(const GistTransforms&) = delete;
  GistTransforms& operator=(const GistTransforms&) = delete;

  //! The prefilter applied to a real image on the padded grid.
  cv::Mat prefilter(const cv::Mat& x) const { return prefilter_.apply(x); }

  //! The full complex spectrum (CV_32FC2, image grid) of a real image (CV_32F).
  cv::Mat spectrum(const cv::Mat& z) const;
  //! |IDFT(spec .* g)| (with the 1/N factor) for a spectrum from spectrum() and a real transfer
  //! function g (CV_32F, image grid, unshifted); writes CV_32F into magnitude.
  void filtered_magnitude(const cv::Mat& spec, const cv::Mat& g, cv::Mat& magnitude) const;

 private:
  struct FftwPlans;
  RealEvenFilter prefilter_;
  cv::Size image_;
  FftLibrary library_;
  std::unique_ptr<FftwPlans> fftw_;
};

}  // namespace ratslam::frontends
