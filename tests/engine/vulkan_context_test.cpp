// The Vulkan backend's context (engine/vulkan/context.cpp) and buffers (buffer.cpp): device
// selection and its overrides, the GPU-only rule of --backend auto, the validation layer after
// every kernel, and template buffers that grow without losing what they hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "ratslam/engine/vulkan_device_name.hpp"
#include "support/expect_error.hpp"
#include "support/template_data.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

using test::ScopedEnv;

PoseCellStepParams posecell_params(int dim_xy, int dim_th) {
  PoseCellStepParams p;
  p.dim_xy = dim_xy;
  p.dim_th = dim_th;
  p.excite_dim = 7;
  p.inhibit_dim = 5;
  const auto gaussian = [](int side, double sigma) {
    std::vector<double> w;
    const int r = side / 2;
    for (int z = -r; z <= r; ++z)
      for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) w.push_back(std::exp(-(x * x + y * y + z * z) / sigma));
    return w;
  };
  p.excite_weights = gaussian(7, 2.0);
  p.inhibit_weights = gaussian(5, 1.5);
  for (double& w : p.inhibit_weights) w *= 0.08;
  p.global_inhibition = 0.00002;
  return p;
}

TEST(VulkanContextTest, PicksLavapipeByNameSubstringAndByIndex) {
  BackendOptions by_name;
  by_name.vulkan_device = "LLVMpipe";  // case-insensitive substring
  RATSLAM_VULKAN_OR_SKIP(backend, by_name);
  EXPECT_EQ(backend->kind(), BackendKind::kVulkan);
  EXPECT_EQ(backend->name().rfind("vulkan (llvmpipe", 0), 0u) << backend->name();

  BackendOptions by_index;
  by_index.vulkan_device = "0";
  RATSLAM_VULKAN_OR_SKIP(first, by_index);
  EXPECT_EQ(first->name().rfind("vulkan (", 0), 0u) << first->name();
}

TEST(VulkanContextTest, UnknownDeviceIsUnavailableAndNamed) {
  {
    BackendOptions probe;
    RATSLAM_VULKAN_OR_SKIP(any, probe);  // only meaningful where some device exists
  }
  BackendOptions options;
  options.vulkan_device = "no-such-gpu";
  test::expect_error_mentioning<BackendUnavailable>(
      [&] { create_backend(BackendKind::kVulkan, options); }, {"no-such-gpu", "available"});
  options.vulkan_device = "99";
  test::expect_error_mentioning<BackendUnavailable>(
      [&] { create_backend(BackendKind::kVulkan, options); }, {"'99'"});
}

TEST(VulkanContextTest, EnvironmentOverrideAppliesUnlessTheOptionIsSet) {
  {
    BackendOptions probe;
    RATSLAM_VULKAN_OR_SKIP(any, probe);
  }
  ScopedEnv env("RATSLAM_VULKAN_DEVICE", "env-named-device");
  test::expect_error_mentioning<BackendUnavailable>([] { create_backend(BackendKind::kVulkan); },
                                                    {"env-named-device"});
  BackendOptions options;
  options.vulkan_device = "llvmpipe";
  RATSLAM_VULKAN_OR_SKIP(backend, options);  // the option wins over the environment
}

// A device the user named must exist under --backend auto too: falling back to the cpu backend
// would hide the typo (or a stale RATSLAM_VULKAN_DEVICE). Needs no device: with none, the
// named one is missing all the more.
TEST(VulkanContextTest, AutoRefusesANamedDeviceThatIsNotThere) {
  BackendOptions options;
  options.vulkan_device = "no-such-gpu";
  test::expect_error_mentioning<BackendUnavailable>(
      [&] { create_backend(BackendKind::kAuto, options); }, {"no-such-gpu", "--device"});
  ScopedEnv env("RATSLAM_VULKAN_DEVICE", "stale-gpu");
  test::expect_error_mentioning<BackendUnavailable>([] { create_backend(BackendKind::kAuto); },
                                                    {"stale-gpu", "RATSLAM_VULKAN_DEVICE"});
  EXPECT_EQ(named_vulkan_device({}), "stale-gpu");
  // Where devices exist, the message lists them.
  BackendOptions probe;
  probe.vulkan_device = "0";
  try {
    create_backend(BackendKind::kVulkan, probe);
  } catch (const BackendUnavailable&) {
    return;  // no device at all: nothing to list
  }
  test::expect_error_mentioning<BackendUnavailable>(
      [&] { create_backend(BackendKind::kAuto, options); }, {"no-such-gpu", "available: 0: "});
}

TEST(VulkanContextTest, AutoTakesOnlyARealGpu) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  const bool cpu_device = backend->name().find("llvmpipe") != std::string::npos;
  if (!cpu_device) GTEST_SKIP() << "a GPU is present: " << backend->name();
  // On a machine whose only device is lavapipe, auto falls back to the cpu backend.
  EXPECT_EQ(create_backend(BackendKind::kAuto)->kind(), BackendKind::kCpu);
}

