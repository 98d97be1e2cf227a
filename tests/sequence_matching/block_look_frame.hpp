// A generated place look for the sequence tests: look k is a 64x32 grey image of 4 x 8 blocks,
// the same for every place showing it; each (lap, place) adds its own small noise so that laps
// are not pixel-identical. A route whose places pick from a few looks has single frames that
// repeat all along it and runs of places that do not.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>

namespace ratslam::test {

inline cv::Mat block_look_frame(int look, int lap, int place) {
  std::mt19937 blocks(100 + look);
  std::mt19937 noise(1000 * lap + place);
  std::uniform_int_distribution<int> level(30, 220), jitter(-4, 4);
  cv::Mat image(32, 64, CV_8UC1);
  for (int by = 0; by < 4; ++by)
    for (int bx = 0; bx < 8; ++bx) {
      const int v = level(blocks);
      for (int y = by * 8; y < by * 8 + 8; ++y)
        for (int x = bx * 8; x < bx * 8 + 8; ++x)
          image.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(v + jitter(noise));
    }
  return image;
}

}  // namespace ratslam::test
