// DdsNode: this program as a node of a ROS 2 graph, on Fast DDS (Debian's libfastrtps-dev, ROS
// 2's default middleware), without a ROS installation: one domain participant, and topics that
// keep ROS 2's conventions (a topic /a/b is the DDS topic "rt/a/b"; the DDS type names of
// ros2/ros2_messages.hpp; plain CDR payloads), so every rclcpp or rclpy node on the same domain
// (either middleware) sees them. QoS: ROS 2's default profile (reliable, keep last 10,
// volatile), or best effort for the inputs (ROS 2's sensor-data profile) when asked.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ratslam::ros2 {

//! Thrown when the participant, a topic, a reader or a writer cannot be made; what() says which.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DdsNodeOptions {
  int domain = 0;  //!< ROS_DOMAIN_ID, 0..232
  //! Only 127.0.0.1 (ROS_LOCALHOST_ONLY=1 in ROS 2 Humble): UDP on the loopback interface,
  //! peers found by unicast on it; otherwise Fast DDS's defaults (multicast discovery, UDP and
  //! shared memory).
  bool localhost_only = false;
  std::string name = "ratslam";  //!< the participant's name
};

class DdsNode {
 public:
  //! A payload as received: its CDR bytes, encapsulation header first.
  using Receive = std::function<void(const std::vector<std::uint8_t>& bytes)>;
  class Writer;

  explicit DdsNode(const DdsNodeOptions& options);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  //! Subscribes to ROS 2 topic `topic` ("/a/b") of DDS type `type`; `receive` runs on a Fast
  //! DDS thread for each sample. `best_effort`: accept best-effort publishers too (ROS 2's
  //! sensor-data QoS); otherwise reliable, as ROS 2's default.
  void subscribe(const std::string& topic, const std::string& type, bool best_effort,
                 Receive receive);
  //! Ends every subscription (no `receive` runs after this returns).
  void unsubscribe_all();
  //! A writer of ROS 2 topic `topic`, reliable, keep last 10, volatile; valid while the node
  //! lives. `typical_size`: the bytes a sample usually takes.
  Writer& advertise(const std::string& topic, const std::string& type, std::uint32_t typical_size);
  //! How many readers (of any node) match the writers of `topic` now.
  int matched_readers(const std::string& topic) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class DdsNode::Writer {
 public:
  virtual ~Writer() = default;
  //! Sends one CDR payload; false if Fast DDS refused it (logged by the caller).
  virtual bool write(const std::vector<std::uint8_t>& bytes) = 0;
};

//! "rt/a/b" for ROS 2 topic "/a/b" (ROS 2's prefix for topics).
std::string dds_topic_name(const std::string& ros_topic);

}  // namespace ratslam::ros2
