// ROS topic names and the choice of a bag's camera and odometry topics under a topic root,
// shared by the ROS 1 (io/rosbag_source) and ROS 2 (io/rosbag2_source) bag readers so that both
// pick the same topics and name a missing or mistyped one the same way.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>

namespace ratslam {

//! A topic name as ROS resolves it in the global namespace: a leading '/', repeated slashes
//! collapsed, no trailing '/' ("a//b/" gives "/a/b"; "" gives "/").
std::string normalise_ros_topic(const std::string& name);

//! The three topic names under a root, normalised the way ROS resolves them in the global
//! namespace: "stlucia" and "/stlucia/" give "/stlucia/camera/image/compressed", ... ; "" and
//! "/" give "/camera/image/compressed", ...
struct RosbagTopics {
  std::string compressed_image;
  std::string raw_image;
  std::string odometry;
};
RosbagTopics rosbag_topics(const std::string& topic_root);

//! A topic of a bag: its name as stored and the message types stored on it (one, in a sound
//! bag).
struct BagTopic {
  std::string stored_name;
  std::set<std::string> types;
};
//! Every topic of a bag, by normalised name.
using BagTopics = std::map<std::string, BagTopic>;

//! The message type names of one ROS version ("sensor_msgs/CompressedImage" in ROS 1,
//! "sensor_msgs/msg/CompressedImage" in ROS 2).
struct RosMessageTypeNames {
  std::string compressed_image;
  std::string raw_image;
  std::string odometry;
};

struct ChosenBagTopics {
  std::string image;  //!< stored name of the image topic
  bool compressed = false;
  std::optional<std::string> odometry;  //!< stored name; empty when not wanted
};

//! The image topic under `topic_root` (compressed preferred to raw) and, if `want_odometry`,
//! the odometry topic. Throws InputError starting with `bag` (e.g. "ROS bag 'x.bag'") when a
//! topic is missing (listing the topics the bag has) or holds another message type.
ChosenBagTopics choose_bag_topics(const BagTopics& topics, const std::string& topic_root,
                                  bool want_odometry, const RosMessageTypeNames& types,
                                  const std::string& bag);

//! "name (type), name (type, type), ..." in name order; "none" for no topics.
std::string list_bag_topics(const BagTopics& topics);

}  // namespace ratslam
