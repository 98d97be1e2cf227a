// The Vulkan backend within device limits (engine/vulkan/): templates split into chunks that
// each fit one storage-buffer range, and dispatches split by maxComputeWorkGroupCount. Tiny
// limits forced through the environment cross many boundaries cheaply; two cases cross the real
// limits of lavapipe (65,535 workgroups; 128 MiB per storage buffer). Every result is compared
// with the reference backend: exactly for SAD, within 1e-5 relative for float kernels.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "support/template_data.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

using test::ScopedEnv;

// Limits forced down: 1000-byte buffers (one 60x10 template per chunk... a handful of smaller
// ones), 3 workgroups per dispatch, 4 invocations per workgroup.
class ForcedLimitsTest : public testing::Test {
 protected:
  ScopedEnv bytes_{"RATSLAM_VULKAN_MAX_BUFFER_BYTES", "1000"};
  ScopedEnv groups_{"RATSLAM_VULKAN_MAX_GROUPS", "3"};
  ScopedEnv local_{"RATSLAM_VULKAN_LOCAL_SIZE", "4"};
  std::unique_ptr<ComputeBackend> reference_ = create_backend(BackendKind::kReference);
};

TEST_F(ForcedLimitsTest, SadMatchAndSimilarityEqualTheReferenceAcrossChunks) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  const auto d = vulkan_diagnostics(*backend);
  ASSERT_EQ(d->max_buffer_bytes, 1000u);
  ASSERT_EQ(d->max_groups, 3u);
  ASSERT_EQ(d->local_size, 4u);

  std::mt19937 rng(7767517);
  for (const SadShape& shape :
       {test::sad_shape(17, 3, 2, 2, false), test::sad_shape(9, 2, 0, 1, true),
        test::sad_shape(60, 10, 5, 1, false)}) {
    SCOPED_TRACE(testing::Message() << shape.width << "x" << shape.height);
    const std::size_t bytes = test::template_bytes(shape);
    auto want = reference_->create_sad_store(shape);
    auto got = backend->create_sad_store(shape);
    const std::size_t n = 127;
    const auto pixels = test::drifting_templates(shape, n, rng);
    for (std::size_t first = 0; first < n; first += 10) {  // batches straddle chunk ends
      const std::size_t count = std::min<std::size_t>(10, n - first);
      want->append(pixels.data() + first * bytes, count);
      got->append(pixels.data() + first * bytes, count);
    }
    const int o = shape.offset_count() / 2 * shape.step;
    test::expect_same_sad(*want, *got, test::planted_query(shape, &pixels[77 * bytes], o, 3, rng));
    test::expect_same_sad(*want, *got, test::noise_pixels(bytes, rng));
    SadQuery filtered;
    filtered.max_sum_difference = 40 * bytes;
    test::expect_same_sad(*want, *got, test::noise_pixels(bytes, rng, 60, 200), filtered);

    const std::size_t m = 5;
    const auto queries = test::noise_pixels(m * bytes, rng);
    std::vector<std::uint32_t> want_matrix(m * n), got_matrix(m * n, 0);
    want->similarity(queries.data(), m, want_matrix.data());
    got->similarity(queries.data(), m, got_matrix.data());
    EXPECT_EQ(want_matrix, got_matrix);

    // Read back from the device across chunk ends: the appended pixels.
    std::vector<std::uint8_t> back((n - 3) * bytes);
    got->read(3, n - 3, back.data());
    EXPECT_TRUE(std::equal(back.begin(), back.end(), pixels.begin() + 3 * bytes));

    // Stretches across chunk ends, 177 entries: more than one 125-entry batch of the list
    // (1000-byte buffers / 8 bytes a result), each batch one dispatch per chunk it touches.
    const StoreRange ranges[3] = {{0, n}, {3, 47}, {120, 3}};
    std::vector<std::uint32_t> stretches(n + 50);
    got->min_sads(queries.data(), ranges, 3, stretches.data());
    std::size_t at = 0;
    for (const StoreRange& r : ranges)
      for (std::size_t i = 0; i < r.count; ++i, ++at)
        ASSERT_EQ(stretches[at], want_matrix[r.first + i]) << "template " << r.first + i;

    // A list across chunk ends (match_among: one dispatch per chunk).
    std::vector<std::uint32_t> ids;
    for (std::uint32_t t = 0; t < n; ++t)
      if (t % 7 < 4 || t == 77) ids.push_back(t);
    const auto query = test::planted_query(shape, &pixels[77 * bytes], o, 3, rng);
    const SadMatch a = want->match_among(query.data(), {}, ids.data(), ids.size());
    const SadMatch b = got->match_among(query.data(), {}, ids.data(), ids.size());
    EXPECT_EQ(b.template_index, a.template_index);
    EXPECT_EQ(b.offset, a.offset);
    EXPECT_EQ(b.sad, a.sad);
    EXPECT_EQ(b.templates_read, a.templates_read);
  }
  test::expect_validation_clean(*backend);
}

