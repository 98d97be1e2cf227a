// Which library does the front ends' DFTs. FFTW (single precision, plans made once per size and
// object) is faster than cv::dft here (docs/performance.md); cv::dft is the fallback when the
// build has no FFTW (RATSLAM_HAVE_FFTW), and can be asked for. FFTW's plans are chosen by its
// heuristic (FFTW_ESTIMATE), not by timing candidates (FFTW_MEASURE): the same plan, so the same
// results to the last bit, in every process.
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

enum class FftwPlanning {
  kEstimated,  //!< FFTW_ESTIMATE: the same plans in every process (the default)
  kMeasured,   //!< FFTW_MEASURE: timed candidates; two processes may choose differently, and
               //!< then differ in the last bits of every result
};
//! How plans made from now on are chosen (for benchmarks and tests; plans already made keep
//! theirs). Also forgets the plans FFTW chose so far (its wisdom), which later planning would
//! otherwise reuse: the next plan of each size is chosen afresh, as in a new process. A no-op in
//! a build without FFTW.
void set_fftw_planning(FftwPlanning planning);
//! The FFTW planner flags of set_fftw_planning's choice (FFTW_ESTIMATE unless told otherwise).
unsigned fftw_planner_flags();

}  // namespace ratslam::frontends
