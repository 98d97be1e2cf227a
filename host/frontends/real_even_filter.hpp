// RealEvenFilter: real(IDFT(DFT(x) .* H)) for real images x and a real, even transfer function
// H on one grid. Because H is even the result is real, so only half a spectrum is computed:
// FFTW's r2c/c2r, or cv::dft's packed (CCS) layout. Used by the homomorphic filter and the
// Gist prefilter.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "frontends/fft_library.hpp"

namespace ratslam::frontends {

class RealEvenFilter {
 public:
  //! h: CV_32F, the grid's size, unshifted DFT order (zero frequency at (0, 0)), even
  //! (h(u, v) = h(-u, -v) with wrap-around). Throws std::invalid_argument for another type, an
  //! empty h, or kFftw in a build without FFTW.
  RealEvenFilter(const cv::Mat& h, FftLibrary library);
  ~RealEvenFilter();
  RealEvenFilter(const RealEvenFilter&) = delete;
  RealEvenFilter& operator=(const RealEvenFilter&) = delete;

  cv::Size size() const { return size_; }
  FftLibrary library() const { return library_; }

  //! x: CV_32F of size(); returns the filtered CV_32F image. Safe to call from several threads.
  cv::Mat apply(const cv::Mat& x) const;
  //! The same, into `out` (reallocated only when it is not a continuous CV_32F image of size();
  //! it must not be x). For callers that keep their buffers between frames.
  void apply(const cv::Mat& x, cv::Mat& out) const;

 private:
  struct FftwPlans;
  cv::Size size_;
  FftLibrary library_;
  cv::Mat prepared_h_;  // FFTW: columns 0..width/2 of h / area; OpenCV: h in CCS layout
  std::unique_ptr<FftwPlans> fftw_;
};

}  // namespace ratslam::frontends
