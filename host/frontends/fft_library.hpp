// Which library does the front ends' DFTs. FFTW (single precision, plans chosen by measurement
// once per size and process) is 3-7x faster than cv::dft here (docs/performance.md); cv::dft is
// the fallback when the build has no FFTW (RATSLAM_HAVE_FFTW), and can be asked for.
#pragma once

#include <mutex>

namespace ratslam::frontends {

enum class FftLibrary {
  kFftw,    //!< FFTW 3 (GPL-2+, see docs/dependencies.md); needs a build with RATSLAM_HAVE_FFTW
  kOpenCv,  //!< cv::dft
};

//! True when this build has FFTW.
bool fftw_available();
//! kFftw when available, else kOpenCv.
FftLibrary default_fft_library();
//! Throws std::invalid_argument naming `who` when `library` is kFftw in a build without FFTW.
void check_fft_library(FftLibrary library, const char* who);
//! FFTW's planner is not thread-safe (executing plans is): every plan is made and destroyed
//! under this lock.
std::mutex& fftw_planner_mutex();

}  // namespace ratslam::frontends
