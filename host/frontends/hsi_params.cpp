#include "frontends/hsi_params.hpp"

#include <limits>

#include "common/parameter_check.hpp"

namespace ratslam::frontends {
namespace {
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kTiny = std::numeric_limits<double>::min();  // "> 0" as a closed range
}  // namespace

void HomomorphicParams::validate() const {
  check_range("d0", d0, kTiny, kMax);
  check_range("c", c, kTiny, kMax);
  check_range("r_low", r_low, 0.0, kMax);
  check_range("r_high", r_high, 0.0, kMax);
  check_range("stretch_sigmas", stretch_sigmas, kTiny, kMax);
  check_rule(fft != FftLibrary::kFftw || fftw_available(), "fft",
             "FFTW asked for, but this build has no FFTW");
}

void HsiPreprocessorParams::validate() const {
  homomorphic.validate();
  check_range("guided_radius", guided_radius, 1, 1000);
  check_range("guided_eps", guided_eps, 0.0, kMax);
}

}  // namespace ratslam::frontends
