// RawRos2Publisher: camera and odometry topics published as raw CDR over Fast DDS
// (ros2/dds_node.hpp), for the tests that need payloads as right or as wrong as they like, and
// a count of the poses `ratslam --ros2` sends back. Loopback only.
#pragma once

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "ros2/dds_node.hpp"
#include "ros2/ros2_messages.hpp"
#include "support/cdr_writer.hpp"

namespace ratslam::test {

//! A 64 x 32 (default) mono8 image whose pixels depend on `pattern`.
inline RosImage mono_image(double seconds, int pattern, int width = 64, int height = 32,
                           const std::string& encoding = "mono8") {
  RosImage msg;
  msg.header = ros2_stamped(seconds);
  msg.width = static_cast<std::uint32_t>(width);
  msg.height = static_cast<std::uint32_t>(height);
  msg.encoding = encoding;
  msg.step = static_cast<std::uint32_t>(width);
  msg.data.resize(static_cast<std::size_t>(width * height));
  for (std::size_t i = 0; i < msg.data.size(); ++i)
    msg.data[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(pattern) * 31) % 251);
  return msg;
}

inline RosOdometry odometry_at(double seconds, double vtrans, double vrot) {
  RosOdometry msg;
  msg.header = ros2_stamped(seconds, "odom");
  msg.linear.x = vtrans;
  msg.angular.z = vrot;
  msg.orientation[3] = 1.0;
  return msg;
}

class RawRos2Publisher {
 public:
  RawRos2Publisher(int domain, const std::string& root) : node_(options(domain)) {
    images_ = &node_.advertise(root + "/camera/image", ros2::kImageDdsType, 4096);
    odom_ = &node_.advertise(root + "/odom", ros2::kOdometryDdsType, 1024);
    node_.subscribe(root + "/ratslam/pose", ros2::kPoseStampedDdsType, false,
                    [this](const std::vector<std::uint8_t>&) { ++poses_; });
    root_ = root;
  }

  //! Waits until a run subscribes to both inputs (and a little longer, for its pose writer to
  //! match our reader); false after 20 s.
  bool wait_for_run() {
    for (int i = 0; i < 1000; ++i) {
      if (node_.matched_readers(root_ + "/camera/image") > 0 &&
          node_.matched_readers(root_ + "/odom") > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  //! Waits until `n` poses have come back in all; false after 10 s.
  bool wait_for_poses(int n) {
    for (int i = 0; i < 500 && poses_ < n; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return poses_ >= n;
  }

  ros2::DdsNode::Writer& images() { return *images_; }
  ros2::DdsNode::Writer& odometry() { return *odom_; }
  int poses() const { return poses_; }

  //! Frames k = first .. first + count - 1 at 10 Hz from t0: odometry at each frame's stamp and
  //! one after the last, then the images, a pattern per place (`places` of them, repeating).
  void play(int first, int count, double t0, int places = 1000) {
    for (int k = first; k <= first + count; ++k)
      odom_->write(cdr_odometry(odometry_at(t0 + 0.1 * k, 1.0, 0.05)));
    for (int k = first; k < first + count; ++k)
      images_->write(cdr_image(mono_image(t0 + 0.1 * k, k % places)));
  }

 private:
  static ros2::DdsNodeOptions options(int domain) {
    ros2::DdsNodeOptions o;
    o.domain = domain;
    o.localhost_only = true;
    o.name = "test_publisher";
    return o;
  }

  ros2::DdsNode node_;
  ros2::DdsNode::Writer* images_ = nullptr;
  ros2::DdsNode::Writer* odom_ = nullptr;
  std::atomic<int> poses_{0};
  std::string root_;
};

}  // namespace ratslam::test
