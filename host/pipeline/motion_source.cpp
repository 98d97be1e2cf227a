#include "pipeline/motion_source.hpp"

#include "io/frame_source.hpp"
#include "io/rosbag_source.hpp"

namespace ratslam {

MotionSource::MotionSource(const SystemConfig& config, const std::string& odometry_csv,
                           long long frame_count) {
  if (odometry_csv.empty()) {
    visual_.emplace(config.visual_odometry);
    return;
  }
  rows_ = load_odometry_csv(odometry_csv);
  if (frame_count >= 0 && static_cast<long long>(rows_.size()) != frame_count)
    throw InputError("odometry '" + odometry_csv + "' has " + std::to_string(rows_.size()) +
                     " rows but the input has " + std::to_string(frame_count) + " frames");
  source_ = odometry_csv;
}

void MotionSource::restart_visual_odometry(const SystemConfig& config) {
  if (visual_) visual_.emplace(config.visual_odometry);
}

Motion MotionSource::next(std::size_t frame, const cv::Mat& image) {
  if (bag_) return bag_->motion();
  if (visual_) {
    Motion m = visual_->process(image, ChannelOrder::kBGR);
    if (frame == 0) m.dt = 0.0;
    return m;
  }
  if (frame >= rows_.size())
    throw InputError("odometry '" + source_ + "' has " + std::to_string(rows_.size()) +
                     " rows but the input has more frames");
  Motion m;
  m.vtrans = rows_[frame].vtrans;
  m.vrot = rows_[frame].vrot;
  m.dt = frame == 0 ? 0.0 : rows_[frame].time - rows_[frame - 1].time;
  return m;
}

void MotionSource::check_consumed(std::size_t frames) const {
  if (!bag_ && !visual_ && frames != rows_.size())
    throw InputError("odometry '" + source_ + "' has " + std::to_string(rows_.size()) +
                     " rows but the input has " + std::to_string(frames) + " frames");
}

VisualOdometryState MotionSource::visual_state() const {
  return visual_ ? visual_->state() : VisualOdometryState{};
}

void MotionSource::restore_visual_state(const VisualOdometryState& state) {
  if (visual_) visual_->restore(state);
}

}  // namespace ratslam