TEST_F(ForcedLimitsTest, GistDistanceEqualsTheReferenceAcrossChunks) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  const std::size_t dimension = 24;  // 96 bytes: 10 vectors per chunk
  auto want = reference_->create_gist_store(dimension);
  auto got = backend->create_gist_store(dimension);
  std::vector<float> vectors(203 * dimension);
  for (float& v : vectors) v = value(rng);
  want->append(vectors.data(), 203);
  got->append(vectors.data(), 203);
  std::vector<float> moved(vectors.begin() + 5 * dimension, vectors.begin() + 6 * dimension);
  for (std::size_t index : {0, 9, 10, 150, 202}) {  // first, last, across chunk ends
    want->update(index, moved.data());
    got->update(index, moved.data());
  }
  for (std::size_t index : {0, 9, 10, 150, 202})
    std::copy(moved.begin(), moved.end(), vectors.begin() + index * dimension);
  std::vector<float> back(203 * dimension);
  got->read(0, 203, back.data());  // across chunk ends, the updates included
  EXPECT_EQ(back, vectors);
  std::vector<float> query(vectors.begin() + 150 * dimension, vectors.begin() + 151 * dimension);
  query[3] += 0.01f;
  std::vector<float> want_distances, got_distances;
  const GistMatch w = want->match(query.data(), &want_distances);
  const GistMatch g = got->match(query.data(), &got_distances);
  EXPECT_EQ(w.index, g.index);
  EXPECT_NEAR(w.distance, g.distance, 1e-5 * w.distance + 1e-12);
  ASSERT_EQ(want_distances.size(), got_distances.size());
  for (std::size_t i = 0; i < want_distances.size(); ++i)
    ASSERT_NEAR(got_distances[i], want_distances[i], 1e-5 * want_distances[i]) << "vector " << i;
  test::expect_validation_clean(*backend);
}

TEST_F(ForcedLimitsTest, PosecellStepEqualsTheReferenceWithSlicedDispatches) {
  ScopedEnv bytes("RATSLAM_VULKAN_MAX_BUFFER_BYTES", "1000000");  // the grid is one buffer
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  PoseCellStepParams params;
  params.dim_xy = 11;  // small and odd: wraps on every side of the 7-cube
  params.dim_th = 9;
  params.excite_dim = 7;
  params.inhibit_dim = 5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  for (int i = 0; i < 343; ++i) params.excite_weights.push_back(weight(rng));  // asymmetric
  for (int i = 0; i < 125; ++i) params.inhibit_weights.push_back(0.01 * weight(rng));
  params.global_inhibition = 0.0001;
  std::vector<double> want(11 * 11 * 9, 0.0);
  for (int i = 0; i < 6; ++i) want[rng() % want.size()] = weight(rng);
  std::vector<double> got = want;
  for (int step = 0; step < 3; ++step) {
    reference_->posecell_step(want.data(), params);
    backend->posecell_step(got.data(), params);
  }
  const double peak = *std::max_element(want.begin(), want.end());
  for (std::size_t i = 0; i < want.size(); ++i)
    ASSERT_NEAR(got[i], want[i], 1e-5 * peak) << "cell " << i;
  EXPECT_GT(vulkan_diagnostics(*backend)->dispatches, 6u);  // 273 groups of 4 in slices of 3
  test::expect_validation_clean(*backend);
}

