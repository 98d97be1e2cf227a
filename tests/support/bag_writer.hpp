// Writing small ROS 1 bags for the tests, with the same rosbag_storage library and the real
// sensor_msgs / nav_msgs types the reader uses (tests link ratslam_rosbag_deps).
#pragma once

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "support/bag_test_support.hpp"

namespace ratslam::test {

inline std_msgs::Header stamped(double seconds) {
  std_msgs::Header header;
  header.stamp = ros::Time(seconds);
  return header;
}

//! An image encoded with cv::imencode (".png" or ".jpg") as a CompressedImage.
inline sensor_msgs::CompressedImage compressed_image(double stamp, const cv::Mat& image,
                                                     const std::string& extension) {
  sensor_msgs::CompressedImage msg;
  msg.header = stamped(stamp);
  msg.format = extension == ".png" ? "png" : "jpeg";
  std::vector<std::uint8_t> bytes;
  cv::imencode(extension, image, bytes);
  msg.data = bytes;
  return msg;
}

//! A raw Image of an 8-bit cv::Mat whose channels are already in `encoding`'s order; `padding`
//! extra bytes end every row (step > width * channels).
inline sensor_msgs::Image raw_image(double stamp, const cv::Mat& image, const std::string& encoding,
                                    int padding = 0) {
  sensor_msgs::Image msg;
  msg.header = stamped(stamp);
  fill_raw_image(msg, image, encoding, padding);
  return msg;
}

inline nav_msgs::Odometry odometry(double stamp, double vtrans, double vrot) {
  nav_msgs::Odometry msg;
  msg.header = stamped(stamp);
  msg.twist.twist.linear.x = vtrans;
  msg.twist.twist.angular.z = vrot;
  // Fields the reader must ignore hold something else.
  msg.twist.twist.linear.y = 99.0;
  msg.twist.twist.angular.x = -99.0;
  msg.pose.pose.position.x = 12.0;
  return msg;
}

//! Writes a message at bag (receive) time `stamp`, the order rosbag plays them back in.
template <typename Message>
void write(rosbag::Bag& bag, const std::string& topic, const Message& msg) {
  bag.write(topic, msg.header.stamp, msg);
}

}  // namespace ratslam::test
