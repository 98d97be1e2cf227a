// One message from a live topic, from its CDR bytes to the frame queue: an Image or
// CompressedImage decoded to the 8-bit grey or BGR cv::Mat every frame source gives, an Odometry
// to its stamp and speeds (twist.linear.x, twist.angular.z, as the bag readers take them). A
// message that cannot be decoded is reported to `problems` by kind and goes no further. The
// decoders are io/cdr_messages.hpp and io/ros_image_decoding.hpp, shared with the bag readers;
// tests/fuzz/cdr_messages_fuzzer.cpp drives these two functions too.
#pragma once

#include <cstdint>
#include <vector>

#include "ros2/input_problems.hpp"
#include "ros2/live_frame_queue.hpp"

namespace ratslam::ros2 {

void receive_image_message(const std::vector<std::uint8_t>& bytes, bool compressed,
                           LiveFrameQueue& queue, InputProblems& problems);
void receive_odometry_message(const std::vector<std::uint8_t>& bytes, LiveFrameQueue& queue,
                              InputProblems& problems);

}  // namespace ratslam::ros2
