// GSOM view cells make the same decisions, and end with the same neurons, whichever backend
// holds the weights and runs the batch distance (reference, cpu, Vulkan on lavapipe in CI).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "frontends/gsom_view_cells.hpp"
#include "support/backend_fixture.hpp"

namespace ratslam::frontends {
namespace {

class GsomBackendTest : public test::BackendTest {};

// Descriptors around 12 random places, revisited in random order with small noise, so the run
// both grows neurons and recognises and adapts them.
std::vector<std::vector<float>> revisits(std::size_t count, std::size_t dim) {
  std::mt19937 rng(7);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::vector<std::vector<float>> places(12, std::vector<float>(dim));
  for (auto& p : places)
    for (float& x : p) x = std::abs(gauss(rng));
  std::uniform_int_distribution<std::size_t> pick(0, places.size() - 1);
  std::vector<std::vector<float>> out;
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<float> v = places[pick(rng)];
    for (float& x : v) x = std::abs(x + 0.05f * gauss(rng));
    normalise_l2(v);
    out.push_back(std::move(v));
  }
  return out;
}

TEST_P(GsomBackendTest, DecisionsAndNeuronsEqualTheReference) {
  GsomParams p;
  p.gist.orientations_per_scale = {8, 8};
  p.gist.blocks = 2;  // 64-D descriptors
  p.novelty_threshold = 0.05;
  GsomViewCells expected(p, std::shared_ptr<engine::ComputeBackend>(std::move(reference_)));
  GsomViewCells got(p, std::shared_ptr<engine::ComputeBackend>(std::move(backend_)));
  std::size_t recognised = 0;
  for (const std::vector<float>& v : revisits(150, 64)) {
    const ViewMatch want = expected.process_descriptor(v);
    const ViewMatch have = got.process_descriptor(v);
    ASSERT_EQ(have.id, want.id);
    ASSERT_EQ(have.is_new, want.is_new);
    if (std::isinf(want.error))  // the first input: no neuron to compare with
      ASSERT_EQ(have.error, want.error);
    else
      ASSERT_NEAR(have.error, want.error, 1e-5);
    if (!want.is_new) ++recognised;
  }
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_GT(expected.size(), 5u);  // it grew neurons ...
  EXPECT_GT(recognised, 50u);      // ... and recognised revisits
  for (std::size_t n = 0; n < expected.size(); ++n) {
    const std::vector<float>& a = expected.weights(static_cast<int>(n));
    const std::vector<float>& b = got.weights(static_cast<int>(n));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5) << n << "," << i;
  }
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(GsomBackendTest);

}  // namespace
}  // namespace ratslam::frontends
