// Ros2FrameSource: the frames of `ratslam run --ros2` / `localise --ros2`, live from ROS 2 topics
// under the topic root: <root>/camera/image (sensor_msgs/Image) or <root>/camera/image/compressed
// (CompressedImage), and <root>/odom (nav_msgs/Odometry) unless visual odometry is asked for. The
// messages are decoded by io/cdr_messages.hpp (as a ROS 2 bag's are) and paired, queued and
// checked by ros2/live_frame_queue.hpp. The input ends after `frames` frames, or when SIGINT or
// SIGTERM arrived (ros2/stop_signal.hpp).
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "io/frame_source.hpp"
#include "ros2/dds_node.hpp"
#include "ros2/input_problems.hpp"
#include "ros2/live_frame_queue.hpp"

namespace ratslam::ros2 {

struct Ros2InputOptions {
  std::string topic_root;        //!< "" or "/": /camera/image, ...
  bool visual_odometry = false;  //!< camera only: no odometry topic
  std::size_t queue = 1;         //!< frames that may wait (newest wins), >= 1
  std::size_t frames = 0;        //!< end after this many frames; 0: until SIGINT/SIGTERM
  bool best_effort = false;      //!< also accept best-effort (sensor-data QoS) publishers
};

class Ros2FrameSource final : public FrameSource, public FrameOdometry {
 public:
  //! Subscribes on `node` now; frames that arrive before the loop asks are queued.
  Ros2FrameSource(std::shared_ptr<DdsNode> node, const Ros2InputOptions& options);
  ~Ros2FrameSource() override { node_->unsubscribe_all(); }

  bool next(Frame& frame) override;
  long long size() const override { return -1; }
  const FrameOdometry* odometry() const override {
    return options_.visual_odometry ? nullptr : this;
  }
  const Motion& motion() const override { return motion_; }
  std::string report() const override;
  std::map<std::string, std::size_t> live_counts() const override;
  bool live() const override { return true; }
  void number_from(std::size_t first_index) override { next_index_ = first_index; }

  //! The header stamp of the frame next() returned last.
  const RosTime& stamp() const { return stamp_; }

 private:
  std::shared_ptr<DdsNode> node_;
  Ros2InputOptions options_;
  InputProblems problems_;
  LiveFrameQueue queue_;
  std::size_t next_index_ = 0;
  std::size_t delivered_ = 0;
  Motion motion_;
  RosTime stamp_;
};

}  // namespace ratslam::ros2
