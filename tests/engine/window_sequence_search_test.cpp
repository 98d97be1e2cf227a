// The windowed sequence search on vulkan (window_sequence_search.hpp,
// engine/vulkan/window_sequence_search.cpp): its window scores against the reference backend's
// exhaustive search over the whole columns (the same definitions: the enhancement truncated at
// each column's length, lines valid within it), its best and second end against those scores
// restricted to the windows, its SAD at the best end against the store's; with limits forced
// down so that store chunks end inside the windows; and the bytes a search moves: the same at
// two store sizes, the query and the tables up, 20 bytes back.
#include "ratslam/engine/window_sequence_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/template_data.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

using test::ScopedEnv;

constexpr float kEnhancedTolerance = 1e-4f;  // sequence_search.hpp, vulkan

SequenceSearchParams window_params() {
  SequenceSearchParams p;
  p.length = 5;
  p.enhancement_radius = 4;
  p.uniqueness_radius = 3;
  return p;
}

struct Pushed {
  std::vector<std::vector<std::uint8_t>> queries;
  std::vector<std::size_t> lengths;  // the n each was compared with, oldest first
};

// L queries near templates first, first + 1, ... (a planted route), the oldest compared with
// n - L + 1 templates and each later one with one more, as an online run pushes them.
Pushed route_queries(const SadShape& shape, const std::vector<std::uint8_t>& templates,
                     std::size_t n, std::size_t first, int length, std::mt19937& rng) {
  Pushed p;
  const std::size_t bytes = test::template_bytes(shape);
  for (int q = 0; q < length; ++q) {
    p.queries.push_back(test::planted_query(
        shape, &templates[(first + static_cast<std::size_t>(q)) * bytes], shape.shift, 4, rng));
    p.lengths.push_back(n - static_cast<std::size_t>(length - 1 - q));
  }
  return p;
}

void expect_windows_score_as_the_reference(ComputeBackend& vulkan, std::size_t n,
                                           const std::vector<SequenceWindow>& windows) {
  std::mt19937 rng(23);
  const SadShape shape = test::sad_shape(32, 16, 2, 1, false);
  const std::vector<std::uint8_t> templates = test::drifting_templates(shape, n, rng);
  const SequenceSearchParams params = window_params();
  const Pushed pushed = route_queries(shape, templates, n, n / 2, params.length, rng);
  const double scale = 1.0 / (255.0 * shape.compared_pixels());

  auto reference = create_backend(BackendKind::kReference);
  auto ref_store = reference->create_sad_store(shape);
  ref_store->append(templates.data(), n);
  auto exhaustive = reference->create_sequence_search(params);
  auto got_store = vulkan.create_sad_store(shape);
  got_store->append(templates.data(), n);
  auto windowed = vulkan.create_window_sequence_search(*got_store, params);
  ASSERT_NE(windowed, nullptr);
  for (std::size_t q = 0; q < pushed.queries.size(); ++q) {
    exhaustive->push_sad_column(*ref_store, pushed.queries[q].data(), pushed.lengths[q], scale);
    windowed->push_query(pushed.queries[q].data(), pushed.lengths[q]);
  }
  ASSERT_EQ(windowed->queries(), static_cast<std::size_t>(params.length));
  std::vector<float> all;
  exhaustive->search(0, pushed.lengths.back(), &all);
  std::vector<float> got;
  const WindowSearchResult r = windowed->search(windows.data(), windows.size(), scale, &got);

  // The reference's scores over the windows, and their best and second end by the rule.
  std::vector<std::pair<std::size_t, float>> want;
  for (const SequenceWindow& w : windows)
    for (std::size_t j = w.begin; j < w.end; ++j) want.emplace_back(j, all[j]);
  ASSERT_EQ(got.size(), want.size());
  int finite = 0;
  for (std::size_t e = 0; e < want.size(); ++e) {
    if (std::isinf(want[e].second)) {
      EXPECT_TRUE(std::isinf(got[e])) << "end " << want[e].first;
      continue;
    }
    ++finite;
    EXPECT_NEAR(got[e], want[e].second, params.length * kEnhancedTolerance)
        << "end " << want[e].first;
  }
  EXPECT_GT(finite, 10);
  std::size_t best = 0;
  for (std::size_t e = 1; e < want.size(); ++e)
    if (want[e].second < want[best].second) best = e;
  float second = std::numeric_limits<float>::infinity();
  std::int64_t second_end = -1;
  for (const auto& [j, s] : want)
    if (std::abs(static_cast<long long>(j) - static_cast<long long>(want[best].first)) >
            params.uniqueness_radius &&
        s < second) {
      second = s;
      second_end = static_cast<std::int64_t>(j);
    }
  // The planted route ends at the newest query's template, far ahead of any runner-up.
  EXPECT_EQ(want[best].first, n / 2 + static_cast<std::size_t>(params.length) - 1);
  EXPECT_EQ(r.result.end, static_cast<std::int64_t>(want[best].first));
  EXPECT_NEAR(r.result.score, want[best].second, params.length * kEnhancedTolerance);
  EXPECT_EQ(r.result.second_end, second_end);
  EXPECT_NEAR(r.result.second_score, second, params.length * kEnhancedTolerance);
  std::vector<std::uint32_t> sads(n);
  ref_store->similarity(pushed.queries.back().data(), 1, sads.data());
  EXPECT_EQ(r.sad_at_end, sads[want[best].first]);
}

// Windows at the column's start (lines truncated there), around the planted end, a single end,
// and up to the newest query's length (the older columns end earlier there).
std::vector<SequenceWindow> windows_for(std::size_t n) {
  return {{0, 9}, {40, 41}, {n / 2 - 5, n / 2 + 12}, {n / 2 + 14, n / 2 + 30}, {n - 12, n}};
}

