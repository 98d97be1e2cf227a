// Serialising the three ROS 2 messages the bag reader decodes (io/cdr_messages.hpp) with Fast CDR,
// as a ROS 2 recorder stores them: the 4-byte encapsulation header, then the fields in IDL order.
// For the tests that write rosbag2 bags and for the CDR fuzzer's round trip (link fastcdr).
#pragma once

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/cdr_messages.hpp"

namespace ratslam::test {

enum class CdrByteOrder { kLittle, kBig };

class CdrMessageWriter {
 public:
  //! `capacity`: bytes enough for the whole message (headers, strings, padding and data); the
  //! buffer is zeroed so that padding bytes are 0, as ROS 2's writers leave them.
  CdrMessageWriter(CdrByteOrder order, std::size_t capacity)
      : storage_(capacity, 0),
        buffer_(storage_.data(), storage_.size()),
        cdr_(buffer_,
             order == CdrByteOrder::kLittle ? eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS
                                            : eprosima::fastcdr::Cdr::BIG_ENDIANNESS,
             eprosima::fastcdr::Cdr::DDS_CDR) {
    cdr_.serialize_encapsulation();
  }

  void header(const RosHeader& h) {
    cdr_ << h.stamp.sec << h.stamp.nanosec;
    cdr_ << h.frame_id;  // length counting the NUL, the characters, the NUL
  }
  void bytes(const std::vector<std::uint8_t>& data) {
    cdr_ << static_cast<std::uint32_t>(data.size());
    if (!data.empty()) cdr_.serializeArray(data.data(), data.size());
  }
  void vector3(const RosVector3& v) { cdr_ << v.x << v.y << v.z; }
  template <typename T>
  CdrMessageWriter& operator<<(const T& value) {
    cdr_ << value;
    return *this;
  }
  template <std::size_t N>
  void doubles(const std::array<double, N>& values) {
    cdr_.serializeArray(values.data(), N);
  }

  std::vector<std::uint8_t> payload() const {
    const auto* begin = reinterpret_cast<const std::uint8_t*>(storage_.data());
    return {begin, begin + cdr_.getSerializedDataLength()};
  }

 private:
  std::vector<char> storage_;
  eprosima::fastcdr::FastBuffer buffer_;
  eprosima::fastcdr::Cdr cdr_;
};

//! Bytes beyond the strings and data that any of the three messages needs (the encapsulation,
//! the fixed-size fields, lengths, NULs and padding), with room to spare.
inline constexpr std::size_t kFieldBytes = 256;

inline std::vector<std::uint8_t> cdr_image(const RosImage& msg,
                                           CdrByteOrder order = CdrByteOrder::kLittle) {
  CdrMessageWriter out(
      order, kFieldBytes + msg.header.frame_id.size() + msg.encoding.size() + msg.data.size());
  out.header(msg.header);
  out << msg.height << msg.width << msg.encoding << msg.is_bigendian << msg.step;
  out.bytes(msg.data);
  return out.payload();
}

inline std::vector<std::uint8_t> cdr_compressed_image(const RosCompressedImage& msg,
                                                      CdrByteOrder order = CdrByteOrder::kLittle) {
  CdrMessageWriter out(
      order, kFieldBytes + msg.header.frame_id.size() + msg.format.size() + msg.data.size());
  out.header(msg.header);
  out << msg.format;
  out.bytes(msg.data);
  return out.payload();
}

inline std::vector<std::uint8_t> cdr_odometry(const RosOdometry& msg,
                                              CdrByteOrder order = CdrByteOrder::kLittle) {
  CdrMessageWriter out(order, kFieldBytes + msg.header.frame_id.size() + msg.child_frame_id.size() +
                                  85 * sizeof(double));
  out.header(msg.header);
  out << msg.child_frame_id;
  out.vector3(msg.position);
  out.doubles(msg.orientation);
  out.doubles(msg.pose_covariance);
  out.vector3(msg.linear);
  out.vector3(msg.angular);
  out.doubles(msg.twist_covariance);
  return out.payload();
}

//! A header stamped `seconds` (>= 0), split into sec and nanosec as rclcpp's Time does.
inline RosHeader ros2_stamped(double seconds, const std::string& frame_id = "camera") {
  RosHeader h;
  h.stamp.sec = static_cast<std::int32_t>(seconds);
  h.stamp.nanosec = static_cast<std::uint32_t>((seconds - h.stamp.sec) * 1e9 + 0.5);
  if (h.stamp.nanosec >= 1000000000u) {
    ++h.stamp.sec;
    h.stamp.nanosec -= 1000000000u;
  }
  h.frame_id = frame_id;
  return h;
}

}  // namespace ratslam::test
