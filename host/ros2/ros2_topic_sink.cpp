#include "ros2/ros2_topic_sink.hpp"

#include <spdlog/spdlog.h>

#include <limits>

#include "io/ros_topics.hpp"

namespace ratslam::ros2 {

OutputTopics output_topics(const std::string& topic_root) {
  const std::string base = normalise_ros_topic(topic_root + "/ratslam");
  return {base + "/pose", base + "/view_template", base + "/map_markers", base + "/path"};
}

std::vector<Marker> experience_map_markers(const ExperienceMap& map, const RosHeader& header) {
  Marker nodes, links, loops;
  nodes.header = links.header = loops.header = header;
  nodes.ns = "experiences";
  nodes.id = 0;
  nodes.type = Marker::kSphereList;
  nodes.scale = {0.5, 0.5, 0.5};
  nodes.color = {0.1f, 0.4f, 1.0f, 1.0f};
  links.ns = "links";
  links.id = 1;
  links.type = Marker::kLineList;
  links.scale = {0.1, 0.0, 0.0};  // line width
  links.color = {0.2f, 0.2f, 0.2f, 1.0f};
  loops.ns = "loop_closures";
  loops.id = 2;
  loops.type = Marker::kLineList;
  loops.scale = {0.2, 0.0, 0.0};
  loops.color = {1.0f, 0.1f, 0.1f, 1.0f};
  const std::vector<Experience>& experiences = map.experiences();
  for (const Experience& e : experiences) nodes.points.push_back({e.x, e.y, 0.0});
  // Every experience but the first arrives with the link that made it, the first link to reach
  // it; every other link closed a loop (as RunSummary::loop_closures counts them).
  std::vector<bool> reached(experiences.size(), false);
  for (const ExperienceLink& l : map.links()) {
    if (l.from < 0 || l.to < 0 || static_cast<std::size_t>(l.from) >= experiences.size() ||
        static_cast<std::size_t>(l.to) >= experiences.size())
      continue;
    const bool made = l.to > 0 && !reached[static_cast<std::size_t>(l.to)];
    reached[static_cast<std::size_t>(l.to)] = true;
    Marker& into = made ? links : loops;
    const Experience& a = experiences[static_cast<std::size_t>(l.from)];
    const Experience& b = experiences[static_cast<std::size_t>(l.to)];
    into.points.push_back({a.x, a.y, 0.0});
    into.points.push_back({b.x, b.y, 0.0});
  }
  return {nodes, links, loops};
}

Ros2TopicSink::Ros2TopicSink(std::shared_ptr<DdsNode> node, const std::string& topic_root,
                             std::function<RosTime()> stamp)
    : node_(std::move(node)), stamp_(std::move(stamp)) {
  const OutputTopics topics = output_topics(topic_root);
  pose_ = &node_->advertise(topics.pose, kPoseStampedDdsType, 128);
  view_template_ = &node_->advertise(topics.view_template, kViewTemplateDdsType, 128);
  markers_ = &node_->advertise(topics.map_markers, kMarkerArrayDdsType, 64 * 1024);
  path_ = &node_->advertise(topics.path, kPathDdsType, 64 * 1024);
  spdlog::info("ROS 2: publishing {}, {}, {} and {}", topics.pose, topics.view_template,
               topics.map_markers, topics.path);
}

void Ros2TopicSink::add(const FrameEvent& event) {
  RosHeader header;
  header.stamp = stamp_();
  header.frame_id = "map";
  last_header_ = header;
  const ViewMatch& view = event.mapped ? event.mapped->view : event.localised->view;
  const PlanarPose pose =
      event.mapped
          ? PlanarPose{event.mapped->map_x, event.mapped->map_y, event.mapped->map_th}
          : PlanarPose{event.localised->map_x, event.localised->map_y, event.localised->map_th};
  if (view.is_new && view.id >= 0) {
    if (template_frame_.size() <= static_cast<std::size_t>(view.id))
      template_frame_.resize(static_cast<std::size_t>(view.id) + 1, -1);
    template_frame_[static_cast<std::size_t>(view.id)] = static_cast<long long>(event.frame.index);
  }
  ViewTemplateMessage vt;
  vt.header = header;
  vt.matched = view.id >= 0;
  vt.current_id = vt.matched ? static_cast<std::uint32_t>(view.id) : 0;
  vt.relative_rad = view.relative_rad;
  vt.is_new = view.is_new;
  vt.error = view.error;
  vt.matched_frame = view.frame >= 0 ? view.frame
                     : vt.matched && static_cast<std::size_t>(view.id) < template_frame_.size()
                         ? template_frame_[static_cast<std::size_t>(view.id)]
                         : -1;
  vt.frame = event.frame.index;
  // A localised frame placed nowhere (no experience) has no pose to send.
  const bool placed = event.mapped || event.localised->experience_id >= 0;
  if (placed) {
    path_stamps_.push_back(header);
    path_poses_.push_back(pose);
  }
  bool sent = view_template_->write(encode_view_template(vt));
  if (placed) sent = pose_->write(encode_pose_stamped(header, pose)) && sent;
  if (!sent && ++refused_writes_ == 1) spdlog::warn("ROS 2: Fast DDS refused a sample");

  const ExperienceMap& map = event.system.experience_map();
  const auto now = std::chrono::steady_clock::now();
  if (map.experiences().size() != experiences_ || map.links().size() != links_ ||
      now - last_map_ >= std::chrono::seconds(1))
    publish_map(event.system, header);
}

void Ros2TopicSink::publish_map(const RatSlamSystem& system, const RosHeader& header) {
  const ExperienceMap& map = system.experience_map();
  experiences_ = map.experiences().size();
  links_ = map.links().size();
  last_map_ = std::chrono::steady_clock::now();
  bool sent = markers_->write(encode_marker_array(experience_map_markers(map, header)));
  sent = path_->write(encode_path(header, path_stamps_, path_poses_)) && sent;
  if (!sent && ++refused_writes_ == 1) spdlog::warn("ROS 2: Fast DDS refused a sample");
}

void Ros2TopicSink::finish(const RatSlamSystem& system, const std::filesystem::path&) {
  publish_map(system, last_header_);  // the final map (relaxed after the last frame)
}

}  // namespace ratslam::ros2
