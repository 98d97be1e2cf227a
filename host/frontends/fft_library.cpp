#include "frontends/fft_library.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

#ifdef RATSLAM_HAVE_FFTW
#include <fftw3.h>
#endif

namespace ratslam::frontends {

bool fftw_available() {
#ifdef RATSLAM_HAVE_FFTW
  return true;
#else
  return false;
#endif
}

FftLibrary default_fft_library() {
  return fftw_available() ? FftLibrary::kFftw : FftLibrary::kOpenCv;
}

void check_fft_library(FftLibrary library, const char* who) {
  if (library == FftLibrary::kFftw && !fftw_available())
    throw std::invalid_argument(std::string(who) +
                                ": fft = FFTW, but this build has no FFTW (RATSLAM_HAVE_FFTW)");
}

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {
std::atomic<FftwPlanning> planning{FftwPlanning::kEstimated};
}  // namespace

void set_fftw_planning(FftwPlanning p) {
  planning = p;
#ifdef RATSLAM_HAVE_FFTW
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  fftwf_forget_wisdom();
#endif
}

unsigned fftw_planner_flags() {
#ifdef RATSLAM_HAVE_FFTW
  return planning == FftwPlanning::kMeasured ? FFTW_MEASURE : FFTW_ESTIMATE;
#else
  return 0;
#endif
}

}  // namespace ratslam::frontends
