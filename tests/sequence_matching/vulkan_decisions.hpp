// Shared by sequence_view_cells_test.cpp and indexed_sequence_search_test.cpp: the Vulkan
// backend (skip without a device, fail in CI), and one frame's outcome on vulkan against cpu's.
// Vulkan enhances in float (sequence_search.hpp): scores within L * 1e-4 of cpu's, uniqueness
// within 2e-4; everything decided from them the same; the match error within a float rounding
// (the same SAD, converted on the host or on the device).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "ratslam/engine/backend.hpp"
#include "sequence_matching/sequence_view_cells.hpp"
#include "support/running_in_ci.hpp"

namespace ratslam::test {

//! The Vulkan backend, or null with *why set (the caller skips, or fails in CI).
inline std::shared_ptr<engine::ComputeBackend> vulkan_backend(std::string* why) {
  try {
    return engine::create_backend(engine::BackendKind::kVulkan);
  } catch (const engine::BackendUnavailable& e) {
    *why = e.what();
    return nullptr;
  }
}

#define RATSLAM_SEQUENCE_VULKAN_OR_SKIP(var)                                  \
  std::string var##_why;                                                      \
  const auto var = ::ratslam::test::vulkan_backend(&var##_why);               \
  if (!var) {                                                                 \
    if (::ratslam::test::running_in_ci()) FAIL() << "CI=true: " << var##_why; \
    GTEST_SKIP() << "no Vulkan device: " << var##_why;                        \
  }

inline void expect_decided_alike(const sequence_matching::SequenceDecision& want,
                                 const sequence_matching::SequenceDecision& got, int length,
                                 int frame) {
  EXPECT_EQ(got.searched, want.searched) << "frame " << frame;
  EXPECT_EQ(got.end, want.end) << "frame " << frame;
  EXPECT_EQ(got.recognised, want.recognised) << "frame " << frame;
  EXPECT_EQ(got.has_second, want.has_second) << "frame " << frame;
  EXPECT_NEAR(got.score, want.score, length * 1e-4) << "frame " << frame;
  EXPECT_NEAR(got.uniqueness, want.uniqueness, 2e-4) << "frame " << frame;
}

inline void expect_matched_alike(const ViewMatch& want, const ViewMatch& got, int frame) {
  EXPECT_EQ(got.id, want.id) << "frame " << frame;
  EXPECT_EQ(got.frame, want.frame) << "frame " << frame;
  EXPECT_EQ(got.sequence, want.sequence) << "frame " << frame;
  EXPECT_EQ(got.relative_rad, want.relative_rad) << "frame " << frame;
  if (std::isinf(want.error))  // the first frame: nothing to match
    EXPECT_EQ(got.error, want.error) << "frame " << frame;
  else
    EXPECT_NEAR(got.error, want.error, 1e-6 * want.error) << "frame " << frame;
}

}  // namespace ratslam::test
