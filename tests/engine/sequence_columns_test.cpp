// SequenceSearch's columns straight from a store (push_sad_column, push_gist_column,
// newest_distances; engine/sequence_search_columns.cpp and engine/vulkan/distance_column.cpp):
// every backend against the reference backend's host path (the store's distances to the host,
// converted there, push_column), limits forced down so that store and search chunks cross on
// vulkan; and the Vulkan backend's TransferCounters: per frame only the query, the line table
// and the result cross, the same at two store sizes, while the host path moves the column.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"
#include "support/template_data.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

constexpr float kEnhancedTolerance = 1e-4f;  // sequence_search.hpp, vulkan (cpu: 1e-6)

// The reference's host path: what the device path must equal.
std::vector<float> host_sad_column(SadTemplateStore& store, const std::vector<std::uint8_t>& query,
                                   std::size_t n, double scale) {
  std::vector<std::uint32_t> sad(store.size());
  store.similarity(query.data(), 1, sad.data());
  std::vector<float> column(n);
  for (std::size_t i = 0; i < n; ++i) column[i] = static_cast<float>(sad[i] * scale);
  return column;
}

// Templates drifting along a route: query t is template t's look with noise, so a sequence of
// queries walks the stored route (a planted diagonal).
struct Route {
  SadShape shape = test::sad_shape(32, 16, 2, 1, false);
  std::vector<std::uint8_t> templates;
  std::size_t count = 0;
};

Route make_route(std::size_t count, std::mt19937& rng) {
  Route r;
  r.count = count;
  r.templates = test::drifting_templates(r.shape, count, rng);
  return r;
}

std::vector<std::uint8_t> query_near(const Route& r, std::size_t t, std::mt19937& rng) {
  const std::size_t bytes = test::template_bytes(r.shape);
  return test::planted_query(r.shape, &r.templates[t * bytes], r.shape.shift, 4, rng);
}

// Pushes `pushes` queries near templates first, first + 1, ... through both paths and compares
// the enhanced columns, the distances and the searches. n_of(t): entries of push t.
void expect_sad_paths_agree(ComputeBackend& backend, ComputeBackend& reference, const Route& r,
                            std::size_t first, int pushes, float tolerance,
                            std::size_t (*n_of)(std::size_t, int)) {
  const double scale = 1.0 / (255.0 * r.shape.compared_pixels());
  auto got_store = backend.create_sad_store(r.shape);
  auto want_store = reference.create_sad_store(r.shape);
  got_store->append(r.templates.data(), r.count);
  want_store->append(r.templates.data(), r.count);
  SequenceSearchParams params;
  params.length = 5;
  auto got = backend.create_sequence_search(params);
  auto want = reference.create_sequence_search(params);
  std::mt19937 rng(11);
  for (int t = 0; t < pushes; ++t) {
    const std::size_t n = n_of(r.count, t);
    const auto query = query_near(r, first + static_cast<std::size_t>(t), rng);
    got->push_sad_column(*got_store, query.data(), n, scale);
    const std::vector<float> column = host_sad_column(*want_store, query, n, scale);
    want->push_column(column.data(), n);

    const std::vector<float> e_got = got->enhanced_column(), e_want = want->enhanced_column();
    ASSERT_EQ(e_got.size(), n);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_NEAR(e_got[i], e_want[i], tolerance) << "entry " << i;
    // Distances: the store's SAD converted as the host path converts it, exactly (the device's
    // own float conversion, which the enhancement reads, stays on the device).
    const std::vector<std::size_t> entries = {0, n / 3, n - 1};
    std::vector<float> distances(entries.size());
    got->newest_distances(entries.data(), entries.size(), distances.data());
    for (std::size_t k = 0; k < entries.size(); ++k)
      EXPECT_EQ(distances[k], column[entries[k]]) << "entry " << entries[k];
    if (got->columns() < static_cast<std::size_t>(params.length)) continue;
    const SequenceResult a = want->search(0, n), b = got->search(0, n);
    EXPECT_EQ(b.end, a.end) << "push " << t;  // the planted route wins by far
    EXPECT_EQ(b.end, static_cast<std::int64_t>(first + t));
    EXPECT_NEAR(b.score, a.score, params.length * tolerance);
    EXPECT_NEAR(b.second_score, a.second_score, params.length * tolerance);
  }
}

std::size_t all_entries(std::size_t count, int) { return count; }
// A restored run's columns: push t against fewer stored entries than the store holds.
std::size_t fewer_entries(std::size_t count, int t) {
  return count - 40 + static_cast<std::size_t>(t);
}

class SequenceColumnsTest : public test::BackendTest {
 protected:
  float tolerance() const {
    return is_vulkan() ? kEnhancedTolerance : GetParam() == BackendKind::kCpu ? 1e-6f : 0.0f;
  }
  void TearDown() override {
    if (backend_ && is_vulkan()) test::expect_validation_clean(*backend_);
  }
};

