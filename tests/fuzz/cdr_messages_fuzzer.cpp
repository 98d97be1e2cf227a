// Fuzzes the CDR decoding of the ROS 2 messages a bag holds (io/cdr_messages.hpp). The first
// byte picks the message type (Image, CompressedImage, Odometry), the rest is the payload; or
// (first byte 3 mod 4) the live path of `--ros2` (ros2/live_messages.hpp, live_frame_queue.hpp):
// the rest is a sequence of messages [kind byte, 2-byte length, payload], each received as the
// live frame source receives it into a queue of depth 2, frames popped in between. Live
// contract: nothing but counted refusals; popped frames in strictly increasing stamp order, with
// dt >= 0 and finite speeds; received = popped + dropped + refused after the size/stamp checks.
// Contract: any bytes either decode to a valid message or throw InputError. Valid: a stamp's
// nanosec below 10^9 and strings free of NULs; serialised again with Fast CDR
// (tests/support/cdr_writer.hpp) it decodes to the same message; and an Image either becomes a
// cv::Mat of its height x width (decode_raw_image) or is refused with InputError. Any other
// exception, a crash or a sanitizer report is a bug.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/cdr_messages.hpp"
#include "io/frame_source.hpp"
#include "io/ros_image_decoding.hpp"
#include "ros2/live_frame_queue.hpp"
#include "ros2/live_messages.hpp"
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

void live(const std::uint8_t* data, std::size_t size) {
  ros2::InputProblems problems;
  ros2::LiveFrameQueue queue(2, (size > 0 && data[0] & 1), problems);
  std::size_t popped = 0;
  double last = -1e300;
  const auto pop_all = [&] {
    ros2::LiveFrame frame;
    while (queue.pop(frame, std::chrono::milliseconds(0))) {
      ++popped;
      const double t = frame.image.stamp.seconds();
      check(t > last);
      last = t;
      check(frame.motion.dt >= 0 && std::isfinite(frame.motion.dt));
      check(std::isfinite(frame.motion.vtrans) && std::isfinite(frame.motion.vrot));
      check(!frame.image.image.empty() && frame.image.image.depth() == CV_8U);
    }
  };
  std::size_t at = 1;
  while (at + 3 <= size) {
    const std::uint8_t kind = data[at];
    const std::size_t length =
        std::min<std::size_t>(size - at - 3, data[at + 1] | data[at + 2] << 8);
    const std::vector<std::uint8_t> bytes(data + at + 3, data + at + 3 + length);
    at += 3 + length;
    if (kind % 3 == 2)
      ros2::receive_odometry_message(bytes, queue, problems);
    else
      ros2::receive_image_message(bytes, kind % 3 == 1, queue, problems);
    pop_all();
  }
  check(popped + queue.dropped_images() <= queue.received_images());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* payload = data + 1;
  const std::size_t payload_size = size - 1;
  try {
    switch (data[0] % 4) {
      case 0:
        image(payload, payload_size);
        break;
      case 1:
        compressed_image(payload, payload_size);
        break;
      case 2:
        odometry(payload, payload_size);
        break;
      default:
        live(payload, payload_size);
        break;
    }
  } catch (const InputError&) {
    // Refused with a message: the expected outcome for most inputs.
  }
  return 0;
}
