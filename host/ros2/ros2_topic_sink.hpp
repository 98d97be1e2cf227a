// Ros2TopicSink: a run's results as ROS 2 topics under /<root>/ratslam/ (docs/ros2.md), so that
// RViz and other nodes see it live: each frame's pose in the experience map (pose,
// geometry_msgs/PoseStamped) and view-template decision (view_template, ratslam_msgs/
// ViewTemplate), and the experience graph (map_markers, visualization_msgs/MarkerArray: nodes,
// links, loop closures in their own colour) and the path of the poses (path, nav_msgs/Path),
// whenever the graph grew and at least once a second otherwise. Every header is stamped with the
// frame's image stamp, in frame "map". Writes no file.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/frame_sink.hpp"
#include "ros2/dds_node.hpp"
#include "ros2/ros2_messages.hpp"

namespace ratslam::ros2 {

//! The names of the topics, under a topic root ("" gives /ratslam/pose, ...).
struct OutputTopics {
  std::string pose, view_template, map_markers, path;
};
OutputTopics output_topics(const std::string& topic_root);

//! The experience graph as three markers: experiences (a sphere list), links made with a new
//! experience (a line list) and loop closures (the other links; a line list in another colour).
std::vector<Marker> experience_map_markers(const ExperienceMap& map, const RosHeader& header);

class Ros2TopicSink final : public FrameSink {
 public:
  //! `stamp`: the image stamp of the frame the sink is given (the live source's).
  Ros2TopicSink(std::shared_ptr<DdsNode> node, const std::string& topic_root,
                std::function<RosTime()> stamp);
  void add(const FrameEvent& event) override;
  void finish(const RatSlamSystem& system, const std::filesystem::path& out) override;

 private:
  void publish_map(const RatSlamSystem& system, const RosHeader& header);

  std::shared_ptr<DdsNode> node_;
  std::function<RosTime()> stamp_;
  DdsNode::Writer* pose_;
  DdsNode::Writer* view_template_;
  DdsNode::Writer* markers_;
  DdsNode::Writer* path_;
  std::vector<long long> template_frame_;  // the frame that made each template (this run's)
  std::vector<RosHeader> path_stamps_;
  std::vector<PlanarPose> path_poses_;
  RosHeader last_header_;
  std::size_t experiences_ = 0, links_ = 0;
  std::chrono::steady_clock::time_point last_map_;
  std::size_t refused_writes_ = 0;
};

}  // namespace ratslam::ros2
