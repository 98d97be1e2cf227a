#include "ros2/input_problems.hpp"

#include <spdlog/spdlog.h>

namespace ratslam::ros2 {

const char* input_problem_name(InputProblem kind) {
  switch (kind) {
    case InputProblem::kUndecodable:
      return "undecodable";
    case InputProblem::kImageEncoding:
      return "image_encoding";
    case InputProblem::kImageSize:
      return "image_size";
    case InputProblem::kImageStamp:
      return "image_stamp";
    case InputProblem::kOdometryBackwards:
      return "odometry_backwards";
    case InputProblem::kOdometryValue:
      return "odometry_value";
    case InputProblem::kBeforeOdometry:
      return "before_odometry";
  }
  return "unknown";
}

void InputProblems::report(InputProblem kind, const std::string& detail) {
  std::size_t count;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    count = ++counts_[kind];
  }
  if (count == 1)
    spdlog::warn(
        "ROS 2 input: {} (message ignored; further ones of this kind are counted in "
        "summary.json, not logged)",
        detail);
}

std::map<InputProblem, std::size_t> InputProblems::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::size_t InputProblems::total() const {
  std::size_t n = 0;
  for (const auto& [kind, count] : counts()) n += count;
  return n;
}

}  // namespace ratslam::ros2
