// GistTransforms: the 2-D DFTs of the Gist descriptor, in one place so the library doing them
// can change. FFTW (single precision, plans chosen by measurement once per size and process) is
// about 6x faster than cv::dft at 256x256 here (docs/performance.md); cv::dft is the fallback
// when the build has no FFTW (RATSLAM_HAVE_FFTW), and can be asked for.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

namespace ratslam::frontends {

enum class FftLibrary {
  kFftw,    //!< FFTW 3 (GPL-2+, see docs/dependencies.md); needs a build with RATSLAM_HAVE_FFTW
  kOpenCv,  //!< cv::dft
};

//! True when this build has FFTW.
bool fftw_available();
//! kFftw when available, else kOpenCv.
FftLibrary default_fft_library();

//! Transforms for one pair of grid sizes: the padded prefilter grid and the image grid.
//! The const members are safe to call from several threads at once.
class GistTransforms {
 public:
  //! Throws std::invalid_argument for kFftw in a build without FFTW, or for empty grids.
  GistTransforms(cv::Size padded, cv::Size image, FftLibrary library);
  ~GistTransforms();
  GistTransforms(const GistTransforms&) = delete;
  GistTransforms& operator=(const GistTransforms&) = delete;

  FftLibrary library() const { return library_; }

  //! An even, real transfer function h (CV_32F on the padded grid, unshifted DFT order) in the
  //! layout filter_even() takes.
  cv::Mat prepare_even_filter(const cv::Mat& h) const;
  //! real(IDFT(DFT(x) .* h)) for a real x (CV_32F, padded grid) and a filter from
  //! prepare_even_filter. The result is real because h is even.
  cv::Mat filter_even(const cv::Mat& x, const cv::Mat& prepared_h) const;

  //! The full complex spectrum (CV_32FC2, image grid) of a real image (CV_32F).
  cv::Mat spectrum(const cv::Mat& z) const;
  //! |IDFT(spec .* g)| (with the 1/N factor) for a spectrum from spectrum() and a real transfer
  //! function g (CV_32F, image grid, unshifted); writes CV_32F into magnitude.
  void filtered_magnitude(const cv::Mat& spec, const cv::Mat& g, cv::Mat& magnitude) const;

 private:
  struct FftwPlans;
  cv::Size padded_, image_;
  FftLibrary library_;
  std::unique_ptr<FftwPlans> fftw_;
};

}  // namespace ratslam::frontends
