// LiveFrameQueue: images and odometry arriving on live topics, paired into frames the way the
// bag readers pair them (io/bag_frame_pairing.hpp, io/odometry_track.hpp): a frame's Motion is
// the odometry messages' speeds averaged over the interval since the previous frame. An image
// waits until odometry stamped at or after it has arrived; images stamped before the first
// odometry message are skipped. At most `depth` images wait: when another arrives, the oldest
// waiting one is dropped (the newest frame wins) and counted. Bad messages (ros2/input_problems)
// are refused here, before they can reach the system: an image of another size than the first,
// stamps that do not increase, speeds that are not finite. Thread-safe: Fast DDS threads push,
// the frame loop pops.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "io/cdr_messages.hpp"
#include "io/odometry_csv.hpp"
#include "ros2/input_problems.hpp"
#include "slam/motion.hpp"

namespace ratslam::ros2 {

struct LiveImage {
  RosTime stamp;  //!< the message's header stamp
  cv::Mat image;  //!< 8-bit grey or BGR
};

struct LiveFrame {
  LiveImage image;
  Motion motion;  //!< since the previous frame popped (dt 0 for the first)
};

class LiveFrameQueue {
 public:
  //! `depth` >= 1; `with_odometry`: pair with odometry (false: visual odometry, dt from the
  //! stamps and zero speeds, as the bag readers do without odometry).
  LiveFrameQueue(std::size_t depth, bool with_odometry, InputProblems& problems);

  void push_image(LiveImage image);
  void push_odometry(const RosTime& stamp, double vtrans, double vrot);
  //! The oldest frame that is ready, waiting up to `wait` for one; false if none came.
  bool pop(LiveFrame& out, std::chrono::milliseconds wait);

  std::size_t received_images() const;
  std::size_t dropped_images() const;  //!< dropped for newer ones (the queue was full)

 private:
  // Under mutex_: the front image can be made a frame now; skips those before the odometry.
  bool front_ready();
  Motion motion_to(double stamp);

  const std::size_t depth_;
  const bool with_odometry_;
  InputProblems& problems_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<LiveImage> images_;
  std::deque<OdometrySample> odometry_;  // from the last one at or before the previous frame
  std::optional<double> last_image_;     // stamp of the last image accepted
  std::optional<double> previous_frame_;
  std::optional<cv::Size> size_;
  std::optional<int> type_;
  std::size_t received_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace ratslam::ros2
