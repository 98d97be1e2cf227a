#include "ros2/ros2_frame_source.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "io/ros_topics.hpp"
#include "ros2/live_messages.hpp"
#include "ros2/ros2_messages.hpp"
#include "ros2/stop_signal.hpp"

namespace ratslam::ros2 {

Ros2FrameSource::Ros2FrameSource(std::shared_ptr<DdsNode> node, const Ros2InputOptions& options)
    : node_(std::move(node)),
      options_(options),
      queue_(options.queue, !options.visual_odometry, problems_) {
  const RosbagTopics topics = rosbag_topics(options.topic_root);
  node_->subscribe(topics.raw_image, kImageDdsType, options.best_effort,
                   [this](const std::vector<std::uint8_t>& b) {
                     receive_image_message(b, false, queue_, problems_);
                   });
  node_->subscribe(topics.compressed_image, kCompressedImageDdsType, options.best_effort,
                   [this](const std::vector<std::uint8_t>& b) {
                     receive_image_message(b, true, queue_, problems_);
                   });
  std::string listening = topics.raw_image + " or " + topics.compressed_image;
  if (!options.visual_odometry) {
    node_->subscribe(topics.odometry, kOdometryDdsType, options.best_effort,
                     [this](const std::vector<std::uint8_t>& b) {
                       receive_odometry_message(b, queue_, problems_);
                     });
    listening += ", odometry on " + topics.odometry;
  }
  spdlog::info("ROS 2: listening for images on {}{} (queue {}, {})", listening,
               options.visual_odometry ? " (visual odometry)" : "", options.queue,
               options.frames ? std::to_string(options.frames) + " frames"
                              : std::string("until SIGINT or SIGTERM"));
}

bool Ros2FrameSource::next(Frame& frame) {
  if (options_.frames > 0 && delivered_ >= options_.frames) return false;
  LiveFrame live;
  while (!queue_.pop(live, std::chrono::milliseconds(20)))
    if (stop_requested()) {
      spdlog::info("ROS 2: stop requested after {} frames", delivered_);
      return false;
    }
  frame.image = std::move(live.image.image);
  frame.index = next_index_++;
  char name[48];
  std::snprintf(name, sizeof name, "ros2:%d.%09u", live.image.stamp.sec, live.image.stamp.nanosec);
  frame.name = name;
  frame.segment = 0;
  motion_ = live.motion;
  stamp_ = live.image.stamp;
  ++delivered_;
  return true;
}

std::map<std::string, std::size_t> Ros2FrameSource::live_counts() const {
  std::map<std::string, std::size_t> counts{{"received_images", queue_.received_images()},
                                            {"dropped_frames", queue_.dropped_images()},
                                            {"processed_frames", delivered_}};
  for (const auto& [kind, count] : problems_.counts())
    counts[std::string("refused_") + input_problem_name(kind)] = count;
  return counts;
}

std::string Ros2FrameSource::report() const {
  return "ROS 2 input: " + std::to_string(queue_.received_images()) + " images received, " +
         std::to_string(queue_.dropped_images()) + " dropped for newer ones (queue " +
         std::to_string(options_.queue) + "), " + std::to_string(problems_.total()) +
         " messages refused";
}

}  // namespace ratslam::ros2
