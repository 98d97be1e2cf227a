// What the tests of the two bag readers (io/rosbag_source, io/rosbag2_source) share: test
// images, reading a whole BagSequence, raw image rows with padding, and the expectations on the
// two bags that both suites write the same way (PNG frames around the odometry's span; raw
// mono8 / bgr8 / rgb8 frames, one per odometry interval).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/bag_sequence.hpp"

namespace ratslam::test {

//! A 40x24 image of uniform random values of `type`, the same for the same seed.
inline cv::Mat random_image(int type, unsigned seed) {
  cv::Mat image(24, 40, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

inline bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

//! Every frame of `bag`, with each frame's motion and stamp when asked for.
inline std::vector<Frame> read_all(BagSequence& bag, std::vector<Motion>* motions = nullptr,
                                   std::vector<double>* stamps = nullptr) {
  std::vector<Frame> frames;
  Frame frame;
  while (bag.next(frame)) {
    frames.push_back(frame);
    if (motions) motions->push_back(bag.motion());
    if (stamps) stamps->push_back(bag.stamp());
  }
  return frames;
}

//! Fills a raw image message (sensor_msgs/Image of either ROS) from an 8-bit cv::Mat whose
//! channels are already in `encoding`'s order; `padding` bytes (0xAB) end every row, so
//! step > width * channels.
template <typename ImageMessage>
void fill_raw_image(ImageMessage& msg, const cv::Mat& image, const std::string& encoding,
                    int padding) {
  msg.height = static_cast<std::uint32_t>(image.rows);
  msg.width = static_cast<std::uint32_t>(image.cols);
  msg.encoding = encoding;
  const int row_bytes = image.cols * static_cast<int>(image.elemSize());
  msg.step = static_cast<std::uint32_t>(row_bytes + padding);
  msg.data.assign(static_cast<std::size_t>(msg.step) * msg.height, 0xAB);
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    std::copy(row, row + row_bytes, msg.data.begin() + static_cast<std::ptrdiff_t>(y) * msg.step);
  }
}

//! The bag both suites write first: odometry every 0.5 s from 1.0 to 4.0 s (message k at
//! 1 + 0.5k with k m/s and -k/10 rad/s), and PNG frames at 0.5 (colour), 1.25 (grey), 2.0 and
//! 2.75 (colour) and 4.5 s (grey). Checks what the reader gave: the three frames inside the
//! odometry's span with their pixels, indices, names, stamps and paired motions.
inline void expect_png_frames_paired_with_odometry(BagSequence& bag, const std::string& path,
                                                   const cv::Mat& grey, const cv::Mat& colour) {
  EXPECT_TRUE(bag.compressed());
  EXPECT_EQ(bag.image_topic(), "/irat_red/camera/image/compressed");
  EXPECT_EQ(bag.odometry_messages(), 7u);
  EXPECT_EQ(bag.size(), -1);  // known only once the stamps are read
  std::vector<Motion> motions;
  std::vector<double> stamps;
  const std::vector<Frame> frames = read_all(bag, &motions, &stamps);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(bag.skipped_frames(), 2u);              // 0.5 and 4.5 lie outside the odometry
  EXPECT_TRUE(same_pixels(frames[0].image, grey));  // grey stays one channel
  EXPECT_TRUE(same_pixels(frames[1].image, colour));
  EXPECT_TRUE(same_pixels(frames[2].image, colour));
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].index, i);
  EXPECT_EQ(frames[0].name, path + ":/irat_red/camera/image/compressed#1");
  EXPECT_EQ(stamps, (std::vector<double>{1.25, 2.0, 2.75}));
  // Frame at 1.25: inside (1.0, 1.5], message 1's speeds, no duration.
  EXPECT_EQ(motions[0].dt, 0.0);
  EXPECT_EQ(motions[0].vtrans, 1.0);
  // (1.25, 2.0]: 0.25 s at 1 m/s + 0.5 s at 2 m/s = 1.25 m in 0.75 s; -0.025 - 0.1 rad.
  EXPECT_DOUBLE_EQ(motions[1].dt, 0.75);
  EXPECT_DOUBLE_EQ(motions[1].vtrans, 1.25 / 0.75);
  EXPECT_DOUBLE_EQ(motions[1].vrot, -0.125 / 0.75);
  // (2.0, 2.75]: 0.5 s at 3 m/s + 0.25 s at 4 m/s = 2.5 m in 0.75 s.
  EXPECT_DOUBLE_EQ(motions[2].vtrans, 2.5 / 0.75);
  EXPECT_DOUBLE_EQ(motions[2].vrot, -0.25 / 0.75);
}

//! The raw bag both suites write: the odometry above (under /stlucia), and raw frames at 1.5
//! (mono8), 2.0 (mono8, 3 bytes of row padding), 2.5 (bgr8), 3.0 (rgb8) and 3.5 s (rgb8, 5 bytes
//! of padding) of `grey` and `bgr` (rgb8 ones hold bgr's channels swapped). Checks that every
//! frame decodes to grey or BGR and that each frame interval holds one odometry message.
inline void expect_raw_frames_decoded_to_grey_and_bgr(BagSequence& bag, const cv::Mat& grey,
                                                      const cv::Mat& bgr) {
  EXPECT_FALSE(bag.compressed());
  std::vector<Motion> motions;
  const std::vector<Frame> frames = read_all(bag, &motions);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_TRUE(same_pixels(frames[0].image, grey));
  EXPECT_TRUE(same_pixels(frames[1].image, grey));
  EXPECT_TRUE(same_pixels(frames[2].image, bgr));
  EXPECT_TRUE(same_pixels(frames[3].image, bgr));  // rgb8 swapped into BGR
  EXPECT_TRUE(same_pixels(frames[4].image, bgr));
  // One odometry message per frame interval: its speeds exactly (message k at 1 + 0.5k).
  for (std::size_t i = 1; i < motions.size(); ++i) {
    const double k = 1.0 + static_cast<double>(i);
    EXPECT_EQ(motions[i].vtrans, k);
    EXPECT_EQ(motions[i].vrot, -k / 10.0);
    EXPECT_EQ(motions[i].dt, 0.5);
  }
}

}  // namespace ratslam::test