TEST(VulkanContextTest, ReportsDeviceLimits) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  const auto d = vulkan_diagnostics(*backend);
  ASSERT_TRUE(d.has_value());
  EXPECT_FALSE(vulkan_diagnostics(*create_backend(BackendKind::kReference)).has_value());
  // The device's limits are at least what Vulkan 1.1 guarantees every implementation
  // (maxStorageBufferRange 2^27, maxMemoryAllocationSize 2^30, maxComputeWorkGroupCount 65535)...
  EXPECT_GE(d->device_storage_range, std::uint64_t{1} << 27);
  EXPECT_GE(d->device_max_allocation, std::uint64_t{1} << 30);
  EXPECT_GE(d->device_max_group_count_x, 65535u);
  // ...and, without the RATSLAM_VULKAN_* overrides, the effective ones are exactly the rule of
  // context.cpp: one buffer within both the range and one allocation, groups within x and y,
  // the kernels' workgroup of 64 (every device allows 128 invocations).
  if (!std::getenv("RATSLAM_VULKAN_MAX_BUFFER_BYTES")) {
    EXPECT_EQ(d->max_buffer_bytes, std::min(d->device_storage_range, d->device_max_allocation));
  }
  if (!std::getenv("RATSLAM_VULKAN_MAX_GROUPS")) {
    EXPECT_LE(d->max_groups, d->device_max_group_count_x);
    EXPECT_GE(d->max_groups, 65535u);
  }
  if (!std::getenv("RATSLAM_VULKAN_LOCAL_SIZE")) {
    EXPECT_EQ(d->local_size, 64u);
  }
  // Overrides lower the effective limits and only those.
  {
    ScopedEnv bytes("RATSLAM_VULKAN_MAX_BUFFER_BYTES", "4096");
    ScopedEnv groups("RATSLAM_VULKAN_MAX_GROUPS", "7");
    ScopedEnv local("RATSLAM_VULKAN_LOCAL_SIZE", "32");
    RATSLAM_VULKAN_OR_SKIP(lowered, options);
    const auto l = vulkan_diagnostics(*lowered);
    EXPECT_EQ(l->max_buffer_bytes, 4096u);
    EXPECT_EQ(l->max_groups, 7u);
    EXPECT_EQ(l->local_size, 32u);
    EXPECT_EQ(l->device_storage_range, d->device_storage_range);
    EXPECT_EQ(l->device_max_allocation, d->device_max_allocation);
  }
  std::cout << "[ limits   ] " << d->device_name << ": maxStorageBufferRange "
            << d->device_storage_range << ", maxMemoryAllocationSize " << d->device_max_allocation
            << ", maxComputeWorkGroupCount[0] " << d->device_max_group_count_x << ", local size "
            << d->local_size << "\n";
}

TEST(VulkanContextTest, ValidationLayerReportsNoErrorsAfterEveryKernel) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  std::mt19937 rng(7767517);
  for (const SadShape& shape :
       {test::sad_shape(60, 10, 5, 1, false), test::sad_shape(13, 3, 0, 2, true)}) {
    auto store = backend->create_sad_store(shape);
    const auto pixels = test::noise_pixels(130 * test::template_bytes(shape), rng);
    store->append(pixels.data(), 130);
    const auto queries = test::noise_pixels(3 * test::template_bytes(shape), rng);
    SadPerTemplate all;
    store->match(queries.data(), {}, &all);
    SadQuery filtered;
    filtered.max_sum_difference = 100;
    store->match(queries.data(), filtered);
    std::vector<std::uint32_t> matrix(3 * store->size());
    store->similarity(queries.data(), 3, matrix.data());
  }
  auto gist = backend->create_gist_store(512);
  std::vector<float> vectors(40 * 512, 0.25f);
  gist->append(vectors.data(), 40);
  gist->update(7, vectors.data());
  std::vector<float> distances;
  gist->match(vectors.data(), &distances);

  const PoseCellStepParams params = posecell_params(30, 36);
  std::vector<double> grid(30 * 30 * 36, 0.0);
  grid[100] = 1.0;
  backend->posecell_step(grid.data(), params);
  test::expect_validation_clean(*backend);
}

TEST(VulkanContextTest, GrowingBuffersKeepEarlierTemplates) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  auto reference = create_backend(BackendKind::kReference);
  std::mt19937 rng(13);
  const SadShape shape = test::sad_shape(60, 10, 5, 1, false);
  auto want = reference->create_sad_store(shape);
  auto got = backend->create_sad_store(shape);
  auto want_gist = reference->create_gist_store(31);
  auto got_gist = backend->create_gist_store(31);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  // Batches of 1..37 templates: the buffers double many times, each time copied on the device.
  for (std::size_t batch = 1; want->size() < 2500; batch = batch % 37 + 1) {
    const auto pixels = test::noise_pixels(batch * test::template_bytes(shape), rng);
    want->append(pixels.data(), batch);
    got->append(pixels.data(), batch);
    std::vector<float> vectors(batch * 31);
    for (float& v : vectors) v = value(rng);
    want_gist->append(vectors.data(), batch);
    got_gist->append(vectors.data(), batch);
  }
  ASSERT_EQ(got->size(), want->size());
  EXPECT_GE(vulkan_diagnostics(*backend)->growth_copies, 8u);
  for (int q = 0; q < 3; ++q)
    test::expect_same_sad(*want, *got, test::noise_pixels(test::template_bytes(shape), rng));

  std::vector<float> query(31);
  for (float& v : query) v = value(rng);
  std::vector<float> want_distances, got_distances;
  const GistMatch w = want_gist->match(query.data(), &want_distances);
  const GistMatch g = got_gist->match(query.data(), &got_distances);
  EXPECT_EQ(w.index, g.index);
  ASSERT_EQ(want_distances.size(), got_distances.size());
  for (std::size_t i = 0; i < want_distances.size(); ++i)
    ASSERT_NEAR(got_distances[i], want_distances[i], 1e-5 * want_distances[i]) << "vector " << i;
  test::expect_validation_clean(*backend);
}

}  // namespace
}  // namespace ratslam::engine
