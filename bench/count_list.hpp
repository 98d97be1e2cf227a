// The benchmarks' comma-separated counts ("10000,100000,1000000": checkpoints, sizes).
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace ratslam::bench {

inline std::vector<std::size_t> parse_count_list(const char* text) {
  std::vector<std::size_t> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stoul(item));
  return values;
}

}  // namespace ratslam::bench
