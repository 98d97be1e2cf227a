// FrameSink: one output of a run or a localisation (frames.csv, the experience map, the plots,
// the OpenRatSLAM export, the map store, the live view, ...). The frame loop
// (pipeline/frame_loop.hpp) hands every sink each frame in order, then asks each to finish;
// `run` and `localise` differ only in the system call and the list of sinks.
#pragma once

#include <filesystem>

#include "io/frame_source.hpp"
#include "slam/motion.hpp"
#include "slam/system.hpp"

namespace ratslam {

//! One frame, as a sink sees it. Exactly one of mapped / localised is set: mapped in a run
//! (RatSlamSystem::step), localised in `localise` (RatSlamSystem::localise).
struct FrameEvent {
  const Frame& frame;
  const Motion& motion;
  const RatSlamSystem& system;  //!< the system after the frame
  const FrameResult* mapped = nullptr;
  const LocalisationResult* localised = nullptr;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  //! A frame the system just processed.
  virtual void add(const FrameEvent& event) = 0;
  //! A frame of an earlier part of the run, restored from the map store (`--resume`): no image
  //! and no system state of its own. Sinks whose output covers the whole sequence (frames.csv,
  //! templates.png) take it; the others ignore it.
  virtual void replay(const FrameResult& /*result*/) {}
  //! After the last frame: write the sink's files into `out` (each under a temporary name,
  //! renamed when complete: io/atomic_file.hpp). Sinks finish in list order, so a sink whose
  //! file marks a complete run (frames.csv) goes last. Throws on a bad input seen only now.
  virtual void finish(const RatSlamSystem& /*system*/, const std::filesystem::path& /*out*/) {}
};

}  // namespace ratslam