TEST_P(SequenceColumnsTest, SadColumnEqualsTheHostPath) {
  std::mt19937 rng(3);
  const Route r = make_route(1500, rng);
  expect_sad_paths_agree(*backend_, *reference_, r, 700, 8, tolerance(), all_entries);
}

TEST_P(SequenceColumnsTest, SadColumnAgainstTheFirstEntriesOnly) {
  std::mt19937 rng(4);
  const Route r = make_route(900, rng);
  expect_sad_paths_agree(*backend_, *reference_, r, 300, 8, tolerance(), fewer_entries);
}

TEST_P(SequenceColumnsTest, GistColumnEqualsTheHostPath) {
  std::mt19937 rng(5);
  std::normal_distribution<float> value(0.0f, 1.0f);
  const std::size_t dimension = 40, count = 1200;
  std::vector<float> vectors(count * dimension);
  for (float& v : vectors) v = value(rng);
  auto got_store = backend_->create_gist_store(dimension);
  auto want_store = reference_->create_gist_store(dimension);
  got_store->append(vectors.data(), count);
  want_store->append(vectors.data(), count);
  SequenceSearchParams params;
  params.length = 4;
  auto got = backend_->create_sequence_search(params);
  auto want = reference_->create_sequence_search(params);
  for (std::size_t t = 0; t < 6; ++t) {
    std::vector<float> query(vectors.begin() + (500 + t) * dimension,
                             vectors.begin() + (501 + t) * dimension);
    for (float& q : query) q += 0.1f * value(rng);
    got->push_gist_column(*got_store, query.data(), count);
    std::vector<float> squared;
    want_store->match(query.data(), &squared);
    for (float& d : squared) d = std::sqrt(std::max(0.0f, d));
    want->push_column(squared.data(), count);
    const std::vector<std::size_t> entries = {0, 500 + t, count - 1};
    std::vector<float> distances(entries.size());
    got->newest_distances(entries.data(), entries.size(), distances.data());
    // The squared distances agree within 1e-5 relative (gist_distance.hpp): their roots, half.
    for (std::size_t k = 0; k < entries.size(); ++k)
      EXPECT_NEAR(distances[k], squared[entries[k]], 1e-5f * squared[entries[k]]);
    const std::vector<float> e_got = got->enhanced_column(), e_want = want->enhanced_column();
    for (std::size_t i = 0; i < count; ++i)
      ASSERT_NEAR(e_got[i], e_want[i], 1e-3f) << "entry " << i;  // float L2 sums on top of e
    if (got->columns() == 4u) {
      EXPECT_EQ(got->search(0, count).end, static_cast<long long>(500 + t));
    }
  }
}

