#include "eval/perturbation.hpp"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "common/text_fields.hpp"
#include "slam/angle_constants.hpp"

namespace ratslam::eval {
namespace {

// SplitMix64: mixes seed and frame index into one well-spread engine seed.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from the 53 high bits (std::mt19937_64's output is fixed by the standard,
// so this is the same on every platform, unlike std::normal_distribution).
double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * (1.0 / 9007199254740992.0);
}

double parse_number(const std::string& step, const std::string& key, const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
    throw PerturbationError("perturbation '" + step + "': " + key + " = '" + text +
                            "' is not a number");
  return value;
}

std::string format(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

cv::Mat to_float(const cv::Mat& image) {
  cv::Mat f;
  image.convertTo(f, CV_32F);
  return f;
}

}  // namespace

double noise_sigma_from_seed(std::uint64_t seed) {
  std::mt19937_64 engine(mix(seed));
  return 0.01 + 0.09 * uniform01(engine);
}

cv::Mat motion_blur_kernel(int length, double angle_deg) {
  if (length < 1) throw std::invalid_argument("motion blur: length must be >= 1");
  const int size = length % 2 == 1 ? length : length + 1;
  cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
  const int centre = size / 2;
  const double dx = std::cos(angle_deg * kPi / 180.0), dy = -std::sin(angle_deg * kPi / 180.0);
  const double half = (length - 1) / 2.0;
  const int samples = 4 * length + 1;  // several samples per pixel give an even line
  for (int i = 0; i < samples; ++i) {
    const double t = samples == 1 ? 0.0 : -half + 2.0 * half * i / (samples - 1);
    const int x = centre + static_cast<int>(std::lround(t * dx));
    const int y = centre + static_cast<int>(std::lround(t * dy));
    kernel.at<float>(y, x) += 1.0f;
  }
  kernel /= cv::sum(kernel)[0];
  return kernel;
}

cv::Mat Perturbation::apply(const cv::Mat& image, std::size_t frame_index) const {
  if (image.empty()) throw std::invalid_argument("perturbation: empty image");
  if (image.depth() != CV_8U) throw std::invalid_argument("perturbation: image must be 8-bit");
  if (steps_.empty()) return image.clone();
  cv::Mat work = to_float(image);
  for (std::size_t s = 0; s < steps_.size(); ++s) {
    const PerturbationStep& step = steps_[s];
    switch (step.kind) {
      case PerturbationStep::Kind::kNoise: {
        // One engine per (seed, step, frame): frame k is perturbed the same way however many
        // frames came before it, and in any order.
        std::mt19937_64 engine(mix(mix(step.seed) ^ mix(frame_index * 31 + s)));
        const double sd = step.sigma * 255.0;
        float* p = work.ptr<float>();
        const std::size_t n = work.total() * static_cast<std::size_t>(work.channels());
        for (std::size_t i = 0; i < n; i += 2) {
          // Box-Muller: two independent standard normals from two uniforms.
          const double u1 = 1.0 - uniform01(engine), u2 = uniform01(engine);
          const double r = std::sqrt(-2.0 * std::log(u1));
          p[i] += static_cast<float>(sd * r * std::cos(2.0 * kPi * u2));
          if (i + 1 < n) p[i + 1] += static_cast<float>(sd * r * std::sin(2.0 * kPi * u2));
        }
        break;
      }
      case PerturbationStep::Kind::kBlur:
        if (step.length > 1)
          cv::filter2D(work, work, -1, motion_blur_kernel(step.length, step.angle_deg),
                       cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
        break;
      case PerturbationStep::Kind::kBrightness:
        work += cv::Scalar::all(step.offset);
        break;
      case PerturbationStep::Kind::kGamma: {
        cv::Mat clipped = cv::max(cv::min(work, 255.0), 0.0) / 255.0;
        cv::pow(clipped, step.gamma, work);
        work *= 255.0;
        break;
      }
    }
    if (s + 1 < steps_.size()) work = cv::max(cv::min(work, 255.0), 0.0);
  }
  cv::Mat out;
  work.convertTo(out, image.type());  // rounds and saturates to 0..255
  return out;
}

std::string Perturbation::describe() const {
  std::string out;
  for (const PerturbationStep& s : steps_) {
    if (!out.empty()) out += "+";
    switch (s.kind) {
      case PerturbationStep::Kind::kNoise:
        out += "noise:sigma=" + format(s.sigma) + ",seed=" + std::to_string(s.seed);
        break;
      case PerturbationStep::Kind::kBlur:
        out += "blur:length=" + std::to_string(s.length) + ",angle=" + format(s.angle_deg);
        break;
      case PerturbationStep::Kind::kBrightness:
        out += "brightness:offset=" + format(s.offset);
        break;
      case PerturbationStep::Kind::kGamma:
        out += "gamma:g=" + format(s.gamma);
        break;
    }
  }
  return out;
}

namespace {

using StepValues = std::vector<std::pair<std::string, std::string>>;

// The KEY=VALUE pairs after a step's ':' (none without one).
StepValues step_values(const std::string& text, std::string::size_type colon) {
  StepValues values;
  if (colon == std::string::npos) return values;
  for (const std::string& kv : split_trimmed(text.substr(colon + 1), ',')) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw PerturbationError("perturbation '" + text + "': '" + kv + "' is not KEY=VALUE");
    values.emplace_back(trim_whitespace(kv.substr(0, eq)), trim_whitespace(kv.substr(eq + 1)));
  }
  return values;
}

[[noreturn]] void unknown_key(const std::string& text, const std::string& key, const char* valid) {
  throw PerturbationError("perturbation '" + text + "': unknown key '" + key +
                          "' (valid: " + valid + ")");
}

// Each kind's keys, checked; `text` is the whole step, for the messages.
PerturbationStep noise_step(const std::string& text, const StepValues& values) {
  PerturbationStep step;
  step.kind = PerturbationStep::Kind::kNoise;
  bool has_sigma = false;
  for (const auto& [key, value] : values) {
    if (key == "sigma") {
      step.sigma = parse_number(text, key, value);
      has_sigma = true;
      if (step.sigma < 0.0 || step.sigma > 1.0)
        throw PerturbationError("perturbation '" + text + "': sigma must be in [0, 1]");
    } else if (key == "seed") {
      const double seed = parse_number(text, key, value);
      if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15)
        throw PerturbationError("perturbation '" + text + "': seed must be a non-negative integer");
      step.seed = static_cast<std::uint64_t>(seed);
    } else {
      unknown_key(text, key, "sigma, seed");
    }
  }
  if (!has_sigma) step.sigma = noise_sigma_from_seed(step.seed);
  return step;
}

PerturbationStep blur_step(const std::string& text, const StepValues& values) {
  PerturbationStep step;
  step.kind = PerturbationStep::Kind::kBlur;
  step.length = 9;
  for (const auto& [key, value] : values) {
    if (key == "length") {
      const double length = parse_number(text, key, value);
      if (length < 1 || length > 501 || length != std::floor(length))
        throw PerturbationError("perturbation '" + text +
                                "': length must be an integer in [1, 501]");
      step.length = static_cast<int>(length);
    } else if (key == "angle") {
      step.angle_deg = parse_number(text, key, value);
    } else {
      unknown_key(text, key, "length, angle");
    }
  }
  return step;
}

PerturbationStep brightness_step(const std::string& text, const StepValues& values) {
  PerturbationStep step;
  step.kind = PerturbationStep::Kind::kBrightness;
  bool given = false;
  for (const auto& [key, value] : values) {
    if (key != "offset") unknown_key(text, key, "offset");
    step.offset = parse_number(text, key, value);
    given = true;
  }
  if (!given) throw PerturbationError("perturbation '" + text + "': give offset=VALUE");
  return step;
}

PerturbationStep gamma_step(const std::string& text, const StepValues& values) {
  PerturbationStep step;
  step.kind = PerturbationStep::Kind::kGamma;
  bool given = false;
  for (const auto& [key, value] : values) {
    if (key != "g") unknown_key(text, key, "g");
    step.gamma = parse_number(text, key, value);
    given = true;
    if (step.gamma <= 0.0) throw PerturbationError("perturbation '" + text + "': g must be > 0");
  }
  if (!given) throw PerturbationError("perturbation '" + text + "': give g=VALUE");
  return step;
}

}  // namespace

Perturbation parse_perturbation(const std::string& spec) {
  std::vector<PerturbationStep> steps;
  if (trim_whitespace(spec).empty()) return Perturbation();
  for (const std::string& text : split_trimmed(spec, '+')) {
    if (text.empty()) throw PerturbationError("perturbation spec '" + spec + "' has an empty step");
    const auto colon = text.find(':');
    const std::string kind = trim_whitespace(text.substr(0, colon));
    const StepValues values = step_values(text, colon);
    if (kind == "noise")
      steps.push_back(noise_step(text, values));
    else if (kind == "blur")
      steps.push_back(blur_step(text, values));
    else if (kind == "brightness")
      steps.push_back(brightness_step(text, values));
    else if (kind == "gamma")
      steps.push_back(gamma_step(text, values));
    else
      throw PerturbationError("perturbation '" + text + "': unknown kind '" + kind +
                              "' (valid: noise, blur, brightness, gamma)");
  }
  return Perturbation(std::move(steps));
}

}  // namespace ratslam::eval
