// MotionSource: the motion of each frame of a sequence, from an odometry CSV (time,vtrans,vrot
// per frame), the frame source's own odometry (a ROS bag's topic), or visual odometry on the
// images. Shared by run_sequence
// and localise_sequence.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "slam/motion.hpp"
#include "slam/visual_odometry.hpp"

namespace ratslam {

class MotionSource {
 public:
  //! odometry_csv empty: visual odometry. frame_count (-1: unknown) must equal the CSV's rows;
  //! throws InputError naming the file otherwise.
  MotionSource(const SystemConfig& config, const std::string& odometry_csv, long long frame_count);
  //! Samples already read (one per frame), named `source` in messages; the same checks.
  MotionSource(std::vector<OdometrySample> samples, const std::string& source,
               long long frame_count);
  //! The frame source's own odometry (FrameSource::odometry(): a bag's), read for the frame it
  //! last returned; the source must outlive this.
  explicit MotionSource(const FrameOdometry& odometry) : carried_(&odometry) {}

  //! Visual odometry compares consecutive frames; a new traversal of another image size
  //! starts it afresh (zero speed on that frame).
  void restart_visual_odometry(const SystemConfig& config);

  //! Motion of frame `frame` (dt 0 on frame 0). Throws InputError past the CSV's last row.
  Motion next(std::size_t frame, const cv::Mat& image);

  //! Throws InputError unless every CSV row was used by `frames` frames.
  void check_consumed(std::size_t frames) const;

  bool visual() const { return visual_.has_value(); }
  //! The visual odometry's state (a default state for CSV motion); see VisualOdometry.
  VisualOdometryState visual_state() const;
  void restore_visual_state(const VisualOdometryState& state);
  //! The odometry's clock at frame 0 (s): the first sample's time; 0 for visual odometry and
  //! bags (their frame times start at 0).
  double start_time() const { return rows_.empty() ? 0.0 : rows_.front().time; }

 private:
  const FrameOdometry* carried_ = nullptr;
  std::optional<VisualOdometry> visual_;
  std::vector<OdometrySample> rows_;
  std::string source_;
};

}  // namespace ratslam
