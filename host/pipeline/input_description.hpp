// What a run ran on, in one line, for the map store's sessions table (`images a/images; odometry
// a/odometry.csv`): enough for a person to tell one session's input from another's.
#pragma once

#include <string>

#include "pipeline/sequence_runner.hpp"

namespace ratslam {

//! "images A, B" / "video V" / "image list L" / "bag B" / "frames from the caller", then
//! "; odometry O" (a CSV or the samples' source), "; bag odometry" or "; visual odometry".
std::string describe_input(const SequenceInput& input);

}  // namespace ratslam
