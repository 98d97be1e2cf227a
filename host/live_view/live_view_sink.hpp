// LiveViewSink: the frame loop's live view output (`--view`). At most every min_interval_s it
// turns the frame just processed into a LiveViewScene, renders it and shows it; in between it
// only reads the clock. A run without --view has no such sink, so nothing of this runs then.
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>

#include "live_view/live_view_display.hpp"
#include "live_view/live_view_renderer.hpp"
#include "pipeline/frame_sink.hpp"

namespace ratslam::live_view {

struct LiveViewSinkParams {
  //! Shortest time between two pictures, s: drawing and showing one takes a few milliseconds,
  //! so a fast run draws only some of its frames (0: every frame). Default: at most 10 per second.
  double min_interval_s = 0.1;
  //! Throws ParameterError unless 0 <= min_interval_s <= 3600.
  void validate() const;
};

//! What the live view shows for `event`: the frame, its template and the active view cell's
//! (from the view cells' template_image / frame_template_image), the pose-cell activity, the
//! experience map and the robot's map pose after the frame.
LiveViewScene scene_of(const FrameEvent& event);

class LiveViewSink final : public FrameSink {
 public:
  //! display: where the pictures go (not null). params are validated (ParameterError).
  explicit LiveViewSink(std::unique_ptr<LiveViewDisplay> display, LiveViewSinkParams params = {});
  void add(const FrameEvent& event) override;
  //! Pictures shown so far.
  std::size_t pictures() const { return pictures_; }

 private:
  std::unique_ptr<LiveViewDisplay> display_;
  LiveViewSinkParams params_;
  std::size_t pictures_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace ratslam::live_view
