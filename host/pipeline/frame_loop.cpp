#include "pipeline/frame_loop.hpp"

#include <chrono>
#include <string>

#include "io/progress_bar.hpp"

namespace ratslam {
namespace {

[[noreturn]] void throw_size_change(const Frame& frame, cv::Size size) {
  throw InputError("image '" + frame.name + "' is " + std::to_string(frame.image.cols) + "x" +
                   std::to_string(frame.image.rows) + " but earlier frames are " +
                   std::to_string(size.width) + "x" + std::to_string(size.height));
}

}  // namespace

FrameLoopResult run_frame_loop(FrameSource& source, MotionSource& motion, RatSlamSystem& system,
                               const SystemConfig& config, const std::vector<FrameSink*>& sinks,
                               const FrameLoopOptions& options) {
  FrameLoopResult result;
  ProgressBar progress(options.progress ? source.size() : 0, stderr);
  const auto start = std::chrono::steady_clock::now();
  cv::Size size = options.last_size;
  std::size_t segment = options.last_segment;
  double localise_time = 0.0;
  Frame frame;
  while (source.next(frame)) {
    ++result.input_frames;
    if (frame.index < options.skip) {
      if (options.check_skipped) options.check_skipped(frame);
      continue;
    }
    // Within a traversal the image size must stay fixed; a new folder (e.g. Gardens Point's
    // 960x540 day run followed by its 640x360 night run) may bring another size.
    if (frame.index > 0 && frame.image.size() != size) {
      if (frame.segment == segment) throw_size_change(frame, size);
      motion.restart_visual_odometry(config);
    }
    // A new folder is another traversal: no sequence of frames spans the boundary.
    if (frame.segment != segment) system.begin_traversal();
    size = frame.image.size();
    segment = frame.segment;
    const Motion m = motion.next(frame.index, frame.image);
    FrameEvent event{frame, m, system};
    FrameResult mapped;
    LocalisationResult localised;
    if (options.mode == FrameLoopMode::kMap) {
      mapped = system.step(frame.image, ChannelOrder::kBGR, m);
      event.mapped = &mapped;
    } else {
      localised = system.localise(frame.image, ChannelOrder::kBGR, m, frame.index);
      localise_time += m.dt;
      localised.time = localise_time;
      event.localised = &localised;
    }
    for (FrameSink* sink : sinks) sink->add(event);
    ++result.processed_frames;
    if (options.progress)
      progress.update(static_cast<long long>(options.skip + result.processed_frames));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.progress)
    progress.finish(static_cast<long long>(options.skip + result.processed_frames));
  return result;
}

}  // namespace ratslam
