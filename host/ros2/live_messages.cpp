#include "ros2/live_messages.hpp"

#include "io/cdr_messages.hpp"
#include "io/frame_source.hpp"
#include "io/ros_image_decoding.hpp"

namespace ratslam::ros2 {

void receive_image_message(const std::vector<std::uint8_t>& bytes, bool compressed,
                           LiveFrameQueue& queue, InputProblems& problems) {
  LiveImage image;
  // Two steps, two kinds: the CDR layout (undecodable), then the pixels (image_encoding).
  RosImage raw;
  RosCompressedImage packed;
  try {
    if (compressed) {
      packed = decode_cdr_compressed_image(bytes.data(), bytes.size(), "compressed image message");
      image.stamp = packed.header.stamp;
    } else {
      raw = decode_cdr_image(bytes.data(), bytes.size(), "image message");
      image.stamp = raw.header.stamp;
    }
  } catch (const InputError& e) {
    problems.report(InputProblem::kUndecodable, e.what());
    return;
  }
  try {
    image.image = compressed ? decode_compressed_image(packed.data.data(), packed.data.size(),
                                                       packed.format, "compressed image message")
                             : decode_raw_image({raw.height, raw.width, raw.encoding, raw.step},
                                                raw.data.data(), raw.data.size(), "image message");
  } catch (const InputError& e) {
    problems.report(InputProblem::kImageEncoding, e.what());
    return;
  }
  queue.push_image(std::move(image));
}

void receive_odometry_message(const std::vector<std::uint8_t>& bytes, LiveFrameQueue& queue,
                              InputProblems& problems) {
  RosOdometry msg;
  try {
    msg = decode_cdr_odometry(bytes.data(), bytes.size(), "odometry message");
  } catch (const InputError& e) {
    problems.report(InputProblem::kUndecodable, e.what());
    return;
  }
  queue.push_odometry(msg.header.stamp, msg.linear.x, msg.angular.z);
}

}  // namespace ratslam::ros2
