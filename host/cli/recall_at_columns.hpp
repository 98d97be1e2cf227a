// The Recall@N columns `ratslam eval` and `ratslam match` print after their table's figures.
#pragma once

#include <cstddef>
#include <cstdio>
#include <vector>

#include "eval/recall_at_n.hpp"

namespace ratslam::cli {

//! One " %7.3f" column per N; "-" in each of `count` columns when the front end does not rank.
inline void print_recall_at_n(const std::vector<eval::RecallAtN>& recall, std::size_t count) {
  if (recall.empty()) {
    for (std::size_t i = 0; i < count; ++i) std::printf(" %7s", "-");
    return;
  }
  for (const eval::RecallAtN& r : recall) std::printf(" %7.3f", r.recall());
}

}  // namespace ratslam::cli
