// The three ROS 2 messages a rosbag2 bag holds for a run, decoded from their CDR payloads (the
// bytes of a row of rosbag2's `messages` table): a 4-byte encapsulation header (00 00: big
// endian, 00 01: little endian; plain CDR only) and the fields in IDL order, each aligned to its
// size from the end of the header. Decoded with Debian's Fast CDR library (libfastcdr-dev),
// separately from the bag reader so that it can be fuzzed (tests/fuzz/cdr_messages_fuzzer.cpp).
//
// Every function either returns a message whose strings and byte sequences lay wholly inside the
// payload (strings NUL-terminated there, with no NUL inside), with header.stamp.nanosec < 10^9, or
// throws InputError starting with `what` and naming the message type and the problem: a header
// other than plain CDR, a payload that ends inside a field (truncated), or more than 3 bytes after
// the last field (not this type; up to 3 are the padding to a 4-byte boundary that some writers
// add).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ratslam {

//! builtin_interfaces/msg/Time
struct RosTime {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  //!< < 10^9
  //! sec + nanosec / 10^9, as ROS 1's ros::Time::toSec() computes it.
  double seconds() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nanosec); }
};

//! std_msgs/msg/Header
struct RosHeader {
  RosTime stamp;
  std::string frame_id;
};

//! sensor_msgs/msg/Image
struct RosImage {
  RosHeader header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string encoding;
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

//! sensor_msgs/msg/CompressedImage
struct RosCompressedImage {
  RosHeader header;
  std::string format;
  std::vector<std::uint8_t> data;
};

//! geometry_msgs/msg/Vector3 (and Point: the same three doubles)
struct RosVector3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

//! nav_msgs/msg/Odometry (geometry_msgs PoseWithCovariance and TwistWithCovariance flattened)
struct RosOdometry {
  RosHeader header;
  std::string child_frame_id;
  RosVector3 position;
  std::array<double, 4> orientation{};  //!< quaternion x, y, z, w
  std::array<double, 36> pose_covariance{};
  RosVector3 linear;   //!< twist.twist.linear, m/s
  RosVector3 angular;  //!< twist.twist.angular, rad/s
  std::array<double, 36> twist_covariance{};
};

//! ROS 2 type names as rosbag2's `topics.type` stores them.
inline constexpr const char* kRos2ImageType = "sensor_msgs/msg/Image";
inline constexpr const char* kRos2CompressedImageType = "sensor_msgs/msg/CompressedImage";
inline constexpr const char* kRos2OdometryType = "nav_msgs/msg/Odometry";

RosImage decode_cdr_image(const std::uint8_t* data, std::size_t size, const std::string& what);
RosCompressedImage decode_cdr_compressed_image(const std::uint8_t* data, std::size_t size,
                                               const std::string& what);
RosOdometry decode_cdr_odometry(const std::uint8_t* data, std::size_t size,
                                const std::string& what);

}  // namespace ratslam
