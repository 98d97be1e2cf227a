// Counting re-recognitions on a route driven in laps of equal length: a frame of a later lap
// that matched a template created in the first lap is correct if that template was made within
// +-tolerance frames of the same place. Used by `ratslam demo` and the end-to-end tests.
#pragma once

#include <cstddef>
#include <vector>

#include "slam/system.hpp"

namespace ratslam {

struct PlaceRecognitionCount {
  std::size_t frames = 0;      //!< frames after the first lap
  std::size_t recognised = 0;  //!< of those, frames that matched a first-lap template
  std::size_t correct = 0;     //!< of those, matches at the right place
};

//! results: one per frame, in order. frames_per_lap > 0. closed_loop: the route ends where it
//! starts, so place distance wraps around the lap (false for an open route walked twice).
PlaceRecognitionCount count_lap_recognitions(const std::vector<FrameResult>& results,
                                             std::size_t frames_per_lap,
                                             std::size_t tolerance_frames, bool closed_loop = true);

}  // namespace ratslam
