#include "pipeline/motion_source.hpp"

#include "io/frame_source.hpp"

namespace ratslam {
namespace {
void check_row_count(const std::vector<OdometrySample>& rows, const std::string& source,
                     long long frame_count) {
  if (frame_count >= 0 && static_cast<long long>(rows.size()) != frame_count)
    throw InputError("odometry '" + source + "' has " + std::to_string(rows.size()) +
                     " rows but the input has " + std::to_string(frame_count) + " frames");
}
}  // namespace

MotionSource::MotionSource(const SystemConfig& config, const std::string& odometry_csv,
                           long long frame_count) {
  if (odometry_csv.empty()) {
    visual_.emplace(config.visual_odometry);
    return;
  }
  rows_ = load_odometry_csv(odometry_csv);
  check_row_count(rows_, odometry_csv, frame_count);
  source_ = odometry_csv;
}

MotionSource::MotionSource(std::vector<OdometrySample> samples, const std::string& source,
                           long long frame_count)
    : rows_(std::move(samples)), source_(source) {
  check_row_count(rows_, source_, frame_count);
}

void MotionSource::restart_visual_odometry(const SystemConfig& config) {
  if (visual_) visual_.emplace(config.visual_odometry);
}

Motion MotionSource::next(std::size_t frame, const cv::Mat& image) {
  if (carried_) return carried_->motion();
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
  if (!carried_ && !visual_ && frames != rows_.size())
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
