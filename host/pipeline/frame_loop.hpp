// run_frame_loop: the one per-frame flow of `run` and `localise`: frame source → motion →
// RatSlamSystem (step, or localise against a fixed map) → every output sink, in order.
#pragma once

#include <cstddef>
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "config/system_config.hpp"
#include "io/frame_source.hpp"
#include "pipeline/frame_sink.hpp"
#include "pipeline/motion_source.hpp"
#include "slam/system.hpp"

namespace ratslam {

enum class FrameLoopMode {
  kMap,       //!< RatSlamSystem::step: learn view cells, experiences and links
  kLocalise,  //!< RatSlamSystem::localise: match against the map without changing it
};

struct FrameLoopOptions {
  FrameLoopMode mode = FrameLoopMode::kMap;
  bool progress = true;  //!< progress line on stderr (only drawn on a terminal)
  //! Frames [0, skip) were processed by an earlier part of the run (`--resume`): they are read
  //! only to be checked by check_skipped, not processed, and no sink sees them.
  std::size_t skip = 0;
  std::function<void(const Frame&)> check_skipped;
  //! The image size and traversal of the last frame processed before this loop (resume).
  cv::Size last_size;
  std::size_t last_segment = 0;
};

struct FrameLoopResult {
  std::size_t input_frames = 0;      //!< frames the source gave, skipped ones included
  std::size_t processed_frames = 0;  //!< frames given to the system and the sinks
  double seconds = 0.0;              //!< wall time of the loop
};

//! Reads `source` to its end. Within a traversal (Frame::segment) the image size must stay
//! fixed (InputError naming the image otherwise); a new traversal may bring another size,
//! restarts visual odometry and begins a traversal of the system (no sequence spans it).
//! Localisation times are the sum of the motions' dt. Does not finish the sinks.
FrameLoopResult run_frame_loop(FrameSource& source, MotionSource& motion, RatSlamSystem& system,
                               const SystemConfig& config, const std::vector<FrameSink*>& sinks,
                               const FrameLoopOptions& options);

}  // namespace ratslam
