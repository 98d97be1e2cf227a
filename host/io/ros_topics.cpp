#include "io/ros_topics.hpp"

#include "io/frame_source.hpp"

namespace ratslam {
namespace {

std::string join(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

// ROS resolves names by joining with '/', and collapsing repeated slashes; names in the
// global namespace start with '/'.
std::string normalise_ros_topic(const std::string& name) {
  std::string out = "/";
  for (char c : name) {
    if (c == '/' && out.back() == '/') continue;
    out += c;
  }
  if (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

RosbagTopics rosbag_topics(const std::string& topic_root) {
  const std::string root = normalise_ros_topic(topic_root);
  const std::string prefix = root == "/" ? "" : root;
  return {prefix + "/camera/image/compressed", prefix + "/camera/image", prefix + "/odom"};
}

std::string list_bag_topics(const BagTopics& topics) {
  std::string list;
  for (const auto& [name, topic] : topics)
    list += (list.empty() ? "" : ", ") + name + " (" + join(topic.types) + ")";
  return list.empty() ? std::string("none") : list;
}

ChosenBagTopics choose_bag_topics(const BagTopics& topics, const std::string& topic_root,
                                  bool want_odometry, const RosMessageTypeNames& types,
                                  const std::string& bag) {
  auto require_type = [&](const std::string& topic, const std::string& type) {
    const BagTopic& found = topics.at(topic);
    if (found.types.size() != 1 || *found.types.begin() != type)
      throw InputError(bag + ": topic " + topic + " holds " + join(found.types) + ", expected " +
                       type);
    return found.stored_name;
  };

  ChosenBagTopics chosen;
  const RosbagTopics wanted = rosbag_topics(topic_root);
  if (topics.count(wanted.compressed_image)) {
    chosen.image = require_type(wanted.compressed_image, types.compressed_image);
    chosen.compressed = true;
  } else if (topics.count(wanted.raw_image)) {
    chosen.image = require_type(wanted.raw_image, types.raw_image);
  } else {
    throw InputError(bag + " has no image topic " + wanted.compressed_image + " or " +
                     wanted.raw_image + " (topic root '" + topic_root +
                     "'); its topics: " + list_bag_topics(topics));
  }
  if (!want_odometry) return chosen;
  if (!topics.count(wanted.odometry))
    throw InputError(
        bag + " has no odometry topic " + wanted.odometry + " (topic root '" + topic_root +
        "'; a camera-only bag needs visual odometry); its topics: " + list_bag_topics(topics));
  chosen.odometry = require_type(wanted.odometry, types.odometry);
  return chosen;
}

}  // namespace ratslam