TEST(WindowSequenceSearchVulkanTest, ScoresTheWindowsAsTheExhaustiveReference) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(vulkan, options);
  expect_windows_score_as_the_reference(*vulkan, 300, windows_for(300));
  test::expect_validation_clean(*vulkan);
}

// 16 KiB buffers: 32 templates of 512 bytes a store chunk, so the windows' segments are cut at
// chunk ends into several dispatches; three workgroups of four a dispatch slice.
TEST(WindowSequenceSearchVulkanTest, ScoresTheWindowsAcrossStoreChunks) {
  ScopedEnv bytes("RATSLAM_VULKAN_MAX_BUFFER_BYTES", "16384");
  ScopedEnv groups("RATSLAM_VULKAN_MAX_GROUPS", "3");
  ScopedEnv local("RATSLAM_VULKAN_LOCAL_SIZE", "4");
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(vulkan, options);
  expect_windows_score_as_the_reference(*vulkan, 300, windows_for(300));
  test::expect_validation_clean(*vulkan);
}

TEST(WindowSequenceSearchVulkanTest, RefusesBadWindowsAndEarlySearches) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(vulkan, options);
  std::mt19937 rng(5);
  const SadShape shape = test::sad_shape(32, 16, 2, 1, false);
  const std::vector<std::uint8_t> templates = test::drifting_templates(shape, 50, rng);
  auto store = vulkan->create_sad_store(shape);
  store->append(templates.data(), 50);
  auto windowed = vulkan->create_window_sequence_search(*store, window_params());
  const SequenceWindow ok{0, 10};
  EXPECT_THROW(windowed->search(&ok, 1, 0.01), std::logic_error);  // no queries yet
  EXPECT_THROW(windowed->push_query(templates.data(), 51), std::invalid_argument);
  EXPECT_THROW(windowed->push_query(templates.data(), 0), std::invalid_argument);
  for (int q = 0; q < 5; ++q) windowed->push_query(templates.data(), 40);
  const std::vector<SequenceWindow> beyond{{30, 41}}, overlapping{{0, 10}, {9, 12}}, empty{{4, 4}};
  EXPECT_THROW(windowed->search(beyond.data(), 1, 0.01), std::invalid_argument);
  EXPECT_THROW(windowed->search(overlapping.data(), 2, 0.01), std::invalid_argument);
  EXPECT_THROW(windowed->search(empty.data(), 1, 0.01), std::invalid_argument);
  EXPECT_THROW(windowed->search(&ok, 1, std::nan("")), std::invalid_argument);
  EXPECT_EQ(windowed->search(&ok, 1, 0.01).result.end >= 0, true);
  windowed->clear();
  EXPECT_EQ(windowed->queries(), 0u);
  // Not the backend's own store: no windowed search (the host computes the windows).
  auto cpu = create_backend(BackendKind::kCpu);
  auto cpu_store = cpu->create_sad_store(shape);
  EXPECT_EQ(vulkan->create_window_sequence_search(*cpu_store, window_params()), nullptr);
  EXPECT_EQ(cpu->create_window_sequence_search(*cpu_store, window_params()), nullptr);
}

// A frame's search: up the newest query (512 bytes packed), the tables (4 bytes a column, 12 a
// segment and a window) and the store's stretch table (8 bytes a segment: no chunk ends here);
// back the 20-byte result. The same at 2,000 and 20,000 stored templates.
TEST(WindowSequenceSearchVulkanTest, BytesPerSearchDoNotGrowWithTheStore) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(vulkan, options);
  const SequenceSearchParams params = window_params();
  std::vector<TransferCounters> per_size;
  for (std::size_t n : {2000u, 20000u}) {
    std::mt19937 rng(8);
    const SadShape shape = test::sad_shape(32, 16, 2, 1, false);
    const std::vector<std::uint8_t> templates = test::drifting_templates(shape, n, rng);
    auto store = vulkan->create_sad_store(shape);
    store->append(templates.data(), n);
    auto windowed = vulkan->create_window_sequence_search(*store, params);
    const Pushed pushed = route_queries(shape, templates, n, 500, params.length + 1, rng);
    for (int q = 0; q < params.length; ++q)
      windowed->push_query(pushed.queries[static_cast<std::size_t>(q)].data(), pushed.lengths[q]);
    // Three windows near the route, far apart: three segments.
    const std::vector<SequenceWindow> windows{{100, 141}, {480, 521}, {1200, 1241}};
    windowed->search(windows.data(), windows.size(), 0.001);
    const TransferCounters before = vulkan->transfers();
    windowed->push_query(pushed.queries.back().data(), pushed.lengths.back());
    const WindowSearchResult r = windowed->search(windows.data(), windows.size(), 0.001);
    EXPECT_EQ(r.result.end, 505);
    const TransferCounters after = vulkan->transfers();
    per_size.push_back({after.host_to_device_bytes - before.host_to_device_bytes,
                        after.device_to_host_bytes - before.device_to_host_bytes});
  }
  const std::uint64_t tables = 4 * (5 + 3 * 3 + 3 * 3);
  EXPECT_EQ(per_size[0].host_to_device_bytes, 512u + tables + 8 * 3);
  EXPECT_EQ(per_size[0].device_to_host_bytes, 20u);
  EXPECT_EQ(per_size[1].host_to_device_bytes, per_size[0].host_to_device_bytes);
  EXPECT_EQ(per_size[1].device_to_host_bytes, per_size[0].device_to_host_bytes);
}

}  // namespace
}  // namespace ratslam::engine
