// Image perturbations applied on the fly to every frame of an evaluation, each deterministic for
// its seed and the frame index: additive Gaussian noise, motion blur, brightness offset, gamma.
//
// Spec: STEP[+STEP...], STEP = KIND[:KEY=VALUE[,KEY=VALUE...]], applied left to right:
//   noise:sigma=0.05,seed=3   Gaussian noise, sigma as a fraction of full scale (x255 on 8-bit);
//                             without sigma, sigma is drawn uniformly in [0.01, 0.1) from seed
//   blur:length=9,angle=30    motion blur along a line of `length` px at `angle` degrees
//                             (counter-clockwise from the image x axis); length 1 = no blur
//   brightness:offset=10      adds offset (8-bit units, may be negative)
//   gamma:g=1.5               out = 255 * (in / 255)^g
// Results are saturated to 0..255.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace ratslam::eval {

//! A malformed perturbation spec; what() names the part that is wrong.
class PerturbationError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct PerturbationStep {
  enum class Kind { kNoise, kBlur, kBrightness, kGamma };
  Kind kind = Kind::kNoise;
  double sigma = 0.0;      //!< noise: fraction of full scale
  std::uint64_t seed = 0;  //!< noise
  int length = 1;          //!< blur: px
  double angle_deg = 0.0;  //!< blur
  double offset = 0.0;     //!< brightness: 8-bit units
  double gamma = 1.0;      //!< gamma
};

class Perturbation {
 public:
  Perturbation() = default;
  explicit Perturbation(std::vector<PerturbationStep> steps) : steps_(std::move(steps)) {}

  //! The perturbed copy of an 8-bit image (1, 3 or 4 channels) for frame `frame_index`: the
  //! same image, seed and frame index always give the same result. Throws
  //! std::invalid_argument for an empty or non-8-bit image.
  cv::Mat apply(const cv::Mat& image, std::size_t frame_index) const;

  bool empty() const { return steps_.empty(); }
  const std::vector<PerturbationStep>& steps() const { return steps_; }
  //! The spec with every value resolved (the drawn sigma included), e.g. "noise:sigma=0.05,seed=3".
  std::string describe() const;

 private:
  std::vector<PerturbationStep> steps_;
};

//! Parses a spec (see the file comment); an empty spec gives no perturbation. Throws
//! PerturbationError for an unknown kind or key, a missing or bad value, or a value out of range.
Perturbation parse_perturbation(const std::string& spec);

//! The sigma `noise` draws from `seed` when none is given: uniform in [0.01, 0.1).
double noise_sigma_from_seed(std::uint64_t seed);

//! The normalised motion-blur kernel (odd size, sums to 1) for a line of `length` px at
//! `angle_deg`.
cv::Mat motion_blur_kernel(int length, double angle_deg);

}  // namespace ratslam::eval
