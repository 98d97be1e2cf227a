// Fuzzes the CDR decoding of the ROS 2 messages a bag holds (io/cdr_messages.hpp). The first
// byte picks the message type (Image, CompressedImage, Odometry), the rest is the payload.
// Contract: any bytes either decode to a valid message or throw InputError. Valid: a stamp's
// nanosec below 10^9 and strings free of NULs; serialised again with Fast CDR
// (tests/support/cdr_writer.hpp) it decodes to the same message; and an Image either becomes a
// cv::Mat of its height x width (decode_raw_image) or is refused with InputError. Any other
// exception, a crash or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/cdr_messages.hpp"
#include "io/frame_source.hpp"
#include "io/ros_image_decoding.hpp"
#include "support/cdr_writer.hpp"

namespace {

using namespace ratslam;

void check(bool ok) {
  if (!ok) std::abort();
}

// Bitwise, so that a NaN read back is the NaN written.
template <typename T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

void check_header(const RosHeader& h) {
  check(h.stamp.nanosec < 1000000000u);
  check(h.frame_id.find('\0') == std::string::npos);
}

bool same_header(const RosHeader& a, const RosHeader& b) {
  return a.stamp.sec == b.stamp.sec && a.stamp.nanosec == b.stamp.nanosec &&
         a.frame_id == b.frame_id;
}

void image(const std::uint8_t* data, std::size_t size) {
  const RosImage msg = decode_cdr_image(data, size, "fuzz");
  check_header(msg.header);
  check(msg.encoding.find('\0') == std::string::npos);
  const std::vector<std::uint8_t> again = test::cdr_image(msg);
  const RosImage back = decode_cdr_image(again.data(), again.size(), "again");
  check(same_header(back.header, msg.header) && back.height == msg.height &&
        back.width == msg.width && back.encoding == msg.encoding &&
        back.is_bigendian == msg.is_bigendian && back.step == msg.step && back.data == msg.data);
  try {
    const cv::Mat pixels = decode_raw_image({msg.height, msg.width, msg.encoding, msg.step},
                                            msg.data.data(), msg.data.size(), "fuzz");
    check(pixels.rows == static_cast<int>(msg.height) &&
          pixels.cols == static_cast<int>(msg.width));
    check(pixels.depth() == CV_8U && (pixels.channels() == 1 || pixels.channels() == 3));
  } catch (const InputError&) {
  }
}

void compressed_image(const std::uint8_t* data, std::size_t size) {
  const RosCompressedImage msg = decode_cdr_compressed_image(data, size, "fuzz");
  check_header(msg.header);
  check(msg.format.find('\0') == std::string::npos);
  const std::vector<std::uint8_t> again = test::cdr_compressed_image(msg, test::CdrByteOrder::kBig);
  const RosCompressedImage back = decode_cdr_compressed_image(again.data(), again.size(), "again");
  check(same_header(back.header, msg.header) && back.format == msg.format && back.data == msg.data);
}

void odometry(const std::uint8_t* data, std::size_t size) {
  const RosOdometry msg = decode_cdr_odometry(data, size, "fuzz");
  check_header(msg.header);
  check(msg.child_frame_id.find('\0') == std::string::npos);
  const std::vector<std::uint8_t> again = test::cdr_odometry(msg);
  const RosOdometry back = decode_cdr_odometry(again.data(), again.size(), "again");
  check(same_header(back.header, msg.header) && back.child_frame_id == msg.child_frame_id);
  check(same_bits(back.position, msg.position) && same_bits(back.orientation, msg.orientation) &&
        same_bits(back.pose_covariance, msg.pose_covariance) &&
        same_bits(back.linear, msg.linear) && same_bits(back.angular, msg.angular) &&
        same_bits(back.twist_covariance, msg.twist_covariance));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* payload = data + 1;
  const std::size_t payload_size = size - 1;
  try {
    switch (data[0] % 3) {
      case 0:
        image(payload, payload_size);
        break;
      case 1:
        compressed_image(payload, payload_size);
        break;
      default:
        odometry(payload, payload_size);
        break;
    }
  } catch (const InputError&) {
    // Refused with a message: the expected outcome for most inputs.
  }
  return 0;
}