// More than 65,535 workgroups in one chunk: 70,000 templates, one invocation per workgroup.
TEST(VulkanRealLimitsTest, PastTheWorkgroupCountLimit) {
  ScopedEnv local("RATSLAM_VULKAN_LOCAL_SIZE", "1");
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  const auto d = vulkan_diagnostics(*backend);
  const std::size_t n = 70'000;
  ASSERT_GT(n, d->max_groups) << "the device allows " << d->max_groups << " workgroups";
  const SadShape shape = test::sad_shape(8, 2, 1, 1, false);
  auto reference = create_backend(BackendKind::kReference);
  auto want = reference->create_sad_store(shape);
  auto got = backend->create_sad_store(shape);
  std::mt19937 rng(70000);
  const auto pixels = test::noise_pixels(n * 16, rng);
  want->append(pixels.data(), n);
  got->append(pixels.data(), n);
  const std::uint64_t before = vulkan_diagnostics(*backend)->dispatches;
  // Plant a match past the limit: only the second dispatch slice can find it.
  test::expect_same_sad(*want, *got, test::planted_query(shape, &pixels[69'990 * 16], 2, 0, rng));
  EXPECT_EQ(got->match(test::planted_query(shape, &pixels[69'990 * 16], 2, 0, rng).data(), {})
                .template_index,
            69'990);
  EXPECT_GE(vulkan_diagnostics(*backend)->dispatches - before, 2u * 3u);
  test::expect_validation_clean(*backend);
}

// More than one storage-buffer range of templates: 140 MiB of 60x10 templates (lavapipe's
// maxStorageBufferRange is 128 MiB), so the store spans two chunks.
TEST(VulkanRealLimitsTest, PastTheStorageBufferRange) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  const auto d = vulkan_diagnostics(*backend);
  const SadShape shape = test::sad_shape(60, 10, 0, 1, false);  // one offset: the upload dominates
  const std::size_t n = (140u << 20) / 600;
  ASSERT_GT(n * 600, d->max_buffer_bytes);
  std::mt19937 rng(140);
  std::vector<std::uint8_t> pixels = test::noise_pixels(n * 600, rng);
  const std::size_t planted = n - 17;  // in the second chunk
  auto store = backend->create_sad_store(shape);
  store->append(pixels.data(), n);
  ASSERT_EQ(store->size(), n);
  const std::vector<std::uint8_t> query(pixels.begin() + planted * 600,
                                        pixels.begin() + (planted + 1) * 600);
  SadPerTemplate all;
  const SadMatch best = store->match(query.data(), {}, &all);
  EXPECT_EQ(best.template_index, static_cast<std::int64_t>(planted));
  EXPECT_EQ(best.sad, 0u);
  EXPECT_EQ(best.templates_read, n);
  // Per-template truth on both sides of the chunk boundary, by brute force.
  const std::size_t boundary = d->max_buffer_bytes / 600;
  for (std::size_t t : {std::size_t{0}, boundary - 1, boundary, boundary + 1, n - 1}) {
    std::uint32_t sad = 0;
    for (std::size_t i = 0; i < 600; ++i)
      sad += static_cast<std::uint32_t>(std::abs(int(pixels[t * 600 + i]) - int(query[i])));
    EXPECT_EQ(all.sad[t], sad) << "template " << t;
  }
  test::expect_validation_clean(*backend);
}

}  // namespace
}  // namespace ratslam::engine
