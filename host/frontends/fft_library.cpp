#include "frontends/fft_library.hpp"

#include <stdexcept>
#include <string>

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

}  // namespace ratslam::frontends
