// A generated place look for the sequence tests: look k is a 64x32 grey image of 4 x 8 blocks,
// the same for every place showing it; each (lap, place) adds its own small noise so that laps
// are not pixel-identical. A route whose places pick from a few looks has single frames that
// repeat all along it and runs of places that do not.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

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

//! Places per lap of the two-lap route of the sequence view cells' tests.
inline constexpr int kTwoLapPlaces = 120;

//! The look of each of its places: a random walk over 16 looks, so every place has ~7 exact
//! twins along the route while runs of several places are unique.
inline std::vector<int> two_lap_place_looks() {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 15);
  std::vector<int> looks(kTwoLapPlaces);
  for (int& l : looks) l = pick(rng);
  return looks;
}

//! Two laps of the route (or of its first `places` places), lap 1 after lap 0.
inline std::vector<cv::Mat> two_lap_frames(int places = kTwoLapPlaces) {
  const std::vector<int> looks = two_lap_place_looks();
  std::vector<cv::Mat> frames;
  for (int lap = 0; lap < 2; ++lap)
    for (int p = 0; p < places; ++p) frames.push_back(block_look_frame(looks[p], lap, p));
  return frames;
}

}  // namespace ratslam::test
