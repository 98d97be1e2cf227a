// A calibration set of one sequence that revisits itself (RTAB-Map's loop samples, a robot's own
// route): `ratslam tune --images DIR`. A trial is what `ratslam eval --sequence L` measures at the
// view level: the online sequence view cells over every frame once, in order, each frame
// matched against the earlier ones (outside exclude_recent, at least min_gap back to count), then
// the uniqueness sweep. The split is in time: frames 0 .. c-1 choose, c .. n-1 report, where c
// follows the floor(split x P)-th of the P frames with a true place. Every decision of a choose
// frame reads earlier frames only, so no report frame reaches a choice; a report frame's matches
// may read the choose part (the route it comes back to), as a robot's would.
#pragma once

#include <cstddef>
#include <string>

#include "eval/ground_truth.hpp"
#include "tune/calibration.hpp"

namespace ratslam::tune {

//! The set's ground truth over its frames (eval's rules for one sequence; tolerance < 0: 0).
//! Throws eval::GroundTruthError as LoopGroundTruth::load does.
eval::LoopGroundTruth sequence_ground_truth(const CalibrationSet& set);

//! Sets set.choose_frames from set.split: the frames up to and including the
//! max(1, floor(split x P))-th frame with a true place, so that at least one such frame is left
//! to report. Throws std::invalid_argument when fewer than 2 frames have a true place.
void split_one_sequence(CalibrationSet& set);

//! One trial on a one-sequence set (see above). A trial whose sequence is longer than the
//! choose part comes back with `error` set; bad images throw.
TrialResult run_sequence_trial(const CalibrationSet& set, const Trial& trial,
                               const SystemConfig& base, const std::string& default_frontend);

}  // namespace ratslam::tune
