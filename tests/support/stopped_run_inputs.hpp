// write_stopped_run_inputs: the inputs of a "stopped, then resumed" map-store test from a
// generated route: image lists of all frames and of the first `stop_after` frames, and the
// odometry CSV cut to those frames (header and their rows), so a first run ends there as a
// stopped run would and a --resume run continues over the whole list.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/temp_dir.hpp"
#include "support/text_file.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::test {

//! Writes dir/all.txt, dir/first.txt and dir/first.csv; returns the route's images in order.
inline std::vector<std::string> write_stopped_run_inputs(const DemoRoute& route,
                                                         std::size_t stop_after,
                                                         const TempDir& dir) {
  std::vector<std::string> images;
  for (const auto& entry : std::filesystem::directory_iterator(route.image_dir))
    images.push_back(entry.path().string());
  std::sort(images.begin(), images.end());
  std::ofstream all(dir.str("all.txt")), first(dir.str("first.txt"));
  for (std::size_t i = 0; i < images.size(); ++i) {
    all << images[i] << '\n';
    if (i < stop_after) first << images[i] << '\n';
  }
  const std::vector<std::string> odometry = lines_of(read_text(route.odometry_csv));
  std::ofstream first_odometry(dir.str("first.csv"));
  for (std::size_t i = 0; i <= stop_after && i < odometry.size(); ++i)
    first_odometry << odometry[i] << '\n';
  return images;
}

}  // namespace ratslam::test
