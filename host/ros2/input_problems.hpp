// InputProblems: bad messages on a live topic, counted by kind. The first of each kind is logged
// (one clear line naming the problem); the rest only counted, so a publisher that sends the same
// wrong thing at 30 Hz does not flood the log. Thread-safe (Fast DDS threads report here).
#pragma once

#include <cstddef>
#include <map>
#include <mutex>
#include <string>

namespace ratslam::ros2 {

enum class InputProblem {
  kUndecodable,        //!< the payload is not the type's layout (or not plain CDR)
  kImageEncoding,      //!< an image this program cannot read (encoding, compressed data)
  kImageSize,          //!< an image of another size than the run's first
  kImageStamp,         //!< an image stamped not after the previous one
  kOdometryBackwards,  //!< odometry stamped not after the previous message
  kOdometryValue,      //!< odometry with a speed that is not finite
  kBeforeOdometry,     //!< an image stamped before the first odometry message
};

//! The name summary.json gives the kind ("undecodable", "image_encoding", ...).
const char* input_problem_name(InputProblem kind);

class InputProblems {
 public:
  //! Counts one message of `kind`; the first of each kind logs `detail` as a warning.
  void report(InputProblem kind, const std::string& detail);
  std::map<InputProblem, std::size_t> counts() const;
  std::size_t total() const;

 private:
  mutable std::mutex mutex_;
  std::map<InputProblem, std::size_t> counts_;
};

}  // namespace ratslam::ros2