TEST_P(SequenceColumnsTest, RejectsBadEntriesAndSizes) {
  std::mt19937 rng(6);
  const Route r = make_route(50, rng);
  auto store = backend_->create_sad_store(r.shape);
  store->append(r.templates.data(), r.count);
  auto search = backend_->create_sequence_search(SequenceSearchParams{});
  const std::size_t entry = 0;
  float out = 0.0f;
  EXPECT_THROW(search->newest_distances(&entry, 1, &out), std::logic_error);  // nothing pushed
  const auto query = query_near(r, 10, rng);
  EXPECT_THROW(search->push_sad_column(*store, query.data(), 0, 1.0), std::invalid_argument);
  EXPECT_THROW(search->push_sad_column(*store, query.data(), 51, 1.0), std::invalid_argument);
  EXPECT_EQ(search->columns(), 0u);
  search->push_sad_column(*store, query.data(), 50, 1.0);
  const std::size_t beyond = 50;
  EXPECT_THROW(search->newest_distances(&beyond, 1, &out), std::out_of_range);
  // scale 1: the raw SAD of template 10 against its own planted copy.
  std::vector<std::uint32_t> sad(50);
  store->similarity(query.data(), 1, sad.data());
  const std::size_t ten = 10;
  search->newest_distances(&ten, 1, &out);
  EXPECT_EQ(out, static_cast<float>(sad[10]));
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(SequenceColumnsTest);

TEST(SequenceColumnsHostTest, ReferenceAndCpuMoveNoBytes) {
  for (BackendKind kind : {BackendKind::kReference, BackendKind::kCpu}) {
    auto backend = create_backend(kind);
    std::mt19937 rng(7);
    const Route r = make_route(100, rng);
    auto store = backend->create_sad_store(r.shape);
    store->append(r.templates.data(), r.count);
    auto search = backend->create_sequence_search(SequenceSearchParams{});
    search->push_sad_column(*store, query_near(r, 3, rng).data(), 100, 1.0);
    EXPECT_EQ(backend->transfers().host_to_device_bytes, 0u);
    EXPECT_EQ(backend->transfers().device_to_host_bytes, 0u);
  }
}

// Store and search chunks of different sizes (16 KiB buffers: 32 templates of 512 bytes per store
// chunk, a few hundred entries per search chunk), three workgroups per dispatch: every search
// chunk's raw range is converted from several store chunks.
TEST(SequenceColumnsVulkanLimitsTest, DeviceColumnsEqualTheReferenceAcrossChunks) {
  test::ScopedEnv bytes("RATSLAM_VULKAN_MAX_BUFFER_BYTES", "16384");
  test::ScopedEnv groups("RATSLAM_VULKAN_MAX_GROUPS", "3");
  test::ScopedEnv local("RATSLAM_VULKAN_LOCAL_SIZE", "16");
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  auto reference = create_backend(BackendKind::kReference);
  std::mt19937 rng(8);
  const Route r = make_route(1300, rng);
  expect_sad_paths_agree(*backend, *reference, r, 640, 7, kEnhancedTolerance, all_entries);
  expect_sad_paths_agree(*backend, *reference, r, 200, 7, kEnhancedTolerance, fewer_entries);
  test::expect_validation_clean(*backend);
}

// One online frame's traffic on vulkan: its column (on the device or through the host), the
// search of every end and the best end's distance, from the counters around it.
TransferCounters frame_bytes(ComputeBackend& backend, std::size_t n, bool device_path) {
  std::mt19937 rng(9);
  const Route r = make_route(n, rng);
  auto store = backend.create_sad_store(r.shape);
  store->append(r.templates.data(), r.count);
  SequenceSearchParams params;
  params.length = 3;  // 5 speeds: a line table of 15 offsets, 3 slots and 10 bounds (112 bytes)
  auto search = backend.create_sequence_search(params);
  std::vector<float> column(n);
  const TransferCounters before_frames = backend.transfers();
  TransferCounters last{};
  for (std::size_t t = 0; t < 3; ++t) {
    const auto query = query_near(r, n / 2 + t, rng);
    const TransferCounters before = backend.transfers();
    if (device_path) {
      search->push_sad_column(*store, query.data(), n, 1.0);
    } else {
      std::vector<std::uint32_t> sad(n);
      store->similarity(query.data(), 1, sad.data());
      for (std::size_t i = 0; i < n; ++i) column[i] = static_cast<float>(sad[i]);
      search->push_column(column.data(), n);
    }
    if (t < 2) continue;
    const SequenceResult result = search->search(0, n);
    EXPECT_EQ(result.end, static_cast<std::int64_t>(n / 2 + t));
    const std::size_t end = static_cast<std::size_t>(result.end);
    float error = 0.0f;
    search->newest_distances(&end, 1, &error);
    const TransferCounters after = backend.transfers();
    last = {after.host_to_device_bytes - before.host_to_device_bytes,
            after.device_to_host_bytes - before.device_to_host_bytes};
  }
  EXPECT_GT(backend.transfers().host_to_device_bytes, before_frames.host_to_device_bytes);
  return last;
}

TEST(SequenceColumnsVulkanTest, BytesPerFrameDoNotGrowWithTheStore) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  // Appending moves the templates (packed 512-byte images) and their 4-byte sums.
  const TransferCounters before = backend->transfers();
  std::mt19937 rng(10);
  const Route r = make_route(200, rng);
  auto store = backend->create_sad_store(r.shape);
  store->append(r.templates.data(), r.count);
  EXPECT_EQ(backend->transfers().host_to_device_bytes - before.host_to_device_bytes,
            200u * (512 + 4));
  EXPECT_EQ(backend->transfers().device_to_host_bytes, before.device_to_host_bytes);

  // Device path: up, the 512-byte query and the 112-byte line table; down, the two pairs of
  // the search's one chunk (16 bytes) and the best end's distance (4). Both sizes alike.
  for (std::size_t n : {200u, 2000u}) {
    SCOPED_TRACE(testing::Message() << "N " << n);
    const TransferCounters frame = frame_bytes(*backend, n, true);
    EXPECT_EQ(frame.host_to_device_bytes, 512u + 112u);
    EXPECT_EQ(frame.device_to_host_bytes, 16u + 4u);
  }
  // The host path moves the column both ways: its N SADs down, its N floats up.
  for (std::size_t n : {200u, 2000u}) {
    SCOPED_TRACE(testing::Message() << "N " << n);
    const TransferCounters frame = frame_bytes(*backend, n, false);
    EXPECT_EQ(frame.host_to_device_bytes, 512u + 4 * n + 112u);
    EXPECT_EQ(frame.device_to_host_bytes, 4 * n + 16u + 4u);
  }
  test::expect_validation_clean(*backend);
}

}  // namespace
}  // namespace ratslam::engine
